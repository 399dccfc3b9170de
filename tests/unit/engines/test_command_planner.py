"""The command-template planner, with real little programs as planners."""

from __future__ import annotations

import shlex
import sys
import time
from pathlib import Path

import psutil
import pytest

from artiplan.engines.command import CommandPlanner
from artiplan.engines.protocol import Limits, Status
from artiplan.engines.registry import create
from artiplan.errors import InputError

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"
DOMAIN = FIXTURES / "arm-basic" / "domain.pddl"
PROBLEM = FIXTURES / "arm-basic" / "p01.pddl"
GOOD_PLAN = "(increase-angle l1 l0 j1 d0 d90)\n(decrease-angle l2 l1 j2 d0 d270)\n"
LIMITS = Limits(cpu_seconds=20, wall_seconds=20)
PY = shlex.quote(sys.executable)


def _script(tmp_path: Path, name: str, body: str) -> str:
    """A Python script file; returns the command prefix that runs it."""
    path = tmp_path / name
    path.write_text(body)
    return f"{PY} {shlex.quote(str(path))}"


def test_valid_plan_is_solved(tmp_path: Path) -> None:
    writer = _script(
        tmp_path, "ok.py", f"import sys\nopen(sys.argv[1], 'w').write({GOOD_PLAN!r})\n"
    )
    planner = create("command", cmd=f"{writer} {{plan}}", plan_glob=None, search=None)
    result = planner.solve(DOMAIN, PROBLEM, LIMITS)
    assert result.status is Status.SOLVED, result.message
    assert result.plan is not None and len(result.plan) == 2
    assert result.log_path is not None
    assert result.log_path.read_text().splitlines()[0].startswith("$ " + sys.executable)


def test_last_plan_file_in_natural_order_wins(tmp_path: Path) -> None:
    # plan.2 is nonsense; plan.10 is the newest (natural order) and valid.
    writer = _script(
        tmp_path,
        "anytime.py",
        "import sys\n"
        "open(sys.argv[1] + '.2', 'w').write('(fly me to the moon)')\n"
        f"open(sys.argv[1] + '.10', 'w').write({GOOD_PLAN!r})\n",
    )
    result = create("command", cmd=f"{writer} {{plan}}", plan_glob="{plan}.*").solve(
        DOMAIN, PROBLEM, LIMITS
    )
    assert result.status is Status.SOLVED, result.message
    assert result.stats["plans_found"] == 2


def test_placeholders_are_filled_in_each_word(tmp_path: Path) -> None:
    writer = _script(
        tmp_path,
        "dirs.py",
        "import sys, pathlib\n"
        "d, dom, prob = sys.argv[1], sys.argv[2].removeprefix('--domain='), sys.argv[3]\n"
        "assert pathlib.Path(dom).is_file() and pathlib.Path(prob).is_file()\n"
        f"pathlib.Path(d, 'out.sol').write_text({GOOD_PLAN!r})\n",
    )
    planner = CommandPlanner(f"{writer} {{dir}} --domain={{domain}} {{problem}}", plan_glob="*.sol")
    assert planner.command(DOMAIN, PROBLEM, tmp_path)[-2:] == [f"--domain={DOMAIN}", str(PROBLEM)]
    assert planner.solve(DOMAIN, PROBLEM, LIMITS).status is Status.SOLVED


def test_garbage_plan_is_error_with_one_line(tmp_path: Path) -> None:
    writer = _script(
        tmp_path, "garbage.py", "import sys\nopen(sys.argv[1], 'w').write('hello ((( world')\n"
    )
    result = create("command", cmd=f"{writer} {{plan}}").solve(DOMAIN, PROBLEM, LIMITS)
    assert result.status is Status.ERROR
    assert result.plan is None
    assert result.message and "\n" not in result.message


def test_invalid_plan_is_error(tmp_path: Path) -> None:
    wrong = "(increase-angle l1 l0 j1 d90 d180)\n"  # j1 is at d0, not d90
    writer = _script(tmp_path, "wrong.py", f"import sys\nopen(sys.argv[1], 'w').write({wrong!r})\n")
    result = create("command", cmd=f"{writer} {{plan}}").solve(DOMAIN, PROBLEM, LIMITS)
    assert result.status is Status.ERROR
    assert "invalid plan" in result.message
    assert "\n" not in result.message


def test_crashing_planner_is_error(tmp_path: Path) -> None:
    crash = _script(tmp_path, "crash.py", "import ctypes\nctypes.string_at(0)\n")
    result = create("command", cmd=crash).solve(DOMAIN, PROBLEM, LIMITS)
    assert result.status is Status.ERROR
    assert "signal 11" in result.message
    assert "\n" not in result.message


def test_failing_planner_is_error_with_its_last_line(tmp_path: Path) -> None:
    body = "import sys\nprint('cannot parse the domain')\nsys.exit(1)\n"
    fail = _script(tmp_path, "fail.py", body)
    result = create("command", cmd=fail).solve(DOMAIN, PROBLEM, LIMITS)
    assert result.status is Status.ERROR
    assert result.message == "exit 1: cannot parse the domain"


def test_timeout_kills_forked_grandchild(tmp_path: Path) -> None:
    pid_file = tmp_path / "pid"
    forker = _script(
        tmp_path,
        "fork.py",
        "import subprocess, sys, time\n"
        "child = subprocess.Popen(['sleep', '60'])\n"
        f"open({str(pid_file)!r}, 'w').write(str(child.pid))\n"
        "time.sleep(60)\n",
    )
    result = create("command", cmd=forker).solve(
        DOMAIN, PROBLEM, Limits(cpu_seconds=20, wall_seconds=1.0)
    )
    assert result.status is Status.TIMEOUT
    grandchild = int(pid_file.read_text())
    deadline = time.monotonic() + 2
    while psutil.pid_exists(grandchild) and time.monotonic() < deadline:
        try:
            if psutil.Process(grandchild).status() == psutil.STATUS_ZOMBIE:
                break
        except psutil.NoSuchProcess:
            break
        time.sleep(0.05)
    alive = psutil.pid_exists(grandchild) and psutil.Process(grandchild).status() != "zombie"
    assert not alive


def test_missing_program_is_unusable() -> None:
    planner = create("command", cmd="no-such-planner-xyz -o {plan}")
    assert not planner.availability().usable  # type: ignore[attr-defined]
    with pytest.raises(InputError, match="needs a command template"):
        create("command").solve(DOMAIN, PROBLEM, LIMITS)  # the user's error, not a failure


def test_bad_template_is_input_error() -> None:
    with pytest.raises(InputError):
        create("command", cmd="probe 'unclosed")
    with pytest.raises(InputError):
        create("command", cmd="probe", search="astar(blind())")
