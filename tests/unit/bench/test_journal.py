"""The results journal: durable appends, torn-tail recovery, resume keys."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.bench.journal import COLUMNS, Journal, done_keys, read_rows
from artiplan.bench.spec import RunKey
from artiplan.errors import InputError


def _row(seed: int, planner: str = "exact") -> dict[str, str]:
    row = RunKey("E1", "basic", "exact", 3, 90, seed, planner).as_row()
    row.update(status="solved", cpu="0.1", wall="0.1", memory="10", length="4", optimum="4",
               valid="true", message="a, quoted \"message\"")
    return row


def test_rows_written_are_read_back_with_their_keys(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with Journal(path) as journal:
        assert journal.open(resume=False) == []
        journal.append(_row(1))
        journal.append(_row(2))
    rows = read_rows(path)
    assert [r["seed"] for r in rows] == ["1", "2"]
    assert rows[0]["message"] == "a, quoted \"message\""
    assert done_keys(rows) == {RunKey("E1", "basic", "exact", 3, 90, s, "exact") for s in (1, 2)}


def test_a_torn_last_line_is_dropped_and_cut_off_on_resume(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    with Journal(path) as journal:
        journal.open(resume=False)
        journal.append(_row(1))
    with open(path, "a", encoding="utf-8") as handle:
        handle.write("E1,basic,exact,3,90,2,exa")  # a kill -9 in mid-write
    assert len(read_rows(path)) == 1
    with Journal(path) as journal:
        kept = journal.open(resume=True)
        assert len(kept) == 1
        journal.append(_row(3))
    rows = read_rows(path)
    assert [r["seed"] for r in rows] == ["1", "3"]
    assert path.read_text(encoding="utf-8").count("\n") == 3


def test_without_resume_the_journal_starts_afresh(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    for _ in range(2):
        with Journal(path) as journal:
            journal.open(resume=False)
            journal.append(_row(1))
    assert len(read_rows(path)) == 1
    assert path.read_text(encoding="utf-8").splitlines()[0] == ",".join(COLUMNS)


def test_a_foreign_csv_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    path.write_text("a,b,c\n1,2,3\n", encoding="utf-8")
    with pytest.raises(InputError, match="not a results file"):
        read_rows(path)


def test_resume_can_drop_errored_rows_for_a_retry(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    failed = _row(2)
    failed["status"] = "error"
    with Journal(path) as journal:
        journal.open(resume=False)
        journal.append(_row(1))
        journal.append(failed)
    with Journal(path) as journal:
        kept = journal.open(resume=True, drop=lambda row: row["status"] == "error")
        assert [r["seed"] for r in kept] == ["1"]
        journal.append(_row(2))
    rows = read_rows(path)
    assert [(r["seed"], r["status"]) for r in rows] == [("1", "solved"), ("2", "solved")]
