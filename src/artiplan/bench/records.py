"""One finished planner run, as every suite records it: :class:`RunRecord`, a row of CSV.

The worker builds a record from a planner's :class:`~artiplan.engines.protocol.PlanResult`;
the journal stores it as a ``results.csv`` row (columns :data:`COLUMNS`, then a suite's own
extra columns) and reads it back on ``--resume``. Times are kept at the CSV's precision, so
that a report is the same whether its runs were just made or read back from the journal.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from artiplan.bench.spec import RunKey, Task
from artiplan.engines.protocol import PlanResult, Status

#: A ``results.csv`` row: column name → text.
Row = dict[str, str]

#: The columns of every results file, in order: the run key, the outcome, a diagnostic.
COLUMNS: tuple[str, ...] = (
    "experiment", "model", "variant", "joints", "step", "seed", "planner",
    "status", "cpu", "wall", "memory", "length", "optimum", "valid", "message",
)

_VALID = {"true": True, "false": False, "": None}


@dataclass(frozen=True, slots=True)
class RunRecord:
    """How one run of :attr:`key` ended: status, CPU and wall seconds, peak MB, plan length.

    ``valid`` is the benchmark's own re-check of the plan (None when there is no plan or it
    was not checked); ``extra`` holds a suite's additional columns, in order.
    """

    key: RunKey
    status: Status
    cpu: float
    wall: float
    memory: float
    length: int | None = None
    optimum: int | None = None
    valid: bool | None = None
    message: str = ""
    extra: tuple[tuple[str, str], ...] = ()

    @classmethod
    def of(cls, task: Task, result: PlanResult, valid: bool | None, memory: float) -> RunRecord:
        """The record of ``task`` finished with ``result`` (times rounded as in the CSV)."""
        message = " ".join(result.message.split())
        if result.status is Status.TIMEOUT and result.cpu_seconds < 0.95 * task.cpu_seconds:
            # Stopped by the wall guard on a loaded machine: say so, the CPU cutoff was not hit.
            message = f"wall guard before the CPU cutoff; {message}"
        return cls(
            key=task.key,
            status=result.status,
            cpu=round(result.cpu_seconds, 3),
            wall=round(result.wall_seconds, 3),
            memory=round(memory, 1),
            length=len(result.plan) if result.plan is not None else None,
            optimum=task.optimum,
            valid=valid,
            message=message[:200],
            extra=task.extra,
        )

    @property
    def solved(self) -> bool:
        """Solved with a plan the validator accepted (or could not judge)."""
        return self.status is Status.SOLVED and self.valid is not False

    @property
    def supported(self) -> bool:
        """False for a run whose planner does not handle the model (e.g. conditional effects)."""
        return self.status is not Status.UNSUPPORTED

    def column(self, name: str) -> str:
        """The value of one of the suite's extra columns ('' if absent)."""
        return dict(self.extra).get(name, "")

    def as_row(self) -> Row:
        """The record as a CSV row: :data:`COLUMNS`, then the extra columns."""
        row = self.key.as_row()
        row.update(
            status=self.status.value,
            cpu=f"{self.cpu:.3f}",
            wall=f"{self.wall:.3f}",
            memory=f"{self.memory:.1f}",
            length="" if self.length is None else str(self.length),
            optimum="" if self.optimum is None else str(self.optimum),
            valid={True: "true", False: "false", None: ""}[self.valid],
            message=self.message,
        )
        row.update(dict(self.extra))
        return row

    @classmethod
    def from_row(cls, row: Mapping[str, str]) -> RunRecord:
        """The record of a CSV row (raises KeyError/ValueError on a malformed row)."""
        return cls(
            key=RunKey.from_row(dict(row)),
            status=Status(row["status"]),
            cpu=float(row["cpu"]),
            wall=float(row["wall"]),
            memory=float(row["memory"]),
            length=int(row["length"]) if row["length"] else None,
            optimum=int(row["optimum"]) if row["optimum"] else None,
            valid=_VALID[row["valid"]],
            message=row["message"],
            extra=tuple((name, value) for name, value in row.items() if name not in COLUMNS),
        )


def failed_record(task: Task, status: Status, message: str, cpu: float = 0.0) -> RunRecord:
    """The record of a run that never returned a result (a crash, a hard kill)."""
    result = PlanResult(status=status, planner=task.key.planner, cpu_seconds=cpu,
                        wall_seconds=cpu, message=message)
    return RunRecord.of(task, result, None, 0.0)
