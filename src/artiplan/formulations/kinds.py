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
    """The paper's two formulations: relative joint angles or absolute link orientations."""

    BASIC = "basic"
    CONDITIONAL = "conditional"

    @classmethod
    def parse(cls, text: str) -> Model:
        """The model named ``text``; anything else is an :class:`InputError`."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(m.value for m in cls)
            raise InputError(f"unknown model {text!r} (known: {known})") from None


class SpatialModel(enum.Enum):
    """The 3D models (README, "Multi-dimensional joints (3D)"): relative joint rotations or
    absolute link orientations in the cube group, at δ = 90°."""

    BASIC3D = "basic3d"
    CONDITIONAL3D = "conditional3d"

    @classmethod
    def parse(cls, text: str) -> SpatialModel:
        """The 3D model named ``text``; anything else is an :class:`InputError`."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(m.value for m in cls)
            raise InputError(f"unknown 3D model {text!r} (known: {known})") from None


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
