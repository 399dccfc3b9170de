"""The rope backend in the loop: its goal is the shape (the seen Yu error), not the
abstraction's bins (a real MuJoCo cable and depth camera; no action is simulated)."""

from __future__ import annotations

import pytest

from artiplan.engines import registry
from artiplan.formulations import Model
from artiplan.model import Grid
from artiplan.robot.backend import Faults, ShapeGoal
from artiplan.robot.loop import RobotLoop, RunConfig
from artiplan.robot.scene import preset
from artiplan.robot.tasks import rope_limits, rope_task

pytestmark = pytest.mark.slow


def test_a_rope_already_in_its_goal_shape_stops_on_the_seen_shape_error() -> None:
    # The goal is the start (the rope laid straight): the seen shape is within the
    # threshold, so the run ends at once, without a look at the bins.
    chosen = preset("rope").with_joints(5)
    line = ((0.0, 0.0), (1.0, 0.0))
    initial, goal = rope_task(line, 5, Grid(15))
    config = RunConfig(
        chosen, step=15, model=Model.BASIC, noise_deg=0.0, faults=Faults(slip=0.0),
        backend="physics", record_frames=False, initial=initial, goal=goal, goal_line=line,
        **rope_limits(),
    )
    loop = RobotLoop(config, registry.create("exact"))
    assert isinstance(loop.backend, ShapeGoal)
    result = loop.run()
    assert result.actions == 0
    assert result.success, result.reason
    assert result.trace["summary"]["shape"]["error_cm"] < 5.0
    assert loop.backend.target_degrees() == pytest.approx((0.0,) * 5, abs=0.5)
