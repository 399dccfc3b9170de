"""The landmark graph: landmarks with their achievers, and orderings between them."""

from __future__ import annotations

import enum
from collections.abc import Iterator
from dataclasses import dataclass

from artiplan.grounding.task import Task


class OrderingKind(enum.IntEnum):
    """How strongly one landmark is ordered before another (stronger is larger).

    ``NATURAL``: A is true some time before B in every plan; ``GREEDY_NECESSARY``: A is
    true right before B first becomes true; ``REASONABLE``: achieving B before A would
    only mean undoing B to reach A (Hoffmann, Porteous and Sebastia), not true of every
    plan, so only the inadmissible count uses it.
    """

    REASONABLE = 1
    NATURAL = 2
    GREEDY_NECESSARY = 3


@dataclass(frozen=True, slots=True)
class Landmark:
    """One landmark: a fact, or a disjunction of facts of one predicate (``disjunctive``).

    ``achievers`` are the operators that can make one of its facts true (unconditionally or
    through a conditional effect); ``first_achievers`` those that can do it first, in the
    relaxed task where the landmark was never true; ``derived``: an axiom can derive one of
    its facts. ``cost`` is the cheapest first achiever's cost (0 when an axiom can derive
    it first). ``goal``: one of its facts is a goal.
    """

    facts: tuple[int, ...]
    mask: int
    goal: bool
    achievers: tuple[int, ...]
    first_achievers: tuple[int, ...]
    cost: int
    derived: bool = False

    @property
    def achievable(self) -> bool:
        """Whether any operator or axiom can make it true."""
        return bool(self.achievers) or self.derived

    @property
    def disjunctive(self) -> bool:
        """Whether it is a disjunction of several facts."""
        return len(self.facts) > 1

    def holds(self, state: int) -> bool:
        """Whether one of its facts is true in ``state``."""
        return bool(state & self.mask)


@dataclass(frozen=True, slots=True, order=True)
class Ordering:
    """``before`` is ordered before ``after`` (indices into :attr:`LandmarkGraph.landmarks`)."""

    before: int
    after: int
    kind: OrderingKind


@dataclass(frozen=True, slots=True)
class LandmarkGraph:
    """Landmarks and orderings of one task; at most one ordering per pair, the strongest."""

    landmarks: tuple[Landmark, ...]
    orderings: tuple[Ordering, ...]

    def __len__(self) -> int:
        return len(self.landmarks)

    def __iter__(self) -> Iterator[Landmark]:
        return iter(self.landmarks)

    @property
    def disjunctive_count(self) -> int:
        """How many landmarks are disjunctions."""
        return sum(1 for lm in self.landmarks if lm.disjunctive)

    def find(self, *facts: int) -> int | None:
        """The index of the landmark with exactly these facts, or None."""
        wanted = sorted(facts)
        for index, lm in enumerate(self.landmarks):
            if sorted(lm.facts) == wanted:
                return index
        return None

    def describe(self, task: Task, index: int) -> str:
        """``(at a b)`` or ``(at a b) | (at a c)``: a landmark by its facts' names."""
        return " | ".join(task.fact_name(f) for f in self.landmarks[index].facts)
