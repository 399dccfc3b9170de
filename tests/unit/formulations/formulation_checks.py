"""Shared by the agreement and paper-difference tests: random tasks, robot meaning, FK."""

from __future__ import annotations

import math

from hypothesis import strategies as st

from artiplan.formulations import Model, Variant, decode_state, domain_pddl, problem_pddl
from artiplan.instances import Instance
from artiplan.model import (
    ArticulatedObject,
    Configuration,
    Grid,
    Side,
    joint_positions,
    link_orientations_from_positions,
)
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.plan import PlanStep
from artiplan.validate.semantics import Simulator

STEPS = [30, 45, 60, 90, 120, 180]


@st.composite
def tasks(draw: st.DrawFn, model: Model, variant: Variant) -> Instance:
    """A random object (1..6 joints, random lengths and base) in a random state."""
    joints = draw(st.integers(1, 6))
    grid = Grid(draw(st.sampled_from(STEPS)))
    length = st.floats(0.05, 1.0, allow_nan=False, allow_infinity=False)
    coord = st.floats(-2.0, 2.0, allow_nan=False, allow_infinity=False)
    obj = ArticulatedObject(
        tuple(draw(st.lists(length, min_size=joints, max_size=joints))),
        (draw(coord), draw(coord)),
    )
    orientation = st.integers(0, grid.size - 1)
    configs = [
        Configuration(tuple(draw(st.lists(orientation, min_size=joints, max_size=joints))), grid)
        for _ in range(2)
    ]
    return Instance("task", obj, grid, configs[0], configs[1], model, variant)


def robot_rotation(model: Model, step: PlanStep) -> tuple[int, Side, int]:
    """README "The basic model's gripper rule": basic holds upstream and turns downstream;
    conditional turns ?link1."""
    link1, _link2, joint = step.args[:3]
    i = int(joint[1:])
    direction = 1 if step.action == "increase-angle" else -1
    if model is Model.BASIC or int(link1[1:]) == i:
        return i, Side.DOWNSTREAM, direction
    return i, Side.UPSTREAM, direction


def forward_kinematics_rotation(
    obj: ArticulatedObject, config: Configuration, joint: int, side: Side, degrees: int
) -> Configuration:
    """Rotate the moving points about joint ``joint`` and read the orientations back."""
    points = joint_positions(obj, config.degrees())
    px, py = points[joint - 1]  # points[k] is j_{k+1}; points[n] is the free end
    moving = range(joint, obj.joints + 1) if side is Side.DOWNSTREAM else range(joint - 1)
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    turned = list(points)
    for k in moving:
        x, y = points[k][0] - px, points[k][1] - py
        turned[k] = (px + c * x - s * y, py + s * x + c * y)
    orientations = link_orientations_from_positions(turned)
    return Configuration(tuple(config.grid.nearest(o) for o in orientations), config.grid)


def simulate(instance: Instance) -> tuple[Simulator, frozenset[tuple[str, ...]]]:
    domain = parse_domain(domain_pddl(instance.model, instance.variant), "domain.pddl")
    problem = parse_problem(problem_pddl(instance), "problem.pddl")
    simulator = Simulator(domain, problem)
    return simulator, simulator.initial_state()


def _angles_removed(state: frozenset[tuple[str, ...]]) -> frozenset[tuple[str, ...]]:
    return frozenset(a for a in state if a[0] != "angle-joint")


def check_agreement(instance: Instance) -> None:
    simulator, state = simulate(instance)
    assert decode_state(instance, state) == instance.initial
    steps = simulator.applicable(state)
    n = instance.obj.joints
    if instance.model is Model.BASIC:
        assert len(steps) == 4 * n  # 2 operators x 2 bindings of ?link1/?link2 per joint
    else:
        assert len(steps) == 4 * n - 2  # l0 never turns about j1
    for step in steps:
        successor = simulator.successor(state, step)
        assert _angles_removed(successor) == _angles_removed(state)
        joint, side, direction = robot_rotation(instance.model, step)
        got = decode_state(instance, successor)
        assert got == instance.initial.rotated(instance.obj, joint, side, direction), step
        assert got == forward_kinematics_rotation(
            instance.obj, instance.initial, joint, side, direction * instance.grid.step
        ), step
