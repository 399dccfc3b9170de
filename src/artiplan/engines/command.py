"""Any planner the user has, from a command template (Probe, Madagascar, Yahsp3, …).

``--planner-cmd 'probe -d {domain} -i {problem} -o {plan}' --plan-glob '{plan}*'``: the
template is split like a shell would (``shlex``) but run without one; placeholders
``{domain} {problem} {plan} {dir}`` are filled in each word. A relative program path
(``./myplanner.sh``) is taken from the caller's working directory; the command runs in a
scratch directory. The last plan file matching the glob, in natural order (``plan.2``
before ``plan.10``), is the result.
"""

from __future__ import annotations

import re
import shlex
import shutil
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from artiplan.engines.external import ExternalPlanner, Finished
from artiplan.engines.protocol import Availability, Limits
from artiplan.errors import InputError

PLACEHOLDERS = ("{domain}", "{problem}", "{plan}", "{dir}")
DEFAULT_PLAN_GLOB = "{plan}*"


def fill(word: str, values: dict[str, str]) -> str:
    """``word`` with every placeholder replaced (other braces are left alone)."""
    for key, value in values.items():
        word = word.replace("{" + key + "}", value)
    return word


class CommandPlanner(ExternalPlanner):
    """A planner given as a command template and a plan-file glob."""

    def __init__(
        self,
        template: str | None,
        *,
        plan_glob: str = DEFAULT_PLAN_GLOB,
        name: str = "command",
        log_dir: Path | str | None = None,
    ) -> None:
        super().__init__(name, log_dir)
        self.words: tuple[str, ...] = ()
        if template is not None:
            try:
                self.words = tuple(shlex.split(template))
            except ValueError as exc:
                raise InputError(f"cannot split --planner-cmd: {exc}") from None
            if not self.words:
                raise InputError("--planner-cmd is empty")
            program = self.words[0]
            if "/" in program and not Path(program).is_absolute():
                # The planner runs in a scratch directory: ./myplanner.sh means the one in
                # the caller's working directory, now.
                self.words = (str(Path(program).absolute()), *self.words[1:])
        self.plan_glob = plan_glob

    def availability(self) -> Availability:
        """Usable iff a template was given and its program exists."""
        if not self.words:
            return Availability(False, "needs a command template (--planner-cmd)")
        program = self.words[0]
        found = Path(program).is_file() if "/" in program else shutil.which(program) is not None
        if not found:
            return Availability(False, f"program {program!r} not found")
        return Availability(True, f"runs {program}")

    def configuration_error(self) -> str | None:
        """Without a template there is nothing to run."""
        return None if self.words else "needs a command template (--planner-cmd)"

    def _values(self, domain: Path, problem: Path, scratch: Path) -> dict[str, str]:
        return {
            "domain": str(domain),
            "problem": str(problem),
            "plan": str(scratch / "plan"),
            "dir": str(scratch),
        }

    def command(
        self, domain: Path, problem: Path, scratch: Path, limits: Limits | None = None
    ) -> list[str]:
        """The filled-in command line."""
        values = self._values(domain, problem, scratch)
        return [fill(word, values) for word in self.words]

    def plan_files(self, domain: Path, problem: Path, scratch: Path) -> list[Path]:
        """Files matching the plan glob (relative globs are taken in the scratch dir)."""
        pattern = fill(self.plan_glob, self._values(domain, problem, scratch))
        path = Path(pattern)
        if path.is_absolute():
            return list(Path(path.anchor).glob(str(path.relative_to(path.anchor))))
        return list(scratch.glob(pattern))

    def no_plan_message(self, run: Finished, reason: str) -> str:
        """Exit 0, and nothing matched the glob."""
        return f"no plan file matched {self.plan_glob!r}: {reason}"


def create(
    *, cmd: str | None = None, plan_glob: str = DEFAULT_PLAN_GLOB, name: str = "command",
    log_dir: Path | str | None = None,
) -> CommandPlanner:
    """``command``: options ``cmd`` (the template), ``plan_glob``, ``name`` (what results
    call it: a named command planner's own name), ``log_dir``."""
    return CommandPlanner(cmd, plan_glob=plan_glob, name=name, log_dir=log_dir)


#: ``NAME=VALUE`` of ``--planner-cmd probe='probe …'``: a planner name, then ``=``.
_ASSIGNMENT = re.compile(r"([a-z][a-z0-9_.-]*)=(.*)\Z", re.DOTALL)


@dataclass(frozen=True, slots=True)
class NamedCommand:
    """A command planner under its own name (``--planner-cmd probe='probe -d {domain} …'``),
    usable wherever a registry name is (docs/how-to/reproduce-paper.md)."""

    name: str
    template: str
    plan_glob: str = DEFAULT_PLAN_GLOB

    def options(self) -> tuple[tuple[str, str], ...]:
        """The registry options that make it: ``registry.create(name, **dict(options))``."""
        return (("cmd", self.template), ("plan_glob", self.plan_glob))


@dataclass(frozen=True, slots=True)
class CommandOptions:
    """What ``--planner-cmd`` and ``--plan-glob`` say: named planners, and the template and
    glob without a name (those of the planner ``command``)."""

    named: dict[str, NamedCommand]
    template: str | None = None
    plan_glob: str | None = None


def split_assignment(text: str) -> tuple[str | None, str]:
    """``probe=probe -d …`` → (``probe``, ``probe -d …``); text without ``NAME=`` → (None, it)."""
    match = _ASSIGNMENT.match(text)
    return (match.group(1), match.group(2)) if match else (None, text)


def command_options(commands: Sequence[str], globs: Sequence[str],
                    registered: Iterable[str]) -> CommandOptions:
    """Read the repeated ``--planner-cmd`` and ``--plan-glob`` values; a named planner may not
    take a registered name or be given twice, and a named glob needs its named command."""
    taken = set(registered)
    templates: dict[str, str] = {}
    plan_globs: dict[str, str] = {}
    unnamed: dict[str, str] = {}
    for flag, values, into in (("--planner-cmd", commands, templates),
                               ("--plan-glob", globs, plan_globs)):
        for text in values:
            name, value = split_assignment(text)
            if name is None:
                if flag in unnamed:
                    raise InputError(f"{flag} without a NAME= is given twice")
                unnamed[flag] = value
            elif name in into:
                raise InputError(f"{flag}: {name} is given twice")
            else:
                into[name] = value
    for name in templates:
        if name in taken:
            raise InputError(f"--planner-cmd: {name} is a registered planner; choose another "
                             "name")
    for name in plan_globs:
        if name not in templates:
            raise InputError(f"--plan-glob: {name} has no --planner-cmd {name}='…'")
    named = {name: NamedCommand(name, template, plan_globs.get(name, DEFAULT_PLAN_GLOB))
             for name, template in templates.items()}
    return CommandOptions(named, unnamed.get("--planner-cmd"), unnamed.get("--plan-glob"))
