"""Formulation objects: the registry, trees that print to the files they parse back from,
frames, and the moves the exact solver reads, checked against the validator's simulator."""

from __future__ import annotations

import itertools

import pytest

from artiplan.formulations import (
    FORMULATIONS,
    AngleFrame,
    Model,
    Rotation,
    Variant,
    formulation,
)
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.plan import PlanStep
from artiplan.validate.semantics import Simulator

PAIRS = list(itertools.product(Model.planar(), Variant))
GRID = Grid(90)


def _instance(model: Model, variant: Variant, joints: int = 3) -> Instance:
    initial = Configuration(tuple(k % GRID.size for k in range(joints)), GRID)
    goal = Configuration(tuple((k + 2) % GRID.size for k in range(joints)), GRID)
    obj = ArticulatedObject.uniform(joints, 0.2)
    return Instance("t", obj, GRID, initial, goal, model, variant)


def test_every_model_has_exactly_one_formulation() -> None:
    assert set(FORMULATIONS) == set(Model.planar())
    for model, variant in PAIRS:
        made = formulation(model, variant)
        assert made.model is model and made.variant is variant


@pytest.mark.parametrize(("model", "variant"), PAIRS)
def test_trees_are_what_their_text_parses_back_to(model: Model, variant: Variant) -> None:
    made = formulation(model, variant)
    domain = parse_domain(made.domain_text())
    assert domain == made.domain()
    instance = _instance(model, variant)
    assert parse_problem(made.problem_text(instance), domain=domain) == made.problem(instance)


def test_frames_are_the_models_and_invert_their_readings() -> None:
    assert formulation(Model.BASIC).frame is AngleFrame.RELATIVE
    assert formulation(Model.CONDITIONAL).frame is AngleFrame.ABSOLUTE
    config = Configuration((1, 3, 0, 2), GRID)
    orientations = (10.0, 275.5, -3.0, 181.0)
    for frame in AngleFrame:
        assert frame.configuration(frame.values(config), GRID) == config
        back = frame.orientations(frame.readings(orientations))
        assert back == pytest.approx(orientations)
    assert AngleFrame.RELATIVE.readings(orientations)[1] == pytest.approx(265.5)


def test_rotation_names_the_turned_and_the_held_link() -> None:
    assert (Rotation(1, Side.DOWNSTREAM, 1).turned, Rotation(1, Side.DOWNSTREAM, 1).held) == (
        1,
        None,
    )
    assert (Rotation(3, Side.DOWNSTREAM, -1).turned, Rotation(3, Side.DOWNSTREAM, -1).held) == (
        3,
        2,
    )
    assert (Rotation(3, Side.UPSTREAM, 1).turned, Rotation(3, Side.UPSTREAM, 1).held) == (2, 3)


@pytest.mark.parametrize(("model", "variant"), PAIRS)
@pytest.mark.parametrize("joints", [1, 2, 4])
def test_each_move_shifts_exactly_its_values_in_pddl(
    model: Model, variant: Variant, joints: int
) -> None:
    made = formulation(model, variant)
    instance = _instance(model, variant, joints)
    domain = parse_domain(made.domain_text())
    simulator = Simulator(domain, parse_problem(made.problem_text(instance), domain=domain))
    state = simulator.initial_state()
    before = made.frame.values(instance.initial)
    moves = made.moves(joints)
    for move in moves:
        a1 = GRID.angle_name(before[move.joint - 1])
        args = (f"l{move.turning}", f"l{move.held}", f"j{move.joint}", a1)
        step = PlanStep("increase-angle", (*args, GRID.angle_name(before[move.joint - 1] + 1)))
        after = made.frame.values(
            made.decode_state(instance.obj, GRID, simulator.successor(state, step))
        )
        shifted = [(a - b) % GRID.size for a, b in zip(after, before, strict=True)]
        assert shifted == [int(move.first <= k <= move.last) for k in range(1, joints + 1)], step
    # every applicable ground increase-angle is one of the moves
    applicable = {s.args[:3] for s in simulator.applicable(state) if s.action == "increase-angle"}
    assert applicable == {(f"l{m.turning}", f"l{m.held}", f"j{m.joint}") for m in moves}
