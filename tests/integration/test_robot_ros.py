"""ROS 2 round trip: the ``artiplan ros`` node and a simulated robot client, both inside a
private network namespace (loopback only) with DDS discovery limited to localhost."""

from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("rclpy", reason="the 'ros' extra (ros-rclpy and friends) is not installed")

pytestmark = [pytest.mark.integration, pytest.mark.ros]

CLIENT = Path(__file__).with_name("ros_robot_client.py")
INITIAL = [90, 90, 180, 180, 90, 90, 0]
GOAL = [90, 180, 180, 90, 90, 90, 0]


def test_plan_dispatch_feedback_replan_round_trip() -> None:
    if shutil.which("unshare") is None or os.geteuid() != 0:
        pytest.fail("the ROS test needs root and unshare(1) for a private network namespace")
    python = shlex.quote(sys.executable)
    node = (
        f"{python} -m artiplan.cli.main ros --goal {','.join(map(str, GOAL))} "
        "--step 90 --model conditional --planner exact --duration 90"
    )
    client = f"{python} {shlex.quote(str(CLIENT))} {shlex.quote(json.dumps([INITIAL, GOAL, 90]))}"
    script = (
        f"ip link set lo up; {node} & NODE=$!; {client}; RC=$?; kill $NODE; wait $NODE; exit $RC"
    )
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"}
    done = subprocess.run(
        ["unshare", "-n", "sh", "-c", script],
        capture_output=True,
        text=True,
        timeout=150,
        env=env,
        check=False,
    )
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    assert lines, f"no client report; stdout={done.stdout!r} stderr={done.stderr[-2000:]!r}"
    report = json.loads(lines[-1])
    assert report["plan"][0] is True
    assert "-angle" in report["plan"][1]  # the plan text, IPC format
    statuses = [s["status"] for s in report["statuses"]]
    assert statuses[0] == "planned"
    assert "replanned" in statuses  # the first action slipped: the node saw it and replanned
    assert statuses[-1] == "goal reached"
    assert report["reached"] is True and report["final_deg"] == GOAL
    assert done.returncode == 0
