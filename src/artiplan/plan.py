"""Sequential plans: the value passed from planners to the validator and the robot."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field


@dataclass(frozen=True, slots=True)
class PlanStep:
    """One ground action of a plan, names lower-cased; ``line`` is its plan-file line."""

    action: str
    args: tuple[str, ...] = ()
    line: int = field(default=0, compare=False)

    def __str__(self) -> str:
        return "(" + " ".join([self.action, *self.args]) + ")"


@dataclass(frozen=True, slots=True)
class Plan:
    """A totally ordered sequence of ground actions."""

    steps: tuple[PlanStep, ...] = ()

    def __len__(self) -> int:
        return len(self.steps)

    def __iter__(self) -> Iterator[PlanStep]:
        return iter(self.steps)

    def to_ipc(self, comment: str | None = None) -> str:
        """The plan in IPC format, one ``(action args)`` per line, with a cost comment."""
        lines = [str(step) for step in self.steps]
        lines.append(comment if comment is not None else f"; cost = {len(self.steps)} (unit cost)")
        return "\n".join(lines) + "\n"
