"""Exactness of the 3D models: every applicable ground action is the physical rotation.

For random objects and states, every applicable ground action is simulated with the
validator's simulator (VAL semantics), decoded, and compared with the rotation computed
with floats in ``spatial_checks`` (Rodrigues about the held link's axis for ``basic3d``,
about the table's for ``conditional3d``). The robot meaning of a step is read from the
README's convention here, not from the package under test.
"""

from __future__ import annotations

from hypothesis import given, settings

from artiplan.formulations import Model, spatial_formulation
from artiplan.instances import SpatialInstance
from artiplan.model import Side
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.plan import PlanStep
from artiplan.validate.semantics import Simulator
from spatial_checks import physical_turn, spatial_tasks


def _meaning(model: Model, step: PlanStep) -> tuple[int, Side, str, bool]:
    """(joint, side, turn, about the held link's axes?) of a step, by the README's rule."""
    if model is Model.BASIC3D:  # (turn j_i q r1 r2): hold l_{i-1}, held-link axes
        return int(step.args[0][1:]), Side.DOWNSTREAM, step.args[1], True
    link1, _link2, joint, turn = step.args  # (turn l_a l_b j_i q): l_a turns, table axes
    i = int(joint[1:])
    side = Side.DOWNSTREAM if int(link1[1:]) == i else Side.UPSTREAM
    return i, side, turn, False


def _check(instance: SpatialInstance) -> None:
    made = spatial_formulation(instance.model)
    domain = parse_domain(made.domain_text(), "domain.pddl")
    simulator = Simulator(domain, parse_problem(made.problem_text(instance), "problem.pddl"))
    state = simulator.initial_state()
    obj, initial = instance.obj, instance.initial
    assert made.decode_state(obj, state) == initial
    steps = simulator.applicable(state)
    n = obj.joints
    assert len(steps) == (6 * n if instance.model is Model.BASIC3D else 6 * (2 * n - 1))
    others = {a for a in state if a[0] != made.state_predicate}
    for step in steps:
        successor = simulator.successor(state, step)
        assert {a for a in successor if a[0] != made.state_predicate} == others
        joint, side, turn, held_frame = _meaning(instance.model, step)
        want, _ = physical_turn(obj, initial, joint, side, turn=turn, held_frame=held_frame)
        assert made.decode_state(obj, successor) == want, step
        assert made.successor(obj, initial, step) == want, step
        assert made.encode_step(obj, initial, made.physical_turn(obj, step)) == step


@settings(max_examples=60, deadline=None)
@given(spatial_tasks(Model.BASIC3D))
def test_basic3d_agrees_with_the_physical_rotation(instance: SpatialInstance) -> None:
    _check(instance)


@settings(max_examples=60, deadline=None)
@given(spatial_tasks(Model.CONDITIONAL3D))
def test_conditional3d_agrees_with_the_physical_rotation(instance: SpatialInstance) -> None:
    _check(instance)


@settings(max_examples=30, deadline=None)
@given(spatial_tasks(Model.CONDITIONAL3D, max_joints=4))
def test_both_frames_name_the_same_downstream_motions(instance: SpatialInstance) -> None:
    # At delta = 90 degrees the six turns about the held link's axes are the six about the
    # table's in another order, so both models reach the same configurations in one
    # downstream step.
    obj, config = instance.obj, instance.initial
    basic = spatial_formulation(Model.BASIC3D).moves(obj.joints)
    conditional = [m for m in spatial_formulation(Model.CONDITIONAL3D).moves(obj.joints)
                   if m.side is Side.DOWNSTREAM]
    assert {config.turned(obj, m) for m in basic} == {config.turned(obj, m)
                                                       for m in conditional}
