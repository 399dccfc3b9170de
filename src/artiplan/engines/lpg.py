"""LPG-td, through the binary bundled in PyPI ``up-lpg``.

LPG handles the basic formulation only: a task whose domain needs conditional effects
gets UNSUPPORTED before LPG runs (the paper notes LPG and Yahsp3 lack them).
"""

from __future__ import annotations

from pathlib import Path

from artiplan import binaries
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
from artiplan.errors import ArtiplanError, InputError
from artiplan.pddl.syntax import AndEffect, Effect, ForAllEffect, When

#: LPG search modes: the first plan (``-n 1``), ``-speed`` or ``-quality`` (LPG's own modes).
MODES = {"first": ["-n", "1"], "speed": ["-speed"], "quality": ["-quality"]}
#: What LPG writes into its plan file when it has none.
NO_SOLUTION = "no solution"
#: LPG's messages when its reachability / mutex analysis proves the goal unreachable.
UNSOLVABLE_PHRASES = ("Goals of the planning problem can not be reached", "problem is unsolvable")


def needs_conditional_effects(domain: Path) -> bool:
    """Whether the domain declares ``:conditional-effects`` or has a ``when`` effect."""
    from artiplan.pddl.parser import load_domain

    parsed = load_domain(domain)
    if ":conditional-effects" in parsed.requirements:
        return True
    return any(_has_when(action.effect) for action in parsed.actions)


def _has_when(effect: Effect) -> bool:
    if isinstance(effect, When):
        return True
    if isinstance(effect, AndEffect):
        return any(_has_when(part) for part in effect.parts)
    if isinstance(effect, ForAllEffect):
        return _has_when(effect.body)
    return False


class LPG:
    """LPG-td on basic (STRIPS + typing + equality) tasks."""

    def __init__(
        self, *, mode: str = "first", seed: int | None = None, log_dir: Path | None = None
    ) -> None:
        if mode not in MODES:
            raise InputError(f"unknown LPG mode {mode!r} (known: {', '.join(MODES)})")
        self.mode = mode
        self.seed = seed
        self.log_dir = log_dir

    @property
    def name(self) -> str:
        """``lpg``."""
        return "lpg"

    def availability(self) -> Availability:
        """Usable iff the ``lpg`` binary of ``up-lpg`` is installed."""
        if binaries.lpg_binary() is None:
            return Availability(False, "PyPI package up-lpg is not installed")
        return Availability(True, "LPG-td from up-lpg (basic formulation only)")

    def command(self, domain: Path, problem: Path, scratch: Path, limits: Limits) -> list[str]:
        """LPG's command line; its plan goes to ``scratch/plan`` (and ``plan_N.SOL``)."""
        binary = binaries.lpg_binary()
        if binary is None:
            raise InputError("LPG is not installed (PyPI up-lpg)")
        argv = [str(binary), "-o", str(domain), "-f", str(problem), "-out", str(scratch / "plan")]
        argv += MODES[self.mode]
        if self.seed is not None:
            argv += ["-seed", str(self.seed)]
        if limits.cpu_seconds is not None:
            argv += ["-cputime", str(max(1, int(limits.cpu_seconds)))]
        return argv

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Refuse conditional tasks, run LPG, and return its plan, validated."""
        availability = self.availability()
        if not availability.usable:
            return PlanResult(Status.UNSUPPORTED, self.name, message=availability.reason)
        domain, problem = domain.resolve(), problem.resolve()
        try:
            conditional = needs_conditional_effects(domain)
        except ArtiplanError as exc:
            return PlanResult(Status.ERROR, self.name, message=f"cannot read the domain: {exc}")
        if conditional:
            return PlanResult(
                Status.UNSUPPORTED,
                self.name,
                message="LPG does not support conditional effects (use the basic formulation)",
            )
        run = run_in_scratch(
            self.name,
            lambda scratch: self.command(domain, problem, scratch, limits),
            lambda scratch: [*scratch.glob("plan_*.SOL"), scratch / "plan"],
            limits,
            self.log_dir,
        )
        if isinstance(run, PlanResult):
            return run
        return self._result(run, domain, problem, limits)

    def _result(self, run: Finished, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        outcome = run.outcome
        solved = outcome.returncode == 0 and not any(NO_SOLUTION in t for t in run.plan_texts)
        if run.plan_texts and solved:
            # ``plan`` holds LPG's final (best) plan; else its last numbered solution.
            final = [i for i, path in enumerate(run.plan_files) if path.name == "plan"]
            index = final[0] if final else len(run.plan_files) - 1
            return plan_result(
                self.name,
                outcome,
                (domain, problem),
                (run.plan_texts[index], run.plan_files[index].name),
                plans_found=len(run.plan_texts),
            )
        stopped = limit_status(outcome, limits)
        if stopped is not None:
            return failure(self.name, stopped, outcome, f"{stopped.value} (limits {limits})")
        log = outcome.log_text()
        if any(phrase in log for phrase in UNSOLVABLE_PHRASES):
            return failure(
                self.name, Status.UNSOLVABLE, outcome, "goals unreachable or mutex (LPG's analysis)"
            )
        reason = log_reason(outcome, "no output")
        code = outcome.returncode
        if code < 0:
            return failure(self.name, Status.ERROR, outcome, f"killed by signal {-code}: {reason}")
        return failure(self.name, Status.ERROR, outcome, f"no plan (exit {code}): {reason}")


def create(**options: object) -> LPG:
    """``lpg``: options ``mode`` (first, speed, quality), ``seed``, ``log_dir``."""
    chosen = planner_options(options, "lpg", ("mode", "seed", "log_dir"))
    seed = chosen.get("seed")
    return LPG(
        mode=str(chosen.get("mode", "first")),
        seed=int(str(seed)) if seed is not None else None,
        log_dir=Path(str(chosen["log_dir"])) if "log_dir" in chosen else None,
    )
