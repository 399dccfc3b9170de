"""Problem PDDL and the ground atoms of a task, from an instance.

Atoms are tuples ``("predicate", "arg1", …)`` with lower-case names, the same shape the
validator's simulator uses for states.
"""

from __future__ import annotations

from collections.abc import Iterator

from artiplan.formulations.kinds import Model, ProblemSpec, TaskSpec, Variant, domain_name
from artiplan.model import Configuration

GroundAtom = tuple[str, ...]


def angle_atoms(model: Model, configuration: Configuration) -> frozenset[GroundAtom]:
    """The ``angle-joint`` atoms of ``configuration``: relative (basic) or absolute angles."""
    grid = configuration.grid
    values = configuration.relative if model is Model.BASIC else configuration.orientations
    return frozenset(
        ("angle-joint", grid.angle_name(v), f"j{i}") for i, v in enumerate(values, start=1)
    )


def _angle_order(spec: TaskSpec) -> Iterator[GroundAtom]:
    size = spec.grid.size
    for k in range(size):
        # Circular: the last angle precedes d0.
        yield ("angle-before", spec.grid.angle_name(k), spec.grid.angle_name((k + 1) % size))


def _connections(spec: TaskSpec) -> Iterator[GroundAtom]:
    for i in range(1, spec.obj.joints + 1):
        yield ("connected", f"j{i}", f"l{i - 1}")
        yield ("connected", f"j{i}", f"l{i}")


def affected_atoms(spec: TaskSpec) -> list[GroundAtom]:
    """The ``affected`` facts (conditional model only), in a fixed order.

    Turning l_i about j_i affects every joint downstream of j_i; turning l_{i-1} about j_i
    every joint upstream of it. The exact variant adds the self fact (j_i, l_i, j_i)
    because its operators have no direct effect on ``?joint``.
    """
    if spec.model is not Model.CONDITIONAL:
        return []
    n = spec.obj.joints
    atoms: list[GroundAtom] = []
    for i in range(1, n + 1):
        if spec.variant is Variant.EXACT:
            atoms.append(("affected", f"j{i}", f"l{i}", f"j{i}"))
        atoms.extend(("affected", f"j{k}", f"l{i}", f"j{i}") for k in range(i + 1, n + 1))
        if i >= 2:
            atoms.extend(("affected", f"j{k}", f"l{i - 1}", f"j{i}") for k in range(1, i))
    return atoms


def static_atoms(spec: TaskSpec) -> list[GroundAtom]:
    """Facts no operator changes: angle order, topology, and ``affected``."""
    return [*_angle_order(spec), *_connections(spec), *affected_atoms(spec)]


def _ordered_angles(model: Model, configuration: Configuration) -> list[GroundAtom]:
    return sorted(angle_atoms(model, configuration), key=lambda atom: int(atom[2][1:]))


def initial_atoms(instance: ProblemSpec) -> frozenset[GroundAtom]:
    """Every atom true in the initial state."""
    return frozenset(static_atoms(instance)) | angle_atoms(instance.model, instance.initial)


def goal_atoms(instance: ProblemSpec) -> frozenset[GroundAtom]:
    """The goal: one ``angle-joint`` atom for every joint."""
    return angle_atoms(instance.model, instance.goal)


def _fmt(atom: GroundAtom) -> str:
    return "(" + " ".join(atom) + ")"


def problem_pddl(instance: ProblemSpec) -> str:
    """The problem file text for ``instance`` (deterministic, byte-identical per input)."""
    spec = instance
    links = spec.obj.link_names()
    if spec.model is Model.CONDITIONAL and spec.variant is Variant.EXACT:
        links = links[1:]  # l0 is a domain constant there
    angles = [spec.grid.angle_name(k) for k in range(spec.grid.size)]
    seed = "none" if spec.seed is None else str(spec.seed)
    lines = [
        f"; artiplan problem: {spec.name} model={spec.model.value} "
        f"variant={spec.variant.value} step={spec.grid.step} seed={seed}",
        f"; initial orientations (deg, l1..ln): {' '.join(map(str, spec.initial.degrees()))}",
        f"; goal orientations (deg, l1..ln): {' '.join(map(str, spec.goal.degrees()))}",
        f"(define (problem {spec.name})",
        f"  (:domain {domain_name(spec.model, spec.variant)})",
        "  (:objects",
        f"    {' '.join(links)} - link",
        f"    {' '.join(spec.obj.joint_names())} - joint",
        f"    {' '.join(angles)} - angle)",
        "  (:init",
    ]
    lines += [f"    {_fmt(a)}" for a in static_atoms(spec)]
    lines += [f"    {_fmt(a)}" for a in _ordered_angles(spec.model, spec.initial)]
    lines[-1] += ")"
    lines.append("  (:goal (and")
    lines += [f"    {_fmt(a)}" for a in _ordered_angles(spec.model, spec.goal)]
    lines[-1] += ")))"
    return "\n".join(lines) + "\n"
