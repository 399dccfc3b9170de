"""The scene knowledge base: an OWL ontology (``data/tbox.ttl``) and its scene (ABox) in a
SPARQL store, every perception kept, checked by the shapes, reasoned over by the rules,
and on disk before it is acknowledged (docs/ontology.md).

A perception goes: triples (:mod:`~artiplan.ontology.perception`) → the joint-angle rule
back to orientations, if it gave joint angles → the shapes (refused: a report naming link
and constraint, the previous belief untouched) → the state rules (bins, joint angles) →
the journal (``fsync``) → the belief update. Each step is bound to the new perception
(measured, ``artiplan bench kb``, the cost still grows with the history: docs/ontology.md).
"""

from __future__ import annotations

import os
from collections.abc import Iterable

from pyoxigraph import (
    DefaultGraph,
    Literal,
    NamedNode,
    Quad,
    QueryBoolean,
    QueryTriples,
    RdfFormat,
    Store,
    Triple,
    serialize,
)

from artiplan.errors import InputError, InternalError
from artiplan.formulations import Model, Variant
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import abox, journal, problem, resources, shapes
from artiplan.ontology.perception import PerceptionInput, header_quads, perception_quads
from artiplan.ontology.results import (
    Deviation,
    HistoryEntry,
    PerceptionResult,
    QueryResult,
    Verdict,
    typed,
)
from artiplan.ontology.sparql import construct, solutions, update
from artiplan.ontology.vocabulary import AP, RDF_TYPE, SCENE, Source, ap, integer, scene, string
from artiplan.pddl.syntax import Problem
from artiplan.plan import PlanStep

_PREFIXES = {"ap": AP, "scene": SCENE, "rdf": "http://www.w3.org/1999/02/22-rdf-syntax-ns#",
             "rdfs": "http://www.w3.org/2000/01/rdf-schema#",
             "owl": "http://www.w3.org/2002/07/owl#",
             "xsd": "http://www.w3.org/2001/XMLSchema#"}


class SceneKB:
    """One scene's knowledge base (see the module docstring); ``writer`` is its file's
    journal, or None for a knowledge base in memory only (the robot loop's)."""

    def __init__(self, store: Store, writer: journal.Writer | None, sequence: int) -> None:
        self.store = store
        self._writer = writer
        self._sequence = sequence  # the next perception's number
        # Expected states are numbered across the file's life: a reopened file goes on.
        counted = next(iter(solutions(store, f"SELECT (COUNT(?e) AS ?n) WHERE {{ ?e a "
                                             f"<{AP}ExpectedState> }}")))["n"]
        self._expected = int(counted.value) if isinstance(counted, Literal) else 0
        self._belief_cache: Configuration | None = None
        task = problem.select(store, "scene")[0]
        self.task = problem.SceneTask(task[0], int(task[3]) if task[3] else None)
        self.model = Model.parse(task[1])
        self.variant = Variant.parse(task[2])
        self.grid = Grid(int(task[4]))
        rows = problem.select(store, "links")
        self.obj = ArticulatedObject(tuple(float(r[1]) for r in rows if r[2] != "true"),
                                     name=_object_name(store))

    # -- making and opening ----------------------------------------------------------
    @classmethod
    def create(
        cls,
        instance: Instance,
        path: str | os.PathLike[str] | None = None,
        *,
        source: Source = Source.TASK,
        force: bool = False,
    ) -> SceneKB:
        """A knowledge base for ``instance``: its object, grid and goal, and its initial
        configuration as perception 0 (from ``source``); in memory, or written to ``path``."""
        if instance.limits is not None:
            raise InputError("tasks with joint limits are not covered by the knowledge base "
                             "(docs/ontology.md)")
        store = _new_store()
        quads = abox.scene_quads(instance.obj, instance.grid, instance.model, instance.variant,
                                 name=instance.name, seed=instance.seed)
        quads += [Quad(abox.OBJECT, ap("goal"), abox.GOAL),
                  *abox.state_quads("goal", "Goal", instance.goal)]
        store.extend(quads)
        quads += run_rules(store, abox.OBJECT, resources.STRUCTURE_RULES)
        quads += run_rules(store, abox.GOAL, resources.STATE_RULES)
        kb = cls(store, None, 0)
        first = PerceptionInput.of_configuration(instance.initial, source)
        made = kb._candidate(first)
        if made[1]:
            raise InternalError(f"the task's own configuration was refused: {made[1]}")
        quads += made[0]
        if path is not None:
            journal.create(path, _ntriples(quads), force=force)
            kb._writer = journal.Writer(path, journal.read(path))
        kb._believe(scene("perception-0"))
        kb._sequence = 1
        return kb

    @classmethod
    def open(cls, path: str | os.PathLike[str], *, writable: bool = True) -> SceneKB:
        """The knowledge base of ``path``, checked (:mod:`~artiplan.ontology.journal`);
        ``writable`` holds the file's lock until :meth:`close`."""
        contents = journal.read(path)
        store = _new_store()
        try:
            store.load(contents.triples, format=RdfFormat.N_TRIPLES)
        except SyntaxError as error:
            line = error.lineno if isinstance(error.lineno, int) else None
            raise journal.CorruptKnowledgeBase(
                f"corrupted knowledge base: not N-Triples ({error.msg})", file=str(path),
                line=line) from None
        if not problem.select(store, "scene"):
            raise journal.CorruptKnowledgeBase("corrupted knowledge base: no scene",
                                               file=str(path))
        store.update(resources.text(resources.HISTORY_BELIEF_RULE))
        count = solutions(store, f"SELECT (MAX(?s) AS ?m) WHERE {{ ?p <{AP}sequence> ?s }}")
        last = next(iter(count))["m"]
        sequence = int(last.value) + 1 if isinstance(last, Literal) else 0
        writer = journal.Writer(path, contents) if writable else None
        return cls(store, writer, sequence)

    def close(self) -> None:
        """Release the file (its lock), if there is one."""
        if self._writer is not None:
            self._writer.close()

    # -- perceptions -----------------------------------------------------------------
    def _candidate(self, perception: PerceptionInput) -> tuple[list[Quad], tuple[
            shapes.Violation, ...]]:
        """Add ``perception`` as the next, check it and (if it passes) reason over it:
        its quads, or the violations (and nothing left in the store)."""
        node = scene(f"perception-{self._sequence}")
        quads = perception_quads(perception, self._sequence)
        self.store.extend(quads)
        quads += run_rules(self.store, node, resources.STATE_RULES[:1])
        found = shapes.violations(self.store, node)
        if found:
            for quad in quads:
                self.store.remove(quad)
            return [], found
        quads += run_rules(self.store, node, resources.STATE_RULES[1:])
        return quads, ()

    def perceive(self, perception: PerceptionInput) -> PerceptionResult:
        """Check ``perception``, and accept it (the belief follows it; on disk when this
        returns) or refuse it with a report naming link and constraint (kept in the
        history as refused; the belief unchanged)."""
        sequence = self._sequence
        quads, found = self._candidate(perception)
        if found:
            quads = _refused_quads(perception, sequence, found)
            self.store.extend(quads)
        try:
            self._persist(quads)
        except BaseException:
            for quad in quads:
                self.store.remove(quad)
            raise
        self._sequence += 1
        if found:
            return PerceptionResult(Verdict.REFUSED, sequence, found)
        self._believe(scene(f"perception-{sequence}"))
        return PerceptionResult(Verdict.ACCEPTED, sequence)

    def _persist(self, quads: list[Quad]) -> None:
        if self._writer is not None:
            try:
                self._writer.append(_ntriples(quads))
            except OSError as exc:
                raise InputError(f"cannot write: {exc.strerror}",
                                 file=str(self._writer.path)) from None

    def _believe(self, node: NamedNode) -> None:
        update(self.store, resources.text(resources.BELIEF_RULE), {"this": node})
        self._belief_cache = None

    def observe(self, configuration: Configuration, source: Source) -> PerceptionResult:
        """Perceive every link at ``configuration``'s grid orientations."""
        return self.perceive(PerceptionInput.of_configuration(configuration, source))

    # -- what it believes ------------------------------------------------------------
    def belief(self) -> Configuration:
        """The current belief (rules/belief.ru: each link at its latest seen bin)."""
        if self._belief_cache is None:
            rows = problem.state_rows(problem.select(self.store, "belief"))
            self._belief_cache = Configuration.from_degrees([r.degrees for r in rows],
                                                            self.grid)
        return self._belief_cache

    def goal(self) -> Configuration:
        """The goal configuration."""
        rows = problem.state_rows(problem.select(self.store, "state", state=abox.GOAL))
        return Configuration.from_degrees([r.degrees for r in rows], self.grid)

    def history(self) -> tuple[HistoryEntry, ...]:
        """Every perception received, in order."""
        return tuple(
            HistoryEntry(int(s), t, src, a == "true", int(n), r)
            for s, t, src, a, n, r in problem.select(self.store, "history")
        )

    def query(self, sparql: str) -> QueryResult:
        """Run a read-only SPARQL query (prefixes ap:, scene:, rdf:, rdfs:, owl:, xsd:
        predefined); a query that does not parse is an :class:`InputError`."""
        try:
            answer = self.store.query(sparql, prefixes=_PREFIXES)
        except SyntaxError as error:
            first = str(error.msg).splitlines()[0] if error.msg else "does not parse"
            raise InputError(f"SPARQL: {first[:160]}") from None
        if isinstance(answer, QueryBoolean):
            return QueryResult(("ask",), ((bool(answer),),))
        if isinstance(answer, QueryTriples):
            return QueryResult(("subject", "predicate", "object"), tuple(
                (typed(t.subject), typed(t.predicate), typed(t.object)) for t in answer))
        columns = tuple(v.value for v in answer.variables)
        return QueryResult(columns, tuple(tuple(typed(row[c]) for c in columns)
                                          for row in answer))

    # -- planning --------------------------------------------------------------------
    def problem(self, model: Model | None = None, variant: Variant | None = None,
                name: str | None = None) -> tuple[Problem, tuple[str, ...]]:
        """The problem (syntax tree and comment lines) from the belief to the goal, by
        SPARQL (:mod:`~artiplan.ontology.problem`); the task's own model and variant by
        default, and its name."""
        task = self.task if name is None else problem.SceneTask(name, self.task.seed)
        return problem.problem_parts(self.store, model or self.model, variant or self.variant,
                                     task, abox.GOAL)

    def problem_text(self, model: Model | None = None, variant: Variant | None = None,
                     name: str | None = None) -> str:
        """The problem file (see :meth:`problem`)."""
        task = self.task if name is None else problem.SceneTask(name, self.task.seed)
        return problem.problem_text(self.store, model or self.model, variant or self.variant,
                                    task, abox.GOAL)

    def expect(self, step: PlanStep, configuration: Configuration) -> NamedNode:
        """Record the manipulation ``step`` and its expected effect ``configuration``; the
        expected state's node (for :meth:`deviations`)."""
        self._expected += 1
        name = f"expected-{self._expected}"
        action = scene(f"manipulation-{self._expected}")
        quads = [
            Quad(action, RDF_TYPE, ap("Manipulation")),
            Quad(action, ap("pddlAction"), string(str(step))),
            Quad(action, ap("expects"), scene(name)),
            *abox.state_quads(name, "ExpectedState", configuration),
        ]
        self.store.extend(quads)
        quads += run_rules(self.store, scene(name), resources.STATE_RULES)
        self._persist(quads)
        return scene(name)

    def record_plan(self, name: str, steps: Iterable[PlanStep]) -> NamedNode:
        """Record a plan found for the problem ``name``: its steps in order, each the
        manipulation it performs (the joint, the turned and the held link, the
        direction); the plan's node."""
        plan = scene(f"plan-{name}")
        quads = [Quad(plan, RDF_TYPE, ap("Plan")), Quad(plan, ap("pddlName"), string(name))]
        for k, step in enumerate(steps):
            node, action = scene(f"plan-{name}-step{k}"), scene(f"plan-{name}-action{k}")
            turned, held, joint = step.args[:3]
            direction = "Increase" if step.action == "increase-angle" else "Decrease"
            quads += [
                Quad(plan, ap("hasStep"), node),
                Quad(node, RDF_TYPE, ap("PlanStep")),
                Quad(node, ap("stepIndex"), integer(k)),
                Quad(node, ap("performs"), action),
                Quad(action, RDF_TYPE, ap("Manipulation")),
                Quad(action, ap("pddlAction"), string(str(step))),
                Quad(action, ap("aboutJoint"), scene(joint)),
                Quad(action, ap("turnedLink"), scene(turned)),
                Quad(action, ap("heldLink"), scene(held)),
                Quad(action, ap("direction"), ap(direction)),
            ]
        self.store.extend(quads)
        self._persist(quads)
        return plan

    def deviations(self, expected: NamedNode) -> tuple[Deviation, ...]:
        """The links whose belief differs from the expected state ``expected``: the
        executive's comparison of observed and expected effects, as a query."""
        return tuple(Deviation(*row) for row in problem.select(self.store, "deviations",
                                                               state=expected))

    # -- files -----------------------------------------------------------------------
    def export(self, rdf_format: RdfFormat) -> bytes:
        """The ontology and the scene as one document (Turtle or RDF/XML)."""
        data = self.store.dump(format=rdf_format, from_graph=DefaultGraph(),
                               prefixes=_PREFIXES)
        return data if isinstance(data, bytes) else b""


def _object_name(store: Store) -> str:
    for row in solutions(store, f"SELECT ?n WHERE {{ <{SCENE}object> <{AP}pddlName> ?n }}"):
        return str(row["n"].value)
    return "object"


def _new_store() -> Store:
    store = Store()
    store.load(resources.text("tbox.ttl"), format=RdfFormat.TURTLE)
    return store


def run_rules(store: Store, node: NamedNode, rules: Iterable[str]) -> list[Quad]:
    """Run the CONSTRUCT ``rules`` (data file names) with ``$this`` = ``node``, adding to
    ``store`` what each derives; the quads derived."""
    derived: list[Quad] = []
    for name in rules:
        triples = construct(store, resources.text(name), {"this": node})
        quads = [Quad(t.subject, t.predicate, t.object) for t in triples]
        store.extend(quads)
        derived += quads
    return derived


def _refused_quads(perception: PerceptionInput, sequence: int,
                   found: tuple[shapes.Violation, ...]) -> list[Quad]:
    report = Quad(scene(f"perception-{sequence}"), ap("report"),
                  string("; ".join(map(str, found))))
    return [*header_quads(perception, sequence, "RefusedPerception"), report]


def _ntriples(quads: Iterable[Quad]) -> bytes:
    data = serialize([Triple(q.subject, q.predicate, q.object) for q in quads],
                     format=RdfFormat.N_TRIPLES)
    return data if isinstance(data, bytes) else b""
