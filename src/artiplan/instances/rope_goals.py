"""Goal shapes of a real rope as centrelines on the table, and the shape error
(docs/rope.md).

A goal is a polyline from the rope's first end, which lies at the origin pointing along
+x (the start: the rope laid straight), of the rope's length. Named shapes: ``u`` (two
arms joined by a half circle), ``s`` (a half circle one way, then one the other way),
``l`` (two arms and a quarter circle), ``arc`` (a circular arc turning 180°), ``circle``
(a circle turning 330°: closed, the ends would touch, and a rope touching itself has no
centreline to see). ``random`` shapes are smooth: the curvature along the rope is a sum of
three sines of random amplitude and phase from ``random.Random(seed)``, redrawn until the
shape keeps 5 cm clear of itself. A JSON goal is ``{"format": "artiplan-rope-goal",
"version": 1, "points": [[x, y], …]}`` in metres, relative to the first end.

The error (Yu et al., *Global Model Learning for Large Deformation Control of Elastic
Deformable Linear Objects*, T-RO 2023): 10 feature points equally spaced along the rope
and along the goal, the L2 norm of their 10 stacked distances; success is an error below
5 cm.
"""

from __future__ import annotations

import enum
import itertools
import json
import math
import random
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from artiplan.errors import InputError
from artiplan.model import angle_difference

Point = tuple[float, float]

#: The feature points of the shape error, and its success threshold (metres).
FEATURE_POINTS = 10
SUCCESS_M = 0.05
_SAMPLES = 200  # points of a generated goal


class GoalShape(enum.Enum):
    """The named goal shapes (module docstring)."""

    U = "u"
    S = "s"
    L = "l"
    ARC = "arc"
    CIRCLE = "circle"
    RANDOM = "random"

    @classmethod
    def parse(cls, text: str) -> GoalShape:
        """The shape named ``text`` (any case); anything else is an :class:`InputError`."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(s.value for s in cls)
            raise InputError(f"unknown goal shape {text!r} (known: {known})") from None


def _integrate(curvature: Sequence[float], length: float) -> list[Point]:
    """The polyline of a curve starting at the origin along +x with the given curvature
    (1/m) at ``len(curvature)`` equal steps."""
    ds = length / len(curvature)
    x = y = heading = 0.0
    points = [(0.0, 0.0)]
    for k in curvature:
        heading += k * ds / 2
        x, y = x + ds * math.cos(heading), y + ds * math.sin(heading)
        heading += k * ds / 2
        points.append((x, y))
    return points


def _pieces(pieces: Sequence[tuple[float, float]], length: float) -> list[Point]:
    """A curve of (share of the length, turn in degrees) pieces of constant curvature."""
    curvature: list[float] = []
    for share, turn in pieces:
        n = round(share * _SAMPLES)
        curvature += [math.radians(turn) / (share * length)] * n
    return _integrate(curvature, length)


def goal_centreline(shape: GoalShape, length: float, seed: int = 1) -> list[Point]:
    """The goal polyline of ``shape`` for a rope ``length`` metres long."""
    if shape is GoalShape.U:
        return _pieces([(0.25, 0.0), (0.5, 180.0), (0.25, 0.0)], length)
    if shape is GoalShape.S:
        return _pieces([(0.1, 0.0), (0.4, 180.0), (0.4, -180.0), (0.1, 0.0)], length)
    if shape is GoalShape.L:
        return _pieces([(0.4, 0.0), (0.2, 90.0), (0.4, 0.0)], length)
    if shape is GoalShape.ARC:
        return _pieces([(1.0, 180.0)], length)
    if shape is GoalShape.CIRCLE:
        return _pieces([(1.0, 330.0)], length)
    return random_goal(random.Random(seed), length)


def random_goal(rng: random.Random, length: float) -> list[Point]:
    """A smooth random goal (module docstring), clear of itself by 5 cm."""
    for _ in range(1000):
        modes = [(rng.uniform(-1.0, 1.0), rng.uniform(0, 2 * math.pi)) for _ in range(3)]
        curvature = [
            sum(a * 6.0 / (m + 1) * math.sin((m + 1) * math.pi * i / _SAMPLES + phase)
                for m, (a, phase) in enumerate(modes))
            for i in range(_SAMPLES)
        ]
        points = _integrate(curvature, length)
        if clear_of_itself(points, 0.05):
            return points
    raise InputError("no random goal shape clear of itself was found in 1000 draws")


def clear_of_itself(points: Sequence[Point], gap: float) -> bool:
    """Whether points more than ``3 · gap`` apart along the polyline are ``gap`` apart."""
    xy = np.asarray(points, dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    apart = np.abs(arc[:, None] - arc[None, :]) > 3 * gap
    near = np.linalg.norm(xy[:, None, :] - xy[None, :, :], axis=-1) < gap
    return not bool(np.any(apart & near))


def read_goal(path: Path) -> list[Point]:
    """A JSON goal file (module docstring); bad content is an :class:`InputError`
    naming the file."""
    try:
        document = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise InputError(f"{path}: cannot read the goal file ({error.strerror})") from None
    except json.JSONDecodeError as error:
        raise InputError(f"{path}:{error.lineno}: not JSON ({error.msg})") from None
    if not isinstance(document, dict) or document.get("format") != "artiplan-rope-goal":
        raise InputError(f"{path}: not an artiplan rope goal (format artiplan-rope-goal)")
    if document.get("version") != 1:
        raise InputError(f"{path}: rope goal version {document.get('version')!r} (known: 1)")
    points = document.get("points")
    if not isinstance(points, list) or len(points) < 2:
        raise InputError(f"{path}: 'points' must be a list of at least two [x, y] pairs")
    out: list[Point] = []
    for i, p in enumerate(points):
        if not (isinstance(p, list) and len(p) == 2
                and all(isinstance(v, int | float) and not isinstance(v, bool) for v in p)
                and all(math.isfinite(v) for v in p)):
            raise InputError(f"{path}: point {i} must be [x, y], two finite numbers, got {p!r}")
        out.append((float(p[0]), float(p[1])))
    if sum(math.dist(a, b) for a, b in itertools.pairwise(out)) <= 0:
        raise InputError(f"{path}: the goal polyline has zero length")
    return out


def placed(points: Sequence[Point], base: Point) -> list[Point]:
    """``points`` (relative to the first end) with the first end at ``base``."""
    return [(x + base[0], y + base[1]) for x, y in points]


def feature_points(points: Sequence[Point], count: int = FEATURE_POINTS) -> np.ndarray:
    """``count`` points equally spaced by arc length along ``points``, both ends
    included (count × 2)."""
    xy = np.asarray(points, dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    wanted = np.linspace(0.0, arc[-1], count)
    return np.column_stack([np.interp(wanted, arc, xy[:, 0]), np.interp(wanted, arc, xy[:, 1])])


@dataclass(frozen=True, slots=True)
class ShapeError:
    """The shape error of a rope against its goal: the L2 norm of the stacked feature
    point distances and their mean (metres), and whether it counts as success."""

    norm_m: float
    mean_point_m: float

    @property
    def success(self) -> bool:
        """An error below :data:`SUCCESS_M`."""
        return self.norm_m < SUCCESS_M

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for traces and bench records."""
        return {
            "error_cm": round(100 * self.norm_m, 2),
            "mean_point_cm": round(100 * self.mean_point_m, 2),
            "success": self.success,
        }


def shape_error(rope: Sequence[Point], goal: Sequence[Point]) -> ShapeError:
    """The error of the centreline ``rope`` against ``goal`` (both in the table frame,
    each from its first end)."""
    distances = np.linalg.norm(feature_points(rope) - feature_points(goal), axis=1)
    return ShapeError(float(np.linalg.norm(distances)), float(np.mean(distances)))


#: How many links ahead a steered link aims (:func:`steered`): one link would turn it by
#: the whole sideways error of its first joint at once, and by a centimetre of the depth
#: camera's error (~6°, beyond the 5° a link is laid to); two halve both.
STEER_LOOKAHEAD = 2
#: The most a link's target is steered off the goal's own orientation (degrees): a bin.
STEER_LIMIT_DEG = 15.0


def steered(
    orientations: Sequence[float], rope: Sequence[Point], goal: Sequence[Point]
) -> tuple[float, ...]:
    """The goal's link ``orientations`` (degrees, ``k`` links), each turned toward where
    the goal is from where the link's first joint lies on ``rope``: the shape is judged by
    positions (:func:`shape_error`), and a link laid at the goal's orientation from a joint
    already off the goal keeps the rest of the rope off by as much. Link ``l_i`` aims
    from its first joint on the rope at the goal's joint :data:`STEER_LOOKAHEAD` links on,
    the turn against the goal's own chord there at most :data:`STEER_LIMIT_DEG`."""
    k = len(orientations)
    seen, wanted = feature_points(rope, k + 1), feature_points(goal, k + 1)
    out = []
    for i, theta in enumerate(orientations):
        ahead = wanted[min(i + STEER_LOOKAHEAD, k)]
        aim, chord = ahead - seen[i], ahead - wanted[i]
        turn = angle_difference(math.degrees(math.atan2(aim[1], aim[0])),
                                math.degrees(math.atan2(chord[1], chord[0])))
        out.append(theta + max(-STEER_LIMIT_DEG, min(STEER_LIMIT_DEG, turn)))
    return tuple(out)
