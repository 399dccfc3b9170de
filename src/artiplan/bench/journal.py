"""``results.csv`` as a crash-safe journal: one row per finished run, fsynced at once.

A ``kill -9`` can at worst leave a torn last line; :func:`read_rows` drops it, and
:meth:`Journal.open` cuts it off so that appended rows start on a fresh line.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from types import TracebackType

from artiplan.bench.records import COLUMNS, Row
from artiplan.bench.spec import RunKey
from artiplan.errors import InputError
from artiplan.fileio import atomic_write_text

__all__ = ["COLUMNS", "Journal", "done_keys", "read_rows"]


def read_rows(path: Path, columns: Sequence[str] = COLUMNS) -> list[Row]:
    """Every complete row of a journal; a torn trailing line is ignored."""
    if not path.exists():
        return []
    text = path.read_text(encoding="utf-8")
    if not text:
        return []
    lines = text.splitlines(keepends=True)
    header = next(csv.reader([lines[0]]))
    if tuple(header) != tuple(columns):
        raise InputError(
            f"not a results file of this benchmark (header {header[:3]}…)", file=str(path), line=1
        )
    if not lines[-1].endswith("\n"):
        lines = lines[:-1]  # torn by a kill in mid-write
    rows: list[Row] = []
    for record in csv.reader(io.StringIO("".join(lines[1:]))):
        if len(record) == len(columns):
            rows.append(dict(zip(columns, record, strict=True)))
    return rows


def done_keys(rows: Iterable[Row]) -> set[RunKey]:
    """The keys of runs already in a journal."""
    return {RunKey.from_row(row) for row in rows}


class Journal:
    """Append-only CSV writer that makes each row durable before returning."""

    def __init__(self, path: Path, columns: Sequence[str] = COLUMNS) -> None:
        self.path = path
        self.columns = tuple(columns)
        self._handle: io.TextIOWrapper | None = None

    def open(
        self, *, resume: bool, drop: Callable[[Row], bool] | None = None
    ) -> list[Row]:
        """Open for appending; returns the rows kept (none unless ``resume``).

        With ``drop``, resumed rows it selects are removed (the file is rewritten atomically)
        so that their runs can be done again without duplicate keys.
        """
        kept = read_rows(self.path, self.columns) if resume else []
        if resume and drop is not None and any(drop(row) for row in kept):
            kept = [row for row in kept if not drop(row)]
            buffer = io.StringIO()
            writer = csv.writer(buffer, lineterminator="\n")
            writer.writerow(self.columns)
            writer.writerows([row.get(c, "") for c in self.columns] for row in kept)
            atomic_write_text(self.path, buffer.getvalue())
        if resume and self.path.exists():
            self._truncate_torn_tail()
            self._handle = open(self.path, "a", encoding="utf-8", newline="")  # noqa: SIM115
        else:
            self._handle = open(self.path, "w", encoding="utf-8", newline="")  # noqa: SIM115
        if self._handle.tell() == 0:
            self._write_line(self.columns)
        return kept

    def _truncate_torn_tail(self) -> None:
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            with open(self.path, "r+b") as handle:
                handle.truncate(data.rfind(b"\n") + 1)

    def append(self, row: Row) -> None:
        """Write one row and fsync it."""
        self._write_line([row.get(column, "") for column in self.columns])

    def _write_line(self, fields: Sequence[str]) -> None:
        if self._handle is None:
            raise RuntimeError("journal is not open")
        buffer = io.StringIO()
        csv.writer(buffer, lineterminator="\n").writerow(fields)
        self._handle.write(buffer.getvalue())
        self._handle.flush()
        os.fsync(self._handle.fileno())

    def close(self) -> None:
        """Close the file (rows are already durable)."""
        if self._handle is not None:
            self._handle.close()
            self._handle = None

    def __enter__(self) -> Journal:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
