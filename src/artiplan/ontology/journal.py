"""The knowledge base on disk: an append-only N-Quads file, one committed update after
another, each on disk (``fsync``) before it is acknowledged.

The file is plain N-Quads (any RDF tool reads it; ``#`` lines are comments; a perception's
triples carry its own graph name) in which every update ends with a commit line::

    # artiplan knowledge base, format 2
    <…> <…> <…> .
    <…> <…> <…> <…perception-1> .
    # commit 0 sha256=5f1c…

A commit line names the update's number and the SHA-256 of its triples' bytes. Loading
checks every commit: a missing header, a commit out of order or a checksum that does not
match is a :class:`CorruptKnowledgeBase` naming the line, and the file is left as it is.
Bytes after the last commit line are an update that was being written when the writer was
killed: it was never acknowledged, so loading ignores it and the next append writes over it.
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path

from artiplan.errors import InputError

HEADER = b"# artiplan knowledge base, format 2\n"
#: Format 1 (N-Triples, every perception in the default graph) is refused, by name.
_OLD_HEADER = b"# artiplan knowledge base, format 1\n"
#: The largest knowledge base opened: a perception of 200 links takes about 280 kB with
#: what the rules derive, so 1,000 of them fit with room (the 256 MB of other inputs would
#: not hold them).
MAX_KB_BYTES = 1024 * 1024 * 1024
_COMMIT = re.compile(rb"# commit (\d+) sha256=([0-9a-f]{64})\n\Z")


class CorruptKnowledgeBase(InputError):
    """A knowledge-base file that is not what artiplan wrote (exit code 2); never replaced."""


@dataclass(frozen=True, slots=True)
class Contents:
    """The committed part of a knowledge-base file: its updates' quads (N-Quads bytes,
    the header included, so that parse errors name file lines), how many updates, where
    the committed part ends, and whether an unacknowledged update was cut short after it."""

    triples: bytes
    updates: int
    end: int
    torn: bool


def _corrupt(path: Path, line: int, why: str) -> CorruptKnowledgeBase:
    return CorruptKnowledgeBase(f"corrupted knowledge base: {why}", file=str(path), line=line)


def read(path: str | os.PathLike[str]) -> Contents:
    """Check and read the committed updates of the knowledge base at ``path``."""
    where = Path(path)
    try:
        with open(where, "rb") as handle:
            data = handle.read(MAX_KB_BYTES + 1)
    except FileNotFoundError:
        raise InputError("no such knowledge base", file=str(where)) from None
    except IsADirectoryError:
        raise InputError("a knowledge base is a file, not a directory", file=str(where)) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=str(where)) from None
    if len(data) > MAX_KB_BYTES:
        raise InputError(f"refused: a knowledge base may hold at most {MAX_KB_BYTES:,} "
                         "bytes", file=str(where))
    if data.startswith(_OLD_HEADER):
        raise _corrupt(where, 1, "format 1, made by an earlier artiplan: make it again with "
                                 "artiplan kb init")
    if not data.startswith(HEADER):
        raise _corrupt(where, 1, "not an artiplan knowledge base (no header line)")
    updates, end, line = 0, len(HEADER), 1
    digest = hashlib.sha256()
    offset = len(HEADER)
    while offset < len(data):
        newline = data.find(b"\n", offset)
        line += 1
        if newline < 0:
            break  # a last line cut short: the update it belongs to was never committed
        raw, offset = data[offset:newline + 1], newline + 1
        if raw.startswith(b"# commit"):
            match = _COMMIT.match(raw)
            if match is None:
                raise _corrupt(where, line, "malformed commit line")
            if int(match.group(1)) != updates:
                raise _corrupt(where, line, f"update {int(match.group(1))} where update "
                                            f"{updates} was due")
            if digest.hexdigest().encode() != match.group(2):
                raise _corrupt(where, line, f"update {updates} does not match its checksum "
                                            "(changed outside artiplan)")
            updates, end, digest = updates + 1, offset, hashlib.sha256()
            continue
        digest.update(raw)
    if updates == 0:
        raise _corrupt(where, 2, "no committed update (not made by artiplan kb init)")
    committed = data[:end]
    return Contents(committed, updates, end, torn=end < len(data))


def _commit(triples: bytes, number: int) -> bytes:
    if triples and not triples.endswith(b"\n"):
        triples += b"\n"
    return triples + b"# commit %d sha256=%s\n" % (number, hashlib.sha256(triples).hexdigest()
                                                  .encode())


def create(path: str | os.PathLike[str], triples: bytes, *, force: bool = False) -> None:
    """Write a new knowledge base holding update 0 (``triples``), on disk when this
    returns; an existing file is refused unless ``force`` (it is then replaced whole)."""
    where = Path(path)
    if where.exists() and not force:
        raise InputError("exists: a knowledge base is never overwritten (--force replaces it)",
                         file=str(where))
    parent = where.parent if str(where.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{where.name}.", suffix=".tmp", dir=parent)
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror}", file=str(where)) from None
    try:
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 is for secrets; this is a user file
        with os.fdopen(fd, "wb") as handle:
            handle.write(HEADER + _commit(triples, 0))
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, where)
        _sync_directory(parent)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)


def _sync_directory(directory: Path) -> None:
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class Writer:
    """The one process appending to a knowledge base: holds an exclusive lock on the file
    while open, and appends each update durably (written and ``fsync``-ed, then returns)."""

    def __init__(self, path: str | os.PathLike[str], contents: Contents) -> None:
        self.path = Path(path)
        self._handle = open(self.path, "r+b")  # noqa: SIM115 - held open until close()
        try:
            fcntl.flock(self._handle.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._handle.close()
            raise InputError("the knowledge base is open for writing by another process",
                             file=str(self.path)) from None
        self._end = contents.end
        self._updates = contents.updates
        size = os.fstat(self._handle.fileno()).st_size
        if size < self._end:
            self.close()
            raise _corrupt(self.path, 1, "shorter than when it was read")

    @property
    def updates(self) -> int:
        """How many updates the file holds."""
        return self._updates

    def append(self, triples: bytes) -> None:
        """Append one update; on disk when this returns. An unacknowledged update cut short
        after the last commit (a writer killed mid-write) is overwritten."""
        record = _commit(triples, self._updates)
        handle = self._handle
        handle.seek(self._end)
        handle.truncate(self._end)
        handle.write(record)
        handle.flush()
        os.fsync(handle.fileno())
        self._end += len(record)
        self._updates += 1

    def close(self) -> None:
        """Release the lock and the file."""
        if not self._handle.closed:
            self._handle.close()
