"""RunRecord: one record per run, read back from its CSV row exactly as it was written."""

from __future__ import annotations

from artiplan.bench.records import COLUMNS, RunRecord, failed_record
from artiplan.bench.spec import RunKey, Task
from artiplan.engines.protocol import PlanResult, Status
from artiplan.plan import Plan

KEY = RunKey("E2", "conditional", "exact", 5, 90, 1, "builtin")


def test_a_record_survives_its_csv_row_with_extra_columns() -> None:
    task = Task(KEY, "", "", 20.0, optimum=3, extra=(("problem", "p00001"),))
    result = PlanResult(Status.SOLVED, "builtin", plan=Plan(()), cpu_seconds=0.12345,
                        wall_seconds=0.5, message="two\n lines")
    record = RunRecord.of(task, result, valid=True, memory=17.04)
    row = record.as_row()
    assert tuple(row)[: len(COLUMNS)] == COLUMNS
    assert (row["cpu"], row["length"], row["valid"], row["message"]) == ("0.123", "0", "true",
                                                                         "two lines")
    assert RunRecord.from_row(row) == record
    assert record.column("problem") == "p00001" and record.solved


def test_an_early_timeout_is_said_to_be_the_wall_guard() -> None:
    task = Task(KEY, "", "", 20.0)
    result = PlanResult(Status.TIMEOUT, "builtin", cpu_seconds=3.0, message="time limit")
    record = RunRecord.of(task, result, valid=None, memory=0.0)
    assert record.message.startswith("wall guard before the CPU cutoff")
    assert not record.solved and record.length is None


def test_a_rejected_plan_is_unsolved_and_a_crash_has_no_figures() -> None:
    task = Task(KEY, "", "", 20.0)
    solved = PlanResult(Status.SOLVED, "builtin", plan=Plan(()))
    assert not RunRecord.of(task, solved, valid=False, memory=1.0).solved
    crash = failed_record(task, Status.ERROR, "worker died")
    assert (crash.status, crash.cpu, crash.memory, crash.valid) == (Status.ERROR, 0.0, 0.0, None)
    assert crash.supported and RunRecord.from_row(crash.as_row()) == crash
