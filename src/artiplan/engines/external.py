"""One base for every adapter to an external planner, in unified-planning's ``PDDLPlanner`` shape.

A subclass of :class:`ExternalPlanner` says only what is its own: whether it is installed
(:meth:`~ExternalPlanner.availability`), its command line (:meth:`~ExternalPlanner.command`),
where it writes plans (:meth:`~ExternalPlanner.plan_files`) and which one is the answer
(:meth:`~ExternalPlanner.chosen_plan`), and its exit-code table
(:meth:`~ExternalPlanner.exit_status`). The base owns the rest: refusing when unusable, the
scratch directory and the log, the limits, the process and its signals, and parsing and
validating the plan (docs/reference/planners.md, "How a run is done").
"""

from __future__ import annotations

import abc
import dataclasses
import os
import re
import shutil
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import ArtiplanError, InputError, InternalError, UnsupportedError
from artiplan.plan import Plan

if TYPE_CHECKING:
    # The sandbox (and psutil) is imported when a planner runs, not when the registry loads.
    from artiplan.engines.process import RunOutcome
    from artiplan.pddl.names import Renaming

#: Seconds VAL may take to check one plan of a task outside artiplan's fragment.
VAL_TIMEOUT = 120
#: Where planner logs go unless a planner is given ``log_dir=``; logs outlive the run.
DEFAULT_LOG_DIR = Path(tempfile.gettempdir()) / "artiplan-logs"


def new_log_path(log_dir: Path | None, planner: str) -> Path:
    """A fresh, unique log file for one run of ``planner``."""
    directory = log_dir if log_dir is not None else DEFAULT_LOG_DIR
    directory.mkdir(parents=True, exist_ok=True)
    handle, name = tempfile.mkstemp(prefix=f"{planner}-", suffix=".log", dir=directory)
    os.close(handle)
    return Path(name)


def natural_key(path: Path) -> tuple[object, ...]:
    """Sort key under which ``plan.2`` comes before ``plan.10``."""
    return tuple(int(part) if part.isdigit() else part for part in re.split(r"(\d+)", path.name))


def one_line(text: str) -> str:
    """``text`` squeezed onto one line (messages in results and tables are single lines)."""
    return " ".join(text.split())[:300]


@dataclass(frozen=True, slots=True)
class Finished:
    """A finished run: its outcome and the plan files it left, in natural order."""

    outcome: RunOutcome
    plan_files: tuple[Path, ...]
    plan_texts: tuple[str, ...]


@dataclass(frozen=True, slots=True)
class NoPlan:
    """Why a planner gives no plan: the status and a one-line message."""

    status: Status
    message: str


def log_reason(outcome: RunOutcome, default: str) -> str:
    """The last line the planner wrote (its usual error message), or ``default``."""
    from artiplan.engines.process import last_line

    lines = outcome.log_text().splitlines()[1:]  # the first line is our command line
    return last_line("\n".join(lines), default)


def check_plan(domain: Path, problem: Path, text: str, source: str) -> Plan:
    """Parse a plan in the planner's own format and validate it; raise with a one-line reason.

    Raises :class:`ArtiplanError` (PlanFileError for garbage, InternalError for an invalid
    plan). A task outside artiplan's PDDL fragment (e.g. numeric fluents) is checked by VAL.
    """
    from artiplan.validate import validate_files
    from artiplan.validate.planfile import parse_plan

    plan = parse_plan(text, source=source)
    try:
        report = validate_files(domain, problem, plan)
    except UnsupportedError as exc:
        _val_check(domain, problem, plan, exc)
        return plan
    if not report.valid:
        first = report.to_text().strip().splitlines()
        raise InternalError(f"invalid plan: {first[0] if first else 'rejected by the validator'}")
    return plan


def _val_check(domain: Path, problem: Path, plan: Plan, why: UnsupportedError) -> None:
    """Validate with VAL (:func:`artiplan.validate.val.run_val`); raise unless it is valid."""
    import subprocess

    from artiplan.validate.val import Verdict, run_val

    with tempfile.TemporaryDirectory(prefix="artiplan-val-") as scratch:
        plan_file = Path(scratch) / "plan"
        plan_file.write_text(plan.to_ipc(), encoding="utf-8")
        try:
            verdict = run_val(domain, problem, plan_file, timeout=VAL_TIMEOUT)
        except InputError:
            raise InternalError(
                f"cannot validate the plan: {why} (and VAL is not installed)"
            ) from None
        except subprocess.TimeoutExpired:
            raise InternalError(f"cannot validate: VAL took over {VAL_TIMEOUT} s") from None
    if verdict.verdict is not Verdict.VALID:
        raise InternalError(f"invalid plan (VAL): {verdict.reason()}")


class ExternalPlanner(abc.ABC):
    """A planner program run in a scratch directory under limits; see the module docstring."""

    def __init__(self, name: str, log_dir: Path | str | None = None) -> None:
        self._name = name
        self.log_dir = Path(log_dir) if log_dir is not None else None

    @property
    def name(self) -> str:
        """The registry name, e.g. ``fd-lama-first``."""
        return self._name

    @abc.abstractmethod
    def availability(self) -> Availability:
        """Usable or not on this machine (installed?), with the reason."""

    @abc.abstractmethod
    def command(
        self, domain: Path, problem: Path, scratch: Path, limits: Limits | None = None
    ) -> list[str]:
        """The command line; plans are to be written inside ``scratch``.

        ``limits`` are enforced from outside; they are given for a planner that also takes
        them on its command line.
        """

    @abc.abstractmethod
    def plan_files(self, domain: Path, problem: Path, scratch: Path) -> Iterable[Path]:
        """Where the run may have left plan files (missing ones are ignored)."""

    def configuration_error(self) -> str | None:
        """Why the options given cannot make a run (e.g. a missing template), or None."""
        return None

    def refusal(self, domain: Path, problem: Path) -> NoPlan | None:
        """Why this planner will not take this task before running, or None."""
        return None

    def chosen_plan(self, run: Finished, stopped: Status | None) -> int | None:
        """The index of the plan file that is the answer, or None: by default the last one
        of a run that exited 0. ``stopped`` is the limit the run hit, if any."""
        del stopped
        return len(run.plan_texts) - 1 if run.plan_texts and run.outcome.returncode == 0 else None

    def exit_status(self, run: Finished) -> NoPlan | None:
        """What a run without an answer means, from its exit code or log; None if unknown."""
        del run
        return None

    def gave_up(self, run: Finished, text: str) -> str | None:
        """Why a chosen plan that does not validate means the search gave up, or None."""
        del run, text
        return None

    def no_plan_message(self, run: Finished, reason: str) -> str:
        """The message when the run exited 0 without an answer."""
        del run
        return f"no plan file written: {reason}"

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Run the planner and return its plan, validated; failures are a status.

        Options that cannot make a run (:meth:`configuration_error`) raise InputError.
        """
        misconfigured = self.configuration_error()
        if misconfigured is not None:
            # The options cannot make a run (``fd`` without a search string): the user's
            # error, as an unknown option is, not a planner failure.
            raise InputError(misconfigured)
        availability = self.availability()
        if not availability.usable:
            return PlanResult(Status.UNSUPPORTED, self.name, message=availability.reason)
        domain, problem = domain.resolve(), problem.resolve()
        refused = self.refusal(domain, problem)
        if refused is not None:
            return PlanResult(refused.status, self.name, message=refused.message)
        return self.run_ascii((domain, problem), limits)

    def run_ascii(self, task: tuple[Path, Path], limits: Limits) -> PlanResult:
        """Run on ``task``; names outside ASCII (``λ1``) are renamed for the planner and its
        plan is read back with the original names (:mod:`artiplan.pddl.names`)."""
        from artiplan.pddl.names import ascii_renaming

        try:
            texts = [path.read_text(encoding="utf-8-sig") for path in task]
        except (OSError, UnicodeDecodeError):
            return self.run(task, task, limits)  # the planner reports it its own way
        renaming = ascii_renaming(*texts)
        if renaming is None:
            return self.run(task, task, limits)
        with tempfile.TemporaryDirectory(prefix=f"artiplan-{self.name}-ascii-") as scratch:
            files = (Path(scratch) / "domain.pddl", Path(scratch) / "problem.pddl")
            for path, text in zip(files, texts, strict=True):
                path.write_text(renaming.rename(text), encoding="utf-8")
            result = self.run(files, task, limits, renaming)
        renamed = len(renaming.aliases)
        return dataclasses.replace(result, stats={**result.stats, "renamed_names": renamed})

    def run(self, files: tuple[Path, Path], task: tuple[Path, Path], limits: Limits,
            renaming: Renaming | None = None) -> PlanResult:
        """Run on the PDDL ``files``; the plan is validated against ``task`` (the user's),
        after ``renaming`` gave its names back."""
        from artiplan.engines.process import run_limited

        log_path = new_log_path(self.log_dir, self.name)
        scratch = Path(tempfile.mkdtemp(prefix=f"artiplan-{self.name}-"))
        try:
            argv = self.command(files[0], files[1], scratch, limits)
            try:
                outcome = run_limited(argv, cwd=scratch, log_path=log_path, limits=limits)
            except OSError as exc:
                return PlanResult(
                    Status.ERROR, self.name, log_path=log_path,
                    message=one_line(f"cannot start {argv[0]}: {exc.strerror or exc}"),
                )
            found = self.plan_files(files[0], files[1], scratch)
            paths = sorted({p for p in found if p.is_file()}, key=natural_key)
            texts = tuple(p.read_text(encoding="utf-8", errors="replace") for p in paths)
            if renaming is not None:
                texts = tuple(renaming.restore(text) for text in texts)
        finally:
            shutil.rmtree(scratch, ignore_errors=True)
        return self._read(Finished(outcome, tuple(paths), texts), task, limits)

    def _read(self, run: Finished, task: tuple[Path, Path], limits: Limits) -> PlanResult:
        """The result of a finished run: its validated plan, or why there is none."""
        from artiplan.engines.process import limit_status

        outcome = run.outcome
        stopped = limit_status(outcome, limits)
        index = self.chosen_plan(run, stopped)
        if index is not None:
            return self._plan(run, index, task, stopped)
        if stopped is not None:
            return self.failure(stopped, outcome, f"{stopped.value} (limits: {limits.describe()})")
        known = self.exit_status(run)
        if known is not None:
            return self.failure(known.status, outcome, known.message)
        code = outcome.returncode
        reason = log_reason(outcome, "no output")
        if code < 0:
            return self.failure(Status.ERROR, outcome, f"killed by signal {-code}: {reason}")
        if code != 0:
            return self.failure(Status.ERROR, outcome, f"exit {code}: {reason}")
        return self.failure(Status.ERROR, outcome, self.no_plan_message(run, reason))

    def _plan(
        self, run: Finished, index: int, task: tuple[Path, Path], stopped: Status | None
    ) -> PlanResult:
        """SOLVED with plan file ``index`` validated, or why it is not an answer."""
        outcome, text, source = run.outcome, run.plan_texts[index], run.plan_files[index].name
        stats: dict[str, float | int | str] = {"plans_found": len(run.plan_texts)}
        try:
            plan = check_plan(task[0], task[1], text, source)
        except ArtiplanError as exc:
            why = self.gave_up(run, text)
            if why is not None:
                return self.failure(Status.INCOMPLETE, outcome, why, **stats)
            return self.failure(Status.ERROR, outcome, f"{source}: {exc}", **stats)
        note = ""
        if outcome.returncode != 0 or stopped is not None:
            note = "anytime search stopped by a limit; the last plan is kept"
        stats["plan_length"] = len(plan)
        return self._result(Status.SOLVED, outcome, note, stats, plan)

    def failure(
        self, status: Status, outcome: RunOutcome, message: str, **stats: float | int | str
    ) -> PlanResult:
        """A result without a plan, with the run's resource figures and a one-line message."""
        return self._result(status, outcome, message, stats)

    def _result(
        self,
        status: Status,
        outcome: RunOutcome,
        message: str,
        stats: dict[str, float | int | str],
        plan: Plan | None = None,
    ) -> PlanResult:
        return PlanResult(
            status,
            self.name,
            plan=plan,
            cpu_seconds=outcome.cpu_seconds,
            wall_seconds=outcome.wall_seconds,
            peak_memory_mb=outcome.peak_memory_mb,
            log_path=outcome.log_path,
            message=one_line(message),
            stats={"returncode": outcome.returncode, **stats},
        )
