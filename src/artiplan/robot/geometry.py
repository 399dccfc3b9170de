"""Self-intersection of the chain, and the chain leaving the table: links are segments.

Two non-adjacent links collide when the segments come closer than ``clearance`` (the
wooden links have a width); two adjacent links share only their joint, so they collide
when one folds back onto the other (the joint angle within ``fold_deg`` of 180°). A link
leaves a table when a joint or end of it comes within ``margin`` of an edge (half the
link's width: its side is then over the edge). A motion is checked by sweeping it in
sub-steps of at most ``sweep_deg``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from artiplan.model import ArticulatedObject
from artiplan.robot.scene import Point, Pose, angle_error


@dataclass(frozen=True, slots=True)
class Contact:
    """The first pair of links found touching: link indices (1-based), and where."""

    first: int
    second: int
    fraction: float = 1.0  # how far through the checked motion the contact happens

    def __str__(self) -> str:
        return f"l{self.first} touches l{self.second}"


def _orient(a: Point, b: Point, c: Point) -> float:
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])


def _point_segment(p: Point, a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    norm = dx * dx + dy * dy
    t = 0.0 if norm == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / norm))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def segment_distance(a: Point, b: Point, c: Point, d: Point) -> float:
    """Shortest distance between segments ``ab`` and ``cd`` (0 when they cross)."""
    o1, o2, o3, o4 = _orient(a, b, c), _orient(a, b, d), _orient(c, d, a), _orient(c, d, b)
    if o1 * o2 < 0 and o3 * o4 < 0:
        return 0.0
    return min(
        _point_segment(a, c, d),
        _point_segment(b, c, d),
        _point_segment(c, a, b),
        _point_segment(d, a, b),
    )


def self_contact(
    obj: ArticulatedObject, pose: Pose, clearance: float = 0.02, fold_deg: float = 10.0
) -> Contact | None:
    """The first touching pair of links in ``pose``, or ``None`` if the chain is free."""
    pts = pose.points(obj)
    n = obj.joints
    for i in range(1, n):
        joint_angle = pose.orientations[i] - pose.orientations[i - 1]
        if angle_error(joint_angle, 180.0) < fold_deg:
            return Contact(i, i + 1)
    for i in range(n):
        for k in range(i + 2, n):
            if segment_distance(pts[i], pts[i + 1], pts[k], pts[k + 1]) < clearance:
                return Contact(i + 1, k + 1)
    return None


def sweep_contact(
    obj: ArticulatedObject,
    motion: Callable[[float], Pose],
    degrees: float,
    sweep_deg: float = 5.0,
) -> Contact | None:
    """The first contact along ``motion(f)`` for f in (0, 1], sampled every ``sweep_deg``.

    ``motion(f)`` is the pose after the fraction ``f`` of a rotation of ``degrees``.
    """
    steps = max(1, math.ceil(abs(degrees) / sweep_deg))
    for s in range(1, steps + 1):
        fraction = s / steps
        contact = self_contact(obj, motion(fraction))
        if contact is not None:
            return Contact(contact.first, contact.second, fraction)
    return None


def off_table(obj: ArticulatedObject, pose: Pose, table: Point, margin: float = 0.03) -> int | None:
    """The first link of ``pose`` reaching within ``margin`` of the edge of a table of
    half-sizes ``table`` centred on the origin, or ``None`` if the chain is on it."""
    pts = pose.points(obj)
    for link in range(1, obj.joints + 1):
        for x, y in (pts[link - 1], pts[link]):
            if abs(x) > table[0] - margin or abs(y) > table[1] - margin:
                return link
    return None


def sweep_off_table(
    obj: ArticulatedObject,
    motion: Callable[[float], Pose],
    degrees: float,
    table: Point,
    sweep_deg: float = 5.0,
) -> int | None:
    """The first link that leaves the table along ``motion`` (as :func:`sweep_contact`
    samples it), or ``None`` if the chain stays on it."""
    steps = max(1, math.ceil(abs(degrees) / sweep_deg))
    for s in range(1, steps + 1):
        link = off_table(obj, motion(s / steps), table)
        if link is not None:
            return link
    return None
