"""The formulations by model name: ``artiplan generate``'s model choices derive from here.

A new formulation is one module defining a :class:`Formulation` subclass plus one line in
:data:`FORMULATIONS` (README, "How to extend").
"""

from __future__ import annotations

from collections.abc import Callable

from artiplan.errors import InputError
from artiplan.formulations.basic import BasicFormulation
from artiplan.formulations.basic3d import Basic3DFormulation
from artiplan.formulations.conditional import ConditionalFormulation
from artiplan.formulations.conditional3d import Conditional3DFormulation
from artiplan.formulations.formulation import Formulation
from artiplan.formulations.kinds import Model, SpatialModel, TaskSpec, Variant
from artiplan.formulations.spatial import SpatialFormulation

#: Model → the formulation of that model in a given variant.
FORMULATIONS: dict[Model, Callable[[Variant], Formulation]] = {
    Model.BASIC: BasicFormulation,
    Model.CONDITIONAL: ConditionalFormulation,
}

#: 3D model → its formulation (a sibling base: the state is cube-group orientations).
SPATIAL_FORMULATIONS: dict[SpatialModel, Callable[[], SpatialFormulation]] = {
    SpatialModel.BASIC3D: Basic3DFormulation,
    SpatialModel.CONDITIONAL3D: Conditional3DFormulation,
}


def formulation(model: Model, variant: Variant = Variant.EXACT) -> Formulation:
    """The formulation of ``model`` in ``variant``."""
    try:
        make = FORMULATIONS[model]
    except KeyError:
        raise InputError(f"no formulation registered for model {model.value!r}") from None
    return make(variant)


def formulation_of(spec: TaskSpec) -> Formulation:
    """The formulation a task (or an :class:`~artiplan.formulations.kinds.Encoding`) uses."""
    return formulation(spec.model, spec.variant)


def spatial_formulation(model: SpatialModel) -> SpatialFormulation:
    """The formulation of the 3D model ``model``."""
    try:
        make = SPATIAL_FORMULATIONS[model]
    except KeyError:
        raise InputError(f"no formulation registered for 3D model {model.value!r}") from None
    return make()
