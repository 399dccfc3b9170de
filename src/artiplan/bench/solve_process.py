"""Run a Python planner (``builtin``, ``exact``) as the process a user runs: ``artiplan solve``.

Inside the benchmark's own process such a planner would skip what a user pays: interpreter
start-up, imports, parsing. Here :func:`solve_in_own_process` runs ``artiplan solve --json``
under the engines' sandbox (:func:`artiplan.engines.process.run_limited`, the one that runs
Fast Downward), so its CPU, wall and peak memory are measured exactly like an external
planner's, and reads the status and plan back from the JSON it prints.
"""

from __future__ import annotations

import dataclasses
import json
import shutil
import sys
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from artiplan.engines.protocol import Limits, PlanResult, Status

if TYPE_CHECKING:
    from artiplan.engines.process import RunOutcome

#: Seconds (CPU and wall) the sandbox grants beyond the planner's own limit, so that the
#: planner's limit fires first: that is what lets the anytime search return its best plan.
SLACK = 2.0
#: ``artiplan solve`` prints no JSON for bad input or an unsupported requirement (exit 2,
#: docs/reference/solving.md); for a generated task that can only be the latter.
_SILENT_EXITS = {2: Status.UNSUPPORTED}


def _command(planner: str, domain: Path, problem: Path, limits: Limits,
             options: Mapping[str, str]) -> list[str]:
    argv = [sys.executable, "-m", "artiplan.cli.main", "solve", str(domain), str(problem),
            "--planner", planner, "--json", "--quiet"]
    if limits.cpu_seconds is not None:
        # The built-in planner's own limit counts CPU seconds, in or out of a sandbox:
        # --timeout gives it the cutoff, as the sandbox's RLIMIT_CPU does to FD.
        argv += ["--timeout", f"{limits.cpu_seconds:g}"]
    if limits.memory_mb is not None:
        argv += ["--memory", str(limits.memory_mb)]
    for name, value in options.items():
        argv += [f"--{name.replace('_', '-')}", value]
    return argv


def solve_in_own_process(
    planner: str, domain: Path, problem: Path, limits: Limits, options: Mapping[str, str]
) -> PlanResult:
    """Run registry planner ``planner`` on the files as ``artiplan solve``, under ``limits``."""
    from artiplan.engines.process import run_limited

    scratch = Path(tempfile.mkdtemp(prefix="artiplan-solve-process-"))
    try:
        argv = _command(planner, domain.resolve(), problem.resolve(), limits, options)
        sandbox = dataclasses.replace(
            limits,
            cpu_seconds=None if limits.cpu_seconds is None else limits.cpu_seconds + SLACK,
            wall_seconds=None if limits.wall_seconds is None else limits.wall_seconds + SLACK,
        )
        try:
            outcome = run_limited(argv, cwd=scratch, log_path=scratch / "run.log",
                                  limits=sandbox)
        except OSError as exc:
            return PlanResult(Status.ERROR, planner, message=f"cannot start {argv[0]}: {exc}")
        return _read_result(planner, outcome, sandbox)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def _answer(log: str) -> dict[str, Any] | None:
    """The JSON object ``artiplan solve --json`` printed (stderr lines may surround it)."""
    start = log.find("\n{\n")
    if start < 0:
        return None
    try:
        answer, _ = json.JSONDecoder().raw_decode(log, start + 1)
    except ValueError:
        return None
    return answer if isinstance(answer, dict) else None


def _read_result(planner: str, outcome: RunOutcome, sandbox: Limits) -> PlanResult:
    """The planner's answer with the sandbox's figures; no answer is a limit or an error."""
    from artiplan.engines.process import last_line, limit_status
    from artiplan.validate.planfile import parse_plan

    log = outcome.log_text()
    answer = _answer(log)
    if answer is None:
        status = (limit_status(outcome, sandbox) or _SILENT_EXITS.get(outcome.returncode)
                  or Status.ERROR)
        reason = last_line(log.partition("\n")[2], f"exit code {outcome.returncode}")
        result = PlanResult(status, planner, message=reason.removeprefix("artiplan: "))
    else:
        steps = answer["plan"]
        plan = None if steps is None else parse_plan("".join(f"{s}\n" for s in steps))
        result = PlanResult(Status(answer["status"]), planner, plan=plan,
                            message=answer["message"], stats=answer["stats"],
                            optimal=answer["optimal"])
    return dataclasses.replace(result, cpu_seconds=outcome.cpu_seconds,
                               wall_seconds=outcome.wall_seconds,
                               peak_memory_mb=outcome.peak_memory_mb)
