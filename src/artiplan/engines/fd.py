"""Fast Downward, through the driver bundled in PyPI ``up-fast-downward``.

Aliases ``lama-first`` and ``lama`` (anytime: the last plan file ``sas_plan.N`` is the
best) and a free ``--search`` string. Exit codes follow the driver's ``returncodes.py``.
"""

from __future__ import annotations

import dataclasses
import re
import sys
import tempfile
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan import binaries
from artiplan.engines.external import ExternalPlanner, Finished, NoPlan
from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import ArtiplanError, InputError

if TYPE_CHECKING:
    from artiplan.engines.process import RunOutcome

#: The driver's exit codes (driver/returncodes.py) mapped to a status when no plan exists.
#: 12 is an incomplete search that gave up: no proof that no plan exists, so not UNSOLVABLE.
EXIT_STATUS: dict[int, tuple[Status, str]] = {
    10: (Status.UNSOLVABLE, "translator proved the task unsolvable"),
    11: (Status.UNSOLVABLE, "search proved the task unsolvable"),
    12: (Status.INCOMPLETE, "incomplete search ended without a plan"),
    13: (Status.UNSOLVABLE, "no plan within the cost bound"),
    20: (Status.MEMOUT, "translator out of memory"),
    21: (Status.TIMEOUT, "translator out of time"),
    22: (Status.MEMOUT, "search out of memory"),
    23: (Status.TIMEOUT, "search out of time"),
    24: (Status.MEMOUT, "search out of memory and time"),
    30: (Status.ERROR, "translator critical error"),
    31: (Status.ERROR, "translator input error"),
    32: (Status.ERROR, "search critical error"),
    33: (Status.ERROR, "search input error"),
    34: (Status.UNSUPPORTED, "search configuration does not support this task"),
    35: (Status.ERROR, "driver critical error"),
    36: (Status.ERROR, "driver input error"),
    37: (Status.UNSUPPORTED, "driver: unsupported"),
}
#: The translator could not read the PDDL text.
TRANSLATE_INPUT_ERROR = 31
#: Exit codes with which a plan may have been written (plan found, then a limit hit).
PLAN_CODES = frozenset({0, 1, 2, 3})

ALIASES = ("lama-first", "lama")
#: Words of the lines in which Fast Downward's components say what went wrong.
_REASON = re.compile(
    r"no feature|error|not support|unsupported|expected|unknown|could not|invalid", re.I
)
#: Driver bookkeeping lines, never the reason.
_NOISE = ("INFO", "[t=", "Peak memory", "Remove intermediate", "Driver aborting", "Terminating")


def fd_reason(outcome: RunOutcome) -> str:
    """The first line of the log that says what went wrong (else its last line)."""
    lines = [line.strip() for line in outcome.log_text().splitlines()[1:]]
    useful = [line for line in lines if line and not line.startswith(_NOISE)]
    useful = [line for line in useful if "exit code:" not in line]
    for line in useful:
        if _REASON.search(line):
            return line[:200]
    return useful[-1][:200] if useful else "no output"


class FastDownward(ExternalPlanner):
    """Fast Downward with an alias (``lama-first``, ``lama``) or a ``--search`` string."""

    def __init__(
        self,
        *,
        alias: str | None = None,
        search: str | None = None,
        name: str | None = None,
        log_dir: Path | str | None = None,
    ) -> None:
        if alias is not None and search is not None:
            raise InputError("Fast Downward takes an alias or a --search string, not both")
        if alias is not None and alias not in ALIASES:
            raise InputError(f"unknown Fast Downward alias {alias!r} (known: {', '.join(ALIASES)})")
        super().__init__(name or (f"fd-{alias}" if alias else "fd"), log_dir)
        self.alias = alias
        self.search = search

    @property
    def anytime(self) -> bool:
        """Whether the configuration writes a sequence of improving plans."""
        return self.alias == "lama"

    def availability(self) -> Availability:
        """Usable iff the driver of ``up-fast-downward`` is installed."""
        if binaries.fast_downward_driver() is None:
            return Availability(False, "PyPI package up-fast-downward is not installed")
        if self.alias is None and not self.search:
            return Availability(True, "Fast Downward driver found; give a --search string")
        return Availability(True, "Fast Downward driver from up-fast-downward")

    def configuration_error(self) -> str | None:
        """``fd`` without a search string cannot run."""
        if self.alias is None and not (self.search or "").strip():
            return "planner fd needs a --search string (--fd-search)"
        return None

    def command(
        self, domain: Path, problem: Path, scratch: Path, limits: Limits | None = None
    ) -> list[str]:
        """The driver's command line; plans go to ``scratch/sas_plan[.N]``."""
        driver = binaries.fast_downward_driver()
        if driver is None:
            raise InputError("Fast Downward is not installed (PyPI up-fast-downward)")
        argv = [sys.executable, str(driver), "--plan-file", str(scratch / "sas_plan")]
        if self.alias is not None:
            argv += ["--alias", self.alias, str(domain), str(problem)]
        else:
            argv += [str(domain), str(problem), "--search", str(self.search)]
        return argv

    def plan_files(self, domain: Path, problem: Path, scratch: Path) -> Iterable[Path]:
        """``sas_plan``, or ``sas_plan.1``, ``sas_plan.2``, … of an anytime search."""
        return scratch.glob("sas_plan*")

    def chosen_plan(self, run: Finished, stopped: Status | None) -> int | None:
        """The last plan, if FD says it found one, or an anytime search hit a limit."""
        # Numbered plan files (sas_plan.N) come from an anytime search, also a --search one.
        anytime = self.anytime or any(path.name != "sas_plan" for path in run.plan_files)
        code = run.outcome.returncode
        if run.plan_texts and (code in PLAN_CODES or (anytime and stopped is not None)):
            return len(run.plan_texts) - 1
        return None

    def exit_status(self, run: Finished) -> NoPlan | None:
        """The driver's exit-code table; errors quote the component's own reason."""
        code = run.outcome.returncode
        if code not in EXIT_STATUS:
            return None
        status, what = EXIT_STATUS[code]
        if status in (Status.ERROR, Status.UNSUPPORTED):
            what = f"{what}: {fd_reason(run.outcome)}"
        return NoPlan(status, f"{what} (exit {code})")

    def no_plan_message(self, run: Finished, reason: str) -> str:
        """FD exited 0 and wrote no plan."""
        return "exit 0 but no plan file written"

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """Run the driver; if its translator cannot read the text, retry once reformatted."""
        result = super().solve(domain, problem, limits)
        if result.stats.get("returncode") != TRANSLATE_INPUT_ERROR:
            return result
        return self._retry_reformatted(domain.resolve(), problem.resolve(), limits, result)

    def _retry_reformatted(
        self, domain: Path, problem: Path, limits: Limits, first: PlanResult
    ) -> PlanResult:
        """FD's translator rejected the text (the authors' ``?j -joint``, say): if artiplan's
        parser reads it, run FD once more on the same task written by artiplan's writer."""
        from artiplan.pddl.names import ascii_renaming
        from artiplan.pddl.parser import load_domain, load_problem
        from artiplan.pddl.writer import format_domain, format_problem

        try:
            parsed = load_domain(domain)
            task = load_problem(problem, parsed)
        except ArtiplanError:
            return first
        texts = (format_domain(parsed), format_problem(task))
        renaming = ascii_renaming(*texts)
        if renaming is not None:  # both at once: the authors' layout and Unicode names
            texts = (renaming.rename(texts[0]), renaming.rename(texts[1]))
        with tempfile.TemporaryDirectory(prefix="artiplan-fd-reformat-") as scratch:
            files = (Path(scratch) / "domain.pddl", Path(scratch) / "problem.pddl")
            files[0].write_text(texts[0], encoding="utf-8")
            files[1].write_text(texts[1], encoding="utf-8")
            retry = self.run(files, (domain, problem), limits, renaming)
        note = "FD's translator rejected the PDDL text; ran on artiplan's re-formatting of it"
        return dataclasses.replace(
            retry,
            cpu_seconds=first.cpu_seconds + retry.cpu_seconds,
            wall_seconds=first.wall_seconds + retry.wall_seconds,
            peak_memory_mb=max(first.peak_memory_mb, retry.peak_memory_mb),
            message=f"{note}; {retry.message}" if retry.message else note,
            stats={**retry.stats, "reformatted": 1},
        )


def lama_first(*, log_dir: Path | str | None = None) -> FastDownward:
    """``fd-lama-first``: LAMA's first iteration (greedy, FF + landmarks)."""
    return FastDownward(alias="lama-first", log_dir=log_dir)


def lama(*, log_dir: Path | str | None = None) -> FastDownward:
    """``fd-lama``: anytime LAMA; the best (last) plan is returned."""
    return FastDownward(alias="lama", log_dir=log_dir)


def search(*, search: str | None = None, log_dir: Path | str | None = None) -> FastDownward:
    """``fd``: Fast Downward with ``search=`` a free ``--search`` string (checked at solve)."""
    return FastDownward(search=search, log_dir=log_dir)
