"""The ROS 2 nodes as separate processes (``artiplan ros up``) driven by a client that
uses only ``artiplan_interfaces`` and the documented names, inside a private network
namespace (loopback only) with DDS discovery limited to localhost (issue 18, item 5).

One kinematic bring-up serves the task (the perception process killed after the first
dispatch, restarted, the task still reaching its goal with the knowledge base's history
intact), the cancel, the bad traffic, and the SIGTERM at the end; one physics bring-up
(``slow``) reaches the goal through MuJoCo and shows the camera."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("rclpy", reason="the 'ros' extra (ros-rclpy and friends) is not installed")
pytest.importorskip("artiplan_interfaces", reason="the ROS 2 interfaces are not built "
                                                  "(make setup)")

pytestmark = [pytest.mark.integration, pytest.mark.ros]

DRIVER = Path(__file__).parent / "ros" / "bringup.py"
SEVEN = 7


def bring_up(spec: dict[str, Any], timeout: float) -> dict[str, Any]:
    if shutil.which("unshare") is None or os.geteuid() != 0:
        pytest.fail("the ROS tests need root and unshare(1) for a private network namespace")
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "MUJOCO_GL": "egl"}
    script = f"ip link set lo up; exec {sys.executable} {DRIVER} '{json.dumps(spec)}'"
    done = subprocess.run(["unshare", "-n", "sh", "-c", script], capture_output=True,
                          text=True, timeout=timeout, env=env, check=False)
    lines = [line for line in done.stdout.splitlines() if line.startswith("{")]
    assert lines, f"no report; stdout={done.stdout[-2000:]!r} stderr={done.stderr[-3000:]!r}"
    report: dict[str, Any] = json.loads(lines[-1])
    report["output"] = "\n".join(report["up_output"])
    return report


def scenario(report: dict[str, Any], name: str) -> dict[str, Any]:
    found = [r for r in report["results"] if r["scenario"] == name]
    assert found and found[0]["report"] is not None, (found, report["output"][-3000:])
    result: dict[str, Any] = found[0]["report"]
    return result


@pytest.fixture(scope="module")
def bag(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("ros") / "bag"


@pytest.fixture(scope="module")
def kinematic(bag: Path) -> dict[str, Any]:
    spec = {"up": ["--backend", "kinematic", "--preset", "seven-stiff", "--camera-rate", "2",
                   "--bag", str(bag)],
            "scenarios": [["task", "--kill-perception"], ["bad", SEVEN], ["cancel"]]}
    return bring_up(spec, timeout=600)


def test_the_nodes_come_up_in_order_and_say_so_once(kinematic: dict[str, Any]) -> None:
    assert kinematic["ready"], kinematic["output"][-3000:]
    ready = [line for line in kinematic["up_output"] if "ros up: ready" in line]
    assert len(ready) == 1
    assert "world, perception, knowledge, planner, executive" in ready[0]


def test_execute_task_reaches_the_goal_though_perception_died(
        kinematic: dict[str, Any]) -> None:
    task = scenario(kinematic, "task")
    assert task["killed"] is True
    assert task["success"] is True and task["outcome"] == 0, task
    assert task["final_error_deg"] < 10
    assert "node perception died" in kinematic["output"]
    assert "node perception is active again" in kinematic["output"]
    # Feedback: planned (0), dispatched (1) and achieved (2) were all announced.
    assert {0, 1, 2} <= set(task["events"])
    # Nothing lost from the knowledge base: its history grew across the restart.
    assert task["history_after"] > task["history_before"] >= 1
    assert task["accepted"] >= 1 and task["problem_ok"]
    assert task["joint_states"] > 0 and task["object_states"] > 0


def test_a_cancel_aborts_the_task_cleanly(kinematic: dict[str, Any]) -> None:
    cancel = scenario(kinematic, "cancel")
    assert cancel["accepted"] is True
    assert cancel["outcome"] == 6, cancel  # OUTCOME_ABORTED
    assert cancel["success"] is False
    assert cancel["status"] == 5  # GoalStatus.STATUS_CANCELED


def test_bad_messages_are_rejected_with_a_reason_and_every_node_stays_up(
        kinematic: dict[str, Any]) -> None:
    bad = scenario(kinematic, "bad")
    out = kinematic["output"]
    assert bad["update_accepted"] is False
    assert bad["update_report"][0].startswith("rejected: expected 7 links, got 6")
    assert bad["plan_status"] == 5 and "unknown planner" in bad["plan_message"]
    assert bad["reach_reachable"] is False
    assert bad["manipulate_outcome"] == 8  # OUTCOME_REJECTED
    assert "joint 99" in bad["manipulate_message"]
    # A slide on a malformed estimate or with an unknown arm is refused; a good one is
    # answered (the kinematic world, as in process, cannot slide: nothing moves).
    short, elbow, good = bad["slide"]
    assert short["outcome"] == 8 and "expected 7 links" in short["message"], short
    assert elbow["outcome"] == 8 and "unknown arm" in elbow["message"], elbow
    assert good["slid"] is False and "cannot slide" in good["message"], good
    assert bad["task_outcome"] == 8 and "expected 7 goal angles" in bad["task_reason"]
    # Each node's rejection is logged ("rejected on …"), but under load a node's log line
    # does not always reach ros up's output before the end: the replies above are checked.
    # A flood of 50 is announced at most once a second by each listener (a few seconds on
    # a loaded machine), not echoed 50 times.
    assert out.count("object_state: expected 7 links") <= 10
    assert "died" not in out.replace("node perception died", "")
    assert "Traceback" not in out


def test_sigterm_leaves_no_process(kinematic: dict[str, Any]) -> None:
    assert kinematic["children"] >= 5
    assert kinematic["left"] == []
    assert kinematic["up_exit"] == 0


def test_the_bag_opens_with_rosbags_and_holds_the_typed_messages(
        kinematic: dict[str, Any], bag: Path) -> None:
    from rosbags.rosbag2 import Reader

    from artiplan.ros.bag import typestore

    assert kinematic["ready"]
    store = typestore()
    with Reader(bag) as reader:
        topics = {c.topic: c.msgtype for c in reader.connections}
        assert topics["/artiplan/object_state"] == "artiplan_interfaces/msg/ObjectState"
        assert topics["/artiplan/joint_states"] == "sensor_msgs/msg/JointState"
        assert "/clock" in topics
        states = [store.deserialize_cdr(data, c.msgtype)
                  for c, _, data in reader.messages()
                  if c.topic == "/artiplan/object_state"]
    assert len(states) > 3
    assert all(len(s.links) == SEVEN for s in states[:3])
    assert {s.links[0].name for s in states} == {"l1"}


@pytest.mark.slow
def test_physics_reaches_the_goal_and_publishes_the_camera() -> None:
    spec = {"up": ["--backend", "physics", "--preset", "seven-stiff", "--camera-rate", "0"],
            "scenarios": [["camera"], ["stop-step"], ["task"]], "ready_seconds": 180,
            "stop": "ctrl-c"}
    report = bring_up(spec, timeout=600)
    task = scenario(report, "task")
    assert task["success"] is True, (task.get("reason"), task, report["output"][-3000:])
    camera = scenario(report, "camera")
    assert camera["frames"] is True
    assert (camera["color_encoding"], camera["depth_encoding"]) == ("rgb8", "32FC1")
    assert camera["frame_id"] == "overhead_optical_frame"
    # K from the field of view: fx = fy, the principal point at the image's centre.
    k = camera["k"]
    assert k[0] == pytest.approx(k[4]) and k[2] == pytest.approx(camera["width"] / 2 - 0.5)
    # The depth camera: its own frame and pinhole, the sensor's 848 × 480, 1.5 m over the
    # table top (less where an object or arm is in the way, the noise a few millimetres).
    assert camera["depth_frame_id"] == "depth_optical_frame"
    assert camera["depth_size"] == [848, 480]
    dk = camera["depth_k"]
    assert dk[0] == pytest.approx(dk[4]) and dk[2] == pytest.approx(848 / 2 - 0.5)
    assert 1.0 < camera["depth_centre"] <= 1.52 and camera["depth_min"] > 0.28
    # A Manipulate goal cancelled at its first feedback (the approach): the step stops at
    # the next phase boundary before the rotation, the hands open and the arms retreat;
    # each phase's feedback came live, before the result. (A cancel that reached the world
    # only once the rotation had begun lets it end: the outcome is then the rotation's.)
    stop = scenario(report, "stop-step")
    assert stop["reachable"] is True, stop
    assert stop["status"] == 5, stop  # GoalStatus.STATUS_CANCELED
    phases = stop["phases"]
    assert phases[0] == 0 and phases[-1] == 5 and 4 in phases, stop  # approach … retreat
    assert stop["outcome"] == (7 if 3 not in phases else 0), stop  # OUTCOME_ABORTED
    # Ctrl-C (SIGINT to the whole group, nodes included) ends it as cleanly as SIGTERM.
    assert report["up_exit"] == 0, report["output"][-3000:]
    assert "Traceback" not in report["output"], report["output"][-3000:]
    assert report["left"] == []
