"""The formulations' methods as functions of a task: each picks the task's formulation from
the registry and asks it (see :mod:`artiplan.formulations.formulation`)."""

from __future__ import annotations

from collections.abc import Iterable

from artiplan.formulations.kinds import Encoding, Model, ProblemSpec, TaskSpec, Variant
from artiplan.formulations.registry import formulation, formulation_of
from artiplan.formulations.terms import GroundAtom, Rotation
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import PlanStep

SpecLike = TaskSpec | tuple[Model, Variant, ArticulatedObject, Grid]


def _spec(spec: SpecLike) -> TaskSpec:
    if isinstance(spec, tuple):
        return Encoding(*spec)
    return spec


def domain_pddl(model: Model, variant: Variant) -> str:
    """The domain file text for ``model`` and ``variant`` (deterministic; a task with joint
    limits has its own: ``formulation_of(task).domain_text()``)."""
    return formulation(model, variant).domain_text()


def problem_pddl(instance: ProblemSpec) -> str:
    """The problem file text for ``instance`` (deterministic, byte-identical per input)."""
    return formulation_of(instance).problem_text(instance)


def angle_atoms(model: Model, configuration: Configuration) -> frozenset[GroundAtom]:
    """The ``angle-joint`` atoms of ``configuration``: relative (basic) or absolute angles."""
    return formulation(model).state_atoms(configuration)


def static_atoms(spec: TaskSpec) -> list[GroundAtom]:
    """Facts no operator changes: angle order, topology, and the model's own (``affected``)."""
    return formulation_of(spec).static_atoms(spec)


def affected_atoms(spec: TaskSpec) -> list[GroundAtom]:
    """The facts beyond angle order and topology: the conditional model's ``affected``."""
    return formulation_of(spec).extra_static_atoms(spec)


def initial_atoms(instance: ProblemSpec) -> frozenset[GroundAtom]:
    """Every atom true in the initial state."""
    return formulation_of(instance).initial_atoms(instance)


def goal_atoms(instance: ProblemSpec) -> frozenset[GroundAtom]:
    """The goal: one ``angle-joint`` atom for every joint."""
    return formulation_of(instance).goal_atoms(instance)


def decode_state(spec: SpecLike, atoms: Iterable[GroundAtom]) -> Configuration:
    """The configuration a PDDL state encodes (see :meth:`Formulation.decode_state`).

    ``spec`` is an instance, an :class:`Encoding`, or a ``(model, variant, obj, grid)`` tuple.
    """
    task = _spec(spec)
    return formulation_of(task).decode_state(task.obj, task.grid, atoms)


def physical_rotation(spec: SpecLike, step: PlanStep) -> Rotation:
    """The manipulation the robot performs for plan step ``step``."""
    task = _spec(spec)
    return formulation_of(task).physical_rotation(task.obj, step)


def encode_step(spec: SpecLike, configuration: Configuration, rotation: Rotation) -> PlanStep:
    """The ground action that performs ``rotation`` from ``configuration``."""
    task = _spec(spec)
    return formulation_of(task).encode_step(task.obj, configuration, rotation)


def successor_configuration(
    spec: SpecLike, configuration: Configuration, step: PlanStep
) -> Configuration:
    """The physical configuration after ``step`` (the robot meaning, for either variant)."""
    task = _spec(spec)
    return formulation_of(task).successor(task.obj, configuration, step)
