"""``artiplan bench validator``: our validator against VAL, and our parser against ``pddl``.

Task: a conditional-model instance (exact variant; default 20 joints at 30°) and a random
walk of ``--steps`` applicable operators from its initial state (default 100), whose end
configuration becomes the goal, so the plan is valid and every step is checked. Timed in
the same run, medians over repeats (:func:`artiplan.bench.measure.median_times`, CPU with
child processes): ``artiplan.validate.validate_files`` in-process (parsing the three files
included) and VAL's ``Validate -v`` as a process; then ``parse_problem`` of a 1000-joint
basic problem, ours against AI-Planning's ``pddl.parse_problem``, both in-process. Target:
ours ≤ 0.2 s.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import option

if TYPE_CHECKING:
    from artiplan.bench.measure import Medians


@dataclass(frozen=True, slots=True)
class ValidatorOptions:
    """The options of ``bench validator``."""

    joints: int = option(20, "joints of the task (default 20)", parse=values.count)
    step: int = option(30, "angle step in degrees (default 30)", parse=values.angle_step)
    steps: int = option(100, "plan length (default 100)", parse=values.count)
    repeats: int = option(7, "timed repeats of ours", parse=values.count)
    val_repeats: int = option(3, "timed repeats of VAL", parse=values.count)
    seed: int = option(0, "seed of the task and the walk")
    no_pddl: bool = option(False, "skip the parser comparison")
    output: Path | None = option(None, "also write the report to this file", short="-o",
                                 aliases=("--out",))


def _ratio(theirs: float, ours: float) -> float:
    return theirs / max(ours, 1e-9)


def _timed(function: Callable[[], object], repeats: int) -> Medians:
    """Medians of ``function``, CPU including the child processes it waited for (VAL)."""
    from artiplan.bench.measure import median_times

    return median_times(function, repeats, children=True)


def write_task(directory: Path, joints: int, step: int, length: int, seed: int) -> Path:
    """Write domain.pddl, problem.pddl and plan.plan (a valid random walk) into directory."""
    import dataclasses
    import random

    from artiplan.formulations import Model, Variant, decode_state
    from artiplan.instances import generate_instance, write_instance_files
    from artiplan.instances.size import BENCH_HINT, check_task_size
    from artiplan.pddl.parser import load_domain, load_problem
    from artiplan.plan import Plan
    from artiplan.validate.semantics import Simulator

    check_task_size(Model.CONDITIONAL, Variant.EXACT, joints, step, hint=BENCH_HINT)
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


def run(options: ValidatorOptions, log: TextIO) -> str:
    """Time both validators (and both parsers); returns the medians and ratios."""
    import tempfile

    from artiplan.errors import InputError
    from artiplan.fileio import atomic_write_text
    from artiplan.validate import validate_files
    from artiplan.validate.val import Verdict, run_val

    if options.joints < 1 or options.steps < 1 or 360 % options.step:
        raise InputError("--joints and --steps must be positive and --step must divide 360")
    lines = [
        f"validator benchmark: conditional model (exact variant), {options.joints} joints, "
        f"{options.step}°, a valid {options.steps}-step plan (seed {options.seed})"
    ]
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-validator-") as tmp:
        folder = write_task(Path(tmp), options.joints, options.step, options.steps, options.seed)
        files = (folder / "domain.pddl", folder / "problem.pddl", folder / "plan.plan")
        report = validate_files(*files)
        val = run_val(*files)
        if not report.valid or val.verdict is not Verdict.VALID:
            raise InputError(f"the benchmark plan should be valid (VAL: {val.verdict.value})")
        ours = _timed(lambda: validate_files(*files), options.repeats)
        theirs = _timed(lambda: run_val(*files), options.val_repeats)
    lines += [
        "                           wall ms    CPU ms  (medians)",
        f"  ours (parse + validate): {ours.wall * 1000:8.1f}  {ours.cpu * 1000:8.1f}"
        f"  ({options.repeats} runs, in-process; target <= 200 ms)",
        f"  VAL Validate -v:         {theirs.wall * 1000:8.1f}  {theirs.cpu * 1000:8.1f}"
        f"  ({options.val_repeats} runs, a process each)",
        f"  ratio VAL / ours:        {theirs.wall / ours.wall:8.1f}x "
        f"{_ratio(theirs.cpu, ours.cpu):8.1f}x",
    ]
    if not options.no_pddl:
        lines += _parser_lines(options.repeats)
    text = "\n".join(lines) + "\n"
    if options.output is not None:
        atomic_write_text(options.output, text)
    return text


def _parser_lines(repeats: int) -> list[str]:
    import tempfile

    import pddl

    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.pddl.samples import BASIC_DOMAIN, basic_problem

    text = basic_problem(1000)
    domain = parse_domain(BASIC_DOMAIN)
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-parser-") as tmp:
        path = Path(tmp) / "problem.pddl"
        path.write_text(text)
        ours = _timed(lambda: parse_problem(text, "problem.pddl", domain), repeats)
        theirs = _timed(lambda: pddl.parse_problem(path), max(1, repeats // 2))
    return [
        "parser benchmark (both in-process): a 1000-joint basic problem (4004 atoms)",
        f"  ours parse_problem:      {ours.wall * 1000:8.1f}  {ours.cpu * 1000:8.1f}",
        f"  pddl.parse_problem:      {theirs.wall * 1000:8.1f}  {theirs.cpu * 1000:8.1f}",
        f"  ratio pddl / ours:       {theirs.wall / ours.wall:8.1f}x "
        f"{_ratio(theirs.cpu, ours.cpu):8.1f}x",
    ]
