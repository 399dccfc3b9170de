"""Bend limits: presets on each grid, signed bends, and the first joint that leaves them."""

from __future__ import annotations

import pytest

from artiplan.errors import InputError
from artiplan.model import Configuration, Grid
from artiplan.model.limits import BendLimits, LimitPreset, signed_steps


@pytest.mark.parametrize(("preset", "step", "steps"), [
    (LimitPreset.WOODEN, 90, 1), (LimitPreset.WOODEN, 60, 1), (LimitPreset.WOODEN, 30, 3),
    (LimitPreset.STIFF_CABLE, 30, 1), (LimitPreset.STIFF_CABLE, 10, 3),
    (LimitPreset.ROPE, 45, 1), (LimitPreset.ROPE, 10, 1),
])
def test_presets_round_down_to_whole_steps(preset: LimitPreset, step: int, steps: int) -> None:
    limits = preset.limits(4, Grid(step))
    assert limits is not None and limits.steps == (None, steps, steps, steps)
    assert limits.preset == preset.value


def test_free_has_no_limits_and_a_range_below_one_step_is_an_error() -> None:
    assert LimitPreset.FREE.limits(3, Grid(90)) is None
    with pytest.raises(InputError, match=r"stiff-cable \(±30°\) allows no bend on a 90-degree"):
        LimitPreset.STIFF_CABLE.limits(3, Grid(90))


def test_signed_bends_and_violations() -> None:
    grid = Grid(45)
    assert [signed_steps(i, grid) for i in range(8)] == [0, 1, 2, 3, 4, -3, -2, -1]
    limits = BendLimits((None, 1, None), grid)
    assert limits.violation(Configuration.from_relative([5, 1, 4], grid)) is None  # j1, j3 free
    assert limits.violation(Configuration.from_relative([0, 7, 0], grid)) is None
    assert limits.violation(Configuration.from_relative([0, 2, 0], grid)) == (
        "j2 bends +90°, outside its ±45° limit")
    # A range as wide as the circle is no limit at all.
    assert BendLimits((None, 4), grid).limit(2) is None


def test_j1_places_the_object_and_cannot_be_limited() -> None:
    with pytest.raises(InputError, match="j1"):
        BendLimits((1, 1), Grid(90))
    with pytest.raises(InputError, match="j3"):
        BendLimits((None, 1, -1), Grid(90))
