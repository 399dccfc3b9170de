"""Instance files on disk: instance.json alone, or a task directory with its PDDL.

A task is a planar :class:`Instance` or a 3D :class:`SpatialInstance`; :func:`load_task`
reads either (by the file's ``format``), :func:`load_instance` only a planar one.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from artiplan.errors import InputError
from artiplan.fileio import atomic_write_text, read_text, staged_directory
from artiplan.formulations import formulation_of, spatial_formulation
from artiplan.instances import spatial
from artiplan.instances.instance import Instance, instance_from_json
from artiplan.instances.jsonio import read_json
from artiplan.instances.spatial import SpatialInstance, spatial_from_json

#: Any task the generator writes: on the table, or in space.
AnyInstance = Instance | SpatialInstance

DOMAIN_FILE = "domain.pddl"
PROBLEM_FILE = "problem.pddl"
INSTANCE_FILE = "instance.json"


def _read(path: str | os.PathLike[str]) -> str:
    return read_text(path, "instance file")


def load_instance(path: str | os.PathLike[str]) -> Instance:
    """Read a planar instance file; unreadable or malformed files raise InputError naming it."""
    return instance_from_json(_read(path), str(path))


def load_task(path: str | os.PathLike[str]) -> AnyInstance:
    """Read a planar or a 3D instance file, whichever its ``format`` says."""
    text = _read(path)
    document = read_json(text, str(path))
    if isinstance(document, dict) and document.get("format") == spatial.FORMAT:
        return spatial_from_json(text, str(path))
    return instance_from_json(text, str(path))


def save_instance(instance: AnyInstance, path: str | os.PathLike[str]) -> None:
    """Write ``instance`` as JSON, atomically."""
    atomic_write_text(path, instance.to_json())


def task_texts(instance: AnyInstance) -> tuple[str, str]:
    """The domain and problem text of a task."""
    if isinstance(instance, SpatialInstance):
        made = spatial_formulation(instance.model)
        return made.domain_text(), made.problem_text(instance)
    planar = formulation_of(instance)
    return planar.domain_text(), planar.problem_text(instance)


def _write_task(instance: AnyInstance, directory: Path) -> None:
    domain, problem = task_texts(instance)
    (directory / DOMAIN_FILE).write_text(domain, encoding="utf-8")
    (directory / PROBLEM_FILE).write_text(problem, encoding="utf-8")
    (directory / INSTANCE_FILE).write_text(instance.to_json(), encoding="utf-8")


def write_instance_files(instance: AnyInstance, directory: str | os.PathLike[str]) -> Path:
    """Write domain.pddl, problem.pddl and instance.json into ``directory``, all or nothing."""
    with staged_directory(directory) as stage:
        _write_task(instance, stage)
    return Path(directory)


def write_suite(instances: Iterable[AnyInstance], directory: str | os.PathLike[str]) -> list[Path]:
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
