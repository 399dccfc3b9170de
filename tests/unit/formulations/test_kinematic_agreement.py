"""Kinematic agreement: the exact variant's PDDL successor is the physical rotation.

For random objects, grids and states, every applicable ground action is simulated with the
validator's simulator (VAL semantics) and compared with (a) ``Configuration.rotated`` and
(b) forward kinematics: rotate the moving points about the joint, re-read orientations.
The robot meaning of a step is the README's gripper rule (in ``formulation_checks``), not from
the package under test.
"""

from __future__ import annotations

from formulation_checks import check_agreement, tasks
from hypothesis import given, settings

from artiplan.formulations import Model, Variant
from artiplan.instances import Instance


@settings(max_examples=200, deadline=None)
@given(tasks(Model.BASIC, Variant.EXACT))
def test_basic_exact_agrees_with_kinematics(instance: Instance) -> None:
    check_agreement(instance)


@settings(max_examples=200, deadline=None)
@given(tasks(Model.CONDITIONAL, Variant.EXACT))
def test_conditional_exact_agrees_with_kinematics(instance: Instance) -> None:
    check_agreement(instance)


@settings(max_examples=20, deadline=None)
@given(tasks(Model.BASIC, Variant.PAPER))
def test_basic_paper_also_agrees(instance: Instance) -> None:
    # The basic operators need no fix: the gripper rule (hold l_{i-1}, turn l_i…l_n) makes
    # both bindings of Fig. 3 the same, exact, manipulation.
    check_agreement(instance)
