"""The knowledge base: the robot's current symbolic scene, and problem generation from it.

As in ROSPlan, the planning problem is not kept: every time the loop plans, the problem is
regenerated from what the knowledge base currently believes (an :class:`Instance` written
as PDDL through :mod:`artiplan.formulations`). Expected effects of a step come from the
validator's simulator on that same PDDL, so the monitor checks the model's real semantics.

The knowledge base also records the ground manipulations the robot found it cannot do
where the object lies (:meth:`KnowledgeBase.exclude`); every later problem forbids them
(:func:`artiplan.pddl.exclusion.exclude`), so the planner plans around them (README
"Robot loop", reach-aware replanning).
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from artiplan.engines.protocol import Limits, Planner, PlanResult
from artiplan.errors import InternalError
from artiplan.formulations import Formulation, Model, Variant, formulation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import PlanStep


@dataclass(slots=True)
class KnowledgeBase:
    """The current belief (a grid configuration) and the goal, in one formulation."""

    obj: ArticulatedObject
    grid: Grid
    model: Model
    goal: Configuration
    belief: Configuration
    variant: Variant = Variant.EXACT
    generation: int = field(default=0)  # how many problems have been generated
    #: The ground steps found infeasible, each with the belief it was found at: a step is
    #: forbidden only in that belief's state (it may go once the pose has changed).
    excluded: dict[tuple[PlanStep, Configuration], None] = field(default_factory=dict)
    _simulator: Any = field(default=None, repr=False)  # built once: the objects never change

    @property
    def formulation(self) -> Formulation:
        """The formulation the problems are written in."""
        return formulation(self.model, self.variant)

    def instance(self) -> Instance:
        """The planning task from the current belief to the goal (regenerated each call)."""
        self.generation += 1
        return Instance(
            name=f"robot-{self.model.value}-{self.generation:03d}",
            obj=self.obj,
            grid=self.grid,
            initial=self.belief,
            goal=self.goal,
            model=self.model,
            variant=self.variant,
        )

    def exclude(self, steps: Iterable[PlanStep]) -> tuple[PlanStep, ...]:
        """Record ``steps`` as ground manipulations the robot cannot do in the belief's
        state; the new ones."""
        new = tuple(sorted({s for s in steps if (s, self.belief) not in self.excluded}, key=str))
        self.excluded.update(dict.fromkeys((s, self.belief) for s in new))
        return new

    def forget_elsewhere(self) -> bool:
        """Drop the exclusions found at other beliefs; whether there were any. Reach and
        the table's edges depend on the whole chain's continuous pose, which a belief
        seen again need not have."""
        here = {key: None for key in self.excluded if key[1] == self.belief}
        dropped = len(here) < len(self.excluded)
        self.excluded = here
        return dropped

    def texts(self, instance: Instance) -> tuple[str, str]:
        """The domain and problem PDDL of ``instance``, the excluded steps forbidden (the
        formulation's own text, byte for byte, while nothing is excluded)."""
        made = self.formulation
        if not self.excluded:
            return made.domain_text(), made.problem_text(instance)
        from artiplan.pddl.exclusion import exclude_in_states
        from artiplan.pddl.writer import format_domain, format_problem

        domain, problem = exclude_in_states(
            made.domain(),
            made.problem(instance),
            [
                ((s.action, s.args), made.fluent_atoms(belief))
                for s, belief in sorted(self.excluded, key=lambda k: (str(k[0]), k[1].orientations))
            ],
        )
        note = (
            f"{len(self.excluded)} ground actions excluded in the states they were refused "
            "in: the robot cannot do them there"
        )
        return (
            format_domain(domain, comments=(*made.domain_comments(), note)),
            format_problem(problem, comments=(*made.problem_comments(instance), note)),
        )

    def plan(self, planner: Planner, limits: Limits) -> tuple[Instance, PlanResult]:
        """Generate the problem from the belief, write its PDDL and call ``planner``."""
        instance = self.instance()
        domain_text, problem_text = self.texts(instance)
        with tempfile.TemporaryDirectory(prefix="artiplan-kb-") as tmp:
            domain, problem = Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl"
            domain.write_text(domain_text, encoding="utf-8")
            problem.write_text(problem_text, encoding="utf-8")
            result = planner.solve(domain, problem, limits)
        return instance, replace(result, log_path=None)

    def expected(self, step: PlanStep) -> Configuration:
        """The configuration ``step`` should produce from the belief (PDDL semantics).

        The validator's simulator applies the step to the belief's PDDL state (raising if
        it is not applicable); for the exact variant this must agree with the physical
        rotation.
        """
        instance = Instance(
            "robot-expected",
            self.obj,
            self.grid,
            self.belief,
            self.goal,
            self.model,
            self.variant,
        )
        made = self.formulation
        if self._simulator is None:
            from artiplan.pddl.parser import parse_domain, parse_problem
            from artiplan.validate.semantics import Simulator

            self._simulator = Simulator(
                parse_domain(made.domain_text(), "<kb domain>"),
                parse_problem(made.problem_text(instance), "<kb problem>"),
            )
        atoms = self._simulator.successor(made.initial_atoms(instance), step)
        expected = made.decode_state(self.obj, self.grid, atoms)
        physical = made.successor(self.obj, self.belief, step)
        if self.variant is Variant.EXACT and expected != physical:
            raise InternalError(
                f"{step}: PDDL effect {expected.degrees()} differs from the physical "
                f"rotation {physical.degrees()}"
            )
        return expected

    @property
    def at_goal(self) -> bool:
        """Whether the belief is the goal configuration."""
        return self.belief == self.goal
