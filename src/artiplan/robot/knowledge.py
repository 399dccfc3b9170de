"""The knowledge base: the robot's scene as an OWL ontology, and problem generation from it.

As in ROSPlan, the planning problem is not kept: every time the loop plans, the problem is
regenerated from what the knowledge base currently believes, here by SPARQL over the
ontology (:class:`artiplan.ontology.SceneKB`; docs/ontology.md): every belief the loop
sets is a perception of the scene, kept, checked by the shapes and reasoned over by the
rules. Expected effects of a step come from the validator's simulator on the same PDDL,
so the monitor checks the model's real semantics, and are recorded in the ontology, where
the monitor's comparison of belief and expectation is a query (:meth:`deviations`).

The knowledge base also records the ground manipulations the robot found it cannot do
where the object lies (:meth:`KnowledgeBase.exclude`); every later problem forbids them
(:func:`artiplan.pddl.exclusion.exclude`), so the planner plans around them
(docs/tutorials/robot-loop.md, reach-aware replanning).
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterable
from dataclasses import replace
from pathlib import Path
from typing import Any

from artiplan.engines.protocol import Limits, Planner, PlanResult
from artiplan.errors import InputError, InternalError
from artiplan.formulations import Formulation, Model, Variant, formulation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import (
    Deviation,
    HistoryEntry,
    PerceptionInput,
    PerceptionResult,
    QueryResult,
    SceneKB,
    Source,
)
from artiplan.plan import PlanStep


class KnowledgeBase:
    """The belief and the goal of one object in one formulation, held in an ontology
    (:attr:`scene`); ``belief`` is set by the loop after each perception. ``joint_kind``
    (``"stiff"``, ``"loose"`` or ``"flexible"``, the preset's) is stated in the ontology
    when given."""

    def __init__(  # noqa: PLR0917 - the loop's and the ROS session's positional calls
        self,
        obj: ArticulatedObject,
        grid: Grid,
        model: Model,
        goal: Configuration,
        belief: Configuration,
        variant: Variant = Variant.EXACT,
        *,
        source: Source = Source.LOOP,
        joint_kind: str | None = None,
    ) -> None:
        self.obj, self.grid, self.model, self.variant = obj, grid, model, variant
        self.goal = goal
        self.generation = 0  # how many problems have been generated
        #: The ground steps found infeasible, each with the belief it was found at: a step is
        #: forbidden only in that belief's state (it may go once the pose has changed).
        self.excluded: dict[tuple[PlanStep, Configuration], None] = {}
        self._simulator: Any = None  # built once: the objects never change
        self._expected: Any = None  # the last expected state's node in the ontology
        first = Instance(f"robot-{model.value}-000", obj, grid, belief, goal, model, variant)
        self.scene = SceneKB.create(first, source=source, joint_kind=joint_kind)

    @property
    def belief(self) -> Configuration:
        """The current belief: the ontology's (each link at its latest perceived bin)."""
        return self.scene.belief()

    @belief.setter
    def belief(self, configuration: Configuration) -> None:
        result = self.scene.observe(configuration, Source.LOOP)
        if not result.accepted:  # a Configuration is on the grid and whole: cannot happen
            raise InternalError(result.report())

    # -- what the ROS knowledge node serves ---------------------------------------------
    def perceive(self, perception: PerceptionInput) -> PerceptionResult:
        """Check a perception and accept it (the belief follows it) or refuse it with a
        report naming link and constraint (the belief unchanged); kept in the history."""
        return self.scene.perceive(perception)

    def query(self, sparql: str) -> QueryResult:
        """A read-only SPARQL query over the ontology and the scene: typed rows."""
        return self.scene.query(sparql)

    def history(self) -> tuple[HistoryEntry, ...]:
        """Every perception received, in order, accepted or refused."""
        return self.scene.history()

    def problem_text(self, model: Model | None = None, variant: Variant | None = None) -> str:
        """The PDDL problem from the belief to the goal by SPARQL, in ``model`` and
        ``variant`` (this knowledge base's by default), the excluded steps not forbidden."""
        return self.scene.problem_text(model, variant)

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

    # -- exclusions: kept apart, small (pose-scoped exclusions may replace them) --------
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

    # -- problems ----------------------------------------------------------------------
    def texts(self, instance: Instance) -> tuple[str, str]:
        """The domain and problem PDDL of ``instance`` (this knowledge base's belief and
        goal), the problem by SPARQL over the ontology, the excluded steps forbidden (byte
        for byte the formulation's text while nothing is excluded)."""
        if instance.initial != self.belief or instance.goal != self.goal:
            raise InputError(f"{instance.name} is not the knowledge base's belief and goal")
        made = self.formulation
        if not self.excluded:
            return made.domain_text(), self.scene.problem_text(name=instance.name)
        from artiplan.pddl.exclusion import exclude_in_states
        from artiplan.pddl.writer import format_domain, format_problem

        problem, comments = self.scene.problem(name=instance.name)
        domain, problem = exclude_in_states(
            made.domain(),
            problem,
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
            format_problem(problem, comments=(*comments, note)),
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
        if result.plan is not None:
            self.scene.record_plan(instance.name, result.plan.steps)
        return instance, replace(result, log_path=None)

    def expected(self, step: PlanStep, *more: PlanStep) -> Configuration:
        """The configuration ``step`` (and then each of ``more``: one sweep doing several
        steps) should produce from the belief (PDDL semantics), recorded in the ontology
        as the manipulation's expected effect.

        The validator's simulator applies the steps to the belief's PDDL state (raising if
        one is not applicable); for the exact variant this must agree with the physical
        rotation.
        """
        belief = self.belief
        instance = Instance("robot-expected", self.obj, self.grid, belief, self.goal,
                            self.model, self.variant)
        made = self.formulation
        if self._simulator is None:
            from artiplan.pddl.parser import parse_domain, parse_problem
            from artiplan.validate.semantics import Simulator

            self._simulator = Simulator(
                parse_domain(made.domain_text(), "<kb domain>"),
                parse_problem(made.problem_text(instance), "<kb problem>"),
            )
        atoms, physical = made.initial_atoms(instance), belief
        for each in (step, *more):
            atoms = self._simulator.successor(atoms, each)
            physical = made.successor(self.obj, physical, each)
        expected = made.decode_state(self.obj, self.grid, atoms)
        if self.variant is Variant.EXACT and expected != physical:
            raise InternalError(
                f"{step}: PDDL effect {expected.degrees()} differs from the physical "
                f"rotation {physical.degrees()}"
            )
        self._expected = self.scene.expect(step, expected)
        return expected

    def deviations(self) -> tuple[Deviation, ...]:
        """The links whose belief differs from the last :meth:`expected` effect (a query
        over the ontology); none before any step."""
        return () if self._expected is None else self.scene.deviations(self._expected)

    @property
    def at_goal(self) -> bool:
        """Whether the belief is the goal configuration."""
        return self.belief == self.goal
