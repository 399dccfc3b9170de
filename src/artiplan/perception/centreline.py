"""A rope seen from above: its points → its ordered centreline → the articulated
abstraction (docs/rope.md).

The rope's cells are found on the table by their height above the fitted table plane
(:func:`rope_cells`: sliding windows of a cell, hysteresis against the sensor's noise).
Its ordered centreline (:func:`extract`): one end is the cell farthest along the cells'
neighbour graph from any cell; the cells are binned by their distance along the graph
from that end, and each bin's centre, moved to the height-weighted centre of the points
around it, is a point of the centreline; the other end is the last bin. A bin whose cells
lie far apart is a strand crossing the rope (or two ropes): refused with
:attr:`CentrelineStatus.CROSSING`, never guessed. The line is smoothed, and a line much
shorter than the rope is :attr:`CentrelineStatus.TOO_SHORT`.

The abstraction of a centreline is ``k`` links of equal arc length: the points at arc
lengths 0, L/k, …, L and each chord's absolute orientation (degrees, continuous); the
robot loop's perception puts them on the grid of δ.
"""

from __future__ import annotations

import enum
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import label, uniform_filter
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, shortest_path
from scipy.spatial import cKDTree

from artiplan.errors import InputError
from artiplan.model import angle_difference

Point = tuple[float, float]


class CentrelineStatus(enum.Enum):
    """How extracting a centreline ended."""

    FOUND = "found"
    TOO_FEW_POINTS = "too few points"  # the rope is not (or hardly) in the cloud
    TOO_MANY_POINTS = "too many points"  # the table is not flat, or something else lies there
    CROSSING = "crossing"  # the rope's points branch: it crosses itself
    TOO_SHORT = "too short"  # the path covers too little of the rope's known length


@dataclass(frozen=True, slots=True)
class CentrelineSettings:
    """Extraction parameters (metres): the lowest mean height of a rope cell above the
    table, and of the cells that make a part of it the rope's (hysteresis); the height
    above which points are not the rope, the cell size, how close cells are neighbours,
    the widest spread of rope cells at one distance along it (a crossing strand's is
    wider); the shortest share
    of the known length, and the smoothing window (cells)."""

    low: float = 0.0015
    strong: float = 0.003
    high: float = 0.03
    cell: float = 0.015
    gap: float = 0.035  # bridges one lost cell
    branch: float = 0.06
    min_share: float = 0.8
    smoothing: int = 2


@dataclass(frozen=True, slots=True)
class Centreline:
    """The outcome: a status and, when found, the ordered points (metres, table frame)
    from the first end, and its length."""

    status: CentrelineStatus
    points: tuple[Point, ...] = ()
    detail: str = ""

    @property
    def length(self) -> float:
        """Arc length of the centreline, metres."""
        return polyline_length(self.points)


def polyline_length(points: Sequence[Point]) -> float:
    """The arc length of a polyline."""
    return sum(math.dist(a, b) for a, b in itertools.pairwise(points))


def point_along(points: Sequence[Point], s: float, window: float = 0.03) -> tuple[Point, float]:
    """The point ``s`` metres along the polyline (clamped to its ends) and its heading
    (degrees): that of the chord from ``window`` before it to ``window`` after it, a
    seen line's short pieces being too noisy to give one."""
    xy = np.asarray(points, dtype=float)
    steps = np.diff(xy, axis=0)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(steps[:, 0], steps[:, 1]))])

    def at(t: float) -> np.ndarray:
        t = min(max(t, 0.0), float(arc[-1]))
        return np.array([np.interp(t, arc, xy[:, 0]), np.interp(t, arc, xy[:, 1])])

    here, ahead, behind = at(s), at(s + window), at(s - window)
    heading = math.degrees(math.atan2(ahead[1] - behind[1], ahead[0] - behind[0]))
    return (float(here[0]), float(here[1])), heading


def resample(points: Sequence[Point], count: int) -> list[Point]:
    """``count`` + 1 points equally spaced by arc length along ``points`` (ends kept)."""
    if count < 1:
        raise InputError(f"a polyline is resampled into at least 1 piece, got {count}")
    xy = np.asarray(points, dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    if len(xy) < 2 or arc[-1] <= 0:
        raise InputError("a polyline of zero length has no shape")
    wanted = np.linspace(0.0, arc[-1], count + 1)
    xs, ys = np.interp(wanted, arc, xy[:, 0]), np.interp(wanted, arc, xy[:, 1])
    return [(float(x), float(y)) for x, y in zip(xs, ys, strict=True)]


def rope_cells(
    points: np.ndarray, heights: np.ndarray, settings: CentrelineSettings | None = None
) -> np.ndarray:
    """The centres (M × 2, on the table) of the cells the rope covers, from the cloud's
    points (N × 3, table frame) and their ``heights`` above the fitted table plane.

    A window of a cell's size is the rope's when its points' mean height is above
    ``low``: a depth sensor's noise (σ ≈ 3.5 mm at 1.5 m) lifts a few per cent of the
    table's own points that high, but a window's mean of ~18 points (1.5 cm, ~3.5 mm
    pixels) only 0.8 mm (σ), while a 1 cm rope across it lifts it by ~5 mm. The cells
    returned are those holding a rope window's centre."""
    s = settings or CentrelineSettings()
    below = np.asarray(heights) < s.high  # an arm above the table is not the rope
    fine = s.cell / 3
    keys = np.floor(np.asarray(points)[below, :2] / fine).astype(np.int64)
    if len(keys) == 0:
        return np.zeros((0, 2))
    origin = keys.min(axis=0)
    keys -= origin
    shape = tuple(int(v) + 1 for v in keys.max(axis=0))
    total, count = np.zeros(shape), np.zeros(shape)
    np.add.at(total, (keys[:, 0], keys[:, 1]), np.asarray(heights)[below])
    np.add.at(count, (keys[:, 0], keys[:, 1]), 1.0)
    # Windows of a cell, sliding by a third of one: a rope along a cell boundary is still
    # most of the window centred on it.
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = uniform_filter(total, 3, mode="constant") / uniform_filter(count, 3, mode="constant")
    mean = np.where(uniform_filter(count, 3, mode="constant") * 9 >= 4, mean, 0.0)
    # Hysteresis (as Canny's edges): windows above ``low`` belong to the rope when they
    # are connected to ones above ``strong``; a lone window of noise rarely is.
    labels, _ = label(mean > s.low, structure=np.ones((3, 3)))
    strong = np.bincount(labels.ravel(), weights=(mean > s.strong).ravel())
    strong[0] = 0
    kept = np.argwhere(strong[labels] >= 3)
    centres = (kept + origin + 0.5) * fine
    cells = np.unique(np.floor(centres / s.cell).astype(np.int64), axis=0)
    return np.asarray((cells + 0.5) * s.cell)


def extract(
    cells: np.ndarray,
    length: float,
    first_near: Point | None = None,
    settings: CentrelineSettings | None = None,
    cloud: tuple[np.ndarray, np.ndarray] | None = None,
) -> Centreline:
    """The ordered centreline of the rope cells ``cells`` (M × 2, their centres on the
    table; :func:`rope_cells`) of a rope ``length`` metres long; the end nearer
    ``first_near`` comes first (the rope's first end as last seen), else the end with
    the smaller x. With the ``cloud`` (its points and their heights, as given to
    :func:`rope_cells`) each cell of the path moves to the height-weighted centre of the
    points around it: the rope's axis, finer than a cell."""
    s = settings or CentrelineSettings()
    centres = np.asarray(cells, dtype=float)
    if len(centres) < 4:
        return Centreline(CentrelineStatus.TOO_FEW_POINTS, detail=f"{len(centres)} rope cells")
    if len(centres) > 20 * length / s.cell:
        detail = f"{len(centres)} rope cells, far more than a {length:g} m rope covers"
        return Centreline(CentrelineStatus.TOO_MANY_POINTS, detail=detail)
    centres = _largest_part(centres, s.gap)
    ordered, spread = _slices(centres, s)
    if ordered is None:
        return Centreline(CentrelineStatus.TOO_FEW_POINTS, detail="the rope's cells are scattered")
    if spread > s.branch:
        detail = f"rope cells {100 * spread:.0f} cm apart at one distance along it"
        return Centreline(CentrelineStatus.CROSSING, detail=detail)
    if first_near is not None:
        flip = math.dist(tuple(ordered[-1]), first_near) < math.dist(tuple(ordered[0]), first_near)
    else:
        flip = ordered[-1][0] < ordered[0][0]
    if flip:
        ordered = ordered[::-1]
    if cloud is not None:
        ordered = _refined(ordered, cloud, s)
    smooth = _smoothed(ordered, s.smoothing)
    line = tuple((float(x), float(y)) for x, y in smooth)
    found = polyline_length(line)
    if found < s.min_share * length:
        detail = f"{100 * found:.0f} cm of the rope's {100 * length:.0f} cm seen"
        return Centreline(CentrelineStatus.TOO_SHORT, line, detail)
    return Centreline(CentrelineStatus.FOUND, to_length(line, length))


def to_length(points: Sequence[Point], length: float) -> tuple[Point, ...]:
    """The polyline ``points`` made ``length`` long by trimming (or extending along
    their tangents) both ends by half the difference. Why: a seen rope's two ends are found
    with the same bias, beyond the true end by up to half a cell (a cell partly covered is
    still the rope's), which stretched the seen 1 m rope to 1.01-1.04 m and moved every
    feature point of the shape error along it by up to 2 cm."""
    half = (polyline_length(points) - length) / 2
    xy = np.asarray(resample(points, max(8, 4 * len(points))))
    if half < 0:
        def beyond(end: np.ndarray, inward: np.ndarray) -> np.ndarray:
            away = end - inward
            return np.asarray(end + away / np.linalg.norm(away) * -half)

        xy = np.vstack([beyond(xy[0], xy[3]), xy, beyond(xy[-1], xy[-4])])
        return tuple((float(x), float(y)) for x, y in xy)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    cut = np.linspace(half, float(arc[-1]) - half, len(xy))
    xs, ys = np.interp(cut, arc, xy[:, 0]), np.interp(cut, arc, xy[:, 1])
    return tuple((float(x), float(y)) for x, y in zip(xs, ys, strict=True))


def _parts(centres: np.ndarray, gap: float) -> np.ndarray:
    """The connected part of each cell (cells ``gap`` apart are connected)."""
    pairs = cKDTree(centres).query_pairs(gap, output_type="ndarray")
    n = len(centres)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return np.asarray(connected_components(graph, directed=False)[1])


def _largest_part(centres: np.ndarray, gap: float) -> np.ndarray:
    """The cells of the largest connected part (cells ``gap`` apart are connected): a
    stray cell of sensor noise is dropped, and what the sensor lost of the rope is seen
    as a shorter rope (:attr:`CentrelineStatus.TOO_SHORT`)."""
    labels = _parts(centres, gap)
    largest = np.argmax(np.bincount(labels))
    return np.asarray(centres[labels == largest])


def _slices(centres: np.ndarray, s: CentrelineSettings) -> tuple[np.ndarray | None, float]:
    """The rope's cells ordered from one end: the end is the cell farthest (along the
    cells' neighbour graph) from any cell, and the cells are binned by their distance
    along the graph from it, each bin's centre one point of the centreline. Returns the
    points and the largest spread of a bin (a strand crossing the rope puts cells far
    apart at one distance)."""
    n = len(centres)
    pairs = cKDTree(centres).query_pairs(s.gap, output_type="ndarray")
    gaps = np.linalg.norm(centres[pairs[:, 0]] - centres[pairs[:, 1]], axis=1)
    graph = coo_matrix((gaps, (pairs[:, 0], pairs[:, 1])), shape=(n, n)).tocsr()
    first = shortest_path(graph, directed=False, indices=0)
    end = int(np.argmax(np.where(np.isfinite(first), first, -1.0)))
    along = shortest_path(graph, directed=False, indices=end)
    bins = np.floor(along / s.cell).astype(np.int64)
    points, spread = [], 0.0
    for b in np.unique(bins):
        members = centres[bins == b]
        centre = members.mean(axis=0)
        spread = max(spread, float(np.max(np.linalg.norm(members - centre, axis=1))))
        points.append(centre)
    if len(points) < 2:
        return None, spread
    return np.array(points), spread


def _refined(
    ordered: np.ndarray, cloud: tuple[np.ndarray, np.ndarray], s: CentrelineSettings
) -> np.ndarray:
    """Each path cell moved to the centre of the points within a cell of it, weighted
    by their height above ``low`` (the table's points weigh nothing, the rope's top
    most)."""
    points, heights = np.asarray(cloud[0])[:, :2], np.asarray(cloud[1])
    keep = (heights > s.low) & (heights < s.high)
    points, weights = points[keep], heights[keep] - s.low
    tree = cKDTree(points)
    out = ordered.copy()
    for i, near in enumerate(tree.query_ball_point(ordered, s.cell)):
        if near:
            w = weights[near]
            out[i] = (points[near] * w[:, None]).sum(axis=0) / w.sum()
    return out


def _smoothed(points: np.ndarray, window: int) -> np.ndarray:
    """A moving average over ``window`` cells each side, the ends kept."""
    if window < 1 or len(points) < 2 * window + 1:
        return points
    kernel = np.ones(2 * window + 1) / (2 * window + 1)
    head, tail = np.repeat(points[:1], window, 0), np.repeat(points[-1:], window, 0)
    padded = np.vstack([head, points, tail])
    smooth = np.column_stack([np.convolve(padded[:, i], kernel, mode="valid") for i in (0, 1)])
    smooth[0], smooth[-1] = points[0], points[-1]
    return smooth


@dataclass(frozen=True, slots=True)
class Abstraction:
    """A rope as an articulated object: its first end and each of its ``k`` links'
    absolute orientation (degrees, continuous: consecutive links differ by < 180°)."""

    base: Point
    orientations: tuple[float, ...]


def abstraction(points: Sequence[Point], links: int) -> Abstraction:
    """``links`` links of equal arc length along the centreline ``points``: the joints are
    the points at arc lengths 0, L/k, …, L; each link's orientation is that of the line
    fitted (least squares) to the centreline over its arc, not the chord between its two
    ends. Why: a seen rope's ends are its noisiest points (found to a centimetre or two),
    and a chord through one turned an end link by ±10°; the fit weighs the whole link,
    and on a straight or circular link it is the chord's direction."""
    joints = resample(points, links)
    dense = np.asarray(resample(points, links * _FIT_POINTS))
    # The rope's last cell at either end is the least sure of its points (a half-filled
    # cell's centre): the end links are fitted without it.
    arc = np.linspace(0.0, polyline_length(points), len(dense))
    inner = (arc >= _END_TRIM) & (arc <= arc[-1] - _END_TRIM)
    headings: list[float] = []
    for i, ((x0, y0), (x1, y1)) in enumerate(itertools.pairwise(joints)):
        chord = np.array([x1 - x0, y1 - y0])
        span = slice(i * _FIT_POINTS, (i + 1) * _FIT_POINTS + 1)
        axis = _principal_axis(dense[span][inner[span]], chord)
        theta = math.degrees(math.atan2(axis[1], axis[0]))
        if headings:
            theta = headings[-1] + angle_difference(theta, headings[-1])
        headings.append(theta)
    return Abstraction(joints[0], tuple(headings))


#: Points per link the orientation is fitted to (equally spaced by arc length).
_FIT_POINTS = 8
#: How much of the rope at either end the end links' fits leave out (metres): one cell.
_END_TRIM = CentrelineSettings().cell


def _principal_axis(points: np.ndarray, chord: np.ndarray) -> np.ndarray:
    """The direction of the line fitted to ``points``, pointing the way ``chord`` does
    (the chord itself when the points hardly spread)."""
    if len(points) < 2:
        return chord
    centred = points - points.mean(axis=0)
    _, values, vectors = np.linalg.svd(centred, full_matrices=False)
    if values[0] <= 1e-12:
        return chord
    axis = vectors[0]
    return np.asarray(-axis if float(axis @ chord) < 0 else axis)


def chain_points(base: Point, orientations: Sequence[float], link: float) -> list[Point]:
    """The joints and free end of a chain of links ``link`` metres long."""
    x, y = base
    points = [(x, y)]
    for theta in orientations:
        x += link * math.cos(math.radians(theta))
        y += link * math.sin(math.radians(theta))
        points.append((x, y))
    return points
