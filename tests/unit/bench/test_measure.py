"""One way of timing a planner: its own whole process, builtin included; medians in-process."""

from __future__ import annotations

from pathlib import Path

from artiplan.bench.measure import median_times, runs_in_this_interpreter, solve_whole_process
from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.formulations import Model
from artiplan.instances import generate_instance, write_instance_files


def test_the_python_planners_run_in_this_interpreter_and_fd_does_not() -> None:
    assert runs_in_this_interpreter(create("builtin"))
    assert runs_in_this_interpreter(create("exact"))
    assert not runs_in_this_interpreter(create("fd-lama-first"))


def test_builtin_runs_as_artiplan_solve_with_its_own_figures(tmp_path: Path) -> None:
    instance = generate_instance(Model.CONDITIONAL, 3, 90, 1)
    folder = write_instance_files(instance, tmp_path / "task")
    limits = Limits(cpu_seconds=20.0, wall_seconds=150.0)
    result = solve_whole_process("builtin", folder / "domain.pddl", folder / "problem.pddl",
                                 limits, {"search": "astar"})
    assert result.status is Status.SOLVED and result.plan is not None
    assert result.optimal  # astar proves it: the option reached the planner
    # The child's own process: start-up and imports included, far above 0.
    assert result.cpu_seconds > 0.02 and result.wall_seconds >= result.cpu_seconds * 0.5
    assert result.peak_memory_mb > 5.0


def test_a_planner_stopped_by_its_limit_is_a_timeout(tmp_path: Path) -> None:
    instance = generate_instance(Model.CONDITIONAL, 14, 10, 1)
    folder = write_instance_files(instance, tmp_path / "task")
    result = solve_whole_process("builtin", folder / "domain.pddl", folder / "problem.pddl",
                                 Limits(cpu_seconds=0.2, wall_seconds=30.0), {})
    assert result.status is Status.TIMEOUT and result.plan is None


def test_median_times_calls_the_function_once_per_repeat() -> None:
    calls: list[int] = []
    medians = median_times(lambda: calls.append(sum(range(10_000))), 5)
    assert len(calls) == 5
    assert medians.wall >= 0.0 and medians.cpu >= 0.0
