"""The scene knowledge base: an OWL ontology (``data/tbox.ttl``) and its scene (ABox) in a
SPARQL store, every perception kept, checked by the shapes, reasoned over by the rules,
and on disk before it is acknowledged (docs/ontology.md).

A perception goes: triples (:mod:`~artiplan.ontology.perception`) → the joint-angle rule
back to orientations, if it gave joint angles → the shapes (refused: a report naming link
and constraint, the previous belief untouched) → the state rules (bins, joint angles) →
the journal (``fsync``) → the belief update.

Each perception is its own named graph (named by the perception's node), each expected
effect and each plan too; the default graph holds what does not change (the TBox, the
scene's structure, the goal), and the belief is the named graph ``scene:belief``.

Two stores hold them. :attr:`SceneKB.store` holds every graph: the history, what
``query``, ``history`` and ``export`` read. The *present* holds the scene's structure
(``queries/present.rq``), the belief and the new perception, and is made afresh for every
perception: the shapes, the rules and the belief update run in it, and once the perception
is on disk it replaces the previous present at once (a refused one is dropped with it, the
belief untouched). Why two: pyoxigraph's in-memory store finds a pattern through the list
of its subject, object or predicate before its graph, and keeps what an update deleted in
those lists; a rule run over the history's store walks every perception's ``ap:ofLink``
however the query names the graph, and a belief updated in place a thousand times leaves a
thousand dead values per link. The problem's facts of the default graph never change and
are queried once (:class:`~artiplan.ontology.problem.SceneFacts`); its belief comes from
the present. So accepting a perception and writing the problem cost the same with 1 or
1,000 perceptions stored (``artiplan bench kb``, docs/ontology.md).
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
from artiplan.ontology.sparql import STATIC, construct, solutions, update
from artiplan.ontology.vocabulary import (
    AP,
    BELIEF_GRAPH,
    RDF_TYPE,
    SCENE,
    Source,
    ap,
    scene,
    string,
)
from artiplan.pddl.syntax import Problem
from artiplan.pddl.writer import format_problem
from artiplan.plan import PlanStep

#: What the problem's and the belief's queries read: the structure and the belief.
BELIEVED: tuple[NamedNode | DefaultGraph, ...] = (DefaultGraph(), BELIEF_GRAPH)
_PREFIXES = {"ap": AP, "scene": SCENE, "rdf": "http://www.w3.org/1999/02/22-rdf-syntax-ns#",
             "rdfs": "http://www.w3.org/2000/01/rdf-schema#",
             "owl": "http://www.w3.org/2002/07/owl#",
             "xsd": "http://www.w3.org/2001/XMLSchema#"}


class SceneKB:
    """One scene's knowledge base (see the module docstring); ``writer`` is its file's
    journal, or None for a knowledge base in memory only (the robot loop's)."""

    def __init__(self, store: Store, writer: journal.Writer | None, sequence: int) -> None:
        self.store = store  # every graph: the history (see the module docstring)
        self._structure = [Quad(t.subject, t.predicate, t.object) for t in
                           construct(store, resources.text("queries/present.rq"))]
        self._present = self._fresh(store.quads_for_pattern(None, None, None, BELIEF_GRAPH))
        self._belief_stored = True  # whether store's belief graph is the present's
        self._facts: problem.SceneFacts | None = None
        self._model_facts: dict[tuple[Model, Variant], problem.ModelFacts] = {}
        self._writer = writer
        self._sequence = sequence  # the next perception's number
        # Expected states are numbered across the file's life: a reopened file goes on.
        counted = next(iter(solutions(store, f"SELECT (COUNT(?e) AS ?n) WHERE {{ ?e a "
                                             f"<{AP}ExpectedState> }}", graphs=None)))["n"]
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
        joint_kind: str | None = None,
    ) -> SceneKB:
        """A knowledge base for ``instance``: its object (its joints of ``joint_kind``,
        ``"stiff"``, ``"loose"`` or ``"flexible"``, when known), grid and goal, and its initial
        configuration as perception 0 (from ``source``); in memory, or written to ``path``."""
        if joint_kind not in (None, "stiff", "loose", "flexible"):
            raise InputError(f"unknown joint kind {joint_kind!r} (stiff, loose or flexible)")
        _check_covered(instance)
        store = _new_store()
        quads = abox.scene_quads(instance.obj, instance.grid, instance.model, instance.variant,
                                 name=instance.name, seed=instance.seed, limits=instance.limits,
                                 joint_kind=joint_kind)
        quads += [Quad(abox.OBJECT, ap("goal"), abox.GOAL),
                  *abox.state_quads("goal", "Goal", instance.goal)]
        store.extend(quads)
        quads += run_rules(store, abox.OBJECT, resources.STRUCTURE_RULES)
        quads += run_rules(store, abox.GOAL, resources.STATE_RULES)
        kb = cls(store, None, 0)
        first = PerceptionInput.of_configuration(instance.initial, source)
        made, found, present = kb._candidate(first)
        if found:
            raise InternalError(f"the task's own configuration was refused: {found}")
        if path is not None:
            journal.create(path, _nquads(quads + made), force=force)
            kb._writer = journal.Writer(path, journal.read(path))
        store.extend(made)
        kb._believe(scene("perception-0"), present)
        kb._sequence = 1
        return kb

    @classmethod
    def open(cls, path: str | os.PathLike[str], *, writable: bool = True) -> SceneKB:
        """The knowledge base of ``path``, checked (:mod:`~artiplan.ontology.journal`);
        ``writable`` holds the file's lock until :meth:`close`."""
        contents = journal.read(path)
        store = _new_store()
        try:
            store.load(contents.triples, format=RdfFormat.N_QUADS)
        except SyntaxError as error:
            line = error.lineno if isinstance(error.lineno, int) else None
            raise journal.CorruptKnowledgeBase(
                f"corrupted knowledge base: not N-Quads ({error.msg})", file=str(path),
                line=line) from None
        if not problem.select(store, "scene"):
            raise journal.CorruptKnowledgeBase("corrupted knowledge base: no scene",
                                               file=str(path))
        store.update(resources.text(resources.HISTORY_BELIEF_RULE))  # the present's too
        count = solutions(store, f"SELECT (MAX(?s) AS ?m) WHERE {{ ?p <{AP}sequence> ?s }}",
                          graphs=None)
        last = next(iter(count))["m"]
        sequence = int(last.value) + 1 if isinstance(last, Literal) else 0
        writer = journal.Writer(path, contents) if writable else None
        return cls(store, writer, sequence)

    def close(self) -> None:
        """Release the file (its lock), if there is one."""
        if self._writer is not None:
            self._writer.close()

    # -- perceptions -----------------------------------------------------------------
    def _fresh(self, *quads: Iterable[Quad]) -> Store:
        """A new present: the structure and ``quads``."""
        present = Store()
        present.extend(self._structure)
        for more in quads:
            present.extend(more)
        return present

    def _candidate(self, perception: PerceptionInput) -> tuple[
            list[Quad], tuple[shapes.Violation, ...], Store]:
        """``perception`` as the next, checked and (if it passes) reasoned over in a new
        present (with the belief): its quads, the violations, and that present."""
        node = scene(f"perception-{self._sequence}")
        quads = perception_quads(perception, self._sequence)
        present = self._fresh(
            self._present.quads_for_pattern(None, None, None, BELIEF_GRAPH), quads)
        if perception.joints:
            quads += run_rules(present, node, (resources.JOINT_ANGLE_RULE,), node)
        found = shapes.violations(present, node, graphs=(DefaultGraph(), node))
        if found:
            return [], found, present
        quads += run_rules(present, node, resources.STATE_RULES, node)
        return quads, (), present

    def perceive(self, perception: PerceptionInput) -> PerceptionResult:
        """Check ``perception``, and accept it (the belief follows it; on disk when this
        returns) or refuse it with a report naming link and constraint (kept in the
        history as refused; the belief unchanged)."""
        sequence = self._sequence
        quads, found, present = self._candidate(perception)
        if found:
            quads = _refused_quads(perception, sequence, found)
        self._persist(quads)  # the present is untouched until it is on disk
        self.store.extend(quads)
        self._sequence += 1
        if found:
            return PerceptionResult(Verdict.REFUSED, sequence, found)
        self._believe(scene(f"perception-{sequence}"), present)
        return PerceptionResult(Verdict.ACCEPTED, sequence)

    def _persist(self, quads: list[Quad]) -> None:
        if self._writer is not None:
            try:
                self._writer.append(_nquads(quads))
            except OSError as exc:
                raise InputError(f"cannot write: {exc.strerror}",
                                 file=str(self._writer.path)) from None

    def _believe(self, node: NamedNode, present: Store) -> None:
        """The belief follows the accepted perception ``node`` in its ``present``, which
        becomes the present."""
        update(present, resources.text(resources.BELIEF_RULE), {"this": node})
        self._present = present
        self._belief_cache = None
        self._belief_stored = False

    def _store_belief(self) -> None:
        """Copy the belief into the history's store (before a query or an export reads
        it): once per change of belief, not once per perception."""
        if not self._belief_stored:
            self.store.remove_graph(BELIEF_GRAPH)
            self.store.extend(self._present.quads_for_pattern(None, None, None, BELIEF_GRAPH))
            self._belief_stored = True

    def observe(self, configuration: Configuration, source: Source) -> PerceptionResult:
        """Perceive every link at ``configuration``'s grid orientations."""
        return self.perceive(PerceptionInput.of_configuration(configuration, source))

    # -- what it believes ------------------------------------------------------------
    def belief(self) -> Configuration:
        """The current belief (rules/belief.ru: each link at its latest seen bin)."""
        if self._belief_cache is None:
            rows = problem.state_rows(problem.select(self._present, "belief",
                                                     graphs=BELIEVED))
            self._belief_cache = Configuration.from_degrees([r.degrees for r in rows],
                                                            self.grid)
        return self._belief_cache

    def goal(self) -> Configuration:
        """The goal configuration."""
        rows = self._scene_facts().goal
        return Configuration.from_degrees([r.degrees for r in rows], self.grid)

    def _scene_facts(self) -> problem.SceneFacts:
        if self._facts is None:
            self._facts = problem.scene_facts(self.store, abox.GOAL)
        return self._facts

    def history(self) -> tuple[HistoryEntry, ...]:
        """Every perception received, in order."""
        return tuple(
            HistoryEntry(int(s), t, src, a == "true", int(n), r)
            for s, t, src, a, n, r in problem.select(self.store, "history", graphs=None)
        )

    def query(self, sparql: str) -> QueryResult:
        """Run a read-only SPARQL query over every graph at once (prefixes ap:, scene:,
        rdf:, rdfs:, owl:, xsd: predefined); a query that does not parse is an
        :class:`InputError`."""
        self._store_belief()
        try:
            answer = self.store.query(sparql, prefixes=_PREFIXES, use_default_graph_as_union=True)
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
        key = (model or self.model, variant or self.variant)
        facts = self._scene_facts()
        if key not in self._model_facts:
            self._model_facts[key] = problem.model_facts(self.store, facts, *key)
        belief = problem.state_rows(problem.select(self._present, "belief", graphs=BELIEVED))
        return problem.problem_parts(facts, self._model_facts[key], belief, task)

    def problem_text(self, model: Model | None = None, variant: Variant | None = None,
                     name: str | None = None) -> str:
        """The problem file (see :meth:`problem`)."""
        parts, comments = self.problem(model, variant, name)
        return format_problem(parts, comments=comments)

    def expect(self, step: PlanStep, configuration: Configuration) -> NamedNode:
        """Record the manipulation ``step`` and its expected effect ``configuration``; the
        expected state's node (for :meth:`deviations`)."""
        self._expected += 1
        name = f"expected-{self._expected}"
        node, action = scene(name), scene(f"manipulation-{self._expected}")
        quads = [
            Quad(action, RDF_TYPE, ap("Manipulation"), node),
            Quad(action, ap("pddlAction"), string(str(step)), node),
            Quad(action, ap("expects"), node, node),
            *abox.state_quads(name, "ExpectedState", configuration, node),
        ]
        self._present.extend(quads)  # until the next perception makes a new present
        quads += run_rules(self._present, node, resources.STATE_RULES, node)
        self._persist(quads)
        self.store.extend(quads)
        return node

    def record_plan(self, name: str, steps: Iterable[PlanStep]) -> NamedNode:
        """Record a plan found for the problem ``name``: its steps in order, each the
        manipulation it performs (the joint, the turned and the held link, the
        direction); the plan's node."""
        plan, quads = abox.plan_quads(name, steps)
        self._persist(quads)
        self.store.extend(quads)
        return plan

    def deviations(self, expected: NamedNode) -> tuple[Deviation, ...]:
        """The links whose belief differs from the expected state ``expected``: the
        executive's comparison of observed and expected effects, as a query."""
        if not self._present.contains_named_graph(expected):  # expected before a perception
            self._present.extend(self.store.quads_for_pattern(None, None, None, expected))
        return tuple(Deviation(*row) for row in problem.select(
            self._present, "deviations", graphs=(*BELIEVED, expected), state=expected))

    # -- files -----------------------------------------------------------------------
    def export(self, rdf_format: RdfFormat) -> bytes:
        """The ontology and the scene as one document (Turtle or RDF/XML): every graph's
        triples, merged (each perception's graph is named by the perception node, which
        the triples already say they are about)."""
        self._store_belief()
        triples = dict.fromkeys(quad.triple for quad in self.store)
        data = serialize(triples, format=rdf_format, prefixes=_PREFIXES)
        return data if isinstance(data, bytes) else b""


def _check_covered(instance: Instance) -> None:
    """Refuse joint limits in an encoding the knowledge base's queries do not write (a
    planar :class:`Instance` has no 3D model: ``kb init`` refuses those)."""
    encoding = None if instance.limits is None else instance.limits.encoding
    if encoding is not None and encoding not in problem.COVERED_ENCODINGS:
        raise InputError(f"joint-limit encoding {encoding!r} is not covered by the knowledge "
                         f"base (covered: {', '.join(problem.COVERED_ENCODINGS)})")


def _object_name(store: Store) -> str:
    for row in solutions(store, f"SELECT ?n WHERE {{ <{SCENE}object> <{AP}pddlName> ?n }}"):
        return str(row["n"].value)
    return "object"


def _new_store() -> Store:
    store = Store()
    store.load(resources.text("tbox.ttl"), format=RdfFormat.TURTLE)
    return store


def run_rules(store: Store, node: NamedNode, rules: Iterable[str],
              graph: NamedNode | DefaultGraph | None = None) -> list[Quad]:
    """Run the CONSTRUCT ``rules`` (data file names) with ``$this`` = ``node`` over the
    default graph and ``graph`` (the state's own named graph; None: the default graph
    alone), adding to ``graph`` what each derives; the quads derived."""
    target = DefaultGraph() if graph is None else graph
    graphs = STATIC if isinstance(target, DefaultGraph) else (DefaultGraph(), target)
    derived: list[Quad] = []
    for name in rules:
        triples = construct(store, resources.text(name), {"this": node}, graphs)
        quads = [Quad(t.subject, t.predicate, t.object, target) for t in triples]
        store.extend(quads)
        derived += quads
    return derived


def _refused_quads(perception: PerceptionInput, sequence: int,
                   found: tuple[shapes.Violation, ...]) -> list[Quad]:
    node = scene(f"perception-{sequence}")
    report = Quad(node, ap("report"), string("; ".join(map(str, found))), node)
    return [*header_quads(perception, sequence, "RefusedPerception"), report]


def _nquads(quads: Iterable[Quad]) -> bytes:
    data = serialize(quads, format=RdfFormat.N_QUADS)
    return data if isinstance(data, bytes) else b""
