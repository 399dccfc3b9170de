"""The real external planners (Fast Downward, LPG, LAPKT) on small generated instances."""

from __future__ import annotations

import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import psutil
import pytest

from artiplan.engines.protocol import Limits, PlanResult, Status
from artiplan.engines.registry import create
from artiplan.formulations import Model
from artiplan.instances import generate_instance, write_instance_files
from artiplan.validate import validate_files

pytestmark = pytest.mark.integration

FIXTURES = Path(__file__).resolve().parent.parent / "fixtures" / "pddl"
LIMITS = Limits(cpu_seconds=60, wall_seconds=120)


def _task(root: Path, model: Model, joints: int, step: int, seed: int) -> tuple[Path, Path]:
    directory = root / f"{model.value}-{joints}-{step}-{seed}"
    if not directory.exists():
        directory.mkdir()
        write_instance_files(generate_instance(model, joints, step, seed), directory)
    return directory / "domain.pddl", directory / "problem.pddl"


@pytest.fixture(scope="module")
def basic_task(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    return _task(tmp_path_factory.mktemp("basic"), Model.BASIC, 3, 90, 7)


@pytest.fixture(scope="module")
def conditional_task(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    return _task(tmp_path_factory.mktemp("conditional"), Model.CONDITIONAL, 3, 90, 7)


def _assert_solved(result: PlanResult, domain: Path, problem: Path) -> None:
    assert result.status is Status.SOLVED, result.message
    assert result.plan is not None and len(result.plan) > 0
    # Independent re-check of what the adapter already validated.
    assert validate_files(domain, problem, result.plan).valid
    assert result.cpu_seconds > 0
    assert result.wall_seconds > 0
    assert result.peak_memory_mb > 0
    assert result.log_path is not None
    first = result.log_path.read_text().splitlines()[0]
    assert first.startswith("$ ") and str(domain) in first


@pytest.mark.parametrize(
    ("name", "options"),
    [
        ("fd-lama-first", {}),
        ("fd-lama", {}),
        ("fd", {"search": "astar(blind())"}),
        ("lpg", {}),
        ("bfws", {}),
        ("siw", {}),
    ],
)
def test_planner_solves_basic_instance(
    name: str, options: dict[str, str], basic_task: tuple[Path, Path]
) -> None:
    domain, problem = basic_task
    _assert_solved(create(name, **options).solve(domain, problem, LIMITS), domain, problem)


@pytest.mark.parametrize("name", ["fd-lama-first", "bfws"])
def test_planner_solves_conditional_instance(
    name: str, conditional_task: tuple[Path, Path]
) -> None:
    domain, problem = conditional_task
    _assert_solved(create(name).solve(domain, problem, LIMITS), domain, problem)


def test_optimal_fd_search_finds_a_plan_no_longer_than_lama(
    basic_task: tuple[Path, Path],
) -> None:
    domain, problem = basic_task
    optimal = create("fd", search="astar(blind())").solve(domain, problem, LIMITS)
    greedy = create("fd-lama-first").solve(domain, problem, LIMITS)
    assert optimal.plan is not None and greedy.plan is not None
    assert len(optimal.plan) <= len(greedy.plan)


def test_lpg_refuses_conditional_effects(conditional_task: tuple[Path, Path]) -> None:
    result = create("lpg").solve(*conditional_task, LIMITS)
    assert result.status is Status.UNSUPPORTED
    assert "conditional effects" in result.message
    assert result.plan is None


@pytest.mark.parametrize("name", ["fd-lama-first", "lpg", "bfws", "siw"])
def test_unreachable_goal_is_unsolvable(name: str) -> None:
    domain = FIXTURES / "arm-basic" / "domain.pddl"
    result = create(name).solve(domain, FIXTURES / "arm-basic" / "unsolvable.pddl", LIMITS)
    assert result.status is Status.UNSOLVABLE, result.message
    assert result.plan is None


@pytest.mark.parametrize("name", ["bfws", "siw"])
def test_lapkt_empty_plan_for_unmet_goals_is_an_incomplete_search(name: str) -> None:
    # LAPKT exits 0 with an empty plan file here: the goal asks j1 for two angles at once.
    domain = FIXTURES / "arm-basic" / "domain.pddl"
    result = create(name).solve(domain, FIXTURES / "arm-basic" / "mutex-goal.pddl", LIMITS)
    # Not a success, and not a proof either: the incomplete search gave up.
    assert result.status is Status.INCOMPLETE
    assert "empty plan" in result.message
    assert "\n" not in result.message


PIGEONS = (FIXTURES / "pigeons" / "domain.pddl", FIXTURES / "pigeons" / "p01.pddl")


def test_fast_downward_incomplete_search_that_gives_up_is_incomplete() -> None:
    # Enforced hill-climbing is incomplete: on three pigeons and two holes FD exits 12.
    result = create("fd", search="ehc(ff())").solve(*PIGEONS, LIMITS)
    assert result.status is Status.INCOMPLETE, result.message
    assert "exit 12" in result.message
    assert result.plan is None
    # A complete search on the same task proves it unsolvable.
    assert create("fd-lama-first").solve(*PIGEONS, LIMITS).status is Status.UNSOLVABLE


def test_solve_exit_code_for_an_incomplete_search(capsys: pytest.CaptureFixture[str]) -> None:
    from artiplan.cli.main import main

    argv = ["solve", "--planner", "siw", "--quiet", *map(str, PIGEONS)]
    assert main(argv) == 6
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "artiplan: incomplete:" in captured.err


@contextmanager
def _descendant_watch() -> Iterator[dict[psutil.Process, str]]:
    """Collect every descendant of this process (and its name) seen while the block runs."""
    seen: dict[psutil.Process, str] = {}
    stop = threading.Event()

    def watch() -> None:
        me = psutil.Process()
        while not stop.is_set():
            try:
                for child in me.children(recursive=True):
                    # A child seen between fork and exec is still named ``python``: keep
                    # the name it has once it runs its program.
                    if seen.get(child, "python") == "python":
                        seen[child] = child.name()
            except psutil.Error:
                pass
            stop.wait(0.02)

    thread = threading.Thread(target=watch, daemon=True)
    thread.start()
    try:
        yield seen
    finally:
        stop.set()
        thread.join()


def _survivors(processes: dict[psutil.Process, str]) -> list[psutil.Process]:
    alive = []
    for proc in processes:
        try:
            if proc.is_running() and proc.status() != psutil.STATUS_ZOMBIE:
                alive.append(proc)
        except psutil.NoSuchProcess:
            continue
    return alive


def test_fast_downward_killed_on_wall_timeout_leaves_no_process(tmp_path: Path) -> None:
    # Blind search on 24 orientations of 6 joints (24^6 states) outlasts a 2 s wall limit.
    domain, problem = _task(tmp_path, Model.BASIC, 6, 15, 3)
    limits = Limits(cpu_seconds=60, wall_seconds=2.0)
    with _descendant_watch() as seen:
        result = create("fd", search="astar(blind())").solve(domain, problem, limits)
    assert result.status is Status.TIMEOUT
    assert 2.0 <= result.wall_seconds < 10.0
    # The driver, and its search child: the kill reached a grandchild.
    assert "downward" in seen.values(), seen
    assert _survivors(seen) == []


def test_fast_downward_cpu_limit_is_timeout(tmp_path: Path) -> None:
    domain, problem = _task(tmp_path, Model.BASIC, 6, 15, 3)
    limits = Limits(cpu_seconds=1, wall_seconds=30)
    result = create("fd", search="astar(blind())").solve(domain, problem, limits)
    assert result.status is Status.TIMEOUT
    assert 0.9 <= result.cpu_seconds <= result.wall_seconds * (psutil.cpu_count() or 1) + 0.1


def test_lama_returns_its_last_and_best_plan(tmp_path: Path) -> None:
    domain, problem = _task(tmp_path, Model.CONDITIONAL, 4, 30, 3)
    lama = create("fd-lama").solve(domain, problem, LIMITS)
    first = create("fd-lama-first").solve(domain, problem, LIMITS)
    _assert_solved(lama, domain, problem)
    assert int(lama.stats["plans_found"]) >= 2
    assert lama.plan is not None and first.plan is not None
    assert len(lama.plan) <= len(first.plan)


def test_lama_stopped_by_the_wall_limit_keeps_its_plan(tmp_path: Path) -> None:
    # LAMA finds a plan for 6 joints at 15° fast, then keeps improving until it is killed.
    domain, problem = _task(tmp_path, Model.BASIC, 6, 15, 3)
    result = create("fd-lama").solve(domain, problem, Limits(cpu_seconds=60, wall_seconds=4))
    _assert_solved(result, domain, problem)
    assert "last plan" in result.message


def test_fast_downward_says_why_it_refuses(conditional_task: tuple[Path, Path]) -> None:
    bad = create("fd", search="astar(nonsense())").solve(*conditional_task, LIMITS)
    assert bad.status is Status.ERROR
    assert "nonsense" in bad.message and "\n" not in bad.message
    # LM-cut has no conditional effects: FD's exit 34 is UNSUPPORTED, with FD's own words.
    lmcut = create("fd", search="astar(lmcut())").solve(*conditional_task, LIMITS)
    assert lmcut.status is Status.UNSUPPORTED
    assert "conditional effects" in lmcut.message


def test_task_with_action_costs_is_solved_and_checked(tmp_path: Path) -> None:
    domain, problem = FIXTURES / "arm-costs" / "domain.pddl", FIXTURES / "arm-costs" / "p01.pddl"
    solved = create("fd-lama-first").solve(domain, problem, LIMITS)
    assert solved.status is Status.SOLVED, solved.message
    assert solved.plan is not None and len(solved.plan) == 2
    short = tmp_path / "short.plan"
    short.write_text("(increase-angle l1 l0 j1 d0 d90)\n")  # j2 never moves
    wrong = create("command", cmd=f"cp {short} {{plan}}").solve(domain, problem, LIMITS)
    assert wrong.status is Status.ERROR
    assert "invalid plan" in wrong.message


def test_task_outside_our_fragment_is_checked_by_val(tmp_path: Path) -> None:
    # Numeric fluents are outside artiplan's PDDL fragment (and FD's): VAL is the referee.
    # (Kept out of tests/fixtures/pddl, whose every task artiplan's parser must read.)
    outside = FIXTURES.parent / "pddl-outside-fragment" / "arm-battery"
    domain, problem = outside / "domain.pddl", outside / "p01.pddl"
    good = tmp_path / "good.plan"
    good.write_text("(increase-angle l1 l0 j1 d0 d90)\n(increase-angle l2 l1 j2 d0 d90)\n")
    solved = create("command", cmd=f"cp {good} {{plan}}").solve(domain, problem, LIMITS)
    assert solved.status is Status.SOLVED, solved.message
    drained = tmp_path / "drained.plan"
    drained.write_text(good.read_text() + "(increase-angle l2 l1 j2 d90 d180)\n")  # battery 0
    wrong = create("command", cmd=f"cp {drained} {{plan}}").solve(domain, problem, LIMITS)
    assert wrong.status is Status.ERROR
    assert "invalid plan (VAL)" in wrong.message


def test_fast_downward_runs_on_reformatted_pddl_when_its_translator_refuses() -> None:
    # `?j -joint` (as in the authors' TERIYAKI domains) is read by artiplan, not by FD.
    domain = FIXTURES / "arm-glued-type" / "domain.pddl"
    problem = FIXTURES / "arm-glued-type" / "p01.pddl"
    result = create("fd-lama-first").solve(domain, problem, LIMITS)
    assert result.status is Status.SOLVED, result.message
    assert result.plan is not None and validate_files(domain, problem, result.plan).valid
    assert result.stats["reformatted"] == 1
    assert "re-formatting" in result.message
