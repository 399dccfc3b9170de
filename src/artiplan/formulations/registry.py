"""The formulations by model name: ``artiplan generate``'s model choices derive from here.

A new formulation is one module defining a :class:`Formulation` subclass plus one line in
:data:`FORMULATIONS` (docs/how-to/extend.md).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from artiplan.errors import InputError
from artiplan.formulations.basic import BasicFormulation
from artiplan.formulations.basic3d import Basic3DFormulation
from artiplan.formulations.conditional import ConditionalFormulation
from artiplan.formulations.conditional3d import Conditional3DFormulation
from artiplan.formulations.formulation import Formulation
from artiplan.formulations.kinds import Model, TaskSpec, Variant
from artiplan.formulations.limits import limit_encoding
from artiplan.formulations.spatial import SpatialFormulation

#: Model → the formulation of that model in a given variant.
FORMULATIONS: dict[Model, Callable[[Variant], Formulation]] = {
    Model.BASIC: BasicFormulation,
    Model.CONDITIONAL: ConditionalFormulation,
}

#: 3D model → its formulation (a sibling base: the state is cube-group orientations).
SPATIAL_FORMULATIONS: dict[Model, Callable[[], SpatialFormulation]] = {
    Model.BASIC3D: Basic3DFormulation,
    Model.CONDITIONAL3D: Conditional3DFormulation,
}


def formulation(
    model: Model,
    variant: Variant = Variant.EXACT,
    *,
    limited: bool = False,
    encoding: str | None = None,
) -> Formulation:
    """The formulation of ``model`` in ``variant``; ``limited``: with joint limits, written
    in ``encoding`` (None: the default of the model's angle frame; see
    :mod:`artiplan.formulations.limits`)."""
    try:
        make = FORMULATIONS[model]
    except KeyError:
        raise InputError(f"no formulation registered for model {model.value!r}") from None
    made = make(variant)
    if not limited:
        return made
    return dataclasses.replace(made, limits=limit_encoding(made.frame, encoding))


def formulation_of(spec: TaskSpec) -> Formulation:
    """The formulation a task (or an :class:`~artiplan.formulations.kinds.Encoding`) uses."""
    limits = spec.limits
    if limits is None:
        return formulation(spec.model, spec.variant)
    return formulation(spec.model, spec.variant, limited=True, encoding=limits.encoding)


def spatial_formulation(model: Model) -> SpatialFormulation:
    """The formulation of the 3D model ``model``."""
    try:
        make = SPATIAL_FORMULATIONS[model]
    except KeyError:
        raise InputError(f"no formulation registered for 3D model {model.value!r}") from None
    return make()
