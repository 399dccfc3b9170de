"""The built-in planner's limits: CPU seconds by default, a wall limit on request, and a
default memory limit."""

from __future__ import annotations

from pathlib import Path

from artiplan.engines.builtin import DEFAULT_MEMORY_SHARE, BuiltinPlanner, search_limits_for
from artiplan.engines.protocol import Limits, Status
from artiplan.search.common import Clock
from artiplan.usage import physical_memory_mb

FIXTURES = Path(__file__).parents[2] / "fixtures" / "pddl"


def test_cpu_limit_counts_cpu_seconds_with_the_wall_limit_on_top() -> None:
    limits = search_limits_for(Limits(cpu_seconds=7.0, wall_seconds=20.0), 100.0, 3.0)
    assert limits.clock is Clock.CPU and limits.seconds == 7.0 and limits.started == 3.0
    assert limits.wall_seconds == 20.0 and limits.wall_started == 100.0


def test_wall_limit_alone_counts_wall_seconds() -> None:
    limits = search_limits_for(Limits(cpu_seconds=None, wall_seconds=4.0), 100.0, 3.0)
    assert limits.clock is Clock.WALL and limits.seconds == 4.0 and limits.started == 100.0


def test_default_memory_limit_is_a_share_of_the_machine() -> None:
    physical = physical_memory_mb()
    limits = search_limits_for(Limits(cpu_seconds=1.0), 0.0, 0.0)
    if physical is None:
        assert limits.memory_mb is None
    else:
        assert limits.memory_mb == DEFAULT_MEMORY_SHARE * physical < physical
    assert search_limits_for(Limits(memory_mb=123), 0.0, 0.0).memory_mb == 123


def test_general_task_solved_by_lama_first_iteration() -> None:
    planner = BuiltinPlanner()
    result = planner.solve(FIXTURES / "depot-typed" / "domain.pddl",
                           FIXTURES / "depot-typed" / "p01.pddl", Limits(cpu_seconds=60.0))
    assert result.status is Status.SOLVED and result.plan is not None
    assert int(result.stats["landmarks"]) > 0  # the first phase was LAMA's


def test_tiny_memory_limit_is_a_memout_while_grounding() -> None:
    result = BuiltinPlanner().solve(FIXTURES / "cap-simplified" / "domain.pddl",
                                    FIXTURES / "cap-simplified" / "p01.pddl",
                                    Limits(cpu_seconds=60.0, memory_mb=1))
    assert result.status is Status.MEMOUT


def test_cpu_budget_times_out_once_the_cpu_seconds_are_spent() -> None:
    import time

    from artiplan.search.common import Budget, SearchLimits, SearchStatus, no_progress

    spent = Budget(SearchLimits(0.5, clock=Clock.CPU, started=time.process_time() - 1.0),
                   no_progress, "test")
    assert spent.exceeded() is SearchStatus.TIMEOUT
    fresh = Budget(SearchLimits(60.0, clock=Clock.CPU), no_progress, "test")
    assert all(fresh.exceeded() is None for _ in range(200))


def test_anytime_flag_improves_to_a_proved_optimum(tmp_path: Path) -> None:
    from artiplan.cli.main import main

    plan = tmp_path / "plan"
    code = main(["solve", str(FIXTURES / "depot-typed" / "domain.pddl"),
                 str(FIXTURES / "depot-typed" / "p01.pddl"), "--anytime", "--quiet",
                 "--timeout", "60", "-o", str(plan)])
    assert code == 0
    assert "; cost = 6 (optimal)" in plan.read_text(encoding="utf-8")
