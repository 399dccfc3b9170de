"""The temporal filter of a still scene's depth frames: how many frames, and their mean."""

from __future__ import annotations

import numpy as np
import pytest

from artiplan.errors import InputError
from artiplan.perception.temporal import MAX_FRAMES, frames_for, temporal_mean


def test_enough_frames_put_the_table_noise_four_sigma_below_the_band() -> None:
    floor = 0.015  # ¾ of a 2 cm link
    # The sensor at 1.5 m: σz 3.5 mm, 4σ = 14 mm under the floor: one frame is enough.
    assert frames_for(0.0035, floor) == 1
    assert frames_for(0.0, floor) == 1
    # Four times the noise: 14 mm, the links' height; 14 frames bring 4σ to 15 mm.
    four = frames_for(0.014, floor)
    assert four == 14 and 4 * 0.014 / np.sqrt(four) <= floor
    assert 4 * 0.014 / np.sqrt(four - 1) > floor  # and no fewer would do
    assert frames_for(1.0, floor) == MAX_FRAMES
    with pytest.raises(InputError):
        frames_for(float("nan"), floor)
    with pytest.raises(InputError):
        frames_for(0.01, 0.0)


def test_the_mean_keeps_pixels_most_frames_returned() -> None:
    nan = np.nan
    frames = [
        np.array([[1.0, 2.0, nan, nan]]),
        np.array([[3.0, nan, nan, 4.0]]),
        np.array([[2.0, 4.0, nan, nan]]),
        np.array([[2.0, nan, 5.0, nan]]),
    ]
    mean = temporal_mean(frames)
    assert mean.dtype == np.float32
    assert mean[0, 0] == pytest.approx(2.0) and mean[0, 1] == pytest.approx(3.0)
    # One return in four is a no-return, not that one frame's depth.
    assert np.isnan(mean[0, 2]) and np.isnan(mean[0, 3])
    with pytest.raises(InputError):
        temporal_mean([])


def test_averaging_divides_the_noise_by_the_root_of_the_frames() -> None:
    rng = np.random.default_rng(3)
    frames = [1.5 + rng.normal(0.0, 0.014, (120, 160)) for _ in range(16)]
    assert float(np.std(temporal_mean(frames))) == pytest.approx(0.014 / 4, rel=0.05)
