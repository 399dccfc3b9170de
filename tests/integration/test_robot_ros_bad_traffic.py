"""The ROS node under bad traffic (issue 11): a ``PoseArray`` with the wrong number of poses
or NaN or infinite values, malformed feedback JSON, feedback for an action not in flight,
and 1,000 messages in one second. The node keeps serving, says ``rejected`` on
``/artiplan/plan_status`` with the topic and the reason, and does not crash. Node and
client run once, inside a private network namespace (loopback only), as the round-trip
test does; each test reads its scenario from that run."""

from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("rclpy", reason="the 'ros' extra (ros-rclpy and friends) is not installed")

pytestmark = [pytest.mark.integration, pytest.mark.ros]

CLIENT = Path(__file__).with_name("ros_bad_traffic_client.py")
INITIAL = [90, 90, 180]
GOAL = [90, 180, 180]


@pytest.fixture(scope="module")
def run() -> dict[str, Any]:
    if shutil.which("unshare") is None or os.geteuid() != 0:
        pytest.fail("the ROS test needs root and unshare(1) for a private network namespace")
    python = shlex.quote(sys.executable)
    node = (f"{python} -m artiplan.cli.main ros --goal {','.join(map(str, GOAL))} --step 90 "
            "--model conditional --planner exact --duration 120")
    client = f"{python} {shlex.quote(str(CLIENT))} {shlex.quote(json.dumps([INITIAL, 90]))}"
    script = (f"ip link set lo up; {node} 2>&1 & NODE=$!; {client}; "
              "if kill -0 $NODE; then echo NODE-ALIVE; fi; kill $NODE; wait $NODE")
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    done = subprocess.run(["unshare", "-n", "sh", "-c", script], capture_output=True,
                          text=True, timeout=240, env=env, check=False)
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    assert lines, f"no client report; stdout={done.stdout!r} stderr={done.stderr[-2000:]!r}"
    report: dict[str, Any] = json.loads(lines[-1])
    report["alive"] = "NODE-ALIVE" in done.stdout
    report["output"] = done.stdout + done.stderr
    return report


def _rejections(report: dict[str, Any], scenario: str) -> list[dict[str, Any]]:
    result = report[scenario]
    assert result["serving"] is True, f"{scenario}: the node stopped serving"
    return [s for s in result["statuses"] if s["status"] == "rejected"]


def test_the_node_survives_all_of_it(run: dict[str, Any]) -> None:
    assert run["planned"] is True
    assert run["alive"], run["output"][-3000:]
    assert "Traceback" not in run["output"]


@pytest.mark.parametrize(("scenario", "reason"), [
    ("too-few-poses", "expected 3 poses (one per link), got 2"),
    ("nan-pose", "pose 2 has a value that is not finite"),
    ("inf-pose", "pose 2 has a value that is not finite"),
])
def test_bad_pose_arrays_are_rejected(run: dict[str, Any], scenario: str, reason: str) -> None:
    rejected = _rejections(run, scenario)
    assert [r["topic"] for r in rejected] == ["link_poses"]
    assert rejected[0]["reason"].startswith(reason)


def test_malformed_feedback_json_is_rejected(run: dict[str, Any]) -> None:
    rejected = _rejections(run, "malformed-json")
    assert [r["topic"] for r in rejected] == ["action_feedback"]
    assert rejected[0]["reason"].startswith("malformed JSON:")


def test_feedback_for_an_action_not_in_flight_is_rejected(run: dict[str, Any]) -> None:
    rejected = _rejections(run, "not-in-flight")
    assert [r["reason"] for r in rejected] == ["action 42 is not in flight (none is)"]


def test_a_flood_of_a_thousand_messages_is_announced_not_echoed(run: dict[str, Any]) -> None:
    rejected = _rejections(run, "flood")
    kinds = {(r["topic"], r["reason"].split(":")[0].split(" (")[0]) for r in rejected}
    assert ("action_feedback", "malformed JSON") in kinds
    assert ("link_poses", "expected 3 poses") in kinds
    # Each reason at most once a second: a handful of statuses, not a thousand.
    assert len(rejected) <= 6
