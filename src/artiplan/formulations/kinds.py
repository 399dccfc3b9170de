"""Which formulation a task uses: the model (basic/conditional) and the variant (paper/exact).

The protocols below describe what the PDDL writers need from an instance, so that this
package does not import :mod:`artiplan.instances` (which builds on it).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits


class Model(enum.Enum):
    """The PDDL models: the paper's two planar formulations (relative joint angles or
    absolute link orientations) and their 3D counterparts (relative joint rotations or
    absolute link orientations in the cube group, at δ = 90°; docs/explanation/spatial.md).
    :meth:`planar` and :meth:`spatial_models` split them."""

    BASIC = "basic"
    CONDITIONAL = "conditional"
    BASIC3D = "basic3d"
    CONDITIONAL3D = "conditional3d"

    @property
    def spatial(self) -> bool:
        """Whether this is a 3D model (a chain in space) rather than a planar one."""
        return self in _SPATIAL

    @classmethod
    def planar(cls) -> tuple[Model, ...]:
        """The planar models, basic first."""
        return tuple(m for m in cls if not m.spatial)

    @classmethod
    def spatial_models(cls) -> tuple[Model, ...]:
        """The 3D models, basic3d first."""
        return tuple(m for m in cls if m.spatial)

    @classmethod
    def parse(cls, text: str, *, spatial: bool = False) -> Model:
        """The planar model named ``text`` (a 3D one if ``spatial``); anything else is an
        :class:`InputError`."""
        among = cls.spatial_models() if spatial else cls.planar()
        for model in among:
            if model.value == text.strip().lower():
                return model
        known = ", ".join(m.value for m in among)
        raise InputError(f"unknown {'3D model' if spatial else 'model'} {text!r} (known: {known})")


_SPATIAL = frozenset({Model.BASIC3D, Model.CONDITIONAL3D})


class Variant(enum.Enum):
    """``paper``: the figures literally; ``exact``: every operator moves what really moves."""

    PAPER = "paper"
    EXACT = "exact"

    @classmethod
    def parse(cls, text: str) -> Variant:
        """The variant named ``text``; anything else is an :class:`InputError`."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(v.value for v in cls)
            raise InputError(f"unknown variant {text!r} (known: {known})") from None


class TaskSpec(Protocol):
    """Enough to read and write states: formulation, object, grid and joint limits."""

    @property
    def model(self) -> Model: ...

    @property
    def variant(self) -> Variant: ...

    @property
    def obj(self) -> ArticulatedObject: ...

    @property
    def grid(self) -> Grid: ...

    @property
    def limits(self) -> BendLimits | None: ...


class ProblemSpec(TaskSpec, Protocol):
    """A whole task: a :class:`TaskSpec` plus a name, initial and goal configuration."""

    @property
    def name(self) -> str: ...

    @property
    def initial(self) -> Configuration: ...

    @property
    def goal(self) -> Configuration: ...

    @property
    def seed(self) -> int | None: ...


@dataclass(frozen=True, slots=True)
class Encoding:
    """A :class:`TaskSpec` without configurations, for decoding states of any task."""

    model: Model
    variant: Variant
    obj: ArticulatedObject
    grid: Grid
    limits: BendLimits | None = None


def domain_name(model: Model, variant: Variant) -> str:
    """The PDDL domain name shared by a domain file and its problems."""
    return f"articulated-{model.value}-{variant.value}"
