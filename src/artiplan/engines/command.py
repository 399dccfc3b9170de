"""Any planner the user has, from a command template (Probe, Madagascar, Yahsp3, …).

``--planner-cmd 'probe -d {domain} -i {problem} -o {plan}' --plan-glob '{plan}*'``: the
template is split like a shell would (``shlex``) but run without one; placeholders
``{domain} {problem} {plan} {dir}`` are filled in each word. The last plan file matching the
glob, in natural order (``plan.2`` before ``plan.10``), is the result.
"""

from __future__ import annotations

import shlex
import shutil
from pathlib import Path

from artiplan.engines.external import (
    Finished,
    failure,
    log_reason,
    plan_result,
    planner_options,
    run_in_scratch,
)
from artiplan.engines.process import limit_status
from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import InputError

PLACEHOLDERS = ("{domain}", "{problem}", "{plan}", "{dir}")
DEFAULT_PLAN_GLOB = "{plan}*"


def fill(word: str, values: dict[str, str]) -> str:
    """``word`` with every placeholder replaced (other braces are left alone)."""
    for key, value in values.items():
        word = word.replace("{" + key + "}", value)
    return word


class CommandPlanner:
    """A planner given as a command template and a plan-file glob."""

    def __init__(
        self,
        template: str | None,
        *,
        plan_glob: str = DEFAULT_PLAN_GLOB,
        name: str = "command",
        log_dir: Path | None = None,
    ) -> None:
        self.words: tuple[str, ...] = ()
        if template is not None:
            try:
                self.words = tuple(shlex.split(template))
            except ValueError as exc:
                raise InputError(f"cannot split --planner-cmd: {exc}") from None
            if not self.words:
                raise InputError("--planner-cmd is empty")
        self.plan_glob = plan_glob
        self._name = name
        self.log_dir = log_dir

    @property
    def name(self) -> str:
        """``command`` (or the name given)."""
        return self._name

    def availability(self) -> Availability:
        """Usable iff a template was given and its program exists."""
        if not self.words:
            return Availability(False, "needs a command template (--planner-cmd)")
        program = self.words[0]
        found = Path(program).is_file() if "/" in program else shutil.which(program) is not None
        if not found:
            return Availability(False, f"program {program!r} not found")
        return Availability(True, f"runs {program}")

    def _values(self, domain: Path, problem: Path, scratch: Path) -> dict[str, str]:
        return {
            "domain": str(domain),
            "problem": str(problem),
            "plan": str(scratch / "plan"),
            "dir": str(scratch),
        }

    def command(self, domain: Path, problem: Path, scratch: Path) -> list[str]:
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

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Run the command; the last matching plan file, validated, is the result."""
        availability = self.availability()
        if not availability.usable:
            status = Status.ERROR if not self.words else Status.UNSUPPORTED
            return PlanResult(status, self.name, message=availability.reason)
        domain, problem = domain.resolve(), problem.resolve()
        run = run_in_scratch(
            self.name,
            lambda scratch: self.command(domain, problem, scratch),
            lambda scratch: self.plan_files(domain, problem, scratch),
            limits,
            self.log_dir,
        )
        if isinstance(run, PlanResult):
            return run
        return self._result(run, domain, problem, limits)

    def _result(self, run: Finished, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        outcome = run.outcome
        code = outcome.returncode
        if run.plan_texts and code == 0:
            return plan_result(
                self.name,
                outcome,
                (domain, problem),
                (run.plan_texts[-1], run.plan_files[-1].name),
                plans_found=len(run.plan_texts),
            )
        stopped = limit_status(outcome, limits)
        if stopped is not None:
            return failure(self.name, stopped, outcome, f"{stopped.value} (limits {limits})")
        reason = log_reason(outcome, "no output")
        if code < 0:
            return failure(self.name, Status.ERROR, outcome, f"killed by signal {-code}: {reason}")
        if code != 0:
            return failure(self.name, Status.ERROR, outcome, f"exit {code}: {reason}")
        return failure(
            self.name, Status.ERROR, outcome, f"no plan file matched {self.plan_glob!r}: {reason}"
        )


def create(**options: object) -> CommandPlanner:
    """``command``: options ``cmd`` (the template), ``plan_glob``, ``log_dir``."""
    chosen = planner_options(options, "command", ("cmd", "plan_glob", "log_dir"))
    template = chosen.get("cmd")
    return CommandPlanner(
        str(template) if template is not None else None,
        plan_glob=str(chosen.get("plan_glob", DEFAULT_PLAN_GLOB)),
        log_dir=Path(str(chosen["log_dir"])) if "log_dir" in chosen else None,
    )
