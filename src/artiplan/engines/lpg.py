"""LPG-td, through the binary bundled in PyPI ``up-lpg``.

LPG handles the basic formulation only: a task whose domain needs conditional effects
gets UNSUPPORTED before LPG runs (the paper notes LPG and Yahsp3 lack them).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from artiplan import binaries
from artiplan.engines.external import ExternalPlanner, Finished, NoPlan
from artiplan.engines.protocol import Availability, Limits, Status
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


class LPG(ExternalPlanner):
    """LPG-td on basic (STRIPS + typing + equality) tasks; ``mode`` first, speed or quality."""

    def __init__(
        self, *, mode: str = "first", seed: int | None = None, log_dir: Path | str | None = None
    ) -> None:
        if mode not in MODES:
            raise InputError(f"unknown LPG mode {mode!r} (known: {', '.join(MODES)})")
        super().__init__("lpg", log_dir)
        self.mode = mode
        self.seed = seed

    def availability(self) -> Availability:
        """Usable iff the ``lpg`` binary of ``up-lpg`` is installed."""
        if binaries.lpg_binary() is None:
            return Availability(False, "PyPI package up-lpg is not installed")
        return Availability(True, "LPG-td from up-lpg (basic formulation only)")

    def refusal(self, domain: Path, problem: Path) -> NoPlan | None:
        """Conditional effects are beyond LPG."""
        try:
            conditional = needs_conditional_effects(domain)
        except ArtiplanError as exc:
            return NoPlan(Status.ERROR, f"cannot read the domain: {exc}")
        if conditional:
            message = "LPG does not support conditional effects (use the basic formulation)"
            return NoPlan(Status.UNSUPPORTED, message)
        return None

    def command(
        self, domain: Path, problem: Path, scratch: Path, limits: Limits | None = None
    ) -> list[str]:
        """LPG's command line; its plan goes to ``scratch/plan`` (and ``plan_N.SOL``)."""
        binary = binaries.lpg_binary()
        if binary is None:
            raise InputError("LPG is not installed (PyPI up-lpg)")
        argv = [str(binary), "-o", str(domain), "-f", str(problem), "-out", str(scratch / "plan")]
        argv += MODES[self.mode]
        if self.seed is not None:
            argv += ["-seed", str(self.seed)]
        if limits is not None and limits.cpu_seconds is not None:
            argv += ["-cputime", str(max(1, int(limits.cpu_seconds)))]
        return argv

    def plan_files(self, domain: Path, problem: Path, scratch: Path) -> Iterable[Path]:
        """``plan`` (LPG's final plan) and the numbered solutions ``plan_N.SOL``."""
        return [*scratch.glob("plan_*.SOL"), scratch / "plan"]

    def chosen_plan(self, run: Finished, stopped: Status | None) -> int | None:
        """``plan`` holds LPG's final (best) plan; else its last numbered solution."""
        solved = run.outcome.returncode == 0 and not any(NO_SOLUTION in t for t in run.plan_texts)
        if not (run.plan_texts and solved):
            return None
        final = [i for i, path in enumerate(run.plan_files) if path.name == "plan"]
        return final[0] if final else len(run.plan_files) - 1

    def exit_status(self, run: Finished) -> NoPlan | None:
        """LPG's reachability or mutex analysis proved the goal unreachable."""
        log = run.outcome.log_text()
        if any(phrase in log for phrase in UNSOLVABLE_PHRASES):
            return NoPlan(Status.UNSOLVABLE, "goals unreachable or mutex (LPG's analysis)")
        return None

    def no_plan_message(self, run: Finished, reason: str) -> str:
        """LPG exited 0 and wrote ``no solution`` (or nothing)."""
        return f"no plan (exit 0): {reason}"
