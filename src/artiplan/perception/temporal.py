"""Filtering a static scene's depth frames before segmenting them.

The chain fit takes the object's points from a band above the table plane
(:data:`~artiplan.perception.chain.BAND_FLOOR` of the links' thickness up). A sensor's
axial noise grows with the square of the range: at 1.5 m the noise model of
:mod:`artiplan.physics.depth` gives σ ≈ 3.5 mm, four times that 14 mm, as much as the
links stand above the table, and the table's own returns then fill the band. The world
is still while the camera looks, so frames can be averaged (a depth camera's temporal
filter): ``n`` frames divide σ by √n. :func:`frames_for` picks the fewest frames that put
the band's floor ``k`` averaged σ above the table (``k`` = 4: about one table pixel in
30,000 reaches it, which the chain fit's speck removal absorbs); :func:`temporal_mean`
averages them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from artiplan.errors import InputError

#: How many averaged σ of table noise the band's floor must stand above the table.
SIGMAS_BELOW_FLOOR = 4.0
#: The most frames averaged for one look (1 s of a 30 Hz stream).
MAX_FRAMES = 30


def frames_for(sigma: float, floor: float, k: float = SIGMAS_BELOW_FLOOR) -> int:
    """The fewest frames whose mean has ``k`` σ of axial noise (``sigma``, metres, one
    frame's at the table) below ``floor`` (metres above the table), at most
    :data:`MAX_FRAMES`; 1 for a sensor without noise."""
    if not (sigma >= 0 and math.isfinite(sigma)) or floor <= 0:
        raise InputError(f"frames_for: σ {sigma} must be ≥ 0 and the floor {floor} > 0")
    return max(1, min(MAX_FRAMES, math.ceil((k * sigma / floor) ** 2)))


def temporal_mean(frames: Sequence[np.ndarray]) -> np.ndarray:
    """Per pixel the mean of its returns over ``frames`` (metres, ``NaN``: no return) of a
    static scene; ``NaN`` where fewer than half the frames returned (an edge's dropouts
    are then a no-return, as in each frame, and not a mean of a few)."""
    if not frames:
        raise InputError("temporal_mean: no frames")
    if len(frames) == 1:
        return np.asarray(frames[0], dtype=np.float32)
    stack = np.stack([np.asarray(f, dtype=np.float64) for f in frames])
    returns = np.isfinite(stack)
    count = returns.sum(axis=0)
    total = np.where(returns, stack, 0.0).sum(axis=0)
    mean = np.divide(total, count, out=np.full(count.shape, np.nan), where=count > 0)
    return np.asarray(np.where(2 * count >= len(frames), mean, np.nan), dtype=np.float32)
