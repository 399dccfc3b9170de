"""The ``exact`` planner: the provably shortest plan of an articulated-object task.

It recognises the chain in the PDDL (:func:`artiplan.exact.recognise`), solves the model's
dynamic programme, writes the ground plan and validates it with :mod:`artiplan.validate`
before reporting SOLVED. An instance.json may stand in for the problem (or the domain).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from artiplan.engines.protocol import Availability, Limits, PlanResult, Status
from artiplan.errors import ArtiplanError, InternalError, NotArticulatedError, UnsolvableError
from artiplan.plan import Plan
from artiplan.usage import peak_memory_mb


def optimal_comment(plan: Plan) -> str:
    """The IPC cost line of an optimal plan: ``; cost = N (optimal)``."""
    return f"; cost = {len(plan)} (optimal)"


@dataclass(frozen=True, slots=True)
class _Solved:
    plan: Plan
    stats: dict[str, float | int | str]


def _solve_pddl(domain: Path, problem: Path) -> _Solved:
    from artiplan.exact import chain_plan, recognise
    from artiplan.pddl.parser import load_domain, load_problem
    from artiplan.validate import validate

    start = time.perf_counter()
    parsed_domain = load_domain(domain)
    parsed_problem = load_problem(problem, parsed_domain)
    parsed = time.perf_counter()
    chain = recognise(parsed_domain, parsed_problem)
    plan = chain_plan(chain)
    solved = time.perf_counter()
    report = validate(parsed_domain, parsed_problem, plan)
    if not report.valid:
        first = report.to_text().strip().splitlines()
        raise InternalError(f"exact plan rejected by the validator: {first[0] if first else ''}")
    stats: dict[str, float | int | str] = {
        "model": chain.model.value,
        "variant": chain.variant.value if chain.variant else "any",
        "joints": len(chain.joints),
        "orientations": chain.size,
        "parse_seconds": parsed - start,
        "solve_seconds": solved - parsed,
        "validate_seconds": time.perf_counter() - solved,
    }
    return _Solved(plan, stats)


def _solve_instance(path: Path) -> _Solved:
    from artiplan.exact import chain_plan, instance_chain
    from artiplan.formulations import domain_pddl, problem_pddl
    from artiplan.instances import load_instance
    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.validate import validate

    instance = load_instance(path)
    start = time.perf_counter()
    chain = instance_chain(instance)
    plan = chain_plan(chain)
    solved = time.perf_counter()
    domain = parse_domain(domain_pddl(instance.model, instance.variant), f"{path} (domain)")
    problem = parse_problem(problem_pddl(instance), f"{path} (problem)", domain)
    if not validate(domain, problem, plan).valid:
        raise InternalError(f"exact plan for {path} rejected by the validator")
    stats: dict[str, float | int | str] = {
        "model": instance.model.value,
        "variant": instance.variant.value,
        "joints": instance.obj.joints,
        "orientations": instance.grid.size,
        "solve_seconds": solved - start,
        "validate_seconds": time.perf_counter() - solved,
    }
    return _Solved(plan, stats)


class ExactPlanner:
    """Optimal plans for articulated chains in O(n·g²); other tasks are UNSUPPORTED.

    ``limits`` are not enforced: the dynamic programme needs milliseconds even for
    1000 joints, and parsing and validation are linear in the task size.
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
        del limits  # see the class docstring
        wall, cpu = time.perf_counter(), time.process_time()
        status, plan, message = Status.ERROR, None, ""
        stats: dict[str, float | int | str] = {}
        try:
            json = [p for p in (problem, domain) if Path(p).suffix.lower() == ".json"]
            solved = _solve_instance(Path(json[0])) if json else _solve_pddl(domain, problem)
            status, plan, stats = Status.SOLVED, solved.plan, solved.stats
            stats |= {"plan_length": len(plan), "comment": optimal_comment(plan)}
            message = f"optimal plan of {len(plan)} steps"
        except NotArticulatedError as exc:
            status, message = Status.UNSUPPORTED, str(exc)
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
