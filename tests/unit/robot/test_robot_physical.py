"""The physics backend in the robot loop: a slip is seen by the camera and replanned."""

from __future__ import annotations

import pytest

import artiplan.physics  # noqa: F401  (selects EGL before mujoco is first imported)

pytest.importorskip("mujoco", reason="the physics extra is not installed")
pytest.importorskip("mink", reason="the physics extra is not installed")

import math
import random

from artiplan.engines import registry
from artiplan.formulations import AngleFrame
from artiplan.model import Configuration, Grid
from artiplan.robot.backend import BackendSetup, Faults, Outcome
from artiplan.robot.events import ActionEvent, ReplanEvent
from artiplan.robot.loop import RunConfig, RunResult, run_loop
from artiplan.robot.physical import PhysicalWorld
from artiplan.robot.scene import JointKind, Preset

#: Three 20 cm links with stiff joints: small enough for a fast test, on the arms' table.
THREE = Preset("three-stiff", 3, 0.2, JointKind.STIFF)


@pytest.fixture(scope="module")
def slipped_run() -> RunResult:
    config = RunConfig(
        THREE,
        seed=1,
        noise_deg=0.0,
        faults=Faults(slip=0.0, forced_slips=(1,)),
        backend="physics",
        record_frames=False,
    )
    return run_loop(config, registry.create("exact"))


def test_the_loop_replans_after_an_injected_slip(slipped_run: RunResult) -> None:
    actions = [e for e in slipped_run.events if isinstance(e, ActionEvent)]
    assert actions[0].execution.outcome is Outcome.SLIPPED
    assert not actions[0].match  # the camera saw the link short of the expected angle
    replan = slipped_run.events.index(actions[0]) + 1
    assert isinstance(slipped_run.events[replan], ReplanEvent)
    assert slipped_run.success, slipped_run.reason
    assert slipped_run.final_error_deg < 10.0


def test_each_step_of_the_trace_has_the_physics_details(slipped_run: RunResult) -> None:
    steps = [e for e in slipped_run.trace["events"] if e["event"] == "action"]  # type: ignore[union-attr, index]
    for step in steps:
        assert set(step["execution"]) >= {"ik_status", "contacts", "simulated_seconds"}
        assert step["execution"]["ik_status"] == "solved"
        assert len(step["true_deg"]) == 3 and len(step["true_base"]) == 2
        tags = step["perception"]["tags"]
        assert sorted(tag["link"] for tag in tags) == ["l1", "l2", "l3"]


def test_image_noise_degrades_the_frames_the_loop_reads() -> None:
    grid = Grid(90)
    initial = Configuration.from_degrees((0, 90, 90), grid)
    found = []
    for noise in ((0.0, 0.0), (0.0, 6.0)):
        setup = BackendSetup(THREE, record_frames=False, image_noise=noise)
        world = PhysicalWorld(setup, random.Random(1))
        world.reset(initial, initial)
        found.append(sum(r is not None for r in world.look(AngleFrame.ABSOLUTE).readings))
        world.close()
    assert found[0] == 3  # a clean frame shows every tag
    assert found[1] < 3  # a blur of 6 px loses some


def test_a_slide_moves_the_whole_object_toward_the_arms_keeping_its_angles() -> None:
    grid = Grid(90)
    initial = Configuration.from_degrees((0, 90, 90), grid)
    setup = BackendSetup(THREE, record_frames=False, lay_at=(0.45, 0.3))
    world = PhysicalWorld(setup, random.Random(1))
    try:
        world.reset(initial, initial)
        before = world.pose
        done = world.slide(before, ["left", "right"], 1)
        assert done is not None
        slide, execution = done
        assert execution.outcome is Outcome.DONE, execution.details
        after = world.pose
        moved = (after.base[0] - before.base[0], after.base[1] - before.base[1])
        assert math.dist(moved, slide.shift) < 0.02
        assert math.hypot(*slide.shift) > 0.1  # toward the arms' work centre
        assert math.dist((0.0, 0.0), after.base) < math.dist((0.0, 0.0), before.base)
        for theta, was in zip(after.orientations, before.orientations, strict=True):
            assert abs(theta - was) < 3.0
    finally:
        world.close()
