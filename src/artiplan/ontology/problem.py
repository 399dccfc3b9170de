"""The PDDL problem of the current belief, built from SPARQL over the knowledge base.

Every fact of the problem comes from a query of ``data/queries`` (objects, angle order,
connections, ``affected`` facts, the belief and the goal, each in the model's frame; those
of the default graph, which never changes, once per knowledge base: :class:`SceneFacts`); the
formulation gives only what the domain fixes (its name, its constants, its frame), and
:mod:`artiplan.pddl.writer` prints the tree. For the same task the text is byte-identical
to what ``artiplan generate`` writes (the tests compare them over random objects, both
models, both variants). Tasks with joint limits are not covered (the knowledge base
refuses them).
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
    return [StateRow(j, a, r, int(d)) for j, a, r, d in rows]


@dataclass(frozen=True, slots=True)
class SceneTask:
    """What a problem is about, as the knowledge base holds it: the task's name and seed."""

    name: str
    seed: int | None


def _state_atoms(made: Formulation, rows: Sequence[StateRow]) -> list[Atom]:
    absolute = made.frame is AngleFrame.ABSOLUTE
    return [atom("angle-joint", r.absolute if absolute else r.relative, r.joint) for r in rows]


@dataclass(frozen=True, slots=True)
class SceneFacts:
    """What the problem takes from the default graph (the object, the grid, the goal), which
    never changes: queried once per knowledge base, the ``affected`` facts once per variant
    (:func:`affected_rows`)."""

    links: tuple[str, ...]
    joints: tuple[str, ...]
    angles: tuple[str, ...]
    angle_before: tuple[tuple[str, ...], ...]
    connected: tuple[tuple[str, ...], ...]
    goal: tuple[StateRow, ...]
    step: int


def scene_facts(store: Store, goal_node: NamedNode) -> SceneFacts:
    """The problem's facts of ``store``'s default graph, the goal state ``goal_node``'s."""
    return SceneFacts(
        tuple(row[0] for row in select(store, "links")),
        tuple(row[0] for row in select(store, "joints")),
        tuple(row[0] for row in select(store, "angles")),
        tuple(select(store, "angle-before")),
        tuple(select(store, "connected")),
        tuple(state_rows(select(store, "state", state=goal_node))),
        int(select(store, "scene")[0][4]),
    )


def affected_rows(store: Store, variant: Variant) -> tuple[tuple[str, ...], ...]:
    """The conditional model's ``affected`` facts of ``variant``, in the problem's order."""
    return tuple(select(store, "affected", variant=variant.value))


def problem_parts(  # noqa: PLR0917 - the parts a problem is made of
    facts: SceneFacts,
    affected: Sequence[tuple[str, ...]],
    belief: Sequence[StateRow],
    model: Model,
    variant: Variant,
    task: SceneTask,
) -> tuple[Problem, tuple[str, ...]]:
    """The problem's syntax tree from the ``belief`` (rows of ``belief.rq``) to the goal,
    and its comment lines; ``affected`` is :func:`affected_rows` (conditional model)."""
    made = formulation(model, variant)
    constants = {c.name for c in made.constants()}
    objects = (
        *(TypedName(n, "link") for n in facts.links if n not in constants),
        *(TypedName(n, "joint") for n in facts.joints),
        *(TypedName(n, "angle") for n in facts.angles),
    )
    init = [
        *(atom("angle-before", a, b) for a, b in facts.angle_before),
        *(atom("connected", j, link) for j, link in facts.connected),
    ]
    if model is Model.CONDITIONAL:
        init += [atom("affected", *row) for row in affected]
    joints = len(facts.joints)
    if len(belief) != joints or len(facts.goal) != joints:
        raise InputError(f"the knowledge base believes {len(belief)} and aims at "
                         f"{len(facts.goal)} of the {joints} joints: no problem can be written")
    init += _state_atoms(made, belief)
    problem = Problem(task.name, made.name, objects, tuple(init),
                      And(tuple(_state_atoms(made, facts.goal))))
    return problem, problem_comments(model, variant, task, step=facts.step, belief=belief,
                                     goal=facts.goal)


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
