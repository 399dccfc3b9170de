"""Instance files on disk: instance.json alone, or a task directory with its PDDL."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from artiplan.errors import InputError
from artiplan.fileio import atomic_write_text, staged_directory
from artiplan.formulations import domain_pddl, problem_pddl
from artiplan.instances.instance import Instance
from artiplan.instances.jsonio import instance_from_json

DOMAIN_FILE = "domain.pddl"
PROBLEM_FILE = "problem.pddl"
INSTANCE_FILE = "instance.json"


def load_instance(path: str | os.PathLike[str]) -> Instance:
    """Read an instance file; unreadable or malformed files raise InputError naming it."""
    source = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise InputError("not UTF-8 text", file=source) from None
    except OSError as exc:
        raise InputError(f"cannot read: {exc.strerror}", file=source) from None
    return instance_from_json(text, source)


def save_instance(instance: Instance, path: str | os.PathLike[str]) -> None:
    """Write ``instance`` as JSON, atomically."""
    atomic_write_text(path, instance.to_json())


def _write_task(instance: Instance, directory: Path) -> None:
    (directory / DOMAIN_FILE).write_text(
        domain_pddl(instance.model, instance.variant), encoding="utf-8"
    )
    (directory / PROBLEM_FILE).write_text(problem_pddl(instance), encoding="utf-8")
    (directory / INSTANCE_FILE).write_text(instance.to_json(), encoding="utf-8")


def write_instance_files(instance: Instance, directory: str | os.PathLike[str]) -> Path:
    """Write domain.pddl, problem.pddl and instance.json into ``directory``, all or nothing."""
    with staged_directory(directory) as stage:
        _write_task(instance, stage)
    return Path(directory)


def write_suite(instances: Iterable[Instance], directory: str | os.PathLike[str]) -> list[Path]:
    """One subdirectory per instance (named after it) under ``directory``, all or nothing."""
    written: list[str] = []
    with staged_directory(directory) as stage:
        for instance in instances:
            if instance.name in written:
                raise InputError(f"two instances are named {instance.name}")
            (stage / instance.name).mkdir()
            _write_task(instance, stage / instance.name)
            written.append(instance.name)
    return [Path(directory) / name for name in written]
