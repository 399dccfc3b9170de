"""``artiplan demo`` (interim): the paper's 7-link object at 90°, both formulations, solved.

Writes ``artiplan-demo/<instance>/{domain,problem}.pddl``, ``instance.json`` and, when Fast
Downward is installed, ``plan.ipc`` found by lama-first; then checks that the plan's
physical rotations turn the initial configuration into the goal.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from artiplan.errors import InputError

JOINTS, STEP, SEED = 7, 90, 1


def add_parser(subparsers: Any) -> None:
    """Register ``demo``."""
    parser = subparsers.add_parser(
        "demo", help="generate and solve the paper's 7-link object in both formulations"
    )
    parser.add_argument("-o", "--output", default="artiplan-demo", metavar="DIR")
    parser.add_argument(
        "--timeout",
        type=float,
        default=120.0,
        metavar="S",
        help="wall-clock limit per planner run (default 120)",
    )
    parser.set_defaults(func=run)


def _solve(domain: Path, problem: Path, timeout: float) -> tuple[str | None, str]:
    """Plan text from lama-first (or None) and a one-line note on how it ran."""
    from artiplan.engines import registry

    if "fd-lama-first" in registry.PLANNERS:
        from artiplan.engines.protocol import Limits, Status

        result = registry.create("fd-lama-first").solve(
            domain, problem, Limits(cpu_seconds=timeout, wall_seconds=timeout)
        )
        if result.status is Status.SOLVED and result.plan is not None:
            return result.plan.to_ipc(), f"fd-lama-first adapter, {result.wall_seconds:.2f} s"
        return None, f"fd-lama-first: {result.status.value} {result.message}".strip()
    return _solve_with_driver(domain, problem, timeout)


def _solve_with_driver(domain: Path, problem: Path, timeout: float) -> tuple[str | None, str]:
    from artiplan.engines.binaries import fast_downward_driver

    driver = fast_downward_driver()
    if driver is None:
        return None, "Fast Downward not installed (pip install up-fast-downward)"
    with tempfile.TemporaryDirectory(prefix="artiplan-demo-") as tmp:
        command = [
            sys.executable,
            str(driver),
            "--alias",
            "lama-first",
            str(domain.resolve()),
            str(problem.resolve()),
        ]
        start = time.perf_counter()
        try:
            subprocess.run(command, cwd=tmp, capture_output=True, timeout=timeout, check=False)
        except subprocess.TimeoutExpired:
            return None, f"lama-first timed out after {timeout:g} s"
        plan_file = Path(tmp) / "sas_plan"
        if not plan_file.exists():
            return None, "lama-first found no plan"
        return plan_file.read_text(), f"lama-first, {time.perf_counter() - start:.2f} s"


def _steps(plan_text: str) -> list[Any]:
    from artiplan.plan import PlanStep

    steps = []
    for raw in plan_text.splitlines():
        line = raw.split(";", 1)[0].strip().lower()
        if line.startswith("(") and line.endswith(")"):
            name, *args = line[1:-1].split()
            steps.append(PlanStep(name, tuple(args)))
    return steps


def run(args: argparse.Namespace) -> int:
    """Generate, solve and check; prints what it wrote."""
    from artiplan.fileio import atomic_write_text
    from artiplan.formulations import Model, successor_configuration
    from artiplan.instances import generate_instance, write_instance_files

    if args.timeout <= 0:
        raise InputError(f"--timeout must be positive, got {args.timeout:g}")
    out = Path(args.output)
    instances = [generate_instance(model, JOINTS, STEP, SEED) for model in Model]
    if not out.exists():
        out.mkdir()
    for instance in instances:
        directory = write_instance_files(instance, out / instance.name)
        print(f"{directory}/: domain.pddl problem.pddl instance.json")
        print(f"  initial (deg): {list(instance.initial.degrees())}")
        print(f"  goal    (deg): {list(instance.goal.degrees())}")
        plan_text, note = _solve(
            directory / "domain.pddl", directory / "problem.pddl", args.timeout
        )
        if plan_text is None:
            print(f"  no plan: {note}")
            continue
        atomic_write_text(directory / "plan.ipc", plan_text)
        config = instance.initial
        steps = _steps(plan_text)
        for step in steps:
            config = successor_configuration(instance, config, step)
        reached = "reach" if config == instance.goal else "do NOT reach"
        print(f"  plan.ipc: {len(steps)} steps ({note}); the robot's rotations {reached} the goal")
    return 0
