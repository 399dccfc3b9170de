"""The size guard: estimate a generated task before making it, refuse what would exhaust
the machine (docs/explanation/limits.md).

``generate conditional --joints 100000`` would write 10¹⁰ ``affected`` facts (they grow as
j*²); the estimate comes from the formulation (:meth:`Formulation.problem_size`) without
building anything, and a task beyond :data:`MAX_PROBLEM_SIZE` is refused with the estimate
unless the caller forces it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from artiplan.errors import TooLargeError
from artiplan.formulations import Model, Variant, formulation, spatial_formulation

if TYPE_CHECKING:
    from artiplan.instances import AnyInstance
    from artiplan.model.limits import BendLimits

#: The largest problem made without ``--force``, in atoms and objects: about 60 MB of PDDL
#: and 1 GB of memory while writing it (the conditional model at ~1400 joints; measured:
#: 1000 joints are 1 million facts, 30 MB, 0.45 GB, 12 s).
MAX_PROBLEM_SIZE = 2_000_000
#: Measured per atom: bytes of PDDL text, and bytes of peak memory while generating.
BYTES_PER_ATOM = 30
MEMORY_PER_ATOM = 450


def _amount(count: float, unit: str) -> str:
    for prefix in ("", "k", "M", "G", "T", "P"):
        if count < 1000:
            return f"{count:.0f} {prefix}{unit}"
        count /= 1000
    return f"{count:.0f} E{unit}"


def task_size(model: Model, variant: Variant, joints: int, step: int,
              bends: BendLimits | None = None) -> int:
    """The estimated atoms and objects of a generated problem (see the module docstring),
    with the facts that state the joint limits ``bends`` (docs/explanation/joint-limits.md)."""
    made = formulation(model, variant, limited=bends is not None,
                       encoding=bends.encoding if bends is not None else None)
    return made.problem_size(joints, max(1, 360 // max(1, step)), bends)


#: What the refusal suggests; benchmarks have no ``--force`` for it.
FORCE_HINT = "--force to go ahead"
BENCH_HINT = "benchmarks stay below it"


def _check(size: int, what: str, *, force: bool, hint: str) -> None:
    if size <= MAX_PROBLEM_SIZE or force:
        return
    raise TooLargeError(
        f"refused: {what} would hold about {size:,} atoms "
        f"({_amount(size * BYTES_PER_ATOM, 'B')} of PDDL, "
        f"{_amount(size * MEMORY_PER_ATOM, 'B')} of memory to write); the limit is "
        f"{MAX_PROBLEM_SIZE:,} ({hint})"
    )


def check_task_size(model: Model, variant: Variant, joints: int, step: int, *,
                    force: bool = False, hint: str = FORCE_HINT,
                    bends: BendLimits | None = None) -> None:
    """Raise TooLargeError, with the estimate, for a task beyond the limit (unless forced)."""
    _check(task_size(model, variant, joints, step, bends),
           f"the {model.value} problem for {joints} joints at {step}°", force=force, hint=hint)


def check_spatial_size(model: Model, joints: int, *, force: bool = False,
                       hint: str = FORCE_HINT) -> None:
    """The same for a 3D task (:mod:`artiplan.formulations.spatial`)."""
    _check(spatial_formulation(model).problem_size(joints),
           f"the {model.value} problem for {joints} joints", force=force, hint=hint)


def check_instance_size(instance: AnyInstance, *, force: bool = False) -> None:
    """The size guard for an instance read from a file (planar or 3D)."""
    from artiplan.instances import SpatialInstance

    if isinstance(instance, SpatialInstance):
        check_spatial_size(instance.model, instance.obj.joints, force=force)
    else:
        check_task_size(instance.model, instance.variant, instance.obj.joints,
                        instance.grid.step, force=force, bends=instance.limits)
