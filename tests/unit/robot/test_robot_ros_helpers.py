"""The ROS node's perception helpers (no ROS needed): tag yaw and discretisation."""

from __future__ import annotations

import math

import pytest

from artiplan.formulations import Model
from artiplan.model import Configuration, Grid
from artiplan.robot.ros_node import perceived_configuration, yaw_degrees


@pytest.mark.parametrize("theta", [0.0, 45.0, 90.0, 179.0, 270.0, 359.0])
def test_yaw_of_a_planar_quaternion(theta: float) -> None:
    half = math.radians(theta) / 2
    assert yaw_degrees(math.sin(half), math.cos(half)) == pytest.approx(theta % 360, abs=1e-9)


def test_both_models_read_the_same_configuration_from_noise_free_yaws() -> None:
    grid = Grid(90)
    expected = Configuration.from_degrees((90, 180, 180, 270), grid)
    yaws = [92.0, 178.0, 183.0, 268.0]
    for model in Model.planar():
        assert perceived_configuration(model, grid, yaws) == expected
