"""A simulated robot for the ROS round-trip test (run inside the test's network namespace).

It publishes the link poses of a simulated object, asks the node to plan and dispatch,
executes each dispatched rotation on its object (except the first: an injected slip),
republishes the poses and sends feedback, until the node reports the goal reached.
Prints one JSON line with what happened; exit status 0 iff the true object reached the goal.
"""

from __future__ import annotations

import json
import sys
import time

import rclpy
from geometry_msgs.msg import PoseArray
from ros_clients import call, pose_array
from std_msgs.msg import String

from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.robot.scene import Pose


def main() -> int:
    initial_deg, goal_deg, step = json.loads(sys.argv[1])
    grid = Grid(step)
    obj = ArticulatedObject.uniform(len(initial_deg), 0.2)
    pose = Pose.of(obj, Configuration.from_degrees(initial_deg, grid))
    rclpy.init()
    node = rclpy.create_node("artiplan_test_robot")
    poses_pub = node.create_publisher(PoseArray, "/artiplan/link_poses", 10)
    feedback_pub = node.create_publisher(String, "/artiplan/action_feedback", 10)
    statuses: list[dict[str, object]] = []
    dispatched: list[dict[str, object]] = []
    pending: list[tuple[float, int]] = []

    def publish_poses() -> None:
        poses_pub.publish(pose_array(obj, pose))

    def on_dispatch(msg: String) -> None:
        nonlocal pose
        action = json.loads(msg.data)
        dispatched.append(action)
        if len(dispatched) > 1:  # the first grasp slips: nothing moves
            degrees = action["direction"] * step
            pose = pose.turned(obj, action["joint"], Side(action["side"]), degrees)
        publish_poses()
        pending.append((time.monotonic() + 0.3, action["id"]))  # poses first, then feedback

    node.create_subscription(String, "/artiplan/action_dispatch", on_dispatch, 10)
    node.create_subscription(
        String, "/artiplan/plan_status", lambda m: statuses.append(json.loads(m.data)), 10
    )

    deadline = time.monotonic() + 60.0
    planned = (False, "")
    while time.monotonic() < deadline and not planned[0]:
        publish_poses()
        rclpy.spin_once(node, timeout_sec=0.3)
        planned = call(node, "/artiplan/plan")
    dispatch = call(node, "/artiplan/dispatch")
    while time.monotonic() < deadline:
        rclpy.spin_once(node, timeout_sec=0.05)
        for due, action_id in list(pending):
            if time.monotonic() >= due:
                pending.remove((due, action_id))
                feedback_pub.publish(
                    String(data=json.dumps({"id": action_id, "status": "achieved"}))
                )
        if statuses and statuses[-1]["status"] in ("goal reached", "failed"):
            break
    final = pose.nearest(grid)
    reached = final == Configuration.from_degrees(goal_deg, grid)
    print(
        json.dumps(
            {
                "plan": planned,
                "dispatch": dispatch,
                "statuses": statuses,
                "dispatched": len(dispatched),
                "final_deg": list(final.degrees()),
                "reached": reached,
            }
        )
    )
    node.destroy_node()
    rclpy.shutdown()
    return 0 if reached else 1


if __name__ == "__main__":
    sys.exit(main())
