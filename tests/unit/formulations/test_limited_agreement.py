"""Joint limits (README, "Joint limits"): the limited formulations are still exact, and their
applicable actions are exactly the physical rotations that keep every bend in range.

For random objects, grids, per-joint limits and states within them, every applicable ground
action of the limited domain is simulated with the validator's simulator and compared with
``Configuration.rotated`` and with forward kinematics, and the set of applicable rotations
is compared with the rotations that keep the limits, enumerated here from the definition.
"""

from __future__ import annotations

import dataclasses

from formulation_checks import forward_kinematics_rotation, robot_rotation
from hypothesis import given, settings
from hypothesis import strategies as st

from artiplan.formulations import Model, Variant, decode_state, formulation_of
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.model.limits import BendLimits
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.validate.semantics import Simulator

STEPS = [30, 45, 60, 90, 120]


def _within(limits: BendLimits, grid: Grid, bends: list[int]) -> list[int]:
    """``bends`` (any integers) folded into each joint's range."""
    folded = []
    for joint, bend in enumerate(bends, start=1):
        limit = limits.limit(joint)
        folded.append(bend % grid.size if limit is None else bend % (2 * limit + 1) - limit)
    return folded


@st.composite
def limited_tasks(draw: st.DrawFn, model: Model, encoding: str | None = None) -> Instance:
    """A random object (2..6 joints) with random limits (some free), in a state within them."""
    joints = draw(st.integers(2, 6))
    grid = Grid(draw(st.sampled_from(STEPS)))
    limit = st.one_of(st.none(), st.integers(0, grid.size // 2))
    steps = (None, *draw(st.lists(limit, min_size=joints - 1, max_size=joints - 1)))
    limits = BendLimits(steps, grid, encoding=encoding)
    bend = st.integers(-grid.size, grid.size)
    configs = [
        Configuration.from_relative(
            _within(limits, grid, draw(st.lists(bend, min_size=joints, max_size=joints))), grid
        )
        for _ in range(2)
    ]
    length = st.floats(0.05, 1.0, allow_nan=False, allow_infinity=False)
    obj = ArticulatedObject(tuple(draw(st.lists(length, min_size=joints, max_size=joints))))
    return Instance("task", obj, grid, configs[0], configs[1], model, Variant.EXACT, None, limits)


def _physical_moves(instance: Instance) -> set[tuple[int, Side, int]]:
    """Every rotation the robot may make without leaving the limits."""
    assert instance.limits is not None
    moves = set()
    sides = [Side.DOWNSTREAM] if instance.model is Model.BASIC else list(Side)
    for joint in range(1, instance.obj.joints + 1):
        for side in sides:
            if side is Side.UPSTREAM and joint == 1:
                continue  # l0 is the table
            for direction in (1, -1):
                after = instance.initial.rotated(instance.obj, joint, side, direction)
                if instance.limits.violation(after) is None:
                    moves.add((joint, side, direction))
    return moves


def check_limited(instance: Instance) -> None:
    made = formulation_of(instance)
    domain = parse_domain(made.domain_text(), "domain.pddl")
    simulator = Simulator(domain, parse_problem(made.problem_text(instance), "problem.pddl"))
    state = simulator.initial_state()
    static = state - made.fluent_atoms(instance.initial)
    assert decode_state(instance, state) == instance.initial
    assert simulator.goal_holds(state) == (instance.initial == instance.goal)
    applicable = set()
    for step in simulator.applicable(state):
        joint, side, direction = robot_rotation(instance.model, step)
        successor = simulator.successor(state, step)
        got = decode_state(instance, successor)
        # Every fluent (bends too) is the physical successor's; the goal means the goal.
        assert successor == static | made.fluent_atoms(got), step
        assert simulator.goal_holds(successor) == (got == instance.goal), step
        reached = made.goal_atoms(dataclasses.replace(instance, goal=got))
        assert reached <= successor and not reached <= state, step
        assert got == instance.initial.rotated(instance.obj, joint, side, direction), step
        assert got == forward_kinematics_rotation(
            instance.obj, instance.initial, joint, side, direction * instance.grid.step
        ), step
        assert instance.limits is not None and instance.limits.violation(got) is None, step
        assert made.encode_step(instance.obj, instance.initial, made.physical_rotation(
            instance.obj, step)).args[2:] == step.args[2:]
        applicable.add((joint, side, direction))
    assert applicable == _physical_moves(instance)


@settings(max_examples=100, deadline=None)
@given(limited_tasks(Model.BASIC))
def test_basic_limited_is_exact_and_keeps_the_limits(instance: Instance) -> None:
    check_limited(instance)


@settings(max_examples=100, deadline=None)
@given(limited_tasks(Model.CONDITIONAL, "bends"))
def test_conditional_bends_is_exact_and_keeps_the_limits(instance: Instance) -> None:
    check_limited(instance)


@settings(max_examples=100, deadline=None)
@given(limited_tasks(Model.CONDITIONAL, "neighbour"))
def test_conditional_neighbour_is_exact_and_keeps_the_limits(instance: Instance) -> None:
    check_limited(instance)


@settings(max_examples=100, deadline=None)
@given(limited_tasks(Model.CONDITIONAL, "derived"))
def test_conditional_derived_is_exact_and_keeps_the_limits(instance: Instance) -> None:
    # The derived angle-joint atoms (the simulator's stratified axioms) are the forward
    # kinematics of the bends and the placement: check_limited compares every one.
    check_limited(instance)


@settings(max_examples=50, deadline=None)
@given(limited_tasks(Model.CONDITIONAL, "derived-bends"))
def test_conditional_derived_bends_is_exact_and_keeps_the_limits(instance: Instance) -> None:
    check_limited(instance)
