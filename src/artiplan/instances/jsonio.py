"""The instance file format: versioned JSON, configurations in absolute degrees.

Layout (version 1)::

    {"format": "artiplan-instance", "version": 1, "name": …, "model": "conditional",
     "variant": "exact", "seed": 1, "step": 90,
     "object": {"name": …, "lengths": [0.2, …], "base": [0.0, 0.0]},
     "initial": {"orientations": [deg, …], "joint_angles": [deg, …]},
     "goal": {…}}

``orientations`` (absolute, l1…ln) is authoritative; ``joint_angles`` (relative) is there
for people, and must agree with it when present.

Version 2 adds the optional joint limits (docs/explanation/joint-limits.md)::

    "limits": {"preset": "wooden", "degrees": [null, 90, 90, …], "encoding": "bends"}

one range per joint j1…jn in degrees either side of straight, a multiple of ``step`` (null:
free; j1 is always free), and optionally how the PDDL states them (absent: the model's
default encoding). A task without limits is written as version 1, so files of the
paper's tasks stay as they were; both versions are read.

This module holds the format's constants and the readers every instance file shares;
:mod:`artiplan.instances.instance` (planar) and :mod:`artiplan.instances.spatial` (3D)
write and read their own kind with them, so nothing here imports an instance class.
"""

from __future__ import annotations

import json
import re
from typing import Any

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits, LimitPreset

FORMAT = "artiplan-instance"
VERSION = 1
#: The version of a file with joint limits.
LIMITS_VERSION = 2
_SCALAR = r'(?:[-0-9.eE+]+|null|"[a-z-]*")'  # a number, null, or a name such as "px-py"
_SCALAR_LIST = re.compile(rf"\[\s*((?:{_SCALAR}(?:,\s*{_SCALAR})*)?)\s*\]")


def compact_json(document: dict[str, Any]) -> str:
    """Two-space indented JSON with a final newline, each list of scalars on one line."""
    text = json.dumps(document, indent=2)
    # Lists of numbers (or names) on one line each, so that a configuration reads as a vector.
    return _SCALAR_LIST.sub(_one_line, text) + "\n"


def _one_line(match: re.Match[str]) -> str:
    return "[" + ", ".join(item.strip() for item in match.group(1).split(",")) + "]"


class FieldReader:
    """Field access that turns every schema problem into an InputError naming the file."""

    def __init__(self, source: str) -> None:
        """Read fields of a document from ``source`` (named in every error)."""
        self.source = source

    def fail(self, message: str) -> InputError:
        """An InputError naming the file."""
        return InputError(message, file=self.source)

    def get(self, table: Any, key: str, kind: type | tuple[type, ...], where: str) -> Any:
        """``table[key]``, checked to be a ``kind``; ``where`` names the table in errors."""
        if not isinstance(table, dict):
            raise self.fail(f"{where or 'document'} must be a JSON object")
        if key not in table:
            raise self.fail(f"missing field {where + '.' if where else ''}{key}")
        value = table[key]
        # bool is an int in Python; JSON true/false is never a number here.
        if isinstance(value, bool) and bool not in (kind if isinstance(kind, tuple) else (kind,)):
            raise self.fail(f"field {where + '.' if where else ''}{key} has the wrong type")
        if not isinstance(value, kind):
            raise self.fail(f"field {where + '.' if where else ''}{key} has the wrong type")
        return value

    def version(self, document: Any, form: str, versions: tuple[int, ...], kind: str) -> int:
        """The document's version, once its ``format`` is ``form`` and the version one of
        ``versions``; ``kind`` names the file in errors (``instance``, ``3D instance``)."""
        if self.get(document, "format", str, "") != form:
            article = "an" if kind[0] in "aeiou" else "a"
            raise self.fail(f"not {article} {kind.replace('instance', 'artiplan instance')} "
                            f"(format must be {form!r})")
        version: int = self.get(document, "version", int, "")
        if version not in versions:
            raise self.fail(f"unsupported {kind} version {version} (this artiplan reads "
                            f"{' and '.join(map(str, versions))})")
        return version

    def articulated_object(self, document: Any) -> ArticulatedObject:
        """The object of ``document["object"]``: link lengths, base, name."""
        table = self.get(document, "object", dict, "")
        lengths = self.get(table, "lengths", list, "object")
        base = self.get(table, "base", list, "object")
        if len(base) != 2 or not all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in base
        ):
            raise self.fail("object.base must be two numbers")
        if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in lengths):
            raise self.fail("object.lengths must be numbers")
        return ArticulatedObject(
            tuple(float(v) for v in lengths),
            (float(base[0]), float(base[1])),
            self.get(table, "name", str, "object"),
        )

    def seed(self, document: Any) -> int | None:
        """``document["seed"]``: an integer, or null (absent) for a hand-made instance."""
        seed = document.get("seed")
        if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int)):
            raise self.fail("field seed must be an integer or null")
        return seed

    def configuration(self, document: Any, key: str, grid: Grid) -> Configuration:
        """The planar configuration ``document[key]``."""
        table = self.get(document, key, dict, "")
        orientations = self.get(table, "orientations", list, key)
        if not all(isinstance(d, int) and not isinstance(d, bool) for d in orientations):
            raise self.fail(f"{key}.orientations must be whole degrees")
        try:
            config = Configuration.from_degrees(orientations, grid)
        except InputError as exc:
            raise self.fail(f"{key}.orientations: {exc.message}") from None
        if "joint_angles" in table:
            angles = table["joint_angles"]
            if not isinstance(angles, list) or [
                a % 360 if isinstance(a, int) and not isinstance(a, bool) else None for a in angles
            ] != list(config.relative_degrees()):
                raise self.fail(f"{key}.joint_angles disagree with {key}.orientations")
        return config

    def limits(self, document: Any, joints: int, grid: Grid) -> BendLimits:
        table = self.get(document, "limits", dict, "")
        preset = self.get(table, "preset", str, "limits")
        degrees = self.get(table, "degrees", list, "limits")
        if len(degrees) != joints:
            raise self.fail(f"limits.degrees has {len(degrees)} entries for {joints} joints")
        steps: list[int | None] = []
        for i, value in enumerate(degrees, start=1):
            if value is None:
                steps.append(None)
            elif isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise self.fail(f"limits.degrees of j{i} must be null or whole degrees ≥ 0")
            elif value % grid.step:
                raise self.fail(f"limits.degrees of j{i}: {value} is not on the "
                                f"{grid.step}-degree grid")
            else:
                steps.append(value // grid.step)
        encoding = self.get(table, "encoding", str, "limits") if "encoding" in table else None
        limits = BendLimits(tuple(steps), grid, preset, encoding)
        known = {p.value: p for p in LimitPreset}
        if preset in known and known[preset].limits(joints, grid, encoding) != limits:
            raise self.fail(f"limits.degrees disagree with limits.preset {preset!r}")
        return limits


def read_json(text: str, source: str = "<string>") -> Any:
    """The JSON document of ``text``; malformed text is an InputError naming ``source``."""
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(
            f"malformed JSON: {exc.msg} (column {exc.colno})", file=source, line=exc.lineno
        ) from None
    except RecursionError:
        # json's decoder recurses per nested array or object; no instance nests beyond 3.
        raise InputError("malformed JSON: nested too deeply", file=source) from None
    except ValueError as exc:  # an integer of over 4300 digits, which Python will not read
        raise InputError(f"malformed JSON: {exc}".split(";")[0], file=source) from None
