"""The exact solver's entry points: optimal plans of a recognised chain or commutative task.

Two routes (docs/explanation/exactness.md). The *chain* route reads the paper's operator
pattern on the lifted PDDL and runs the DP of :mod:`artiplan.exact.moves` without
grounding: it is the fast path for the paper's models (grounding a conditional chain is
quadratic in its length). Every other task, and every task with a metric, takes the
*ground* route: ground, recognise the class (:mod:`artiplan.exact.commutative`), solve
over the group (:mod:`artiplan.exact.abelian`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING

from artiplan.errors import InputError, NotArticulatedError, SizeLimitError
from artiplan.exact.abelian import Generator, Method, solve_group
from artiplan.exact.chain import Chain, known_refusal, recognise
from artiplan.exact.emit import commutative_plan, plan_steps
from artiplan.exact.moves import Shift, basic_shifts, conditional_shifts
from artiplan.exact.operators import read_operator
from artiplan.formulations import Model, ProblemSpec, domain_pddl
from artiplan.pddl.syntax import Domain, Problem
from artiplan.plan import Plan

if TYPE_CHECKING:
    from artiplan.exact.commutative import CommutativeTask


def optimal_moves(chain: Chain) -> list[Shift]:
    """A shortest multiset of shifts reaching the goal (see :mod:`artiplan.exact.moves`)."""
    shifts = basic_shifts if chain.model is Model.BASIC else conditional_shifts
    return shifts(chain.initial, chain.goal, chain.size)


def chain_plan(chain: Chain) -> Plan:
    """A provably shortest plan for ``chain``."""
    return plan_steps(chain, optimal_moves(chain))


class Route(Enum):
    """Which recogniser accepted the task."""

    CHAIN = "chain"
    GROUND = "ground"


@dataclass(frozen=True, slots=True)
class ExactSolution:
    """An optimal plan, its cost (total-cost under a metric, else its length) and how."""

    plan: Plan
    cost: int
    route: Route
    methods: tuple[Method, ...] = ()
    stats: Mapping[str, float | int | str] = field(default_factory=dict)


def commutative_task(
    domain: Domain, problem: Problem, deadline: float | None = None
) -> CommutativeTask:
    """The ground task read as a commutative task, or :class:`NotArticulatedError` saying why.

    ``deadline`` (a ``time.perf_counter()`` value) bounds grounding's reachability fixpoint;
    past it, :class:`SizeLimitError`.
    """
    # Imported here: grounding is not needed on the chain route (start-up time).
    from artiplan.exact.commutative import recognise_commutative
    from artiplan.exact.transitions import Refusal
    from artiplan.grounding.ground import ground
    from artiplan.grounding.reachability import GroundingTimeout

    try:
        task = ground(domain, problem, deadline)
    except GroundingTimeout as exc:
        raise SizeLimitError(
            "grounding did not finish before the exact solver's deadline"
        ) from exc
    found = recognise_commutative(task)
    if isinstance(found, Refusal):
        raise NotArticulatedError(found.why)
    return found


def solve_ground(
    domain: Domain, problem: Problem, deadline: float | None = None
) -> ExactSolution:
    """An optimal plan by the ground route (any commutative task, action costs honoured)."""
    found = commutative_task(domain, problem, deadline)
    generators = [Generator(t.shift, t.cost) for t in found.transformations]
    solution = solve_group(found.sizes, found.initial, found.goal, generators, found.variables)
    stats: dict[str, float | int | str] = {
        "variables": len(found.sizes),
        "transformations": len(generators),
        "methods": ", ".join(sorted({m.value for m in solution.methods})) or "none",
    }
    plan = commutative_plan(found, solution.counts)
    return ExactSolution(plan, solution.cost, Route.GROUND, solution.methods, stats)


def solve_task(domain: Domain, problem: Problem, deadline: float | None = None) -> ExactSolution:
    """An optimal plan: the chain route if it recognises the task, else the ground route.

    The chain route ignores action costs, so a task with a metric goes straight to the
    ground route. Raises :class:`NotArticulatedError` (with the ground test's reason) for a
    task outside the class, :class:`SizeLimitError` past a size limit and
    :class:`UnsolvableError` if no plan exists.
    """
    # Neither route can take these; the ground test would refuse them in its own terms.
    reason = known_refusal(domain)
    if reason is not None:
        raise NotArticulatedError(reason)
    if problem.metric is None:
        try:
            chain = recognise(domain, problem)
        except NotArticulatedError:
            chain = None
        if chain is not None:
            plan = chain_plan(chain)
            stats = {"model": chain.model.value, "joints": len(chain.joints),
                     "orientations": chain.size}
            return ExactSolution(plan, len(plan), Route.CHAIN, (Method.INTERVALS,), stats)
    return solve_ground(domain, problem, deadline)


def solve_exact(domain: Domain, problem: Problem) -> Plan:
    """A provably optimal plan for a parsed task in the class (see :func:`solve_task`)."""
    return solve_task(domain, problem).plan


def optimal_cost(domain: Domain, problem: Problem) -> int:
    """The cost of an optimal plan (its length when the task has no metric)."""
    return solve_task(domain, problem).cost


def optimal_length(domain: Domain, problem: Problem) -> int:
    """The length of a shortest plan of a unit-cost task (no metric) in the class."""
    if problem.metric is not None:
        raise InputError("the task minimises a metric: use optimal_cost")
    return optimal_cost(domain, problem)


def instance_chain(instance: ProblemSpec) -> Chain:
    """The chain of a generated instance, named as :mod:`artiplan.formulations` writes it."""
    from artiplan.formulations.limits import EXACT_REFUSAL
    from artiplan.pddl.parser import parse_domain

    if instance.limits is not None:
        raise NotArticulatedError(EXACT_REFUSAL)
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
