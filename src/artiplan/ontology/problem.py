"""The PDDL problem of the current belief, built from SPARQL over the knowledge base.

Every fact of the problem comes from a query of ``data/queries`` (objects, angle order,
connections, ``affected`` facts, the belief and the goal, each in the model's frame; those
of the default graph, which never changes, once per knowledge base: :class:`SceneFacts`); the
formulation gives only what the domain fixes (its name, its constants, its frame), and
:mod:`artiplan.pddl.writer` prints the tree. For the same task the text is byte-identical
to what ``artiplan generate`` writes (the tests compare them over random objects, both
models, both variants, with joint limits in the encodings of :data:`COVERED_ENCODINGS`).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from pyoxigraph import Literal, NamedNode, Store

from artiplan.errors import InputError
from artiplan.formulations import Formulation, Model, Variant, formulation
from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.terms import atom
from artiplan.ontology import resources
from artiplan.ontology.sparql import STATIC, Graphs, solutions
from artiplan.ontology.vocabulary import string
from artiplan.pddl.syntax import And, Atom, Problem, TypedName


@dataclass(frozen=True, slots=True)
class StateRow:
    """One joint of a state: its name, the grid angle of its link's orientation (absolute)
    and of its joint angle (relative), and the orientation in degrees."""

    joint: str
    absolute: str
    relative: str
    degrees: int
    bend: str  # the joint angle as a bend (b0, bp1, bm1 …; the ``bends`` limit encoding's)


def select(store: Store, name: str, graphs: Graphs = STATIC, **bindings: str | NamedNode,
           ) -> list[tuple[str, ...]]:
    """The rows of ``queries/<name>.rq`` over ``graphs`` (:mod:`~artiplan.ontology.sparql`)
    as strings, ``$var`` pre-bound from ``bindings``."""
    terms = {k: (v if isinstance(v, NamedNode) else string(v)) for k, v in bindings.items()}
    answer = solutions(store, resources.text(f"queries/{name}.rq"), terms, graphs)
    # SEP-0007 substitution needs the variable projected; it is not part of the answer.
    columns = [v.value for v in answer.variables if v.value not in bindings]
    return [tuple(_value(row[c]) for c in columns) for row in answer]


def _value(term: object) -> str:
    if isinstance(term, Literal | NamedNode):
        return term.value
    return "" if term is None else str(term)


def state_rows(rows: Iterable[tuple[str, ...]]) -> list[StateRow]:
    """Rows of ``belief.rq`` or ``state.rq`` as :class:`StateRow`."""
    return [StateRow(j, a, r, int(d), b) for j, a, r, d, b in rows]


@dataclass(frozen=True, slots=True)
class SceneTask:
    """What a problem is about, as the knowledge base holds it: the task's name and seed."""

    name: str
    seed: int | None


#: The joint-limit encodings whose facts the knowledge base writes by query (each frame's
#: default); a task naming another is refused by ``SceneKB.create``.
COVERED_ENCODINGS = ("within-limit", "bends")


def _state_atoms(made: Formulation, rows: Sequence[StateRow], *, goal: bool = False
                 ) -> list[Atom]:
    """A state's ``angle-joint`` atoms, joint by joint, in the model's frame; with the
    ``bends`` encoding each joint's bend after its angle, and a goal of ``l1``'s
    orientation and the bends of ``j2 … jn`` (as the encoding states it)."""
    absolute = made.frame is AngleFrame.ABSOLUTE
    bends = made.limits is not None and made.limits.name == "bends"
    atoms: list[Atom] = []
    for k, r in enumerate(rows):
        if not (goal and bends and k > 0):
            atoms.append(atom("angle-joint", r.absolute if absolute else r.relative, r.joint))
        if bends and not (goal and k == 0):
            atoms.append(atom("bend", r.bend, r.joint))
    return atoms


@dataclass(frozen=True, slots=True)
class SceneLimits:
    """The task's joint limits as the knowledge base holds them: preset, encoding (None:
    the model's default) and every joint's range in degrees (None: free)."""

    preset: str
    encoding: str | None
    degrees: tuple[int | None, ...]


@dataclass(frozen=True, slots=True)
class SceneFacts:
    """What the problem takes from the default graph (the object, the grid, the goal, the
    limits), which never changes: queried once per knowledge base (and
    :class:`ModelFacts` once per model and variant)."""

    links: tuple[str, ...]
    joints: tuple[str, ...]
    angles: tuple[str, ...]
    angle_before: tuple[tuple[str, ...], ...]
    connected: tuple[tuple[str, ...], ...]
    goal: tuple[StateRow, ...]
    step: int
    limits: SceneLimits | None


def scene_facts(store: Store, goal_node: NamedNode) -> SceneFacts:
    """The problem's facts of ``store``'s default graph, the goal state ``goal_node``'s."""
    rows = select(store, "limits")
    limits = None if not rows else SceneLimits(
        rows[0][0], rows[0][1] or None, tuple(int(r[3]) if r[3] else None for r in rows))
    return SceneFacts(
        tuple(row[0] for row in select(store, "links")),
        tuple(row[0] for row in select(store, "joints")),
        tuple(row[0] for row in select(store, "angles")),
        tuple(select(store, "angle-before")),
        tuple(select(store, "connected")),
        tuple(state_rows(select(store, "state", state=goal_node))),
        int(select(store, "scene")[0][4]),
        limits,
    )


@dataclass(frozen=True, slots=True)
class ModelFacts:
    """What one model and variant add to :class:`SceneFacts`: the formulation (limited if
    the task has limits), the limit encoding's objects, and the static facts of the model
    (``affected``) and of the limit encoding."""

    made: Formulation
    objects: tuple[TypedName, ...]
    init: tuple[Atom, ...]


def model_facts(store: Store, facts: SceneFacts, model: Model, variant: Variant
                ) -> ModelFacts:
    """The :class:`ModelFacts` of ``model`` and ``variant`` by query (joint limits are
    written for the exact variant only: another is an :class:`InputError`, as for
    ``artiplan generate``)."""
    limits = facts.limits
    made = formulation(model, variant, limited=limits is not None,
                       encoding=None if limits is None else limits.encoding)
    init: list[Atom] = []
    if model is Model.CONDITIONAL:
        init += [atom("affected", *row) for row in select(store, "affected",
                                                          variant=variant.value)]
    objects: tuple[TypedName, ...] = ()
    if made.limits is None:
        pass
    elif made.limits.name == "within-limit":
        init += [atom("within-limit", *row) for row in select(store, "within-limit")]
    elif made.limits.name == "bends":
        objects = tuple(TypedName(name, "bend-value")
                        for _, name in select(store, "bend-values"))
        init += [atom("bend-step", *row) for row in select(store, "bend-steps")]
    else:
        raise InputError(f"joint-limit encoding {made.limits.name!r} is not covered by the "
                         f"knowledge base (covered: {', '.join(COVERED_ENCODINGS)})")
    return ModelFacts(made, objects, tuple(init))


def problem_parts(
    facts: SceneFacts,
    extra: ModelFacts,
    belief: Sequence[StateRow],
    task: SceneTask,
) -> tuple[Problem, tuple[str, ...]]:
    """The problem's syntax tree from the ``belief`` (rows of ``belief.rq``) to the goal,
    in the model of ``extra``, and its comment lines."""
    made = extra.made
    constants = {c.name for c in made.constants()}
    objects = (
        *(TypedName(n, "link") for n in facts.links if n not in constants),
        *extra.objects,
        *(TypedName(n, "joint") for n in facts.joints),
        *(TypedName(n, "angle") for n in facts.angles),
    )
    init = [
        *(atom("angle-before", a, b) for a, b in facts.angle_before),
        *(atom("connected", j, link) for j, link in facts.connected),
        *extra.init,
    ]
    joints = len(facts.joints)
    if len(belief) != joints or len(facts.goal) != joints:
        raise InputError(f"the knowledge base believes {len(belief)} and aims at "
                         f"{len(facts.goal)} of the {joints} joints: no problem can be written")
    init += _state_atoms(made, belief)
    problem = Problem(task.name, made.name, objects, tuple(init),
                      And(tuple(_state_atoms(made, facts.goal, goal=True))))
    comments = problem_comments(made.model, made.variant, task, step=facts.step,
                                belief=belief, goal=facts.goal)
    if facts.limits is not None:
        ranges = " ".join("free" if d is None else str(d) for d in facts.limits.degrees)
        comments += (f"bend limits {facts.limits.preset} (+-deg, j1..jn): {ranges}",)
    return problem, comments


def problem_comments(
    model: Model,
    variant: Variant,
    task: SceneTask,
    *,
    step: int,
    belief: Sequence[StateRow],
    goal: Sequence[StateRow],
) -> tuple[str, ...]:
    """The problem file's comment lines, as the formulation writes them."""
    seed = "none" if task.seed is None else str(task.seed)
    return (
        f"artiplan problem: {task.name} model={model.value} variant={variant.value} "
        f"step={step} seed={seed}",
        f"initial orientations (deg, l1..ln): {' '.join(str(r.degrees) for r in belief)}",
        f"goal orientations (deg, l1..ln): {' '.join(str(r.degrees) for r in goal)}",
    )
