"""The rope backend in the loop: its goal is the shape (the seen Yu error), not the
abstraction's bins (a real MuJoCo cable and depth camera; no action is simulated)."""

from __future__ import annotations

import random

import pytest

from artiplan.engines import registry
from artiplan.formulations import AngleFrame, Model
from artiplan.model import Configuration, Grid, Side
from artiplan.robot.backend import BackendSetup, Faults, ShapeGoal
from artiplan.robot.dispatch import Manipulation
from artiplan.robot.loop import RobotLoop, RunConfig
from artiplan.robot.rope import RopeBackend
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


def test_only_a_short_upstream_side_is_swept() -> None:
    # Turning l1 and l2 upstream moves the first end by ~5 cm; a longer upstream side
    # would carry the shape off its place, and is refused before any motion is planned.
    chosen = preset("rope").with_joints(10)
    line = ((0.0, 0.0), (1.0, 0.0))
    backend = RopeBackend(BackendSetup(chosen, goal_line=line), random.Random(1))
    try:
        straight = Configuration((0,) * 10, Grid(15))
        backend.reset(straight, straight)
        backend.look(AngleFrame.ABSOLUTE)
        estimate = backend.pose
        short = Manipulation(3, Side.UPSTREAM, -1, 2, 3)
        long = Manipulation(6, Side.UPSTREAM, -1, 5, 6)
        assert backend.reach(short, estimate, ("left", "right"), -15.0) is not None
        assert backend.reach(long, estimate, ("left", "right"), -15.0) is None
    finally:
        backend.close()
