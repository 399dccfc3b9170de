"""What joint limits add to a planar formulation: the :class:`LimitEncoding` interface.

A formulation made with limits holds one encoding (:mod:`artiplan.formulations.limits`
names them); the base class asks it for its types, predicates, action parameters,
preconditions and effects, and for the facts of each problem, so an encoding is one module
and a model needs no code of its own to support limits (docs/explanation/joint-limits.md).
"""

from __future__ import annotations

import abc
from collections.abc import Iterator
from typing import ClassVar

from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.terms import GroundAtom, Rotation
from artiplan.model import ArticulatedObject, Configuration
from artiplan.model.limits import BendLimits
from artiplan.pddl.syntax import DerivedPredicate, Effect, Formula, Predicate, TypedName


def range_widths(limits: BendLimits) -> list[int]:
    """Per joint, how many bends (or angles) its range allows: the grid's size if free."""
    size = limits.grid.size
    return [size if s is None else min(size, 2 * s + 1) for s in limits.steps]


class LimitEncoding(abc.ABC):
    """Joint limits in PDDL without numbers, for formulations in :attr:`frame`."""

    name: ClassVar[str]
    frame: ClassVar[AngleFrame]

    @abc.abstractmethod
    def comments(self) -> tuple[str, ...]:
        """Lines for the domain's header comment."""

    def types(self) -> tuple[TypedName, ...]:
        """Types beyond ``link``, ``joint`` and ``angle``."""
        return ()

    @abc.abstractmethod
    def predicates(self) -> tuple[Predicate, ...]:
        """The encoding's predicates."""

    def parameters(self) -> tuple[TypedName, ...]:
        """Action parameters after ``?a2``."""
        return ()

    @abc.abstractmethod
    def guards(self, direction: int) -> tuple[Formula, ...]:
        """Preconditions of the operator turning by ``direction`` × δ."""

    def effects(self, direction: int) -> tuple[Effect, ...]:
        """Effects beyond the model's own (instead of them if :meth:`derived` has rules)."""
        return ()

    def derived(self) -> tuple[DerivedPredicate, ...]:
        """The ``:derived`` rules of ``angle-joint``, if the encoding derives it rather than
        keeping it a fluent: then the model's own effect and static facts (the ``affected``
        cascade) are left out, and :meth:`effects` and :meth:`state` are the whole dynamics
        (:attr:`Formulation.dynamics`)."""
        return ()

    def objects(self, limits: BendLimits) -> tuple[TypedName, ...]:
        """Problem objects beyond the links, joints and angles."""
        return ()

    @abc.abstractmethod
    def facts(self, obj: ArticulatedObject, limits: BendLimits) -> Iterator[GroundAtom]:
        """The initial facts that state ``limits`` (none of them ever changes)."""

    @abc.abstractmethod
    def fact_count(self, limits: BendLimits) -> int:
        """How many facts, objects and fluents the encoding adds for ``limits`` (at most),
        counted without making them: the size guard's estimate (docs/explanation/limits.md)."""

    def state(self, configuration: Configuration) -> frozenset[GroundAtom]:
        """Fluents beyond ``angle-joint`` that describe ``configuration``."""
        return frozenset()

    def goal(self, configuration: Configuration) -> frozenset[GroundAtom] | None:
        """The goal for ``configuration`` if it is stated otherwise than by ``angle-joint``."""
        return None

    def arguments(self, configuration: Configuration, rotation: Rotation) -> tuple[str, ...]:
        """The values of :meth:`parameters` for ``rotation`` from ``configuration``."""
        return ()

    def pseudo_joints(self) -> frozenset[str]:
        """Joint objects that are not joints of the object (ignored when decoding)."""
        return frozenset()
