"""Writing output so that a failure never leaves partial files behind."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

from artiplan.errors import InputError


def read_text(
    path: str | os.PathLike[str], what: str, undecodable: type[InputError] = InputError
) -> str:
    """The UTF-8 text of ``path`` (a BOM tolerated); every failure is an InputError naming it.

    ``what`` names the expected kind of file in messages; ``undecodable`` is the error raised
    for bytes that are not UTF-8.
    """
    try:
        return Path(path).read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError("no such file", file=str(path)) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, not a {what}", file=str(path)) from None
    except UnicodeDecodeError as exc:
        raise undecodable(f"not UTF-8 text ({exc.reason})", file=str(path)) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=str(path)) from None


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` through a temporary sibling and a rename."""
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", dir=directory)
    except OSError as exc:
        raise InputError(f"cannot write here: {exc.strerror}", file=str(target)) from None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextmanager
def staged_directory(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary directory whose files move into ``path`` only if the block succeeds.

    Files already in ``path`` that the block does not write are kept; on any exception
    nothing in ``path`` changes (and ``path`` is not created).
    """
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
                os.replace(item, destination)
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
