"""The MuJoCo cable: it keeps a shape once released, and the pin-and-sweep primitive
really moves it (one short physics run)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artiplan.errors import InputError
from artiplan.instances.rope_goals import GoalShape, goal_centreline, placed, shape_error
from artiplan.perception.centreline import abstraction
from artiplan.physics.cable import CableConfig, RopeWorld
from artiplan.physics.control import Executor
from artiplan.physics.manipulation import Grasp, Manipulation, Outcome

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def rope() -> RopeWorld:
    return RopeWorld()


def test_a_laid_u_keeps_its_shape_and_lies_flat(rope: RopeWorld) -> None:
    goal = placed(goal_centreline(GoalShape.U, rope.cable.length), (-0.3, -0.15))
    rope.place(goal)
    rope.step(500)  # one simulated second
    assert shape_error(rope.centreline(), goal).norm_m < 0.01
    assert rope.height() < 2 * rope.cable.radius


def test_pin_and_sweep_turns_the_swept_part_and_leaves_the_pinned_side(rope: RopeWorld) -> None:
    rope.place([(-0.5, 0.0), (0.5, 0.0)])
    rope.step(100)
    before = abstraction(rope.centreline(), 10)

    def grasp(arm: str, point: tuple[float, float]) -> Grasp:
        body = rope.nearest_body(point)
        middle, heading = rope.body_point(body)
        return Grasp(arm, body, middle, heading)

    pivot = (-0.1, 0.0)
    m = Manipulation(grasp("right", (0.05, 0.0)), grasp("left", pivot), pivot, 30.0)
    result = Executor(rope).execute(m)
    rope.step(250)
    assert result.outcome is Outcome.DONE, result.message
    after = abstraction(rope.centreline(), 10)
    # Links 1-4 lie upstream of the pin at 0.4 m: they stay.
    assert np.allclose(after.orientations[:4], before.orientations[:4], atol=3.0)
    assert math.dist(after.base, before.base) < 0.01
    # Link 5 (0.4-0.5 m, from the pin to the hand) turns with the hand.
    assert after.orientations[4] == pytest.approx(30.0, abs=10.0)
    assert not rope.welded()  # both hands let go


def test_a_cable_out_of_range_is_refused() -> None:
    with pytest.raises(InputError, match="10 to 100 bodies"):
        CableConfig(bodies=5)
