"""The ``exact`` planner: a provably optimal plan of a commutative task.

It recognises the task (:func:`artiplan.exact.solve.solve_task`: the paper's chain on the
lifted PDDL, else the class on the ground task), solves it exactly, and validates the plan
with :mod:`artiplan.validate` before reporting SOLVED. An instance.json may stand in for
the problem (or the domain).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import (
    ArtiplanError,
    InternalError,
    NotArticulatedError,
    SizeLimitError,
    UnsolvableError,
)
from artiplan.plan import Plan
from artiplan.usage import peak_memory_mb

if TYPE_CHECKING:
    from artiplan.pddl.syntax import Domain, Problem

#: Longest the ground route's reachability fixpoint may run (the limits may say less).
GROUND_SECONDS = 60.0


def optimal_comment(plan: Plan, cost: int | None = None) -> str:
    """The IPC cost line of an optimal plan: ``; cost = N (optimal)`` (N: length by default)."""
    return f"; cost = {len(plan) if cost is None else cost} (optimal)"


@dataclass(frozen=True, slots=True)
class _Solved:
    plan: Plan
    stats: dict[str, float | int | str]
    cost: int | None = None


def _load(domain: Path, problem: Path) -> tuple[Domain, Problem]:
    """The parsed task; an instance.json stands in for either file (as in ``solve``)."""
    from artiplan.pddl.parser import load_domain, load_problem, parse_domain, parse_problem

    json = [p for p in (problem, domain) if Path(p).suffix.lower() == ".json"]
    if not json:
        parsed = load_domain(domain)
        return parsed, load_problem(problem, parsed)
    # Imported here: a PDDL task does not need the instance modules (start-up time).
    from artiplan.instances.files import load_task, task_texts
    from artiplan.instances.spatial import SpatialInstance

    instance = load_task(json[0])
    if isinstance(instance, SpatialInstance):
        raise NotArticulatedError(
            "a 3D task: rotations in space do not commute (docs/explanation/spatial.md says "
            "how its optima are found)", file=str(json[0]))
    # Through the PDDL, not the instance's fields: whatever the instance adds to its task
    # is then seen by the recogniser, which refuses what is outside the class.
    domain_text, problem_text = task_texts(instance)
    parsed = (
        load_domain(domain) if Path(domain).suffix.lower() != ".json"
        else parse_domain(domain_text, f"{json[0]} (domain)")
    )
    return parsed, parse_problem(problem_text, f"{json[0]} (problem)", parsed)


def _solve(domain: Path, problem: Path, deadline: float) -> _Solved:
    from artiplan.exact.solve import solve_task
    from artiplan.validate import validate

    start = time.perf_counter()
    parsed_domain, parsed_problem = _load(domain, problem)
    parsed = time.perf_counter()
    solution = solve_task(parsed_domain, parsed_problem, deadline)
    solved = time.perf_counter()
    report = validate(parsed_domain, parsed_problem, solution.plan)
    if not report.valid:
        first = report.to_text().strip().splitlines()
        raise InternalError(f"exact plan rejected by the validator: {first[0] if first else ''}")
    stats: dict[str, float | int | str] = {
        **solution.stats,
        "route": solution.route.value,
        "parse_seconds": parsed - start,
        "solve_seconds": solved - parsed,
        "validate_seconds": time.perf_counter() - solved,
    }
    return _Solved(solution.plan, stats, solution.cost)


class ExactPlanner:
    """Optimal plans of commutative tasks; tasks outside the class are UNSUPPORTED.

    ``limits`` only bound the ground route's grounding (with :data:`GROUND_SECONDS`): the
    chain route's DP needs milliseconds even for 1000 joints, the group search has its own
    size limit, and parsing and validation are linear in the task size.
    """

    @property
    def name(self) -> str:
        """``exact``."""
        return "exact"

    def availability(self) -> Availability:
        """Always usable: pure Python."""
        return Availability(True, "pure Python, always available")

    def solve(self, domain: Path, problem: Path, limits: Limits) -> PlanResult:
        """The shortest plan, validated; never raises (failures become a status)."""
        wall, cpu = time.perf_counter(), time.process_time()
        budget = min(
            [GROUND_SECONDS]
            + [s for s in (limits.cpu_seconds, limits.wall_seconds) if s is not None]
        )
        status, plan, message = Status.ERROR, None, ""
        stats: dict[str, float | int | str] = {}
        try:
            solved = _solve(domain, problem, wall + budget)
            status, plan, stats = Status.SOLVED, solved.plan, solved.stats
            stats |= {"plan_length": len(plan), "comment": optimal_comment(plan, solved.cost)}
            message = f"optimal plan of {len(plan)} steps"
        except NotArticulatedError as exc:
            status, message = Status.UNSUPPORTED, str(exc)
        except SizeLimitError as exc:
            status, message = Status.UNSUPPORTED, f"too large for the exact solver: {exc}"
        except UnsolvableError as exc:
            status, message = Status.UNSOLVABLE, str(exc)
        except ArtiplanError as exc:
            message = str(exc)
        except OSError as exc:
            message = f"{exc.filename}: {exc.strerror}" if exc.filename else str(exc)
        return PlanResult(
            status,
            self.name,
            plan=plan,
            cpu_seconds=time.process_time() - cpu,
            wall_seconds=time.perf_counter() - wall,
            peak_memory_mb=peak_memory_mb(),
            message=message,
            stats=stats,
            optimal=status is Status.SOLVED,
        )
