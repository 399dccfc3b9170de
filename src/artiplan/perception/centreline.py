"""A rope seen from above: its points → its ordered centreline → the articulated
abstraction (docs/rope.md).

The points of the cloud that stand above the table plane by a band around the rope's
height are the rope's. They are binned on the table into cells of ``cell`` metres (the
depth image's ~3.5 mm pixels make a 1 cm rope a few points wide); the cells' minimum
spanning tree is computed, and its longest path (the tree's diameter) is the centreline:
its two ends are the rope's ends. A tree whose side branches are long is a rope that
crosses itself (or two strands): refused with :attr:`CentrelineStatus.CROSSING`, never
guessed. The path is smoothed and resampled by arc length.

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
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, minimum_spanning_tree, shortest_path
from scipy.spatial import cKDTree

from artiplan.errors import InputError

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
    the longest side branch tolerated (a crossing strand is longer); the shortest share
    of the known length, and the smoothing window (cells)."""

    low: float = 0.0015
    strong: float = 0.003
    high: float = 0.03
    cell: float = 0.015
    gap: float = 0.035  # bridges one lost cell
    branch: float = 0.15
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

    A cell is the rope's when its points' mean height is above ``low``: a depth sensor's
    noise (σ ≈ 3.5 mm at 1.5 m) lifts a few per cent of the table's own points that high,
    but a cell's mean of ~18 points (1.5 cm cells, ~3.5 mm pixels) only 0.8 mm (σ), and a
    1 cm rope over a third of a cell lifts it by ~3 mm."""
    s = settings or CentrelineSettings()
    below = np.asarray(heights) < s.high  # an arm above the table is not the rope
    keys = np.floor(np.asarray(points)[below, :2] / s.cell).astype(np.int64)
    cells, inverse, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    total = np.bincount(inverse.ravel(), weights=np.asarray(heights)[below], minlength=len(cells))
    mean = np.asarray(total, dtype=float) / counts
    # Hysteresis (as Canny's edges): cells above ``low`` belong to the rope when they
    # are connected to one above ``strong``; a lone cell of noise rarely is.
    weak = (mean > s.low) & (counts >= 4)
    centres = (cells[weak] + 0.5) * s.cell
    if len(centres) == 0:
        return np.zeros((0, 2))
    labels = _parts(centres, 1.5 * s.cell)
    strong = np.bincount(labels, weights=mean[weak] > s.strong)
    return np.asarray(centres[strong[labels] >= 2])


def extract(
    cells: np.ndarray,
    length: float,
    first_near: Point | None = None,
    settings: CentrelineSettings | None = None,
) -> Centreline:
    """The ordered centreline of the rope cells ``cells`` (M × 2, their centres on the
    table; :func:`rope_cells`) of a rope ``length`` metres long; the end nearer
    ``first_near`` comes first (the rope's first end as last seen), else the end with
    the smaller x."""
    s = settings or CentrelineSettings()
    centres = np.asarray(cells, dtype=float)
    if len(centres) < 4:
        return Centreline(CentrelineStatus.TOO_FEW_POINTS, detail=f"{len(centres)} rope cells")
    if len(centres) > 20 * length / s.cell:
        detail = f"{len(centres)} rope cells, far more than a {length:g} m rope covers"
        return Centreline(CentrelineStatus.TOO_MANY_POINTS, detail=detail)
    centres = _largest_part(centres, s.gap)
    tree = _spanning_tree(centres, s.gap)
    path = _diameter(tree)
    if path is None:
        return Centreline(CentrelineStatus.CROSSING, detail="the rope's cells are not connected")
    branch = _longest_branch(tree, path)
    if branch > s.branch:
        detail = f"a side branch of {100 * branch:.0f} cm leaves the centreline"
        return Centreline(CentrelineStatus.CROSSING, detail=detail)
    ordered = centres[path]
    if first_near is not None:
        flip = math.dist(tuple(ordered[-1]), first_near) < math.dist(tuple(ordered[0]), first_near)
    else:
        flip = ordered[-1][0] < ordered[0][0]
    if flip:
        ordered = ordered[::-1]
    smooth = _smoothed(ordered, s.smoothing)
    line = tuple((float(x), float(y)) for x, y in smooth)
    found = polyline_length(line)
    if found < s.min_share * length:
        detail = f"{100 * found:.0f} cm of the rope's {100 * length:.0f} cm seen"
        return Centreline(CentrelineStatus.TOO_SHORT, line, detail)
    return Centreline(CentrelineStatus.FOUND, line)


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


def _spanning_tree(centres: np.ndarray, gap: float) -> np.ndarray:
    """The minimum spanning tree of the cells (neighbours within ``gap``), as a dense
    symmetric adjacency of edge lengths (0: no edge)."""
    n = len(centres)
    pairs = cKDTree(centres).query_pairs(gap, output_type="ndarray")
    rows, cols = pairs[:, 0], pairs[:, 1]
    gaps = np.linalg.norm(centres[rows] - centres[cols], axis=1)
    graph = coo_matrix((gaps, (rows, cols)), shape=(n, n)).tocsr()
    mst = minimum_spanning_tree(graph).toarray()
    return np.asarray(mst + mst.T)


def _diameter(tree: np.ndarray) -> list[int] | None:
    """The tree's longest path, end to end (``None``: the cells are not connected)."""
    far = shortest_path(tree, directed=False, indices=0)
    if not np.all(np.isfinite(far)):
        return None
    a = int(np.argmax(far))
    distances, predecessors = shortest_path(
        tree, directed=False, indices=a, return_predecessors=True
    )
    b = int(np.argmax(distances))
    path = [b]
    while path[-1] != a:
        path.append(int(predecessors[path[-1]]))
    return path[::-1]


def _longest_branch(tree: np.ndarray, path: list[int]) -> float:
    """How far (metres, along the tree) the farthest cell is from ``path``: the longest
    side branch."""
    distances = shortest_path(tree, directed=False, indices=path)
    return float(np.max(np.min(distances, axis=0)))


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
    """``links`` links of equal arc length along the centreline ``points``."""
    joints = resample(points, links)
    headings: list[float] = []
    for (x0, y0), (x1, y1) in itertools.pairwise(joints):
        theta = math.degrees(math.atan2(y1 - y0, x1 - x0))
        if headings:
            theta = headings[-1] + (theta - headings[-1] + 180.0) % 360.0 - 180.0
        headings.append(theta)
    return Abstraction(joints[0], tuple(headings))


def chain_points(base: Point, orientations: Sequence[float], link: float) -> list[Point]:
    """The joints and free end of a chain of links ``link`` metres long."""
    x, y = base
    points = [(x, y)]
    for theta in orientations:
        x += link * math.cos(math.radians(theta))
        y += link * math.sin(math.radians(theta))
        points.append((x, y))
    return points
