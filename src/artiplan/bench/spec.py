"""What one benchmark run is: a key (experiment, instance cell, seed, planner) and its task.

A :class:`RunKey` names a run in ``results.csv`` and is what ``--resume`` matches on; a
:class:`Task` is everything a worker needs to perform it, including the PDDL text, so that
a Dask worker on another machine needs no shared file system.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass


class Referee(enum.Enum):
    """Who re-checks a returned plan in the worker: artiplan's validator, or the real VAL
    (whose final value then becomes the run's ``cost`` column)."""

    ARTIPLAN = "artiplan"
    VAL = "val"


@dataclass(frozen=True, slots=True, order=True)
class RunKey:
    """The identity of one run: the resume key of ``results.csv``."""

    experiment: str
    model: str
    variant: str
    joints: int
    step: int
    seed: int
    planner: str

    def as_row(self) -> dict[str, str]:
        """The key's CSV fields."""
        return {
            "experiment": self.experiment,
            "model": self.model,
            "variant": self.variant,
            "joints": str(self.joints),
            "step": str(self.step),
            "seed": str(self.seed),
            "planner": self.planner,
        }

    @classmethod
    def from_row(cls, row: dict[str, str]) -> RunKey:
        """The key of a CSV row (raises KeyError/ValueError on a malformed row)."""
        return cls(
            experiment=row["experiment"],
            model=row["model"],
            variant=row["variant"],
            joints=int(row["joints"]),
            step=int(row["step"]),
            seed=int(row["seed"]),
            planner=row["planner"],
        )

    @property
    def cell(self) -> tuple[str, str, str, int, int, int]:
        """The instance this run solves (everything but the planner)."""
        return (self.experiment, self.model, self.variant, self.joints, self.step, self.seed)


@dataclass(frozen=True, slots=True)
class Task:
    """One planner run, self-contained: PDDL text, limits, and the known optimum (if any).

    ``options`` are the planner's registry options (e.g. ``search`` of ``builtin``);
    ``extra`` are a suite's additional results columns, copied into the run's record;
    ``referee`` says who re-checks the plan.
    """

    key: RunKey
    domain_text: str
    problem_text: str
    cpu_seconds: float
    memory_mb: int | None = None
    optimum: int | None = None
    extra: tuple[tuple[str, str], ...] = ()
    options: tuple[tuple[str, str], ...] = ()
    referee: Referee = Referee.ARTIPLAN
