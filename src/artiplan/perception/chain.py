"""Fitting an untagged articulated chain to its points on a table.

The structure comes from the knowledge base: how many links, their lengths, and the
links' width and thickness. The steps (:func:`perceive_chain`):

1. depth image → points in the table frame (:mod:`artiplan.perception.cloud`);
2. the table plane by RANSAC and least squares; the object's points are those between
   half and twice the links' thickness above it (the arms, the floor, stray returns are
   elsewhere);
3. the points on a 5 mm grid, holes closed; the chain's two ends are the cells farthest
   apart along the object (geodesic distance on the grid);
4. from each end a beam search lays the links one after another (every 2°, a link
   scored by how much of its rectangle the points cover, minus what it would share with
   links laid before), then a robust least-squares fit of the joint position and every
   orientation to all the points (point-to-centreline distances, and the centrelines'
   coverage so the ends sit where the points end);
5. each link's confidence is the covered fraction of its centreline away from its joints;
   a link below ``min_confidence`` (hidden by an arm, or off the image) is reported
   unseen: no orientation, never a guess.

A chain whose lengths read the same from both ends fits equally well from either: which
end is ``l1`` is then decided by the prior (the belief, or the configuration the task
states), and reported ambiguous when there is none.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from artiplan.errors import InputError
from artiplan.model import angle_difference
from artiplan.perception.cloud import CameraPose, Intrinsics, back_project, fit_plane
from artiplan.perception.grid import ObjectGrid

Point = tuple[float, float]

_ANGLES = np.radians(np.arange(0.0, 360.0, 2.0))
_ALONG = np.stack([np.cos(_ANGLES), np.sin(_ANGLES)], axis=1)  # each angle's direction
_ACROSS = np.stack([-_ALONG[:, 1], _ALONG[:, 0]], axis=1)
_BEAM = 10
#: The object's points start this fraction of the links' thickness above the table:
#: the links' tops, hardly their sides.
BAND_FLOOR = 0.75
_PER_PARENT = 3


@dataclass(frozen=True, slots=True)
class ChainStructure:
    """What the knowledge base knows of the object: link lengths, width and thickness
    (metres)."""

    lengths: tuple[float, ...]
    width: float = 0.05
    thickness: float = 0.02

    def __post_init__(self) -> None:
        if not self.lengths or min(self.lengths) <= 0 or self.width <= 0 or self.thickness <= 0:
            raise InputError(
                f"chain structure: lengths {self.lengths}, width {self.width}, thickness "
                f"{self.thickness} (at least one link; every size > 0)"
            )


@dataclass(frozen=True, slots=True)
class ChainPrior:
    """What the robot believed before looking: where ``j1`` was (``None``: unknown) and
    each link's orientation in degrees (``None``: unknown). Used to tell the ends of a
    symmetric chain apart and as a start of the fit, never to fill in what is not seen.
    ``also`` are other poses (``j1``, every orientation) the chain may be in: where the
    last look saw it, when the belief is where a step should have left it (a step that
    was blocked or slipped leaves it nearer the last look); each is a start of the fit
    too, and the points decide."""

    base: Point | None
    orientations: tuple[float | None, ...]
    also: tuple[tuple[Point, tuple[float, ...]], ...] = ()


class LinkStatus(enum.Enum):
    """Whether a link's orientation was measured."""

    SEEN = "seen"
    UNSEEN = "unseen"  # too little of it in the image: hidden, or off the image


class EndChoice(enum.Enum):
    """How the fit decided which end of the chain is ``l1``."""

    SHAPE = "shape"  # only one way round fits the lengths
    PRIOR = "prior"  # both fit; the one nearer the prior
    AMBIGUOUS = "ambiguous"  # both fit and there was no prior: the first end found


@dataclass(frozen=True, slots=True)
class LinkEstimate:
    """One link: its orientation in the table frame (degrees, ``None`` when unseen) and
    the fraction of its centreline the points cover."""

    orientation_deg: float | None
    confidence: float
    status: LinkStatus


@dataclass(frozen=True, slots=True)
class ChainEstimate:
    """The chain as perceived: ``j1`` on the table (metres), every link, how ``l1``'s end
    was chosen, how many object points there were and the table's RMS fit (metres)."""

    base: Point
    links: tuple[LinkEstimate, ...]
    end: EndChoice
    object_points: int
    table_rms: float

    @property
    def orientations(self) -> tuple[float | None, ...]:
        """Each link's orientation (degrees) or ``None`` when unseen."""
        return tuple(link.orientation_deg for link in self.links)


def perceive_chain(
    depth: np.ndarray,
    intrinsics: Intrinsics,
    pose: CameraPose,
    structure: ChainStructure,
    prior: ChainPrior | None = None,
    *,
    min_confidence: float = 0.6,
) -> ChainEstimate:
    """The chain in one depth image (metres, ``NaN``: no return) from a camera with
    ``intrinsics`` at ``pose`` in the table frame (module docstring)."""
    points, _ = back_project(depth, intrinsics)
    if len(points) < 3:
        raise InputError("depth image: fewer than three pixels have a return")
    table = pose.to_world(points)
    fit = fit_plane(table, np.random.default_rng(0))
    plane = fit.plane.facing(np.array([0.0, 0.0, 1.0]))
    height = plane.height(table)
    band = (height > BAND_FLOOR * structure.thickness) & (height < 2.0 * structure.thickness)
    # On the plane: the table frame's x and y, the plane's own tilt neglected (≪ 1°).
    xy = table[band][:, :2]
    return fit_chain(xy, structure, prior, min_confidence=min_confidence, table_rms=fit.rms)


def fit_chain(
    xy: np.ndarray,
    structure: ChainStructure,
    prior: ChainPrior | None = None,
    *,
    min_confidence: float = 0.6,
    table_rms: float = 0.0,
) -> ChainEstimate:
    """The chain fitted to the object's points on the table plane (N × 2, metres)."""
    grid = ObjectGrid.of(np.asarray(xy, dtype=float), structure.width)
    if grid is None:
        unseen = LinkEstimate(None, 0.0, LinkStatus.UNSEEN)
        base = prior.base if prior is not None and prior.base is not None else (0.0, 0.0)
        return ChainEstimate(base, (unseen,) * len(structure.lengths), EndChoice.AMBIGUOUS,
                             len(xy), table_rms)
    tree = cKDTree(grid.points)
    fits = []
    for tip, line in grid.ends():
        starts = [_beam(grid, structure, tip), _walk(line, structure)]
        fits += [_refine(grid, tree, structure, p) for p in starts if p is not None]
    fits += [_refine(grid, tree, structure, guess) for guess in _guesses(prior, structure)]
    scored = sorted(((_cost(grid, tree, structure, p), i, p) for i, p in enumerate(fits)))
    best, end = scored[0][2], EndChoice.SHAPE
    rival = _reversal(best, structure)
    if rival is None:
        # Lengths that differ along the chain: the other end's best fit is a rival only
        # if it explains the points about as well.
        rival = next(
            (p for c, _, p in scored[1:]
             if _reversed(best, p, structure) and c - scored[0][0] < 0.02),
            None,
        )
    if rival is not None:
        if prior is None:
            end = EndChoice.AMBIGUOUS
        else:
            end = EndChoice.PRIOR
            best = min((best, rival), key=lambda p: _prior_distance(p, prior))
    links = _links(grid, tree, structure, best, min_confidence)
    return ChainEstimate((float(best[0]), float(best[1])), links, end, len(xy), table_rms)


def _guesses(prior: ChainPrior | None, structure: ChainStructure) -> list[np.ndarray]:
    """The prior's poses known in full (``j1`` and every orientation) as fit parameters."""
    if prior is None:
        return []
    poses = [(prior.base, prior.orientations), *prior.also]
    return [
        np.array([*base, *np.radians(np.asarray(thetas, dtype=float))])
        for base, thetas in poses
        if base is not None and len(thetas) == len(structure.lengths)
        and all(t is not None for t in thetas)
    ]


def _walk(line: np.ndarray, structure: ChainStructure) -> np.ndarray | None:
    """Parameters laid along a centreline: ``j1`` at its start, each next joint where the
    line first reaches the link's length from the joint before (``None`` if it ends)."""
    joint, position = line[0], 0
    params = [float(joint[0]), float(joint[1])]
    for length in structure.lengths:
        distances = np.linalg.norm(line[position:] - joint, axis=1)
        beyond = np.flatnonzero(distances >= length)
        if len(beyond) == 0:
            # The line stops short of the free end (its last centroid is inside the
            # link): aim at where it stops, if that is most of a link away.
            if distances[-1] < 0.5 * length:
                return None
            k, target = len(line) - 1, line[-1]
        else:
            k = position + int(beyond[0])
            # Between the samples k − 1 and k: the point at exactly ``length``.
            a, b = line[max(k - 1, 0)], line[k]
            da, db = np.linalg.norm(a - joint), np.linalg.norm(b - joint)
            t = 0.0 if db == da else float(np.clip((length - da) / (db - da), 0.0, 1.0))
            target = a + t * (b - a)
        params.append(math.atan2(target[1] - joint[1], target[0] - joint[0]))
        joint = joint + length * np.array([math.cos(params[-1]), math.sin(params[-1])])
        position = k
    return np.array(params)


# -- laying the links: the beam search ---------------------------------------------------


def _samples(length: float, width: float) -> tuple[np.ndarray, np.ndarray]:
    """Sample positions along (fraction of the length) and across (metres) a link, away
    from its ends, where the neighbours overlap it."""
    margin = min(0.5 * width, 0.25 * length)
    along = np.linspace(margin, length - margin, max(3, round(length / 0.01))) / length
    across = np.array([-0.3, 0.0, 0.3]) * width
    return along, across


def _beam(grid: ObjectGrid, structure: ChainStructure, end: np.ndarray) -> np.ndarray:
    """Initial parameters (j1 x, y, then each orientation in radians) laid from ``end``."""
    width = structure.width
    # A state: (score, joints so far, orientations so far)
    states: list[tuple[float, list[np.ndarray], list[float]]] = []
    first: list[tuple[float, list[np.ndarray], list[float]]] = []
    for shift in (-0.5, 0.0, 0.5):
        starts = end + shift * width * _ACROSS  # the end cell may be a corner of the end face
        for score, k in _best_angles(grid, structure, 0, starts, []):
            first.append((score, [starts[k]], [float(_ANGLES[k])]))
    states = sorted(first, key=lambda s: -s[0])[:_BEAM]
    for link in range(1, len(structure.lengths)):
        grown = []
        for score, joints, thetas in states:
            length = structure.lengths[link - 1]
            joint = joints[-1] + length * np.array([math.cos(thetas[-1]), math.sin(thetas[-1])])
            starts = np.repeat(joint[None, :], len(_ANGLES), axis=0)
            segments = _segments(joints, thetas, structure)[:-1]  # not the neighbour
            # A joint bent past 150° folds a link onto its neighbour: contact, never a pose.
            bend = (_ANGLES - thetas[-1] + math.pi) % (2 * math.pi) - math.pi
            allowed = np.abs(bend) <= math.radians(150.0)
            for s, k in _best_angles(grid, structure, link, starts, segments, allowed=allowed):
                grown.append((score + s, [*joints, joint], [*thetas, float(_ANGLES[k])]))
        states = sorted(grown, key=lambda s: -s[0])[:_BEAM]
    _, joints, thetas = states[0]
    return np.array([*joints[0], *thetas])


def _segments(
    joints: list[np.ndarray], thetas: list[float], structure: ChainStructure
) -> list[tuple[np.ndarray, np.ndarray]]:
    return [
        (j, j + structure.lengths[i] * np.array([math.cos(t), math.sin(t)]))
        for i, (j, t) in enumerate(zip(joints, thetas, strict=True))
    ]


def _best_angles(
    grid: ObjectGrid,
    structure: ChainStructure,
    link: int,
    starts: np.ndarray,
    earlier: list[tuple[np.ndarray, np.ndarray]],
    *,
    allowed: np.ndarray | None = None,
) -> list[tuple[float, int]]:
    """The best few directions for ``link`` from ``starts`` (one start per angle): local
    maxima of the score, best first."""
    length = structure.lengths[link]
    along, across = _samples(length, structure.width)
    pts = (
        starts[:, None, None, :]
        + (along * length)[None, :, None, None] * _ALONG[:, None, None, :]
        + across[None, None, :, None] * _ACROSS[:, None, None, :]
    )
    flat = pts.reshape(len(_ANGLES), -1, 2)
    score = grid.covered(flat).mean(axis=1)
    clearance = structure.width + 0.005
    centre = pts[:, :, len(across) // 2, :]  # the centreline's samples
    for a, b in earlier:
        # Only links within reach of this one's start can share cells with it.
        if _distance_to_segment(starts[:1], a, b)[0] > length + clearance:
            continue
        score -= 2.0 * (_distance_to_segment(centre, a, b) < clearance).mean(axis=1)
    if allowed is not None:
        score = np.where(allowed, score, -np.inf)
    peaks = (score >= np.roll(score, 1)) & (score >= np.roll(score, -1)) & np.isfinite(score)
    order = [int(k) for k in np.argsort(-score) if peaks[k]]
    return [(float(score[k]), k) for k in order[:_PER_PARENT]]


def _distance_to_segment(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    t = np.clip(((pts - a) @ ab) / max(float(ab @ ab), 1e-12), 0.0, 1.0)
    return np.asarray(np.linalg.norm(pts - (a + t[..., None] * ab), axis=-1))


# -- the least-squares fit ---------------------------------------------------------------


def _joints(params: np.ndarray, structure: ChainStructure) -> np.ndarray:
    """``j1 … jn`` and the free end (n + 1 × 2) of a parameter vector."""
    thetas = params[2:]
    steps = np.array(structure.lengths)[:, None] * np.stack([np.cos(thetas), np.sin(thetas)], 1)
    return np.vstack([params[:2], params[:2] + np.cumsum(steps, axis=0)])


def _segment_distances(points: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """Each point's distance (P × K) to each link's centreline segment."""
    a, b = joints[:-1], joints[1:]
    ab = b - a
    rel = points[:, None, :] - a[None, :, :]
    t = np.clip(np.einsum("pkd,kd->pk", rel, ab) / np.einsum("kd,kd->k", ab, ab), 0.0, 1.0)
    nearest = a[None, :, :] + t[..., None] * ab[None, :, :]
    return np.asarray(np.linalg.norm(points[:, None, :] - nearest, axis=-1))


def _point_distances(points: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """Each point's distance to the nearest link centreline."""
    return np.asarray(_segment_distances(points, joints).min(axis=1))


def _centrelines(params: np.ndarray, structure: ChainStructure) -> np.ndarray:
    joints = _joints(params, structure)
    samples = []
    for i, length in enumerate(structure.lengths):
        t = np.linspace(0.0, 1.0, max(3, round(length / 0.01) + 1))
        samples.append(joints[i] + t[:, None] * (joints[i + 1] - joints[i]))
    return np.asarray(np.vstack(samples))


def _subsample(points: np.ndarray, limit: int = 2500) -> np.ndarray:
    if len(points) <= limit:
        return points
    return np.asarray(points[np.linspace(0, len(points) - 1, limit).astype(int)])


def _assign(
    points: np.ndarray, joints: np.ndarray, thetas: np.ndarray, structure: ChainStructure
) -> tuple[np.ndarray, np.ndarray]:
    """Each point's link, and whether it is used: only points on a link's own stretch,
    away from where a bent joint's neighbour overlaps it (``w/2 · tan(bend/2)`` from the
    joint, on both sides alike: excluding only the inner side of a bend would pull the
    link outwards)."""
    width, lengths = structure.width, np.array(structure.lengths)
    bends = np.abs((np.diff(thetas) + math.pi) % (2 * math.pi) - math.pi)
    overlap = 0.5 * width * np.tan(np.minimum(bends, math.radians(150.0)) / 2) + 0.003
    start = np.concatenate([[0.0], overlap])
    stop = lengths - np.concatenate([overlap, [0.0]])
    u = np.stack([np.cos(thetas), np.sin(thetas)], axis=1)
    normal = np.stack([-u[:, 1], u[:, 0]], axis=1)
    rel = points[:, None, :] - joints[None, :-1, :]
    along = np.einsum("pkd,kd->pk", rel, u)
    across = np.abs(np.einsum("pkd,kd->pk", rel, normal))
    inside = (along > start) & (along < stop) & (across < 0.75 * width)
    # The free ends: points just beyond them still belong to the end links.
    near = across < 0.75 * width
    inside[:, 0] |= (along[:, 0] > -0.02) & (along[:, 0] <= start[0]) & near[:, 0]
    last = len(lengths) - 1
    inside[:, last] |= (
        (along[:, last] >= stop[last]) & (along[:, last] < lengths[last] + 0.02)
        & near[:, last]
    )
    score = np.where(inside, across, np.inf)
    own = np.argmin(score, axis=1)
    return own, np.isfinite(score[np.arange(len(points)), own])


def _refine(
    grid: ObjectGrid, tree: cKDTree, structure: ChainStructure, start: np.ndarray
) -> np.ndarray:
    """Gauss–Newton on the chain's parameters: every point's signed distance from its
    link's centreline (zero on average across a link's width when the line is centred),
    and where the points end along the first and the last link (the chain's two free
    ends). Points where two links overlap at a joint, and points farther than a width
    from every link, are left out; weights are recomputed each step (Huber)."""
    points = _subsample(grid.points)
    lengths = np.array(structure.lengths)
    width, n = structure.width, len(structure.lengths)
    params = np.array(start, dtype=float)
    for _ in range(15):
        joints = _joints(params, structure)
        own, use = _assign(points, joints, params[2:], structure)
        thetas = params[2:]
        u = np.stack([np.cos(thetas), np.sin(thetas)], axis=1)
        normal = np.stack([-u[:, 1], u[:, 0]], axis=1)
        p, k = points[use], own[use]
        rel = p - joints[k]
        residual = np.einsum("pd,pd->p", normal[k], rel)
        jac = np.zeros((len(p), n + 2))
        jac[:, 0], jac[:, 1] = -normal[k, 0], -normal[k, 1]
        # j_k moves with every upstream orientation: ∂j_k/∂θ_m = L_m·n_m (m < k).
        lever = lengths[:, None] * normal  # L_m·n_m
        upstream = np.arange(n)[None, :] < k[:, None]
        jac[:, 2:] = -np.where(upstream, normal[k] @ lever.T, 0.0)
        jac[np.arange(len(p)), 2 + k] = -np.einsum("pd,pd->p", u[k], rel)
        rows, values = [jac], [residual]
        for link, side in ((0, 0.0), (n - 1, 1.0)):
            mine = p[k == link]
            if len(mine) < 5:
                continue
            along = (mine - joints[link]) @ u[link]
            # Where the points end, robustly: the 2nd and 98th percentiles of a uniform
            # stretch lie 2 % of it inside its ends.
            low, high = np.percentile(along, [2.0, 98.0])
            reach = 0.02 / 0.96 * (high - low)
            measured = float(low - reach) if side == 0 else float(high + reach - lengths[link])
            row = np.zeros(n + 2)
            row[:2] = -u[link]
            if link == n - 1:
                row[2:] = -np.where(np.arange(n) < link, u[link] @ lever.T, 0.0)
            weight = math.sqrt(max(10.0, 0.05 * len(mine)))
            rows.append(weight * row[None, :])
            values.append(np.array([weight * measured]))
        jac_all, res_all = np.vstack(rows), np.concatenate(values)
        # Huber beyond half a width: a link's own points are never down-weighted.
        scale = 0.5 * width
        w = np.minimum(1.0, scale / np.maximum(np.abs(res_all), 1e-12))
        weighted = jac_all * w[:, None]
        normal_matrix = jac_all.T @ weighted + 1e-9 * np.eye(n + 2)
        step = np.linalg.solve(normal_matrix, -(weighted.T @ res_all))
        params = params + step
        if np.max(np.abs(step[2:])) < 1e-5 and np.max(np.abs(step[:2])) < 1e-5:
            break
    return params


def _cost(grid: ObjectGrid, tree: cKDTree, structure: ChainStructure, params: np.ndarray) -> float:
    """How badly ``params`` explain the points: the uncovered centreline, and the points
    outside every link."""
    joints = _joints(params, structure)
    outside = float(np.mean(_point_distances(grid.points, joints) > 0.6 * structure.width))
    gaps, _ = tree.query(_centrelines(params, structure))
    return outside + float(np.mean(np.asarray(gaps) > 0.01))


def _reversal(params: np.ndarray, structure: ChainStructure) -> np.ndarray | None:
    """The same chain read from its other end, when its lengths read the same both ways
    (``None`` otherwise)."""
    if structure.lengths != structure.lengths[::-1]:
        return None
    free_end = _joints(params, structure)[-1]
    return np.array([*free_end, *(params[2:][::-1] + math.pi)])


def _reversed(a: np.ndarray, b: np.ndarray, structure: ChainStructure) -> bool:
    """Whether ``b`` is ``a`` read from the other end (its ``j1`` at ``a``'s free end)."""
    return bool(np.linalg.norm(_joints(a, structure)[-1] - b[:2]) < structure.width)


def _prior_distance(params: np.ndarray, prior: ChainPrior) -> float:
    total = 0.0
    if prior.base is not None:
        total += float(np.hypot(params[0] - prior.base[0], params[1] - prior.base[1])) * 10.0
    for theta, belief in zip(np.degrees(params[2:]), prior.orientations, strict=True):
        if belief is not None:
            total += abs(angle_difference(theta, belief)) / 180.0
    return total


def _links(
    grid: ObjectGrid,
    tree: cKDTree,
    structure: ChainStructure,
    params: np.ndarray,
    min_confidence: float,
) -> tuple[LinkEstimate, ...]:
    joints = _joints(params, structure)
    links = []
    for i, length in enumerate(structure.lengths):
        along, _ = _samples(length, structure.width)
        pts = joints[i] + along[:, None] * (joints[i + 1] - joints[i])
        gaps, _ = tree.query(pts)
        confidence = float(np.mean(np.asarray(gaps) < 0.01))
        if confidence < min_confidence:
            links.append(LinkEstimate(None, confidence, LinkStatus.UNSEEN))
        else:
            theta = float(np.degrees(params[2 + i])) % 360.0
            links.append(LinkEstimate(theta, confidence, LinkStatus.SEEN))
    return tuple(links)
