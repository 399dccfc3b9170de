"""The exact solver's entry points: optimal moves, plans and lengths for a recognised chain."""

from __future__ import annotations

from artiplan.exact.chain import Chain, recognise
from artiplan.exact.emit import plan_steps
from artiplan.exact.moves import Shift, basic_shifts, conditional_shifts
from artiplan.exact.operators import read_operator
from artiplan.formulations import Model, ProblemSpec, domain_pddl
from artiplan.pddl.syntax import Domain, Problem
from artiplan.plan import Plan


def optimal_moves(chain: Chain) -> list[Shift]:
    """A shortest multiset of shifts reaching the goal (see :mod:`artiplan.exact.moves`)."""
    shifts = basic_shifts if chain.model is Model.BASIC else conditional_shifts
    return shifts(chain.initial, chain.goal, chain.size)


def chain_plan(chain: Chain) -> Plan:
    """A provably shortest plan for ``chain``."""
    return plan_steps(chain, optimal_moves(chain))


def solve_exact(domain: Domain, problem: Problem) -> Plan:
    """A provably shortest plan for a parsed articulated-object task.

    Raises :class:`NotArticulatedError` if the task is not such a chain, and
    :class:`UnsolvableError` if its goal is contradictory.
    """
    return chain_plan(recognise(domain, problem))


def optimal_length(domain: Domain, problem: Problem) -> int:
    """The length of a shortest plan for a parsed articulated-object task."""
    return sum(abs(m.amount) for m in optimal_moves(recognise(domain, problem)))


def instance_chain(instance: ProblemSpec) -> Chain:
    """The chain of a generated instance, named as :mod:`artiplan.formulations` writes it."""
    from artiplan.pddl.parser import parse_domain

    domain = parse_domain(domain_pddl(instance.model, instance.variant), "<generated domain>")
    shapes = sorted((read_operator(a) for a in domain.actions), key=lambda s: -s.direction)
    basic = instance.model is Model.BASIC
    start, goal = (
        (instance.initial.relative, instance.goal.relative)
        if basic
        else (instance.initial.orientations, instance.goal.orientations)
    )
    grid = instance.grid
    return Chain(
        model=instance.model,
        variant=None if basic else instance.variant,
        links=tuple(instance.obj.link_names()),
        joints=tuple(instance.obj.joint_names()),
        angles=tuple(grid.angle_name(k) for k in range(grid.size)),
        initial=tuple(start),
        goal=tuple(goal),
        increase=shapes[0],
        decrease=shapes[1],
    )


def solve_instance(instance: ProblemSpec) -> Plan:
    """A provably shortest plan for a generated instance, without writing or parsing PDDL."""
    return chain_plan(instance_chain(instance))
