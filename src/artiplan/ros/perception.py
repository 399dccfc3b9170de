"""The ``perception`` node: camera frames → ``ObjectState`` on ``/artiplan/object_state``.

Physics, by tags: each ``/artiplan/overhead/color`` frame's ArUco tags are found
(:func:`artiplan.physics.tags.detect_tags`) and back-projected onto the plane of the tags
through the pinhole of ``/artiplan/overhead/camera_info`` placed at
``/artiplan/overhead/pose`` (the optical frame on the table). Physics, by depth (the
untagged object's default): each ``/artiplan/depth/depth`` frame, with its camera model and
pose, is fitted with the chain of the object's known links
(:func:`artiplan.perception.chain.perceive_chain`, docs/depth-perception.md); the last
estimate (before the first, the task's stated configuration) tells which end is ``l1``.
Kinematic: that world's simulated tag sensor already gives link readings
(``/artiplan/world/tags``); they are checked and passed on. A state keeps its frame's
stamp, so the executive knows which frame it shows.
"""

from __future__ import annotations

import random
from typing import Any

import numpy as np

from artiplan.model import Grid
from artiplan.robot.backend import PerceptionMode
from artiplan.robot.perception import ChainTrack, base_from_first
from artiplan.robot.scene import preset
from artiplan.robot.tasks import lying_task
from artiplan.ros import convert
from artiplan.ros.depth import intrinsics_of, pose_of
from artiplan.ros.node import callback_group, make_base, rejection, settings_of, spin
from artiplan.ros.settings import Settings, topic


class Pinhole:
    """A camera's back-projection onto a horizontal plane: intrinsics K and the optical
    frame's pose on the table."""

    def __init__(self, k: list[float], origin: np.ndarray, rotation: np.ndarray) -> None:
        self.fx, self.cx, self.fy, self.cy = k[0], k[2], k[4], k[5]
        self.origin, self.rotation = origin, rotation

    def to_plane(self, height: float) -> Any:
        """The map from a pixel (u right, v down) to the point it sees at ``height``."""

        def to_table(u: float, v: float) -> np.ndarray:
            ray = self.rotation @ np.array([(u - self.cx) / self.fx, (v - self.cy) / self.fy, 1])
            t = (height - self.origin[2]) / ray[2]
            return np.asarray(self.origin + t * ray, dtype=float)

        return to_table


DEPTH = PerceptionMode.DEPTH


def image_array(msg: Any) -> np.ndarray:
    """An ``rgb8`` ``Image`` as height × width × 3 uint8, or :class:`convert.Rejected`."""
    convert.check_image(msg, "rgb8", 3)
    # The field is an array.array: read in place, not copied.
    return np.frombuffer(msg.data, dtype=np.uint8).reshape(msg.height, msg.width, 3)


class DepthPerception:
    """The depth path: the latest camera model and pose, and the chain fitted to each frame
    with the object's structure and the last estimate as its prior."""

    def __init__(self, settings: Settings) -> None:
        from artiplan.perception.chain import ChainStructure
        from artiplan.physics.scene import DEFAULT_CONFIG

        chosen = preset(settings.preset)
        self.obj = chosen.object()
        self.structure = ChainStructure(self.obj.lengths, DEFAULT_CONFIG.link_width,
                                        DEFAULT_CONFIG.link_thickness)
        # As a person states it (the task's initial configuration, drawn as the world drew
        # it): which end is l1 of a chain that looks the same from both.
        initial, _ = lying_task(self.obj, Grid(settings.step), random.Random(settings.seed))
        stated = tuple(float(d) for d in initial.degrees())
        self.track = ChainTrack([None] * self.obj.joints, self.obj.base, stated)
        self.info: Any = None
        self.pose: Any = None

    def subscribe(self, node: Any, group: Any, on_image: Any, on_expected: Any) -> None:
        """Listen to the depth camera's three topics, and to the executive's expectation,
        on ``node``."""
        from artiplan_interfaces.msg import ObjectState
        from geometry_msgs.msg import PoseStamped
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from sensor_msgs.msg import CameraInfo, Image

        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        node.create_subscription(CameraInfo, topic("depth/camera_info"),
                                 lambda m: setattr(self, "info", m), 2, callback_group=group)
        node.create_subscription(PoseStamped, topic("depth/pose"),
                                 lambda m: setattr(self, "pose", m), latched,
                                 callback_group=group)
        node.create_subscription(Image, topic("depth/depth"), on_image, 2, callback_group=group)
        node.create_subscription(ObjectState, topic("expected_state"), on_expected,
                                 latched, callback_group=group)

    def expect(self, msg: Any) -> None:
        """The executive's expectation of a step just made becomes the next look's prior
        (a bad one is :class:`convert.Rejected`, and the prior stays)."""
        convert.check_object_state(msg, self.obj.joints, expected=True)
        self.track.expect(convert.pose_of_state(msg))

    def frame(self, image: Any) -> Any:
        """The depth frame of ``image`` with the latest camera model and pose."""
        from artiplan.ros.depth import frame_of

        if self.info is None or self.pose is None:
            raise convert.Rejected("no camera_info or camera pose yet")
        return frame_of(image, self.info, self.pose)

    def state(self, msg_type: Any, frame: Any) -> Any:
        """The ``ObjectState`` of the chain fitted to ``frame`` (an unresolved link unseen,
        each link's confidence the fit's)."""
        from artiplan.perception.chain import perceive_chain

        fit = perceive_chain(frame.depth, frame.intrinsics, frame.pose, self.structure,
                             self.track.prior())
        thetas = self.track.seen(fit.orientations)
        if thetas[0] is not None:
            self.track.base = fit.base
        msg = convert.object_state(msg_type, self.obj, fit.base, thetas,
                                   [None] * self.obj.joints, source=msg_type.SOURCE_DEPTH)
        for link, estimate in zip(msg.links, fit.links, strict=True):
            link.confidence = float(estimate.confidence)
        return msg


class PerceptionNode(make_base()):  # type: ignore[misc]
    """Perception as a lifecycle node (module docstring)."""

    def __init__(self) -> None:
        super().__init__("perception", namespace="/artiplan")
        self.settings = settings_of(self)
        self.obj = preset(self.settings.preset).object()
        self.info: Any = None
        self.camera_pose: Any = None
        self.count = 0
        self._reject = rejection(self, "the perception's inputs")

    def on_configure(self, state: Any) -> Any:
        from artiplan_interfaces.msg import ObjectState
        from geometry_msgs.msg import PoseStamped
        from rclpy.lifecycle import TransitionCallbackReturn
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from sensor_msgs.msg import CameraInfo, Image

        self.ObjectState = ObjectState
        g = callback_group()
        self.state_pub = self.create_lifecycle_publisher(ObjectState, topic("object_state"), 10)
        if self.settings.backend == "physics" and self.settings.perceive_by is DEPTH:
            self.by_depth = DepthPerception(self.settings)
            self.by_depth.subscribe(self, g, self._on_depth_frame, self._on_expected)
        elif self.settings.backend == "physics":
            from artiplan.physics.scene import DEFAULT_CONFIG

            self.tag_height = DEFAULT_CONFIG.link_thickness + 0.001
            latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self.create_subscription(CameraInfo, topic("overhead/camera_info"), self._on_info,
                                     2, callback_group=g)
            self.create_subscription(PoseStamped, topic("overhead/pose"), self._on_pose,
                                     latched, callback_group=g)
            self.create_subscription(Image, topic("overhead/color"), self._on_image, 2,
                                     callback_group=g)
            # The tag detector's first frame loads OpenCV's ArUco tables: done while the nodes
            # come up, not while the first look waits.
            from artiplan.physics.tags import detect_tags

            width, height = DEFAULT_CONFIG.camera_pixels
            detect_tags(np.zeros((height, width, 3), dtype=np.uint8))
        else:
            self.create_subscription(ObjectState, topic("world/tags"), self._on_tags, 10,
                                     callback_group=g)
        return TransitionCallbackReturn.SUCCESS

    def _publish(self, msg: Any) -> None:
        self.count += 1
        msg.sequence = self.count
        self.state_pub.publish(msg)

    def _on_tags(self, msg: Any) -> None:
        if not self.active:
            return
        try:
            convert.check_object_state(msg, self.obj.joints)
            if msg.source != self.ObjectState.SOURCE_TAGS:
                raise convert.Rejected(f"expected the tag sensor's source, got {msg.source}")
        except convert.Rejected as exc:
            self._reject(f"world/tags: {exc}")
            return
        self._publish(msg)

    def _on_depth_frame(self, image: Any) -> None:
        if not self.active:
            return
        try:
            frame = self.by_depth.frame(image)
        except convert.Rejected as exc:
            self._reject(f"depth/depth: {exc}")
            return
        msg = self.by_depth.state(self.ObjectState, frame)
        msg.header.stamp, msg.header.frame_id = image.header.stamp, "table"
        self._publish(msg)

    def _on_expected(self, msg: Any) -> None:
        try:
            self.by_depth.expect(msg)
        except convert.Rejected as exc:
            self._reject(f"expected_state: {exc}")

    def _on_info(self, msg: Any) -> None:
        try:
            intrinsics_of(msg)
        except convert.Rejected as exc:
            self._reject(str(exc))
            return
        self.info = msg

    def _on_pose(self, msg: Any) -> None:
        try:
            pose = pose_of(msg)
        except convert.Rejected as exc:
            self._reject(f"overhead/pose: {exc}")
            return
        self.camera_pose = (np.array(pose.position), np.array(pose.rotation))

    def _on_image(self, msg: Any) -> None:
        if not self.active:
            return
        try:
            image = image_array(msg)
            if self.info is None or self.camera_pose is None:
                raise convert.Rejected("no camera_info or camera pose yet")
            if (self.info.width, self.info.height) != (msg.width, msg.height):
                raise convert.Rejected("the image and camera_info sizes differ")
        except convert.Rejected as exc:
            self._reject(f"overhead/color: {exc}")
            return
        self._publish(self.state_of_image(image, msg.header))

    def state_of_image(self, image: np.ndarray, header: Any) -> Any:
        """The object's state as the tags in ``image`` show it."""
        from artiplan.physics.camera import tag_observations
        from artiplan.physics.tags import detect_tags

        camera = Pinhole(list(self.info.k), *self.camera_pose)
        found = tag_observations(detect_tags(image), camera.to_plane(self.tag_height))
        seen = {o.link: o for o in found if 1 <= o.link <= self.obj.joints}
        thetas = [seen[i].orientation_deg if i in seen else None
                  for i in range(1, self.obj.joints + 1)]
        centres = [seen[i].centre if i in seen else None for i in range(1, self.obj.joints + 1)]
        base = (0.0, 0.0)
        if 1 in seen:
            base = base_from_first(seen[1].centre, seen[1].orientation_deg, self.obj.lengths[0])
        msg = convert.object_state(self.ObjectState, self.obj, base, thetas, centres,
                                   source=self.ObjectState.SOURCE_TAGS)
        msg.header.stamp, msg.header.frame_id = header.stamp, "table"
        return msg


def main(args: list[str] | None = None) -> int:
    """Run the perception node in this process."""
    return spin(PerceptionNode, args, single=True)
