"""A client written as a user outside the project would: rclpy, the standard messages and
``artiplan_interfaces`` only, the documented names (docs/ros.md). It runs inside the
tests' network namespace while ``artiplan ros up`` runs there, and prints one JSON line.

``python outside_client.py SCENARIO`` with SCENARIO one of ``task`` (ExecuteTask to the
end, reading joint states and object states meanwhile; with ``--kill-perception PID`` the
perception process is killed after the first dispatch), ``cancel`` (cancel after the first
dispatch), ``stop-step`` (a Manipulate goal cancelled at its first phase), ``bad`` (a malformed
or foreign message on every input), ``camera`` (one colour frame, one depth frame, their
camera_info).
"""

from __future__ import annotations

import json
import math
import os
import signal
import sys
import threading
import time
from typing import Any

import rclpy
from artiplan_interfaces.action import ExecuteTask, Manipulate, Slide
from artiplan_interfaces.msg import LinkState, ObjectState, PlanStep
from artiplan_interfaces.srv import (
    Capture,
    GetHistory,
    GetProblem,
    KnowledgeUpdate,
    Plan,
    Reach,
)
from rclpy.action import ActionClient
from rclpy.executors import MultiThreadedExecutor
from sensor_msgs.msg import CameraInfo, Image, JointState
from std_msgs.msg import String

NS = "/artiplan"


class SafeActionClient(ActionClient):
    """rclpy's ActionClient, made while this client's executor spins in its thread: rclpy
    joins the wait set before making the lock ``take_data`` uses (ros2/rclpy#1589), so the
    lock is made first, as any user's client spun in the background has to."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self._lock = threading.Lock()
        super().__init__(*args, **kwargs)


class Client:
    def __init__(self) -> None:
        rclpy.init()
        self.node = rclpy.create_node("outside_client")
        self.executor = MultiThreadedExecutor(num_threads=3)
        self.executor.add_node(self.node)
        self.spinner = threading.Thread(target=self.executor.spin, daemon=True)
        self.spinner.start()
        self.seen: dict[str, int] = {}
        self.last: dict[str, Any] = {}

    def listen(self, msg_type: Any, name: str) -> None:
        def heard(msg: Any) -> None:
            self.seen[name] = self.seen.get(name, 0) + 1
            self.last[name] = msg

        self.node.create_subscription(msg_type, name, heard, 10)

    def call(self, srv: Any, name: str, request: Any, timeout: float = 30.0) -> Any:
        client = self.node.create_client(srv, name)
        if not client.wait_for_service(timeout_sec=timeout):
            return None
        future = client.call_async(request)
        end = time.monotonic() + timeout
        while not future.done() and time.monotonic() < end:
            time.sleep(0.02)
        return future.result()

    def history_total(self) -> int:
        answer = self.call(GetHistory, f"{NS}/knowledge/history", GetHistory.Request(last=1))
        return -1 if answer is None else int(answer.total)

    def first_perception(self, timeout: float = 30.0) -> int:
        """The history size once the knowledge base holds a perception: the nodes come up
        together, so the first one may still be on its way when the client starts."""
        end = time.monotonic() + timeout
        total = self.history_total()
        while total < 1 and time.monotonic() < end:
            time.sleep(0.1)
            total = self.history_total()
        return total

    def task(self, goal: ExecuteTask.Goal, on_dispatch: Any = None) -> dict[str, Any]:
        client = SafeActionClient(self.node, ExecuteTask, f"{NS}/execute_task")
        assert client.wait_for_server(timeout_sec=60.0), "no executive"
        events: list[int] = []
        dispatched = threading.Event()

        def feedback(message: Any) -> None:
            events.append(int(message.feedback.event))
            if message.feedback.event == ExecuteTask.Feedback.EVENT_DISPATCHED:
                dispatched.set()

        sent = client.send_goal_async(goal, feedback_callback=feedback)
        while not sent.done():
            time.sleep(0.02)
        handle = sent.result()
        if not handle.accepted:
            return {"accepted": False}
        result_future = handle.get_result_async()
        if on_dispatch is not None:
            while not dispatched.wait(0.05) and not result_future.done():
                pass
            if dispatched.is_set():
                on_dispatch(handle)
        while not result_future.done():
            time.sleep(0.05)
        answer = result_future.result()
        r = answer.result
        return {"accepted": True, "status": int(answer.status), "success": bool(r.success),
                "outcome": int(r.outcome), "reason": r.reason, "actions": int(r.actions),
                "replans": int(r.replans), "final_error_deg": float(r.final_error_deg),
                "events": events}


def scenario_task(c: Client, kill: int | None) -> dict[str, Any]:
    c.listen(JointState, f"{NS}/joint_states")
    c.listen(ObjectState, f"{NS}/object_state")
    before = c.first_perception()
    killed: list[bool] = []

    def kill_perception(handle: Any) -> None:
        del handle
        if kill is not None:
            os.kill(kill, signal.SIGKILL)
            killed.append(True)

    out = c.task(ExecuteTask.Goal(), kill_perception)
    problem = c.call(GetProblem, f"{NS}/knowledge/problem", GetProblem.Request())
    history = c.call(GetHistory, f"{NS}/knowledge/history", GetHistory.Request())
    out.update(
        killed=bool(killed), history_before=before,
        history_after=int(history.total) if history else -1,
        accepted=sum(r.accepted for r in history.records) if history else -1,
        joint_states=c.seen.get(f"{NS}/joint_states", 0),
        object_states=c.seen.get(f"{NS}/object_state", 0),
        problem_ok=bool(problem and problem.success and "(:init" in problem.problem_pddl),
    )
    return out


def scenario_cancel(c: Client) -> dict[str, Any]:
    """A goal two bends away from where the object lies, cancelled at the first dispatch."""
    name = f"{NS}/object_state"
    c.listen(ObjectState, name)
    end = time.monotonic() + 30
    while name not in c.last and time.monotonic() < end:
        time.sleep(0.05)
    angles = [90.0 * round(a / 90.0) for a in c.last[name].joint_angles_deg]
    angles[-1] += 90.0
    angles[-2] -= 90.0
    goal = ExecuteTask.Goal(goal_angles_deg=angles)
    return c.task(goal, lambda handle: handle.cancel_goal_async())


def bad_state(links: int) -> ObjectState:
    msg = ObjectState()
    msg.links = [LinkState(name=f"l{i}", seen=True) for i in range(1, links + 1)]
    return msg


def scenario_bad(c: Client, joints: int) -> dict[str, Any]:
    out: dict[str, Any] = {}
    short = c.node.create_publisher(ObjectState, f"{NS}/object_state", 10)
    tags = c.node.create_publisher(ObjectState, f"{NS}/world/tags", 10)
    truth = c.node.create_publisher(ObjectState, f"{NS}/world/truth", 10)
    foreign = c.node.create_publisher(String, f"{NS}/object_state_foreign", 10)
    image = c.node.create_publisher(Image, f"{NS}/overhead/color", 10)
    time.sleep(1.0)  # discovery
    nan = bad_state(joints)
    nan.links[1].orientation_deg = math.nan
    for _ in range(50):  # a small flood: announced, not echoed
        short.publish(bad_state(joints - 1))
        tags.publish(nan)
        truth.publish(bad_state(joints + 2))
        foreign.publish(String(data="{not json"))
        image.publish(Image(encoding="bgr8", width=2, height=2, step=6, data=bytes(12)))
    time.sleep(0.5)
    update = c.call(KnowledgeUpdate, f"{NS}/knowledge/update",
                    KnowledgeUpdate.Request(state=bad_state(joints - 1)))
    out["update_accepted"] = bool(update.accepted) if update else None
    out["update_report"] = list(update.report) if update else None
    plan = c.call(Plan, f"{NS}/plan", Plan.Request(planner="no-such-planner"))
    out["plan_status"] = int(plan.status) if plan else None
    out["plan_message"] = plan.message if plan else None
    bad_step = PlanStep(joint=99, rotation_deg=90.0)
    reach = c.call(Reach, f"{NS}/world/reach",
                   Reach.Request(step=bad_step, estimate=bad_state(joints),
                                 available_arms=["left", "right"]))
    out["reach_reachable"] = bool(reach.reachable) if reach else None
    manip = SafeActionClient(c.node, Manipulate, f"{NS}/manipulate")
    assert manip.wait_for_server(timeout_sec=30.0)
    sent = manip.send_goal_async(Manipulate.Goal(step=bad_step, estimate=bad_state(joints),
                                                 turn_arm="left"))
    while not sent.done():
        time.sleep(0.02)
    result = sent.result().get_result_async()
    while not result.done():
        time.sleep(0.02)
    out["manipulate_outcome"] = int(result.result().result.outcome)
    out["manipulate_message"] = result.result().result.message
    out["slide"] = [_slide(c, bad_state(joints - 1), ["left", "right"]),
                    _slide(c, bad_state(joints), ["left", "elbow"]),
                    _slide(c, bad_state(joints), ["left", "right"])]
    task = c.task(ExecuteTask.Goal(goal_angles_deg=[90.0, 45.0]))
    out["task_outcome"] = task.get("outcome")
    out["task_reason"] = task.get("reason")
    out["history_total"] = c.history_total()
    return out


def _slide(c: Client, estimate: ObjectState, arms: list[str]) -> dict[str, Any]:
    """A Slide goal to its result: slid, outcome and message."""
    client = SafeActionClient(c.node, Slide, f"{NS}/slide")
    assert client.wait_for_server(timeout_sec=30.0)
    sent = client.send_goal_async(Slide.Goal(estimate=estimate, available_arms=arms,
                                             action_number=1))
    while not sent.done():
        time.sleep(0.02)
    result = sent.result().get_result_async()
    while not result.done():
        time.sleep(0.02)
    answer = result.result().result
    return {"slid": bool(answer.slid), "outcome": int(answer.outcome),
            "message": answer.message}


def scenario_camera(c: Client) -> dict[str, Any]:
    names = [f"{NS}/overhead/color", f"{NS}/overhead/camera_info", f"{NS}/depth/depth",
             f"{NS}/depth/camera_info"]
    for name, kind in zip(names, (Image, CameraInfo, Image, CameraInfo), strict=True):
        c.listen(kind, name)
    time.sleep(1.0)  # discovery
    taken = c.call(Capture, f"{NS}/world/capture", Capture.Request())
    end = time.monotonic() + 60
    while time.monotonic() < end and not all(n in c.last for n in names):
        time.sleep(0.1)
    color, info, depth, depth_info = (c.last.get(n) for n in names)
    if color is None or depth is None or info is None or depth_info is None:
        return {"frames": False, "captured": bool(taken and taken.success)}
    import numpy as np

    d = np.frombuffer(bytes(depth.data), dtype="<f4").reshape(depth.height, depth.width)
    return {"frames": True, "color_encoding": color.encoding, "depth_encoding": depth.encoding,
            "frame_id": color.header.frame_id, "k": list(info.k), "width": color.width,
            "height": color.height, "depth_frame_id": depth.header.frame_id,
            "depth_k": list(depth_info.k), "depth_size": [depth.width, depth.height],
            "depth_centre": float(d[d.shape[0] // 2, d.shape[1] // 2]),
            "depth_min": float(np.nanmin(d))}


def scenario_stop_step(c: Client) -> dict[str, Any]:
    """A rotation of the last link sent to the world as a Manipulate goal and cancelled at
    its first feedback (the approach done): the arms stop at the next phase boundary."""
    name = f"{NS}/object_state"
    c.listen(ObjectState, name)
    end = time.monotonic() + 120
    # A frame asked until its state is heard: the subscription may not be matched yet
    # when the first one goes out (the world publishes frames only when asked here).
    while name not in c.last and time.monotonic() < end:
        c.call(Capture, f"{NS}/world/capture", Capture.Request())
        heard = time.monotonic() + 10
        while name not in c.last and time.monotonic() < heard:
            time.sleep(0.05)
    state = c.last[name]
    j = len(state.links)
    step = PlanStep(joint=j, rotation_deg=90.0, side=0, turned_link=j, held_link=j - 1)
    reach = c.call(Reach, f"{NS}/world/reach",
                   Reach.Request(step=step, estimate=state, available_arms=["left", "right"],
                                 command_deg=90.0))
    if reach is None or not reach.reachable:
        return {"reachable": False}
    phases: list[int] = []
    first = threading.Event()

    def feedback(message: Any) -> None:
        phases.append(int(message.feedback.phase))
        first.set()

    manip = SafeActionClient(c.node, Manipulate, f"{NS}/manipulate")
    assert manip.wait_for_server(timeout_sec=30.0)
    sent = manip.send_goal_async(
        Manipulate.Goal(step=step, estimate=state, turn_arm=reach.turn_arm,
                        hold_arm=reach.hold_arm, command_deg=90.0, action_number=1),
        feedback_callback=feedback)
    while not sent.done():
        time.sleep(0.02)
    handle = sent.result()
    result = handle.get_result_async()
    first.wait(300)  # the arms are over their grasp points: the step is under way
    handle.cancel_goal_async()
    while not result.done():
        time.sleep(0.02)
    seen = list(phases)  # the feedback heard before the result
    answer = result.result()
    return {"reachable": True, "status": int(answer.status),
            "outcome": int(answer.result.outcome), "message": answer.result.message,
            "phases": seen}


def main() -> int:
    scenario = sys.argv[1]
    c = Client()
    if scenario == "task":
        kill = int(sys.argv[3]) if len(sys.argv) > 3 and sys.argv[2] == "--kill-perception" \
            else None
        out = scenario_task(c, kill)
    elif scenario == "cancel":
        out = scenario_cancel(c)
    elif scenario == "stop-step":
        out = scenario_stop_step(c)
    elif scenario == "bad":
        out = scenario_bad(c, int(sys.argv[2]))
    else:
        out = scenario_camera(c)
    print(json.dumps(out), flush=True)
    c.executor.shutdown(timeout_sec=1.0)
    c.spinner.join(2.0)
    c.node.destroy_node()
    rclpy.try_shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
