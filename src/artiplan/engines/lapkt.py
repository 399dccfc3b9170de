"""LAPKT's BFWS and SIW, through PyPI ``lapkt`` (its ``lapkt_cmd.py`` front end).

LAPKT grounds with tarski, which needs Debian's ``gringo``. It writes an EMPTY plan file
and reports success when its search gives up; an empty plan is accepted only if the goal
already holds (the validator decides), otherwise the run failed.
"""

from __future__ import annotations

import sys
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
from artiplan.errors import InputError

#: Registry name -> LAPKT planner class (``lapkt_cmd.py`` sub-command).
PLANNER_CLASSES = {"bfws": "BFWS", "siw": "SIW_Planner"}
#: tarski's grounder proves the goal relaxed-unreachable: no plan exists.
UNREACHABLE = "ReachabilityLPUnsolvable"


class LAPKT:
    """One LAPKT planner, run as ``python lapkt_cmd.py CLASS -d DOMAIN -p PROBLEM``."""

    def __init__(self, planner: str, *, iw_bound: int | None = None, log_dir: Path | None = None):
        if planner not in PLANNER_CLASSES:
            raise InputError(f"unknown LAPKT planner {planner!r}")
        self._name = planner
        self.iw_bound = iw_bound
        self.log_dir = log_dir

    @property
    def name(self) -> str:
        """``bfws`` or ``siw``."""
        return self._name

    def availability(self) -> Availability:
        """Usable iff ``lapkt`` (with its ``lapkt_cmd.py``) and Debian ``gringo`` are there."""
        if binaries.package_dir("lapkt") is None:
            return Availability(False, "PyPI package lapkt is not installed")
        if binaries.lapkt_command() is None:
            return Availability(False, "lapkt_cmd.py (from PyPI lapkt) not found beside Python")
        if binaries.gringo() is None:
            return Availability(False, "gringo is missing (Debian gringo: LAPKT grounds with it)")
        return Availability(True, f"LAPKT {PLANNER_CLASSES[self._name]} from PyPI lapkt")

    def command(self, domain: Path, problem: Path, scratch: Path) -> list[str]:
        """The ``lapkt_cmd.py`` command line; the plan goes to ``scratch/plan.ipc``."""
        front = binaries.lapkt_command()
        if front is None:
            raise InputError("LAPKT is not installed (PyPI lapkt)")
        argv = [sys.executable, str(front), PLANNER_CLASSES[self._name]]
        argv += ["-d", str(domain), "-p", str(problem)]
        argv += ["--plan_file", str(scratch / "plan.ipc")]
        argv += ["--log_file", str(scratch / "search.log")]
        if self.iw_bound is not None:
            argv += ["--iw_bound", str(self.iw_bound)]
        return argv

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Run LAPKT and return its plan, validated; an empty plan must satisfy the goal."""
        availability = self.availability()
        if not availability.usable:
            return PlanResult(Status.UNSUPPORTED, self.name, message=availability.reason)
        domain, problem = domain.resolve(), problem.resolve()
        run = run_in_scratch(
            self.name,
            lambda scratch: self.command(domain, problem, scratch),
            lambda scratch: [scratch / "plan.ipc"],
            limits,
            self.log_dir,
        )
        if isinstance(run, PlanResult):
            return run
        return self._result(run, domain, problem, limits)

    def _result(self, run: Finished, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        outcome = run.outcome
        stopped = limit_status(outcome, limits)
        if stopped is not None:
            return failure(self.name, stopped, outcome, f"{stopped.value} (limits {limits})")
        log = outcome.log_text()
        if outcome.returncode != 0:
            if UNREACHABLE in log:
                return failure(
                    self.name, Status.UNSOLVABLE, outcome, "goal relaxed-unreachable (grounder)"
                )
            reason = log_reason(outcome, "no output")
            return failure(self.name, Status.ERROR, outcome, f"exit {outcome.returncode}: {reason}")
        if not run.plan_texts:
            return failure(self.name, Status.ERROR, outcome, "no plan file written")
        text = run.plan_texts[-1]
        result = plan_result(self.name, outcome, (domain, problem), (text, "plan.ipc"))
        if result.status is Status.SOLVED or text.strip():
            return result
        # An empty plan whose goal does not hold: LAPKT's search gave up (not a proof).
        why = "NOT I-REACHABLE" if "NOT I-REACHABLE" in log else "no plan found"
        return failure(
            self.name,
            Status.ERROR,
            outcome,
            f"search failed ({why}): empty plan but the goal does not hold initially",
        )


def bfws(**options: object) -> LAPKT:
    """``bfws``: LAPKT's best-first width search."""
    chosen = planner_options(options, "bfws", ("log_dir",))
    return LAPKT("bfws", log_dir=Path(str(chosen["log_dir"])) if "log_dir" in chosen else None)


def siw(**options: object) -> LAPKT:
    """``siw``: LAPKT's serialized iterated width; option ``iw_bound`` (default 2)."""
    chosen = planner_options(options, "siw", ("iw_bound", "log_dir"))
    bound = chosen.get("iw_bound")
    return LAPKT(
        "siw",
        iw_bound=int(str(bound)) if bound is not None else None,
        log_dir=Path(str(chosen["log_dir"])) if "log_dir" in chosen else None,
    )
