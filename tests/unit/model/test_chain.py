from __future__ import annotations

import pytest

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Configuration, Grid, Side


@pytest.mark.parametrize("step", [0, -90, 7, 361, 100])
def test_grid_rejects_steps_not_dividing_360(step: int) -> None:
    with pytest.raises(InputError, match="does not divide 360"):
        Grid(step)


def test_relative_absolute_round_trip() -> None:
    grid = Grid(30)
    config = Configuration((3, 11, 0, 5), grid)
    assert config.relative == (3, 8, 1, 5)
    assert Configuration.from_relative(config.relative, grid) == config


def test_upstream_rotation_keeps_held_link() -> None:
    obj = ArticulatedObject.uniform(4)
    config = Configuration((0, 0, 0, 0), Grid(90))
    turned = config.rotated(obj, 3, Side.UPSTREAM, 1)
    assert turned.orientations == (1, 1, 0, 0)
    with pytest.raises(InputError, match="l0"):
        config.rotated(obj, 1, Side.UPSTREAM, 1)
