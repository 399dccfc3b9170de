"""The depth camera on ROS: a :class:`~artiplan.physics.depth.DepthFrame` as the three
messages a ROS depth camera sends, and back.

The world node publishes ``/artiplan/depth/depth`` (``32FC1``, metres along the optical
axis, NaN where the sensor has no return, REP 118), ``/artiplan/depth/camera_info`` (K and
P of the sensor's pinhole) in ``depth_optical_frame`` (REP 103), and the optical frame's
pose on the table as ``/artiplan/depth/pose`` (the extrinsic calibration a real rig gets
from TF). The perception node turns them back into the frame and fits the chain to it
(:func:`artiplan.perception.chain.perceive_chain`), as the in-process loop does.
"""

from __future__ import annotations

import math
from array import array
from typing import TYPE_CHECKING, Any

import numpy as np

from artiplan.perception.cloud import CameraPose, Intrinsics
from artiplan.ros import convert

if TYPE_CHECKING:
    from artiplan.physics.depth import DepthFrame

CAMERA = "depth"
OPTICAL_FRAME = f"{CAMERA}_optical_frame"


def rotation_quaternion(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """The unit quaternion (w, x, y, z) of a rotation matrix."""
    import mujoco

    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, np.asarray(rotation, dtype=float).ravel())
    w, x, y, z = (float(v) for v in quat)
    return w, x, y, z


def quaternion_matrix(w: float, x: float, y: float, z: float) -> np.ndarray:
    """The rotation matrix of a unit quaternion."""
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def camera_messages(k: Intrinsics, pose: CameraPose, stamp: Any,
                    frame_id: str) -> tuple[Any, Any]:
    """A camera's ``CameraInfo`` (K and P of its pinhole, in ``frame_id``) and its optical
    frame's pose on the table (``PoseStamped``)."""
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import CameraInfo

    info = CameraInfo(height=k.height, width=k.width, distortion_model="plumb_bob")
    info.header.stamp, info.header.frame_id = stamp, frame_id
    info.d = [0.0] * 5
    info.k = [k.fx, 0.0, k.cx, 0.0, k.fy, k.cy, 0.0, 0.0, 1.0]
    info.r = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    info.p = [k.fx, 0.0, k.cx, 0.0, 0.0, k.fy, k.cy, 0.0, 0.0, 0.0, 1.0, 0.0]
    stamped = PoseStamped()
    stamped.header.stamp, stamped.header.frame_id = stamp, "table"
    p = stamped.pose.position
    p.x, p.y, p.z = (float(v) for v in pose.position)
    o = stamped.pose.orientation
    o.w, o.x, o.y, o.z = rotation_quaternion(np.array(pose.rotation))
    return info, stamped


def image_data(pixels: np.ndarray) -> array[int]:
    """An image's pixels as an ``Image``'s ``data``: one copy into the ``array('B')``
    rclpy keeps (given bytes or a list, it copies again, or element by element: tenths of
    a second for the 11.5 MB overhead frame)."""
    data = array("B")
    data.frombytes(np.ascontiguousarray(pixels).data.cast("B"))
    return data


def frame_messages(frame: DepthFrame, stamp: Any) -> tuple[Any, Any, Any]:
    """``frame`` as its ``Image`` (32FC1), ``CameraInfo`` and ``PoseStamped`` (table)."""
    from sensor_msgs.msg import Image

    height, width = frame.depth.shape
    image = Image(height=height, width=width, encoding="32FC1", step=4 * width)
    image.header.stamp, image.header.frame_id = stamp, OPTICAL_FRAME
    image.data = image_data(np.ascontiguousarray(frame.depth, dtype="<f4"))
    info, pose = camera_messages(frame.intrinsics, frame.pose, stamp, OPTICAL_FRAME)
    return image, info, pose


def depth_array(msg: Any) -> np.ndarray:
    """A ``32FC1`` ``Image`` as height × width float32 metres, or :class:`convert.Rejected`."""
    convert.check_image(msg, "32FC1", 4, "depth image")
    dtype = ">f4" if msg.is_bigendian else "<f4"
    return np.frombuffer(msg.data, dtype=dtype).reshape(msg.height, msg.width)


def intrinsics_of(info: Any) -> Intrinsics:
    """The pinhole of a ``CameraInfo`` (its K), or :class:`convert.Rejected`."""
    k = list(info.k)
    if len(k) != 9 or not all(math.isfinite(v) for v in k) or k[0] <= 0 or k[4] <= 0:
        raise convert.Rejected(f"camera_info: K {k} is not a pinhole's")
    return Intrinsics(int(info.width), int(info.height), k[0], k[4], k[2], k[5])


def pose_of(msg: Any) -> CameraPose:
    """The optical frame's pose on the table from a ``PoseStamped``, or
    :class:`convert.Rejected`."""
    p, o = msg.pose.position, msg.pose.orientation
    values = (p.x, p.y, p.z, o.w, o.x, o.y, o.z)
    norm = math.sqrt(o.w ** 2 + o.x ** 2 + o.y ** 2 + o.z ** 2)
    if not all(math.isfinite(v) for v in values) or abs(norm - 1) > 1e-3:
        raise convert.Rejected(f"not a finite pose with a unit quaternion: {values}")
    return CameraPose.of(quaternion_matrix(o.w, o.x, o.y, o.z), np.array([p.x, p.y, p.z]))


def frame_of(image: Any, info: Any, pose: Any) -> DepthFrame:
    """The depth frame the three messages carry, or :class:`convert.Rejected`."""
    from artiplan.physics.depth import DepthFrame

    depth = depth_array(image)
    intrinsics = intrinsics_of(info)
    if (intrinsics.width, intrinsics.height) != (image.width, image.height):
        raise convert.Rejected("the depth image and camera_info sizes differ")
    return DepthFrame(depth, intrinsics, pose_of(pose))
