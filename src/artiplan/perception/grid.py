"""An object's points on a plane as an occupancy grid: its pieces, its two ends and its
centreline (the centroids of the level sets of geodesic distance from an end).

General to any thin object lying on a table (a chain of links, a rope): points in, cells,
ends and ordered centreline points out. Plain numpy/scipy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

CELL = 0.005  # metres: the occupancy grid's cell


@dataclass(frozen=True, slots=True)
class ObjectGrid:
    """The object's points (N × 2) kept on the grid, the grid's origin, its occupied cells
    (holes closed, specks dropped) and those grown by one cell (what a point may touch)."""

    points: np.ndarray  # the object's points, N × 2
    origin: np.ndarray
    occupied: np.ndarray  # holes closed
    support: np.ndarray  # occupied, grown by one cell

    @classmethod
    def of(cls, xy: np.ndarray, width: float) -> ObjectGrid | None:
        """The grid of ``xy`` for an object ``width`` wide; ``None`` if nothing is left."""
        if len(xy) < 10:
            return None
        origin = xy.min(axis=0) - 4 * CELL
        shape = tuple(np.ceil((xy.max(axis=0) - origin) / CELL).astype(int) + 5)
        counts = np.zeros(shape, dtype=int)
        cells = np.floor((xy - origin) / CELL).astype(int)
        np.add.at(counts, (cells[:, 0], cells[:, 1]), 1)
        occupied = ndimage.binary_closing(counts > 0, iterations=2)
        labels, n = ndimage.label(occupied, structure=np.ones((3, 3)))
        if n == 0:
            return None
        sizes = ndimage.sum(occupied, labels, range(1, n + 1))
        # Specks (stray returns, a few pixels) are not the object: a link's end alone
        # covers (width / cell)² cells.
        keep = np.isin(labels, 1 + np.flatnonzero(sizes >= (width / CELL) ** 2 / 2))
        if not keep.any():
            return None
        inside = keep[cells[:, 0], cells[:, 1]]
        support = ndimage.binary_dilation(keep, iterations=1)
        return cls(xy[inside], origin, keep, support)

    def covered(self, pts: np.ndarray) -> np.ndarray:
        """Whether each point (… × 2) lies on the object's grid."""
        cells = np.floor((pts - self.origin) / CELL).astype(int)
        inside = (
            (cells[..., 0] >= 0)
            & (cells[..., 1] >= 0)
            & (cells[..., 0] < self.support.shape[0])
            & (cells[..., 1] < self.support.shape[1])
        )
        cx = np.clip(cells[..., 0], 0, self.support.shape[0] - 1)
        cy = np.clip(cells[..., 1], 0, self.support.shape[1] - 1)
        return np.asarray(inside & self.support[cx, cy])

    def ends(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """For each end of the object's two largest pieces: the end (metres) and the
        centreline from it (K × 2, ordered away from the end)."""
        labels, n = ndimage.label(self.occupied, structure=np.ones((3, 3)))
        sizes = ndimage.sum(self.occupied, labels, range(1, n + 1))
        ends = []
        for piece in 1 + np.argsort(sizes)[::-1][:2]:
            cells = np.argwhere(labels == piece)
            graph = cell_graph(cells)
            first = int(np.argmax(dijkstra(graph, directed=False, indices=0)))
            from_first = dijkstra(graph, directed=False, indices=first)
            second = int(np.argmax(from_first))
            from_second = dijkstra(graph, directed=False, indices=second)
            centres = self.origin + (cells + 0.5) * CELL
            for tip, along in ((first, from_first), (second, from_second)):
                ends.append((centres[tip], centreline(centres, along * CELL)))
        return ends


STEPS = ((1, 0, 1.0), (0, 1, 1.0), (1, 1, math.sqrt(2)), (1, -1, math.sqrt(2)))


def cell_graph(cells: np.ndarray) -> csr_matrix:
    """The 8-connected grid graph of ``cells`` (K × 2 indices), edges in cell units."""
    index = {(int(x), int(y)): i for i, (x, y) in enumerate(cells)}
    rows, cols, weights = [], [], []
    for i, (x, y) in enumerate(cells):
        for dx, dy, weight in STEPS:
            j = index.get((int(x) + dx, int(y) + dy))
            if j is not None:
                rows.append(i)
                cols.append(j)
                weights.append(weight)
    k = len(cells)
    return csr_matrix((weights, (rows, cols)), shape=(k, k))


def centreline(centres: np.ndarray, along: np.ndarray) -> np.ndarray:
    """The centroids of the cells in 1 cm steps of geodesic distance from an end: the
    object's centreline, in order (the level sets cross the strip)."""
    finite = np.isfinite(along)
    bins = np.floor(along[finite] / 0.01).astype(int)
    pts = centres[finite]
    counts = np.bincount(bins)
    sums = np.stack([np.bincount(bins, pts[:, 0]), np.bincount(bins, pts[:, 1])], axis=1)
    used = counts > 0
    return np.asarray(sums[used] / counts[used][:, None])
