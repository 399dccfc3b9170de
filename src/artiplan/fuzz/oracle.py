"""Run one fuzz case as the real ``artiplan`` command and judge what it did.

A case fails (docs/how-to/fuzz.md) on: a traceback, exit 70, an exit code
docs/reference/exit-codes.md does not document for the command, a signal; a run longer than its
timeout + 20 s; an exit 2 whose message is empty or longer than 3 lines; a ``solve`` exit 0 whose
plan does not validate (with ``artiplan validate``) or differs from what it printed; output left
behind by a failure (the ``-o`` file, or a temporary file beside it).
"""

from __future__ import annotations

import os
import resource
import shutil
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from artiplan.fuzz.corpus import Seed, SeedKind
from artiplan.fuzz.mutations import Files, Special, mutate
from artiplan.fuzz.strategies import Case, Command

#: Exit codes each command documents (docs/explanation/limits.md).
DOCUMENTED = {Command.VALIDATE: frozenset({0, 1, 2, 5}),
              Command.SOLVE: frozenset({0, 2, 3, 4, 5, 6})}
#: Seconds past its own timeout after which a run is a hang.
GRACE = 20.0
#: Lines of an exit-2 message, at most (stats lines ``; …`` are the plan-file comments).
MAX_MESSAGE_LINES = 3


@dataclass(frozen=True, slots=True)
class Limits:
    """Per-case limits: ``solve --timeout`` and the address-space cap of every process."""

    timeout: float
    memory_mb: int


@dataclass(frozen=True, slots=True)
class Verdict:
    """What one case did, and why it fails (``failure`` is None for a pass)."""

    number: int
    argv: tuple[str, ...]
    returncode: int
    seconds: float
    failure: str | None = None
    stderr: str = ""


def case_files(case: Case, corpus: Sequence[Seed]) -> Files:
    """The case's files: its seed's, after its mutations."""
    seed = corpus[case.seed]
    other = corpus[case.other]
    if seed.kind is SeedKind.INSTANCE:
        files: Files = {"instance": seed.instance}
        others = {"instance": other.instance or other.problem}
    else:
        files = {"domain": seed.domain, "problem": seed.problem, "plan": seed.plan}
        others = {"domain": other.domain, "problem": other.problem, "plan": other.plan}
    for mutation in case.mutations:
        files = mutate(files, mutation, others)
    return files


def write_files(directory: Path, files: Files) -> dict[str, Path]:
    """Each file written (or made a directory, or left out) under ``directory``."""
    paths = {}
    for name, content in files.items():
        path = directory / (f"{name}.json" if name == "instance" else f"{name}.pddl")
        if content is Special.DIRECTORY:
            path.mkdir()
        elif isinstance(content, bytes):
            path.write_bytes(content)
        paths[name] = path
    return paths


def _cap(megabytes: int) -> None:
    size = megabytes * 1024 * 1024
    resource.setrlimit(resource.RLIMIT_AS, (size, size))


def run(argv: Sequence[str], limits: Limits, wall: float) -> tuple[int, float, str, str]:
    """Run ``artiplan ARGV`` capped; (exit code, seconds, stdout, stderr); -9 if it hung."""
    env = {k: v for k, v in os.environ.items() if k != "ARTIPLAN_DEBUG"}
    command = [sys.executable, "-m", "artiplan.cli.main", *argv]
    started = time.monotonic()
    try:
        done = subprocess.run(command, capture_output=True, timeout=wall, env=env, check=False,
                              preexec_fn=lambda: _cap(limits.memory_mb))
    except subprocess.TimeoutExpired as exc:
        err = (exc.stderr or b"").decode("utf-8", "replace")
        return -9, time.monotonic() - started, "", err
    seconds = time.monotonic() - started
    return (done.returncode, seconds, done.stdout.decode("utf-8", "replace"),
            done.stderr.decode("utf-8", "replace"))


def _argv(case: Case, paths: dict[str, Path], output: Path, limits: Limits) -> list[str]:
    if case.command is Command.VALIDATE and "domain" in paths:
        return ["validate", str(paths["domain"]), str(paths["problem"]), str(paths["plan"])]
    task = [str(paths["instance"])] if "instance" in paths else [
        str(paths["domain"]), str(paths["problem"])]
    return ["solve", *task, "--planner", case.planner, "--timeout", f"{limits.timeout:g}",
            "--quiet", "-o", str(output)]


def _message_failure(code: int, stderr: str) -> str | None:
    """The generic checks of a finished run."""
    if "Traceback (most recent call last)" in stderr:
        return "traceback"
    if code == 70:
        return "exit 70 (internal error)"
    if code < 0:
        return f"killed by signal {-code}"
    if code == 2:
        lines = [line for line in stderr.strip().splitlines() if not line.startswith("; ")]
        if not lines:
            return "exit 2 without a message"
        if len(lines) > MAX_MESSAGE_LINES:
            return f"exit 2 with a {len(lines)}-line message"
    return None


def _validate_output(case: Case, paths: dict[str, Path], output: Path, stdout: str,
                     limits: Limits) -> str | None:
    """A solved case's plan: printed as written, and valid by ``artiplan validate``."""
    if not output.is_file():
        return "solve exit 0 but no -o file"
    if output.read_text(encoding="utf-8") != stdout:
        return "solve exit 0: the -o file differs from the plan printed"
    if "instance" in paths:
        task = _instance_task(paths["instance"], output.parent.parent)
        if task is None:
            return "solve exit 0 on an instance that does not load"
        domain, problem = task
    else:
        domain, problem = paths["domain"], paths["problem"]
    code, _, _, err = run(["validate", str(domain), str(problem), str(output)], limits, 120)
    if code != 0:
        last = err.strip().splitlines()[-1:] or ["no message"]
        return f"solve exit 0 but validate says {code}: {last[0][:200]}"
    return None


def _instance_task(instance: Path, directory: Path) -> tuple[Path, Path] | None:
    """The PDDL of an instance file, written by artiplan's own writer (None if it fails)."""
    from artiplan.errors import ArtiplanError
    from artiplan.instances import load_task, task_texts

    try:
        domain_text, problem_text = task_texts(load_task(instance))
    except ArtiplanError:
        return None
    domain, problem = directory / "check-domain.pddl", directory / "check-problem.pddl"
    domain.write_text(domain_text, encoding="utf-8")
    problem.write_text(problem_text, encoding="utf-8")
    return domain, problem


def judge(number: int, case: Case, corpus: Sequence[Seed], limits: Limits,
          scratch: Path) -> Verdict:
    """Run case ``number`` in a fresh directory under ``scratch`` and judge it."""
    directory = scratch / f"case-{number:05d}"
    directory.mkdir()
    (directory / "out").mkdir()
    output = directory / "out" / "plan.ipc"
    try:
        try:
            paths = write_files(directory, case_files(case, corpus))
        except Exception as exc:  # a bug of the harness: reported as a failing case
            return Verdict(number, (), -1, 0.0, f"harness error: {type(exc).__name__}: {exc}")
        argv = _argv(case, paths, output, limits)
        wall = limits.timeout + GRACE if argv[0] == "solve" else 60 + GRACE
        code, seconds, stdout, stderr = run(argv, limits, wall)
        failure = _message_failure(code, stderr)
        command = Command(argv[0])
        if failure is None and code == -9:
            failure = f"still running after {wall:g} s"
        if failure is None and code not in DOCUMENTED[command]:
            failure = f"exit {code} is not documented for {command.value}"
        if failure is None and command is Command.SOLVE:
            failure = _output_failure(case, paths, output, code, stdout=stdout, limits=limits)
        return Verdict(number, tuple(argv), code, seconds, failure, stderr[-2000:])
    finally:
        shutil.rmtree(directory, ignore_errors=True)


def _output_failure(case: Case, paths: dict[str, Path], output: Path, code: int, *,
                    stdout: str, limits: Limits) -> str | None:
    """What a ``solve`` left: nothing beside ``-o``; the file iff solved, and then valid."""
    left = sorted(p.name for p in output.parent.iterdir() if p != output)
    if left:
        return f"files left beside the output: {', '.join(left)}"
    if code == 0:
        return _validate_output(case, paths, output, stdout, limits)
    if output.exists():
        return f"solve exit {code} but the -o file was written"
    return None
