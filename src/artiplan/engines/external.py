"""What every adapter to an external planner shares: scratch dirs, logs, plan checking.

An adapter only builds a command line and maps the planner's exit code and output to a
:class:`Status`; running it (:func:`run_in_scratch`), reading and validating the plan
(:func:`plan_result`) and the one-line failure results live here.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from artiplan import binaries
from artiplan.engines.process import RunOutcome, last_line, run_limited
from artiplan.engines.protocol import Limits, PlanResult, Status
from artiplan.errors import ArtiplanError, InputError, UnsupportedError
from artiplan.plan import Plan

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


#: Long option names (as the CLI spells them) -> the factories' keyword names.
OPTION_ALIASES = {"planner_cmd": "cmd", "fd_search": "search"}


def planner_options(
    options: dict[str, object], planner: str, allowed: Sequence[str]
) -> dict[str, object]:
    """The options a factory takes: ``None`` values dropped, unknown names an InputError.

    The ``solve`` CLI forwards ``--planner-cmd``, ``--plan-glob`` and ``--fd-search``; both
    the short names (``cmd=``, ``plan_glob=``, ``search=``) and the option names
    (``planner_cmd=``, ``fd_search=``) are accepted, unset ones may come as ``None``.
    """
    chosen: dict[str, object] = {}
    for key, value in options.items():
        if value is not None:
            chosen[OPTION_ALIASES.get(key, key)] = value
    unknown = sorted(set(chosen) - set(allowed))
    if unknown:
        known = ", ".join(allowed) or "none"
        raise InputError(
            f"planner {planner} does not take option(s) {', '.join(unknown)} (it takes: {known})"
        )
    return chosen


def one_line(text: str) -> str:
    """``text`` squeezed onto one line (messages in results and tables are single lines)."""
    return " ".join(text.split())[:300]


@dataclass(frozen=True, slots=True)
class Finished:
    """A finished run: its outcome and the plan files it left, newest last."""

    outcome: RunOutcome
    plan_files: tuple[Path, ...]
    plan_texts: tuple[str, ...]


def run_in_scratch(
    planner: str,
    build_argv: Callable[[Path], Sequence[str]],
    plan_files: Callable[[Path], Iterable[Path]],
    limits: Limits,
    log_dir: Path | None,
) -> Finished | PlanResult:
    """Run the command ``build_argv(scratch)`` in a fresh scratch dir, removed afterwards.

    Plan files (``plan_files(scratch)``) are read before the directory goes. A command that
    cannot start at all gives an ERROR result.
    """
    log_path = new_log_path(log_dir, planner)
    scratch = Path(tempfile.mkdtemp(prefix=f"artiplan-{planner}-"))
    try:
        argv = build_argv(scratch)
        try:
            outcome = run_limited(argv, cwd=scratch, log_path=log_path, limits=limits)
        except OSError as exc:
            return PlanResult(
                Status.ERROR,
                planner,
                log_path=log_path,
                message=one_line(f"cannot start {argv[0]}: {exc.strerror or exc}"),
            )
        found = sorted({p for p in plan_files(scratch) if p.is_file()}, key=natural_key)
        texts = tuple(p.read_text(encoding="utf-8", errors="replace") for p in found)
        return Finished(outcome, tuple(found), texts)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def failure(
    planner: str, status: Status, outcome: RunOutcome, message: str, **stats: float | int | str
) -> PlanResult:
    """A result without a plan, with the run's resource figures and a one-line message."""
    return PlanResult(
        status,
        planner,
        cpu_seconds=outcome.cpu_seconds,
        wall_seconds=outcome.wall_seconds,
        peak_memory_mb=outcome.peak_memory_mb,
        log_path=outcome.log_path,
        message=one_line(message),
        stats={"returncode": outcome.returncode, **stats},
    )


def log_reason(outcome: RunOutcome, default: str) -> str:
    """The last line the planner wrote (its usual error message), or ``default``."""
    lines = outcome.log_text().splitlines()[1:]  # the first line is our command line
    return last_line("\n".join(lines), default)


def check_plan(domain: Path, problem: Path, text: str, source: str) -> Plan:
    """Parse a plan in the planner's own format and validate it; raise with a one-line reason.

    Raises :class:`ArtiplanError` (PlanFileError for garbage, InternalError for an invalid
    plan). A task outside artiplan's PDDL fragment (e.g. action costs) is checked by VAL.
    """
    from artiplan.errors import InternalError
    from artiplan.validate import validate_files
    from artiplan.validate.planfile import parse_plan

    plan = parse_plan(text, source=source)
    try:
        report = validate_files(domain, problem, plan)
    except UnsupportedError as exc:
        val_check(domain, problem, plan, exc)
        return plan
    if not report.valid:
        first = report.to_text().strip().splitlines()
        raise InternalError(f"invalid plan: {first[0] if first else 'rejected by the validator'}")
    return plan


def val_check(domain: Path, problem: Path, plan: Plan, why: UnsupportedError) -> None:
    """Validate with VAL's ``Validate``; raise InternalError unless it says "Plan valid"."""
    from artiplan.errors import InternalError

    validate = binaries.val_validate()
    if validate is None:
        raise InternalError(f"cannot validate the plan: {why} (and VAL is not installed)")
    with tempfile.TemporaryDirectory(prefix="artiplan-val-") as scratch:
        plan_file = Path(scratch) / "plan"
        plan_file.write_text(plan.to_ipc(), encoding="utf-8")
        try:
            done = subprocess.run(
                [str(validate), str(domain), str(problem), str(plan_file)],
                capture_output=True,
                text=True,
                timeout=VAL_TIMEOUT,
                check=False,
            )
        except subprocess.TimeoutExpired:
            raise InternalError(f"cannot validate: VAL took over {VAL_TIMEOUT} s") from None
    if done.returncode != 0 or "Plan valid" not in done.stdout:
        reason = next(
            (line.strip() for line in done.stdout.splitlines() if "invalid" in line.lower()),
            f"VAL exit {done.returncode}",
        )
        raise InternalError(f"invalid plan (VAL): {reason}")


def plan_result(
    planner: str,
    outcome: RunOutcome,
    task: tuple[Path, Path],
    plan_file: tuple[str, str],
    message: str = "",
    **stats: float | int | str,
) -> PlanResult:
    """SOLVED with the validated plan, or ERROR with a one-line reason (garbage, invalid).

    ``task`` is (domain, problem); ``plan_file`` is (its text, its name for messages).
    """
    text, source = plan_file
    try:
        plan = check_plan(task[0], task[1], text, source)
    except ArtiplanError as exc:
        return failure(planner, Status.ERROR, outcome, f"{source}: {exc}", **stats)
    return PlanResult(
        Status.SOLVED,
        planner,
        plan=plan,
        cpu_seconds=outcome.cpu_seconds,
        wall_seconds=outcome.wall_seconds,
        peak_memory_mb=outcome.peak_memory_mb,
        log_path=outcome.log_path,
        message=one_line(message),
        stats={"returncode": outcome.returncode, "plan_length": len(plan), **stats},
    )
