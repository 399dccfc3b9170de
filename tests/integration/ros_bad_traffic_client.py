"""Bad traffic for the ROS node (run inside the test's network namespace).

It publishes good link poses and has the node plan, then sends, one kind at a time: a
``PoseArray`` with too few poses, one with NaN, one with infinity, malformed feedback JSON,
feedback for an action not in flight, and a flood of 1,000 mixed messages in under a
second; after each it asks the node to plan again. Prints one JSON line: per scenario, the
``plan_status`` messages it caused and whether the node still answered.
"""

from __future__ import annotations

import json
import math
import sys
import time

import rclpy
from geometry_msgs.msg import PoseArray
from ros_clients import call, pose_array
from std_msgs.msg import String

from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.robot.scene import Pose


def main() -> int:
    initial_deg, step = json.loads(sys.argv[1])
    grid = Grid(step)
    obj = ArticulatedObject.uniform(len(initial_deg), 0.2)
    pose = Pose.of(obj, Configuration.from_degrees(initial_deg, grid))
    rclpy.init()
    node = rclpy.create_node("artiplan_bad_traffic")
    poses_pub = node.create_publisher(PoseArray, "/artiplan/link_poses", 10)
    feedback_pub = node.create_publisher(String, "/artiplan/action_feedback", 10)
    statuses: list[dict[str, object]] = []
    node.create_subscription(
        String, "/artiplan/plan_status", lambda m: statuses.append(json.loads(m.data)), 10
    )

    def poses(count: int | None = None, bad: float | None = None) -> PoseArray:
        msg = pose_array(obj, pose)
        if bad is not None:
            msg.poses[1].orientation.z = bad
        msg.poses = msg.poses[:count]
        return msg

    def settle(seconds: float) -> None:
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            rclpy.spin_once(node, timeout_sec=0.05)

    deadline, planned = time.monotonic() + 60.0, False
    while time.monotonic() < deadline and not planned:
        poses_pub.publish(poses())
        settle(0.3)
        planned = call(node, "/artiplan/plan")[0]

    def flood() -> None:
        started = time.monotonic()
        for number in range(1000):
            kind = number % 4
            if kind == 0:
                feedback_pub.publish(String(data="{oops"))
            elif kind == 1:
                feedback_pub.publish(String(data=json.dumps({"id": 500 + number,
                                                             "status": "achieved"})))
            elif kind == 2:
                poses_pub.publish(poses(count=1))
            else:
                poses_pub.publish(poses())
        assert time.monotonic() - started < 1.0, "the flood took over a second"

    scenarios = {
        "too-few-poses": lambda: poses_pub.publish(poses(count=len(initial_deg) - 1)),
        "nan-pose": lambda: poses_pub.publish(poses(bad=math.nan)),
        "inf-pose": lambda: poses_pub.publish(poses(bad=math.inf)),
        "malformed-json": lambda: feedback_pub.publish(String(data="{not json")),
        "not-in-flight": lambda: feedback_pub.publish(
            String(data=json.dumps({"id": 42, "status": "achieved"}))),
        "flood": flood,
    }
    report: dict[str, object] = {"planned": planned}
    for name, send in scenarios.items():
        settle(1.1)  # past the node's quiet time, so each scenario is announced
        before = len(statuses)
        send()
        settle(1.0)
        poses_pub.publish(poses())
        settle(0.3)
        report[name] = {"statuses": statuses[before:], "serving": call(node, "/artiplan/plan")[0]}
    print(json.dumps(report))
    node.destroy_node()
    rclpy.shutdown()
    return 0


if __name__ == "__main__":
    sys.exit(main())
