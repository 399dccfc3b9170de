"""The ``world`` node: the robot and its world (MuJoCo and two UR10 arms, or the kinematic
world) behind ROS interfaces.

* ``/artiplan/manipulate`` (action ``Manipulate``): one planned step run as the primitive
  sequence by the backend (IK, motion check and contact dynamics in physics); feedback as
  each phase ends (physics: live, from the simulation; the kinematic step is instantaneous),
  the outcome as the result. A cancel stops the step at the next phase boundary before the
  rotation: the hands open and the arms retreat home (that is how the arms stop safely); a
  rotation under way ends first.
* ``/artiplan/slide`` (action ``Slide``): the repositioning primitive — two arms slide the
  object back toward them (physics; the kinematic world cannot, as in process), run to its
  end once begun (:mod:`artiplan.ros.sliding`).
* ``/artiplan/world/reach`` (``Reach``): which arm pair reaches a step on an estimate.
* ``/artiplan/world/capture`` (``Capture``): one camera frame now, published (on demand, as
  the paper's perception); frames are also published ``camera_rate`` times a second.
* physics: ``/artiplan/overhead/color`` (``rgb8``), ``/artiplan/overhead/camera_info`` (K
  and P from the field of view) in ``overhead_optical_frame`` (REP 103), and the camera's
  pose on the table as ``/artiplan/overhead/pose``; the depth camera's frames, with the
  sensor's noise model (:mod:`artiplan.physics.depth`), as ``/artiplan/depth/depth``,
  ``/artiplan/depth/camera_info`` and ``/artiplan/depth/pose`` (:mod:`artiplan.ros.depth`).
  Each camera renders only while it is listened to; kinematic: the simulated tag sensor's looks as
  ``ObjectState`` on ``/artiplan/world/tags`` (that world has no camera).
* ``/artiplan/joint_states`` (arms, hands and the object's hinges), ``/artiplan/world/truth``
  (the true ``ObjectState``, for judging and recording only) and ``/clock``.

The frames taken on demand draw their noise from the run's random numbers, in the order
the in-process loop would; the frames published unasked draw from their own, so they do
not change a run.
"""

from __future__ import annotations

import math
import random
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from artiplan.formulations import AngleFrame
from artiplan.model import Grid
from artiplan.robot.backend import PerceptionMode, PrimitiveRecord, RobotBackend
from artiplan.robot.dispatch import ArmChoice, Kind, primitives
from artiplan.robot.loop import backend_setup
from artiplan.robot.registry import make_backend
from artiplan.robot.tasks import lying_task
from artiplan.ros import convert, depth
from artiplan.ros.node import callback_group, make_base, rejection, settings_of, spin
from artiplan.ros.settings import topic

CAMERA = "overhead"
OPTICAL_FRAME = f"{CAMERA}_optical_frame"
ARMS = ("left", "right")
#: ``/clock`` messages a second.
CLOCK_RATE = 5.0
#: The phases of a grasp, the rotation and the release, as the feedback reports them.
_PHASES = {Kind.HOLD: (0, 1, 2), Kind.GRASP: (0, 1, 2), Kind.ROTATE: (3,), Kind.RELEASE: (4, 5)}
#: The physics primitives' names as the feedback's phases.
PHASE_CODES = {"approach": 0, "descend": 1, "close": 2, "rotate": 3, "open": 4, "retreat": 5}


class SimClock:
    """Simulated time: the physics' own while it steps, wall time while the world idles
    (a resting world does not stop the clock the other nodes follow)."""

    def __init__(self, simulated: Callable[[], float]) -> None:
        self._simulated = simulated
        self._start = time.monotonic()
        self._busy = 0.0
        self._since: float | None = None

    def busy(self, on: bool) -> None:
        """Mark the start (or end) of simulated motion."""
        now = time.monotonic()
        if on:
            self._since = now
        elif self._since is not None:
            self._busy += now - self._since
            self._since = None

    def now(self) -> float:
        """Seconds since the world started."""
        idle = (self._since or time.monotonic()) - self._start - self._busy
        return self._simulated() + idle


def _stamp(seconds: float) -> Any:
    from builtin_interfaces.msg import Time

    whole = int(seconds)
    return Time(sec=whole, nanosec=int((seconds - whole) * 1e9))


class WorldNode(make_base()):  # type: ignore[misc]
    """The world as a lifecycle node (module docstring)."""

    def __init__(self) -> None:
        super().__init__("world", namespace="/artiplan")
        self.settings = settings_of(self)
        self.group = callback_group()
        # The backend is one simulator, and an EGL context belongs to the thread that made it
        # current: everything that touches the backend runs on this one thread.
        self.worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="world")
        self.busy = threading.Event()
        self.sequence = 0
        self.backend: RobotBackend
        self.reject = rejection(self, "the world's inputs")

    # -- lifecycle ----------------------------------------------------------------------
    def on_configure(self, state: Any) -> Any:
        from rclpy.lifecycle import TransitionCallbackReturn

        config = self.settings.run_config()
        self.grid = Grid(config.step)
        self.rng = random.Random(config.seed)
        self.backend = make_backend(config.backend, backend_setup(config), self.rng)
        self.obj = self.backend.obj
        initial, goal = lying_task(self.obj, self.grid, self.rng)
        self.backend.reset(initial, goal)
        self.physics = config.backend == "physics"
        self.clock = SimClock(self._simulated_seconds)
        self._make_interfaces()
        # The unasked frames draw their noise from their own numbers (module docstring).
        self.idle_rng = random.Random(config.seed + 1_000_003)
        if self.physics:
            self.on_world(self._warm_up)
        return TransitionCallbackReturn.SUCCESS

    def _warm_up(self) -> None:
        """Render the overhead camera once (on the world's thread, whose GL context it
        makes): the first frame's renderer and shaders are then made while the nodes come
        up, not while the first look waits. No noise is drawn: the run's numbers stay."""
        backend: Any = self.backend
        backend.cameras.render(backend.world.data, CAMERA)

    def on_activate(self, state: Any) -> Any:
        answer = super().on_activate(state)
        self.publish_truth()  # latched: the first truth, for whoever comes
        return answer

    def _simulated_seconds(self) -> float:
        return float(self.backend.world.data.time) if self.physics else 0.0  # type: ignore[attr-defined]

    def _make_interfaces(self) -> None:
        from artiplan_interfaces.action import Manipulate
        from artiplan_interfaces.msg import ObjectState
        from artiplan_interfaces.srv import Capture, Reach
        from rclpy.action.server import ActionServer, CancelResponse
        from rclpy.qos import DurabilityPolicy, QoSProfile
        from rosgraph_msgs.msg import Clock
        from sensor_msgs.msg import CameraInfo, Image, JointState

        self.ObjectState = ObjectState
        g = self.group
        latched = QoSProfile(depth=1, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        # The truth changes only when the world moves: published then, latched for a node
        # that comes up later (no periodic copy wakes its subscribers for nothing).
        self.truth_pub = self.create_lifecycle_publisher(ObjectState, topic("world/truth"),
                                                         latched)
        self.joints_pub = self.create_lifecycle_publisher(JointState, topic("joint_states"), 10)
        self.clock_pub = self.create_publisher(Clock, "/clock", 10)
        if self.physics:
            from geometry_msgs.msg import PoseStamped

            self.color_pub = self.create_lifecycle_publisher(Image, topic(f"{CAMERA}/color"), 2)
            self.info_pub = self.create_lifecycle_publisher(
                CameraInfo, topic(f"{CAMERA}/camera_info"), 2)
            self.pose_pub = self.create_publisher(PoseStamped, topic(f"{CAMERA}/pose"), latched)
            self.depth_pub = self.create_lifecycle_publisher(Image, topic("depth/depth"), 2)
            self.depth_info_pub = self.create_lifecycle_publisher(
                CameraInfo, topic("depth/camera_info"), 2)
            self.depth_pose_pub = self.create_publisher(PoseStamped, topic("depth/pose"),
                                                        latched)
            self._depth_camera: Any = None
            self._idle_pixels = np.random.default_rng(self.settings.seed + 1_000_003)
        else:
            self.tags_pub = self.create_lifecycle_publisher(ObjectState, topic("world/tags"), 10)
        self.create_service(Capture, topic("world/capture"), self._on_capture,
                            callback_group=g)
        self.create_service(Reach, topic("world/reach"), self._on_reach, callback_group=g)
        self.manipulate = ActionServer(
            self, Manipulate, topic("manipulate"), self._on_manipulate, callback_group=g,
            cancel_callback=lambda _: CancelResponse.ACCEPT)
        from artiplan_interfaces.action import Slide

        # A slide runs to its end once begun (a cancel is then the task's to act on).
        self.sliding = ActionServer(
            self, Slide, topic("slide"), self._on_slide, callback_group=g,
            cancel_callback=lambda _: CancelResponse.ACCEPT)
        # Every node on simulated time wakes at each /clock message: a few a second keep
        # their clocks current without taking the CPU from the work (the stamps that
        # matter are the messages' own).
        self.create_timer(1.0 / CLOCK_RATE, self._tick_clock, callback_group=g)
        self.create_timer(0.2, self._tick_joints, callback_group=g)
        if self.settings.camera_rate > 0:
            self.create_timer(1.0 / self.settings.camera_rate, self._tick_camera,
                              callback_group=g)

    # -- what is published --------------------------------------------------------------
    def _tick_clock(self) -> None:
        from rosgraph_msgs.msg import Clock

        self.clock_pub.publish(Clock(clock=_stamp(self.clock.now())))

    def _tick_joints(self) -> None:
        # Sent while listened to, as the camera frames: computed for nobody, the message
        # would take the world's thread from the simulation five times a second.
        if not self.active or self.joints_pub.get_subscription_count() == 0:
            return
        from sensor_msgs.msg import JointState

        msg = JointState()
        msg.header.stamp = _stamp(self.clock.now())
        names: list[str] = []
        positions: list[float] = []
        if self.physics:
            world = self.backend.world  # type: ignore[attr-defined]
            for arm in ARMS:
                q = world.arm_q(arm)
                names += [f"{arm}/joint{i}" for i in range(1, len(q) + 1)] + [f"{arm}/fingers"]
                positions += [float(v) for v in q] + [float(world.finger_opening(arm))]
        pose = self.backend.pose
        angles = convert.state_of_pose(self.ObjectState, self.obj, pose, 2).joint_angles_deg
        names += [f"object/j{i}" for i in range(1, self.obj.joints + 1)]
        positions += [math.radians(a) for a in angles]
        msg.name, msg.position = names, positions
        self.joints_pub.publish(msg)

    def publish_truth(self) -> None:
        """Send the world's true state (latched)."""
        msg = convert.state_of_pose(self.ObjectState, self.obj, self.backend.pose,
                                    self.ObjectState.SOURCE_TRUTH)
        msg.header.stamp, msg.header.frame_id = _stamp(self.clock.now()), "table"
        self.truth_pub.publish(msg)

    def on_world(self, work: Callable[[], Any]) -> Any:
        """Run ``work`` on the world's thread and wait for its result."""
        def marked() -> Any:
            self.busy.set()
            try:
                return work()
            finally:
                self.busy.clear()

        return self.worker.submit(marked).result()

    def _tick_camera(self) -> None:
        # A frame unasked waits for nothing: skipped while the world is busy.
        if self.active and not self.busy.is_set():
            self.on_world(lambda: self._frame(unasked=True))

    def _frame(self, *, unasked: bool, clear_view: bool = False) -> tuple[int, float]:
        """Take and publish one frame (on the world's thread): its number and stamp."""
        self.sequence += 1
        stamp = self.clock.now()
        if self.physics:
            self._camera_frame(stamp, clear_view, unasked)
        else:
            self._tag_frame(stamp, unasked)
        self.publish_truth()
        return self.sequence, stamp

    def _tag_frame(self, stamp: float, unasked: bool) -> None:
        from artiplan.robot.kinematic import SimulatedTags

        if unasked:
            s = self.settings
            look = SimulatedTags(s.noise_deg, 0.0, self.idle_rng).look(
                self.backend.pose, AngleFrame.ABSOLUTE)
        else:
            look = self.backend.look(AngleFrame.ABSOLUTE)
        centres = self.backend.pose.midpoints(self.obj)
        seen = [c if r is not None else None for c, r in zip(centres, look.readings, strict=True)]
        msg = convert.object_state(self.ObjectState, self.obj, look.base, look.readings, seen,
                                   source=self.ObjectState.SOURCE_TAGS)
        msg.header.stamp, msg.header.frame_id = _stamp(stamp), "table"
        msg.sequence = self.sequence
        self.tags_pub.publish(msg)

    def _camera_frame(self, stamp_s: float, clear_view: bool, unasked: bool) -> None:
        backend: Any = self.backend
        by_depth = self.settings.perceive_by is PerceptionMode.DEPTH
        color = not by_depth or self.color_pub.get_subscription_count() > 0
        shot = by_depth or self.depth_pub.get_subscription_count() > 0
        raised = clear_view and backend.executor.clear_view()
        stamp = _stamp(stamp_s)
        image = self._color_frame(stamp) if color else None
        frame = self._depth_frame(unasked) if shot else None
        if raised:
            backend.executor.go_home()
        if frame is not None:
            dimage, dinfo, dpose = depth.frame_messages(frame, stamp)
            self.depth_pose_pub.publish(dpose)
            self.depth_info_pub.publish(dinfo)
            self.depth_pub.publish(dimage)
        if image is not None:
            self.color_pub.publish(image)

    def _color_frame(self, stamp: Any) -> Any:
        """Render the overhead colour frame; publish its camera model and pose; the image."""
        from sensor_msgs.msg import Image

        from artiplan.perception.cloud import Intrinsics
        from artiplan.physics.depth import camera_pose

        backend: Any = self.backend
        world, cameras = backend.world, backend.cameras
        color = cameras.render(world.data, CAMERA)
        height, width = color.shape[:2]
        image = Image(height=height, width=width, encoding="rgb8", step=3 * width)
        image.header.stamp, image.header.frame_id = stamp, OPTICAL_FRAME
        image.data = depth.image_data(color)
        k = Intrinsics.from_fovy(width, height, float(world.model.camera(CAMERA).fovy[0]))
        info, pose = depth.camera_messages(k, camera_pose(world.data, CAMERA), stamp,
                                           OPTICAL_FRAME)
        self.pose_pub.publish(pose)
        self.info_pub.publish(info)
        return image

    def _depth_frame(self, unasked: bool) -> Any:
        """One frame of the depth camera. A frame asked for draws its noise as the
        in-process loop's look would (the backend's camera); one unasked, from its own
        generator, so that it does not change a run."""
        from artiplan.perception.chain import BAND_FLOOR
        from artiplan.physics.depth import DepthCamera, DepthFrame, DepthNoise, camera_pose

        backend: Any = self.backend
        data = backend.world.data
        if self._depth_camera is None:
            self._depth_camera = backend.depth_camera or DepthCamera(
                backend.world.model, DepthNoise(self.settings.depth_noise), self._idle_pixels)
        camera = self._depth_camera
        if not unasked:
            # The driver's temporal filter: as many still frames averaged as the in-process
            # look takes (physics.depth.DepthCamera.look), the same draws.
            floor = BAND_FLOOR * backend.world.config.link_thickness
            return camera.look(data, floor)
        noisy = camera.noise.apply(camera.clean(data), camera.sensor, self._idle_pixels)
        return DepthFrame(noisy, camera.sensor.intrinsics, camera_pose(data))

    # -- services and the action --------------------------------------------------------
    def _on_capture(self, request: Any, response: Any) -> Any:
        if not self.active:
            response.success, response.message = False, "the world is not active"
            return response
        number, stamp = self.on_world(
            lambda: self._frame(unasked=False, clear_view=bool(request.clear_view)))
        response.success, response.sequence, response.stamp = True, number, _stamp(stamp)
        return response

    def _checked(self, step: Any, estimate: Any, arms: list[str]) -> tuple[Any, Any]:
        pose = self.checked_estimate(estimate, arms)
        return convert.manipulation_of_step(step, self.obj), pose

    def checked_estimate(self, estimate: Any, arms: list[str]) -> Any:
        """A goal's estimate as a pose, its arms known; :class:`convert.Rejected` if not."""
        convert.check_object_state(estimate, self.obj.joints)
        if any(a not in ARMS for a in arms):
            raise convert.Rejected(f"unknown arm among {arms} (known: {', '.join(ARMS)})")
        return convert.pose_of_state(estimate)

    def _on_reach(self, request: Any, response: Any) -> Any:
        response.reachable = False
        if not self.active:
            return response
        try:
            m, estimate = self._checked(request.step, request.estimate,
                                        list(request.available_arms))
            if not math.isfinite(request.command_deg):
                raise convert.Rejected("command_deg is not finite")
        except convert.Rejected as exc:
            self.reject(f"reach: {exc}")
            return response
        choice = self.on_world(lambda: self.backend.reach(
            m, estimate, list(request.available_arms), request.command_deg))
        if choice is not None:
            response.reachable, response.turn_arm = True, choice.turn
            response.hold_arm = choice.hold or ""
        return response

    def _on_manipulate(self, goal_handle: Any) -> Any:
        from artiplan_interfaces.action import Manipulate

        goal, result = goal_handle.request, Manipulate.Result()
        try:
            if not self.active:
                raise convert.Rejected("the world is not active")
            m, estimate = self._checked(goal.step, goal.estimate,
                                        [a for a in (goal.turn_arm, goal.hold_arm) if a])
            if not goal.turn_arm or not math.isfinite(goal.command_deg):
                raise convert.Rejected("no turning arm, or a command that is not finite")
        except convert.Rejected as exc:
            self.reject(f"manipulate: {exc}")
            result.outcome, result.message = convert.MANIPULATE_REJECTED, str(exc)
            goal_handle.abort()
            return result
        if goal_handle.is_cancel_requested:
            result.outcome, result.message = convert.MANIPULATE_ABORTED, "cancelled"
            goal_handle.canceled()
            return result
        arms = ArmChoice(goal.turn_arm, goal.hold_arm or None)
        sequence = primitives(m, arms, self.grid.step)
        live = self._live_feedback(goal_handle, arms)

        def run() -> Any:
            self.clock.busy(True)
            if live is not None:
                self.backend.executor.on_phase = live  # type: ignore[attr-defined]
            try:
                return self.backend.execute(m, sequence, estimate=estimate,
                                            command_deg=goal.command_deg,
                                            action_number=int(goal.action_number))
            finally:
                self.clock.busy(False)
                if live is not None:
                    self.backend.executor.on_phase = None  # type: ignore[attr-defined]

        execution = self.on_world(run)
        self.publish_truth()
        if live is None:  # the kinematic world's step is instantaneous: its phases now
            for p in sequence:
                for phase in _PHASES[p.kind]:
                    goal_handle.publish_feedback(Manipulate.Feedback(phase=phase, arm=p.arm))
        result.outcome = convert.OUTCOME_CODES[execution.outcome]
        result.message = str(execution.details.get("message", "")) or execution.outcome.value
        result.failed_arm = execution.failed_arm or ""
        turned = [r.actual for r in execution.records
                  if isinstance(r, PrimitiveRecord) and r.actual is not None]
        result.turned_deg = float(turned[0]) if turned else 0.0
        # A cancel stopped the step at a phase boundary (physics) or came after it.
        if goal_handle.is_cancel_requested:
            goal_handle.canceled()
        else:
            goal_handle.succeed()
        return result


    def _on_slide(self, goal_handle: Any) -> Any:
        from artiplan.ros.sliding import serve

        return serve(self, goal_handle)

    def _live_feedback(self, goal_handle: Any, arms: ArmChoice) -> Callable[[Any], bool] | None:
        """The physics executor's phase hook for one goal: each primitive's feedback as it
        ends, and whether the goal is cancelled (the executor then opens the hands and
        retreats before the rotation). ``None`` for a world without phases in time."""
        if not self.physics:
            return None
        from artiplan_interfaces.action import Manipulate

        both = [a for a in (arms.hold, arms.turn) if a]

        def on_phase(primitive: Any) -> bool:
            phase = PHASE_CODES[primitive.value]
            for arm in [arms.turn] if phase == Manipulate.Feedback.PHASE_ROTATE else both:
                goal_handle.publish_feedback(Manipulate.Feedback(phase=phase, arm=arm))
            return bool(goal_handle.is_cancel_requested)

        return on_phase


def main(args: list[str] | None = None) -> int:
    """Run the world node in this process."""
    return spin(WorldNode, args)
