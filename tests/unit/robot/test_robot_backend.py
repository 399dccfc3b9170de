"""The robot backend interface and its kinematic implementation: the registry, reset,
sensing in the formulation's frame, reach, and execution with a typed outcome."""

from __future__ import annotations

import random

import pytest

from artiplan.errors import InputError
from artiplan.formulations import AngleFrame
from artiplan.model import Configuration, Grid, Side
from artiplan.robot.backend import BackendSetup, Faults, Outcome, RobotBackend
from artiplan.robot.dispatch import Manipulation, primitives
from artiplan.robot.registry import BACKENDS, make_backend
from artiplan.robot.scene import preset

SETUP = BackendSetup(preset("three-loose"), Faults(actuation_deg=0.0), noise_deg=0.0)
GRID = Grid(90)


def _world() -> RobotBackend:
    world = make_backend("kinematic", SETUP, random.Random(1))
    start = Configuration.from_degrees((0, 90, 90), GRID)
    world.reset(start, start)
    return world


def test_registry_names_the_kinematic_backend_and_refuses_others() -> None:
    assert "kinematic" in BACKENDS
    with pytest.raises(InputError, match="unknown robot backend 'nope'"):
        make_backend("nope", SETUP, random.Random(1))


def test_reset_centres_the_object_and_looks_read_the_requested_frame() -> None:
    world = _world()
    xs = [x for x, _ in world.pose.points(world.obj)]
    assert min(xs) == pytest.approx(-max(xs))
    absolute = world.look(AngleFrame.ABSOLUTE)
    relative = world.look(AngleFrame.RELATIVE)
    assert absolute.readings == pytest.approx((0.0, 90.0, 90.0))
    assert relative.readings == pytest.approx((0.0, 90.0, 0.0))
    assert absolute.base == world.pose.base


def test_reach_and_execution_report_typed_outcomes() -> None:
    world = _world()
    turn = Manipulation(3, Side.DOWNSTREAM, 1, 3, 2)  # hold l2, turn l3 by +90°
    arms = world.reach(turn, world.pose, ("left", "right"), 90.0)
    assert arms is not None and arms.turn != arms.hold
    assert world.reach(turn, world.pose, ("right",), 90.0) is None  # one arm cannot do both
    done = world.execute(
        turn, primitives(turn, arms, 90), estimate=world.pose, command_deg=90.0, action_number=1
    )
    assert done.outcome is Outcome.DONE
    assert world.pose == done.pose and done.pose.nearest(GRID).degrees() == (0, 90, 180)
    assert done.records[-1].to_dict()["kind"] == "release"
