"""LAPKT's BFWS and SIW, through PyPI ``lapkt`` (its ``lapkt_cmd.py`` front end).

LAPKT grounds with tarski, which needs Debian's ``gringo``. It writes an EMPTY plan file
and reports success when its search gives up; an empty plan is accepted only if the goal
already holds (the validator decides), otherwise the incomplete search gave up
(INCOMPLETE). tarski cannot parse ``:derived`` rules, so a domain with them is UNSUPPORTED
before LAPKT runs.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable
from pathlib import Path

from artiplan import binaries
from artiplan.engines.external import ExternalPlanner, Finished, NoPlan
from artiplan.engines.protocol import Availability, Limits, Status
from artiplan.errors import ArtiplanError, InputError

#: Registry name -> LAPKT planner class (``lapkt_cmd.py`` sub-command).
PLANNER_CLASSES = {"bfws": "BFWS", "siw": "SIW_Planner"}
#: tarski's grounder proves the goal relaxed-unreachable: no plan exists.
UNREACHABLE = "ReachabilityLPUnsolvable"


class LAPKT(ExternalPlanner):
    """One LAPKT planner, run as ``python lapkt_cmd.py CLASS -d DOMAIN -p PROBLEM``."""

    def __init__(
        self, planner: str, *, iw_bound: int | None = None, log_dir: Path | str | None = None
    ) -> None:
        if planner not in PLANNER_CLASSES:
            raise InputError(f"unknown LAPKT planner {planner!r}")
        super().__init__(planner, log_dir)
        self.iw_bound = iw_bound

    def availability(self) -> Availability:
        """Usable iff ``lapkt`` (with its ``lapkt_cmd.py``) and Debian ``gringo`` are there."""
        if binaries.package_dir("lapkt") is None:
            return Availability(False, "PyPI package lapkt is not installed")
        if binaries.lapkt_command() is None:
            return Availability(False, "lapkt_cmd.py (from PyPI lapkt) not found beside Python")
        if binaries.gringo() is None:
            return Availability(False, "gringo is missing (Debian gringo: LAPKT grounds with it)")
        return Availability(True, f"LAPKT {PLANNER_CLASSES[self.name]} from PyPI lapkt")

    def refusal(self, domain: Path, problem: Path) -> NoPlan | None:
        """Derived predicates are beyond tarski, LAPKT's front end."""
        from artiplan.pddl.parser import load_domain

        try:
            derived = bool(load_domain(domain).derived)
        except ArtiplanError as exc:
            return NoPlan(Status.ERROR, f"cannot read the domain: {exc}")
        if derived:
            message = ("LAPKT's front end (tarski) does not parse derived predicates "
                       "(:derived); use builtin or fd-lama-first")
            return NoPlan(Status.UNSUPPORTED, message)
        return None

    def command(
        self, domain: Path, problem: Path, scratch: Path, limits: Limits | None = None
    ) -> list[str]:
        """The ``lapkt_cmd.py`` command line; the plan goes to ``scratch/plan.ipc``."""
        front = binaries.lapkt_command()
        if front is None:
            raise InputError("LAPKT is not installed (PyPI lapkt)")
        argv = [sys.executable, str(front), PLANNER_CLASSES[self.name]]
        argv += ["-d", str(domain), "-p", str(problem)]
        argv += ["--plan_file", str(scratch / "plan.ipc")]
        argv += ["--log_file", str(scratch / "search.log")]
        if self.iw_bound is not None:
            argv += ["--iw_bound", str(self.iw_bound)]
        return argv

    def plan_files(self, domain: Path, problem: Path, scratch: Path) -> Iterable[Path]:
        """``plan.ipc``."""
        return [scratch / "plan.ipc"]

    def exit_status(self, run: Finished) -> NoPlan | None:
        """The grounder proved the goal relaxed-unreachable."""
        if run.outcome.returncode != 0 and UNREACHABLE in run.outcome.log_text():
            return NoPlan(Status.UNSOLVABLE, "goal relaxed-unreachable (grounder)")
        return None

    def gave_up(self, run: Finished, text: str) -> str | None:
        """An empty plan whose goal does not hold: LAPKT's search gave up (not a proof)."""
        if text.strip():
            return None
        why = "NOT I-REACHABLE" if "NOT I-REACHABLE" in run.outcome.log_text() else "no plan found"
        return f"search gave up ({why}): empty plan but the goal does not hold initially"


def bfws(*, log_dir: Path | str | None = None) -> LAPKT:
    """``bfws``: LAPKT's best-first width search."""
    return LAPKT("bfws", log_dir=log_dir)


def siw(*, iw_bound: int | None = None, log_dir: Path | str | None = None) -> LAPKT:
    """``siw``: LAPKT's serialized iterated width; option ``iw_bound`` (default 2)."""
    return LAPKT("siw", iw_bound=iw_bound, log_dir=log_dir)
