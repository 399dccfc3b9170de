"""What the ROS test clients share: the link poses of a simulated object as a ``PoseArray``,
and one call of a ``std_srvs/Trigger`` service (imported by the client scripts, which run
inside the tests' network namespace)."""

from __future__ import annotations

import math
from typing import Any

import rclpy
from geometry_msgs.msg import Pose as PoseMsg
from geometry_msgs.msg import PoseArray
from std_srvs.srv import Trigger

from artiplan.model import ArticulatedObject
from artiplan.robot.scene import Pose


def pose_array(obj: ArticulatedObject, pose: Pose) -> PoseArray:
    """One tag pose per link: the link's midpoint, its yaw as a planar quaternion."""
    msg = PoseArray()
    for (x, y), theta in zip(pose.midpoints(obj), pose.orientations, strict=True):
        p = PoseMsg()
        p.position.x, p.position.y = x, y
        p.orientation.z = math.sin(math.radians(theta) / 2)
        p.orientation.w = math.cos(math.radians(theta) / 2)
        msg.poses.append(p)
    return msg


def call(node: Any, name: str) -> tuple[bool, str]:
    """Call Trigger service ``name``: (success, message), or (False, why) without an answer."""
    client = node.create_client(Trigger, name)
    if not client.wait_for_service(timeout_sec=20.0):
        return False, f"{name}: no service"
    future = client.call_async(Trigger.Request())
    rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
    result = future.result()
    return (bool(result.success), str(result.message)) if result else (False, "timeout")
