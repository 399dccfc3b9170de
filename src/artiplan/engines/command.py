"""Any planner the user has, from a command template (Probe, Madagascar, Yahsp3, …).

``--planner-cmd 'probe -d {domain} -i {problem} -o {plan}' --plan-glob '{plan}*'``: the
template is split like a shell would (``shlex``) but run without one; placeholders
``{domain} {problem} {plan} {dir}`` are filled in each word. A relative program path
(``./myplanner.sh``) is taken from the caller's working directory; the command runs in a
scratch directory. The last plan file matching the glob, in natural order (``plan.2``
before ``plan.10``), is the result.
"""

from __future__ import annotations

import shlex
import shutil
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
    *, cmd: str | None = None, plan_glob: str = DEFAULT_PLAN_GLOB, log_dir: Path | str | None = None
) -> CommandPlanner:
    """``command``: options ``cmd`` (the template), ``plan_glob``, ``log_dir``."""
    return CommandPlanner(cmd, plan_glob=plan_glob, log_dir=log_dir)
