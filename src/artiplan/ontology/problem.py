"""The PDDL problem of the current belief, built from SPARQL over the knowledge base.

Every fact of the problem comes from a query of ``data/queries`` (objects, angle order,
connections, ``affected`` facts, the belief and the goal, each in the model's frame); the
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
from artiplan.ontology.sparql import solutions
from artiplan.ontology.vocabulary import string
from artiplan.pddl.syntax import And, Atom, Problem, TypedName
from artiplan.pddl.writer import format_problem


@dataclass(frozen=True, slots=True)
class StateRow:
    """One joint of a state: its name, the grid angle of its link's orientation (absolute)
    and of its joint angle (relative), and the orientation in degrees."""

    joint: str
    absolute: str
    relative: str
    degrees: int


def select(store: Store, name: str, **bindings: str | NamedNode) -> list[tuple[str, ...]]:
    """The rows of ``queries/<name>.rq`` as strings, ``$var`` pre-bound from ``bindings``."""
    terms = {k: (v if isinstance(v, NamedNode) else string(v)) for k, v in bindings.items()}
    answer = solutions(store, resources.text(f"queries/{name}.rq"), terms)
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


def problem_parts(
    store: Store,
    model: Model,
    variant: Variant,
    task: SceneTask,
    goal_node: NamedNode,
) -> tuple[Problem, tuple[str, ...]]:
    """The problem's syntax tree from the belief to the goal state ``goal_node``, and its
    comment lines."""
    made = formulation(model, variant)
    constants = {c.name for c in made.constants()}
    links = [row[0] for row in select(store, "links")]
    joints = [row[0] for row in select(store, "joints")]
    angles = [row[0] for row in select(store, "angles")]
    objects = (
        *(TypedName(n, "link") for n in links if n not in constants),
        *(TypedName(n, "joint") for n in joints),
        *(TypedName(n, "angle") for n in angles),
    )
    init = [
        *(atom("angle-before", a, b) for a, b in select(store, "angle-before")),
        *(atom("connected", j, link) for j, link in select(store, "connected")),
    ]
    if model is Model.CONDITIONAL:
        init += [atom("affected", *row) for row in select(store, "affected",
                                                          variant=variant.value)]
    belief = state_rows(select(store, "belief"))
    goal = state_rows(select(store, "state", state=goal_node))
    if len(belief) != len(joints) or len(goal) != len(joints):
        raise InputError(f"the knowledge base believes {len(belief)} and aims at {len(goal)} "
                         f"of the {len(joints)} joints: no problem can be written")
    init += _state_atoms(made, belief)
    problem = Problem(task.name, made.name, objects, tuple(init),
                      And(tuple(_state_atoms(made, goal))))
    step = int(select(store, "scene")[0][4])
    return problem, problem_comments(model, variant, task, step=step, belief=belief, goal=goal)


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


def problem_text(store: Store, model: Model, variant: Variant, task: SceneTask,
                 goal_node: NamedNode) -> str:
    """The problem file of the belief and the goal in ``model`` and ``variant``."""
    problem, comments = problem_parts(store, model, variant, task, goal_node)
    return format_problem(problem, comments=comments)
