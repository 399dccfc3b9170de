"""``artiplan bench validator``: our validator against VAL, and our parser against ``pddl``.

Task: a conditional-model instance (exact variant; default 20 joints at 30°) and a random
walk of ``--steps`` applicable operators from its initial state (default 100), whose end
configuration becomes the goal, so the plan is valid and every step is checked. Timed in
the same run, medians over repeats: ``artiplan.validate.validate_files`` (parsing the three
files included) and VAL's ``Validate -v``; then ``parse_problem`` of a 1000-joint basic
problem, ours against AI-Planning's ``pddl.parse_problem``. Target: ours ≤ 0.2 s.
"""

from __future__ import annotations

import dataclasses
import random
import resource
import statistics
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any


def add_arguments(parser: Any) -> None:
    """Register the options of ``bench validator``."""
    parser.add_argument("--joints", type=int, default=20, help="joints of the task (default 20)")
    parser.add_argument("--step", type=int, default=30, help="angle step in degrees (default 30)")
    parser.add_argument("--steps", type=int, default=100, help="plan length (default 100)")
    parser.add_argument("--repeats", type=int, default=7, help="timed repeats of ours")
    parser.add_argument("--val-repeats", type=int, default=3, help="timed repeats of VAL")
    parser.add_argument("--seed", type=int, default=0, help="seed of the task and the walk")
    parser.add_argument("--no-pddl", action="store_true", help="skip the parser comparison")
    parser.add_argument("--out", type=Path, default=None, help="also write the report here")


def _median(function: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Median wall and CPU seconds of ``function``, CPU including child processes (VAL)."""
    walls, cpus = [], []
    for _ in range(max(1, repeats)):
        start, cpu = time.perf_counter(), _cpu()
        function()
        cpus.append(_cpu() - cpu)
        walls.append(time.perf_counter() - start)
    return statistics.median(walls), statistics.median(cpus)


def _ratio(theirs: float, ours: float) -> float:
    return theirs / max(ours, 1e-9)


def _cpu() -> float:
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def write_task(directory: Path, joints: int, step: int, length: int, seed: int) -> Path:
    """Write domain.pddl, problem.pddl and plan.plan (a valid random walk) into directory."""
    from artiplan.formulations import Model, Variant, decode_state
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.pddl.parser import load_domain, load_problem
    from artiplan.plan import Plan
    from artiplan.validate.semantics import Simulator

    instance = generate_instance(Model.CONDITIONAL, joints, step, seed, Variant.EXACT)
    folder = write_instance_files(instance, directory / "walk")
    domain = load_domain(folder / "domain.pddl")
    simulator = Simulator(domain, load_problem(folder / "problem.pddl", domain))
    rng = random.Random(seed)
    state, steps = simulator.initial_state(), []
    for _ in range(length):
        chosen = rng.choice(sorted(simulator.applicable(state), key=str))
        steps.append(chosen)
        state = simulator.successor(state, chosen)
    goal = decode_state(instance, state)
    folder = write_instance_files(dataclasses.replace(instance, goal=goal), directory / "task")
    (folder / "plan.plan").write_text(Plan(tuple(steps)).to_ipc())
    return folder


def run(args: Any) -> int:
    """Time both validators (and both parsers) and print the medians and ratios."""
    from artiplan.errors import InputError
    from artiplan.fileio import atomic_write_text
    from artiplan.validate import validate_files
    from artiplan.validate.val import Verdict, run_val

    if args.joints < 1 or args.steps < 1 or 360 % args.step:
        raise InputError("--joints and --steps must be positive and --step must divide 360")
    lines = [
        f"validator benchmark: conditional model (exact variant), {args.joints} joints, "
        f"{args.step}°, a valid {args.steps}-step plan (seed {args.seed})"
    ]
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-validator-") as tmp:
        folder = write_task(Path(tmp), args.joints, args.step, args.steps, args.seed)
        files = (folder / "domain.pddl", folder / "problem.pddl", folder / "plan.plan")
        report = validate_files(*files)
        val = run_val(*files)
        if not report.valid or val.verdict is not Verdict.VALID:
            raise InputError(f"the benchmark plan should be valid (VAL: {val.verdict.value})")
        ours, ours_cpu = _median(lambda: validate_files(*files), args.repeats)
        theirs, theirs_cpu = _median(lambda: run_val(*files), args.val_repeats)
    lines += [
        "                           wall ms    CPU ms  (medians)",
        f"  ours (parse + validate): {ours * 1000:8.1f}  {ours_cpu * 1000:8.1f}"
        f"  ({args.repeats} runs; target <= 200 ms)",
        f"  VAL Validate -v:         {theirs * 1000:8.1f}  {theirs_cpu * 1000:8.1f}"
        f"  ({args.val_repeats} runs)",
        f"  ratio VAL / ours:        {theirs / ours:8.1f}x {_ratio(theirs_cpu, ours_cpu):8.1f}x",
    ]
    if not args.no_pddl:
        lines += _parser_lines(args.repeats)
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out is not None:
        atomic_write_text(args.out, text)
    return 0


def _parser_lines(repeats: int) -> list[str]:
    import pddl

    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.pddl.samples import BASIC_DOMAIN, basic_problem

    text = basic_problem(1000)
    domain = parse_domain(BASIC_DOMAIN)
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-parser-") as tmp:
        path = Path(tmp) / "problem.pddl"
        path.write_text(text)
        ours, ours_cpu = _median(lambda: parse_problem(text, "problem.pddl", domain), repeats)
        theirs, theirs_cpu = _median(lambda: pddl.parse_problem(path), max(1, repeats // 2))
    return [
        "parser benchmark: a 1000-joint basic problem (4004 atoms)",
        f"  ours parse_problem:      {ours * 1000:8.1f}  {ours_cpu * 1000:8.1f}",
        f"  pddl.parse_problem:      {theirs * 1000:8.1f}  {theirs_cpu * 1000:8.1f}",
        f"  ratio pddl / ours:       {theirs / ours:8.1f}x {_ratio(theirs_cpu, ours_cpu):8.1f}x",
    ]
