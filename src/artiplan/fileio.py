"""Reading input, and writing output so that a failure never leaves partial files behind.

Every file artiplan writes for the user goes through :func:`write_output`,
:func:`output_path` or :func:`staged_directory` (docs/reference/output-files.md): regular files are
replaced atomically with the user's umask, a symlink's target is written instead of the
link, devices, FIFOs and ``-`` (standard output) are written directly, never replaced.
"""

from __future__ import annotations

import enum
import errno
import os
import secrets
import shutil
import stat
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from artiplan.errors import InputError, TooLargeError

#: The largest input file read (PDDL, plans, instances): four times the largest problem
#: the size guard lets the generator write; a device such as /dev/zero would otherwise
#: fill the memory.
MAX_INPUT_BYTES = 256 * 1024 * 1024


def _too_large(path: str | os.PathLike[str], held: str) -> TooLargeError:
    return TooLargeError(f"refused: holds {held}; an input file may hold at most "
                         f"{MAX_INPUT_BYTES:,} bytes", file=os.fspath(path))


def _bounded_bytes(path: str | os.PathLike[str]) -> bytes:
    """The bytes of ``path``, at most :data:`MAX_INPUT_BYTES` (a pipe is read up to that)."""
    with open(path, "rb") as handle:
        known = os.fstat(handle.fileno())
        if stat.S_ISREG(known.st_mode) and known.st_size > MAX_INPUT_BYTES:
            raise _too_large(path, f"{known.st_size:,} bytes")
        data = handle.read(MAX_INPUT_BYTES + 1)
    if len(data) > MAX_INPUT_BYTES:
        raise _too_large(path, "more")
    return data


def read_text(
    path: str | os.PathLike[str], what: str, undecodable: type[InputError] = InputError
) -> str:
    """The UTF-8 text of ``path`` (a BOM tolerated); every failure is an InputError naming it.

    ``what`` names the expected kind of file in messages; ``undecodable`` is the error raised
    for bytes that are not UTF-8.
    """
    try:
        return _bounded_bytes(path).decode("utf-8-sig")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, not a {what}", file=str(path)) from None
    except UnicodeDecodeError as exc:
        raise undecodable(f"not UTF-8 text ({exc.reason})", file=str(path)) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=str(path)) from None


#: The output path that means standard output.
STDOUT = "-"


class _Kind(enum.Enum):
    """What an output path is, which decides how it is written (docs/reference/output-files.md)."""

    NEW = "new"  # nothing there yet: created atomically
    REGULAR = "regular"  # a regular file: replaced atomically
    SPECIAL = "special"  # a device, FIFO or socket: written directly, never replaced
    STDOUT = "stdout"


def _destination(path: str | os.PathLike[str]) -> tuple[_Kind, Path]:
    """How ``path`` is to be written, and the path that is written: a symlink's target."""
    text = os.fspath(path)
    if text == STDOUT:
        return _Kind.STDOUT, Path(STDOUT)
    # A symlink (or a chain of them, or a dangling one) is written where it points, so the
    # link itself survives; an atomic replace of the link would turn it into a file.
    target = Path(os.path.realpath(text))
    try:
        mode = target.stat().st_mode
    except FileNotFoundError:
        return _Kind.NEW, target
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror}", file=text) from None
    if stat.S_ISDIR(mode):
        raise InputError("is a directory, not a file", file=text)
    return (_Kind.REGULAR if stat.S_ISREG(mode) else _Kind.SPECIAL), target


def _temporary(directory: Path, name: str, shown: str) -> Path:
    """A new empty file in ``directory``, made with mode 0666 so that the umask applies.

    (``mkstemp`` makes 0600 files, which would leave outputs unreadable to the group.)
    The name ends with ``name``'s suffix, so writers that pick a format by suffix still do.
    """
    suffix = Path(name).suffix
    for _ in range(100):
        candidate = directory / f".{name}.{secrets.token_hex(4)}.tmp{suffix}"
        try:
            handle = os.open(candidate, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_CLOEXEC,
                             0o666)
        except FileExistsError:
            continue
        except OSError as exc:
            raise InputError(f"cannot write here: {exc.strerror}", file=shown) from None
        os.close(handle)
        return candidate
    raise InputError("cannot write here: no free temporary name", file=shown)


def _copy_into(source: Path, kind: _Kind, target: Path, shown: str) -> None:
    """Write ``source``'s bytes to a device, FIFO or standard output, directly."""
    try:
        if kind is _Kind.STDOUT:
            sys.stdout.flush()
            sys.stdout.buffer.write(source.read_bytes())
            sys.stdout.buffer.flush()
        else:
            with source.open("rb") as inp, target.open("wb") as out:
                shutil.copyfileobj(inp, out)
    except BrokenPipeError:
        raise
    except OSError as exc:
        raise InputError(f"cannot write: {exc.strerror}", file=shown) from None


def place(source: Path, path: str | os.PathLike[str]) -> None:
    """Move the finished file ``source`` to the output ``path`` by the output-file rules:
    replace a regular file (or create one) atomically, write a symlink's target, write a
    device, FIFO or ``-`` directly; a directory is an error. ``source`` is gone afterwards.
    """
    shown = os.fspath(path)
    kind, target = _destination(path)
    try:
        if kind in (_Kind.NEW, _Kind.REGULAR):
            try:
                os.replace(source, target)
            except OSError as exc:
                if exc.errno != errno.EXDEV:
                    raise InputError(f"cannot write: {exc.strerror}", file=shown) from None
                # Another file system (a staged file moving to a symlink's target): a
                # temporary beside the target first, so the replace stays atomic.
                beside = _temporary(target.parent, target.name, shown)
                try:
                    shutil.copyfile(source, beside)
                    os.replace(beside, target)
                except OSError as exc:
                    beside.unlink(missing_ok=True)
                    raise InputError(f"cannot write: {exc.strerror}", file=shown) from None
        else:
            _copy_into(source, kind, target, shown)
    finally:
        source.unlink(missing_ok=True)


@contextmanager
def output_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path to write (by path: figures, GIFs, videos); when the block
    succeeds its content lands at ``path`` by :func:`place`'s rules; on any exception
    ``path`` is untouched and the temporary is removed.
    """
    shown = os.fspath(path)
    kind, target = _destination(path)
    local = kind in (_Kind.NEW, _Kind.REGULAR)
    directory = target.parent if local else Path(tempfile.gettempdir())
    name = target.name if local else "output" + Path(shown).suffix
    tmp = _temporary(directory, name, shown)
    try:
        yield tmp
        place(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_output(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Write ``data`` (text as UTF-8) to the output ``path`` by :func:`place`'s rules."""
    payload = data.encode("utf-8") if isinstance(data, str) else data
    with output_path(path) as tmp:
        try:
            tmp.write_bytes(payload)
        except OSError as exc:
            raise InputError(f"cannot write: {exc.strerror}", file=os.fspath(path)) from None


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to the output ``path`` (:func:`write_output`; the name predates the
    symlink, device and ``-`` rules)."""
    write_output(path, text)


@contextmanager
def staged_directory(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary directory whose files move into ``path`` only if the block succeeds.

    Files already in ``path`` that the block does not write are kept; on any exception
    nothing in ``path`` changes (and ``path`` is not created).
    """
    if os.fspath(path) == STDOUT:
        raise InputError("expected an output directory, not standard output", file=STDOUT)
    target = Path(path)
    parent = target.parent if str(target.parent) else Path(".")
    if target.exists() and not target.is_dir():
        raise InputError("output path exists and is not a directory", file=str(target))
    if not parent.exists():
        raise InputError("parent directory does not exist", file=str(target))
    try:
        stage = Path(tempfile.mkdtemp(prefix=f".{target.name}.stage.", dir=parent))
    except OSError as exc:
        raise InputError(
            f"cannot write output directory: {exc.strerror}", file=str(target)
        ) from None
    created = False
    try:
        yield stage
        if not target.exists():
            target.mkdir()
            created = True
        for item in sorted(stage.rglob("*")):
            destination = target / item.relative_to(stage)
            if item.is_dir():
                destination.mkdir(exist_ok=True)
            else:
                place(item, destination)
    except OSError as exc:
        if created:
            shutil.rmtree(target, ignore_errors=True)
        raise InputError(
            f"cannot write output directory: {exc.strerror}", file=str(target)
        ) from None
    except BaseException:
        if created:
            shutil.rmtree(target, ignore_errors=True)
        raise
    finally:
        shutil.rmtree(stage, ignore_errors=True)
