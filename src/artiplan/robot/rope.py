"""The rope backend: the robot loop's world with a real cable in MuJoCo (docs/rope.md).

The object the loop plans for is the rope's abstraction, ``k`` links of equal arc length
(the preset's links); the world is :class:`~artiplan.physics.cable.RopeWorld`. Sensing is
the depth camera: its cloud → the rope's cells → the ordered centreline → the
abstraction's orientations (:mod:`artiplan.perception.centreline`); a centreline that is
not found (a crossing, too little seen) is a look with every reading missing, which the
loop's perception treats as stale tags. A rotation of joint ``j_i`` is: one hand pins the
cable at the joint point (turning in place with the sweep when the side it holds is long
enough to stay, or at the first end), the other takes the turning side
:data:`LAYING_LEVER` from the pin (else at its free end, else half-way along,
:data:`LEVER_SHARES`) and sweeps it through the arc; both release and the cable
settles. The turning side is the downstream one, or an upstream one of at most
:data:`UPSTREAM_LONGEST`. Both hands' points are read
off the last centreline seen; a missed grasp is tried again from a new look. The backend
is a :class:`~artiplan.robot.backend.ShapeGoal`: the loop stops when the seen shape error
is below the success threshold. Every action's execution details carry the shape error
(Yu et al.) of the true cable against the goal.
"""

from __future__ import annotations

import itertools
import math
import random
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

import cv2
import numpy as np

from artiplan.formulations import AngleFrame
from artiplan.instances.rope_goals import SUCCESS_M, ShapeError, placed, shape_error, steered
from artiplan.model import ArticulatedObject, Configuration, Side
from artiplan.perception.centreline import (
    Centreline,
    CentrelineStatus,
    abstraction,
    chain_points,
    extract,
    point_along,
    polyline_length,
    rope_cells,
)
from artiplan.perception.cloud import Plane, back_project, fit_plane
from artiplan.physics.cable import CableConfig, RopeWorld
from artiplan.physics.camera import Cameras
from artiplan.physics.control import Executor
from artiplan.physics.depth import DepthCamera, DepthNoise
from artiplan.physics.manipulation import Faults as PhysicsFaults
from artiplan.physics.manipulation import Grasp, ManipulationResult
from artiplan.physics.manipulation import Manipulation as PhysicsManipulation
from artiplan.physics.manipulation import Outcome as PhysicsOutcome
from artiplan.physics.motion import plan_motion
from artiplan.physics.video import VIDEO_PIXELS, captioned
from artiplan.physics.world import ArmWorld
from artiplan.robot.backend import BackendSetup, Execution, Frame, Outcome, TagLook
from artiplan.robot.dispatch import ArmChoice, Manipulation, Primitive, primitive_arms
from artiplan.robot.physical import OUTCOMES
from artiplan.robot.scene import Point, Pose

#: Where the turning hand takes the cable, as shares of the turning side from the pin,
#: tried in order. First a short lever (0: :data:`LAYING_LEVER` from the pin): the shape
#: is laid from the first end one link a sweep (the loop merges a joint's steps into one
#: sweep aimed at the link's goal orientation), so the link between the two hands is
#: placed as a rigid piece while the links already placed stay behind the pin; the rest
#: of the cable is only towed, and is placed by the sweeps after. A hand at the free end
#: (1.0) turns the whole side about the pin, but only roughly once it is long and bent
#: (measured: a +15° turn of j2 swept from the end turned links 2-9 by 10-19°); half-way
#: (0.5) is the last resort.
LEVER_SHARES = (0.0, 1.0, 0.5)
#: The short lever (metres): hands 12 or 20 cm apart mostly meet at the wrists in a
#: sweep of 30-60° (measured on the straight cable, k = 10, turns of j2…j8), 25 cm apart
#: one arm pair or both could make every one of them.
LAYING_LEVER = 0.25
#: How far in from a free end the hand takes the cable (metres): the depth camera finds
#: an end to a centimetre or two, and fingers past the end close on air.
END_INSET = 0.04
#: The shortest lever (metres): two Franka Hands side by side need 12 cm between them.
TURN_REACH = 0.12
#: The longest upstream side swept (metres): turning the first link or two upstream
#: moves the first end by a few centimetres, where the only other way to turn l1, a turn
#: of j1, sweeps the whole cable about its end (measured on a cable bent 4° a link: a
#: -10° turn of j1 turned l1 by -7° and kinked the middle by -17°).
UPSTREAM_LONGEST = 0.2
#: The shortest held side the pin turns with (metres; see :meth:`RopeBackend._physical`).
PIN_TURNS = 0.25
#: Grasps tried again after a miss, each from a new look (a light cable pushed aside
#: by the first finger down lies elsewhere the second time).
REGRASPS = 2
#: The seen shape error at which the loop stops (metres): the success threshold itself.
#: The seen centreline is the true one plus the depth camera's own error (~1 cm a
#: feature point, mostly along the rope), which adds to the true error rather than
#: cancelling it: a straight cable truly 3.2 cm off its goal was seen 3.0-5.0 cm off.
SEEN_SUCCESS_M = SUCCESS_M
#: Depth frames averaged per look: two halve the sensor noise's share of the seen
#: shape error for half a second more a look (the loop's perception also averages up
#: to three looks of the orientations when a reading is near a bin boundary).
FRAMES_PER_LOOK = 2

class RopeBackend:
    """The rope backend (the :class:`~artiplan.robot.backend.RobotBackend` protocol)."""

    def __init__(self, setup: BackendSetup, rng: random.Random) -> None:
        self._setup, self._rng = setup, rng
        self._obj = setup.preset.object()
        self.cable = CableConfig(length=sum(self._obj.lengths))
        self.world = RopeWorld(self.cable)
        # Renderers are made when first used: the overhead one (tags) never is here.
        sizes = {"overhead": self.world.config.camera_pixels, "front": VIDEO_PIXELS}
        self.cameras = Cameras(self.world.model, sizes)
        self.depth = DepthCamera(
            self.world.model, DepthNoise(1.0), np.random.default_rng(rng.getrandbits(64))
        )
        self._planes = np.random.default_rng(rng.getrandbits(64))
        self._table: Plane | None = None  # fitted once: the camera and the table stay put
        self._raw: list[np.ndarray] = []
        hook = self._capture if setup.record_frames else None
        self.executor = Executor(self.world, on_frame=hook)
        # The motion reach found for a manipulation and arm pair, and its lever's share.
        self._spots: dict[tuple[Manipulation, str, str], tuple[PhysicsManipulation, float]] = {}
        self.goal_line: list[Point] = []
        self._first: Point = (0.0, 0.0)
        self.last_centreline: Centreline | None = None
        self._goal_orientations: tuple[float, ...] | None = None

    # -- the state --------------------------------------------------------------------
    @property
    def obj(self) -> ArticulatedObject:
        """The rope's abstraction: k links of equal length."""
        return self._obj

    @property
    def table(self) -> Point:
        """The table top's half-sizes."""
        return self.world.config.table_half_size

    @property
    def pose(self) -> Pose:
        """The abstraction of the true centreline (for judging and traces only)."""
        a = abstraction(self.world.centreline(), self._obj.joints)
        return Pose(a.base, a.orientations)

    def error(self) -> ShapeError:
        """The shape error of the true cable against the goal centreline."""
        return shape_error(self.world.centreline(), self.goal_line)

    def seen_error(self) -> ShapeError | None:
        """The shape error of the last centreline seen against the goal (``None`` when
        the last look found none)."""
        line = self.last_centreline
        if line is None or line.status is not CentrelineStatus.FOUND:
            return None
        return shape_error(line.points, self.goal_line)

    def shape_seen_reached(self) -> bool:
        """The last look saw the cable within :data:`SEEN_SUCCESS_M` of the goal."""
        seen = self.seen_error()
        return seen is not None and seen.norm_m < SEEN_SUCCESS_M

    def shape_truly_reached(self) -> bool:
        """The true cable is within the success threshold (Yu et al.)."""
        return self.error().success

    def target_degrees(self) -> tuple[float, ...]:
        """Each link's orientation to lay it at: the goal centreline's own (not its bin),
        steered toward the goal's place from where the last look saw the link's first
        joint (:func:`~artiplan.instances.rope_goals.steered`)."""
        if self._goal_orientations is None:
            self._goal_orientations = abstraction(self.goal_line, self._obj.joints).orientations
        line = self.last_centreline
        if line is None or line.status is not CentrelineStatus.FOUND:
            return self._goal_orientations
        return steered(self._goal_orientations, line.points, self.goal_line)

    def judge(self) -> Mapping[str, object]:
        """The shape error at the end of a run, for the trace's summary."""
        return {"shape": self.error().to_dict()}

    def reset(self, configuration: Configuration, goal: Configuration) -> None:
        """Lay the cable along ``configuration``'s chain, the work (start and goal
        shapes together) centred on the arms' shared workspace, and let it settle."""
        link = self._obj.lengths[0]
        start = chain_points((0.0, 0.0), [float(d) for d in configuration.degrees()], link)
        goal_rel = list(self._setup.goal_line) or chain_points(
            (0.0, 0.0), [float(d) for d in goal.degrees()], link
        )
        both = np.array(start + goal_rel)
        centre = (both.min(axis=0) + both.max(axis=0)) / 2
        work = self.world.arm.work_centre
        base = (work[0] - float(centre[0]), work[1] - float(centre[1]))
        self.goal_line = placed(goal_rel, base)
        self._goal_orientations, self.last_centreline = None, None
        self.world.place(placed(start, base))
        self.world.step(200)
        self._first = base

    # -- sensing ----------------------------------------------------------------------
    def look(self, frame: AngleFrame) -> TagLook:
        """One look of the depth camera: the abstraction's orientations in ``frame``, or
        every reading missing when no centreline was found."""
        line = self.centreline()
        self.last_centreline = line
        if line.status is not CentrelineStatus.FOUND:
            return TagLook(self._first, (None,) * self._obj.joints)
        a = abstraction(line.points, self._obj.joints)
        self._first = a.base
        readings: tuple[float | None, ...] = a.orientations
        if frame is AngleFrame.RELATIVE:
            readings = tuple(t - p for t, p in zip(a.orientations, (0.0, *a.orientations[:-1]),
                                                   strict=True))
        return TagLook(a.base, readings)

    def centreline(self) -> Centreline:
        """The rope's centreline from :data:`FRAMES_PER_LOOK` averaged depth frames."""
        frames = [self.depth.frame(self.world.data) for _ in range(FRAMES_PER_LOOK)]
        stack = np.stack([f.depth for f in frames])
        seen = np.isfinite(stack).sum(axis=0)
        # A pixel no frame returned stays NaN (no return), without nanmean's warning.
        depth = np.where(seen > 0, np.nansum(stack, axis=0) / np.maximum(seen, 1), np.nan)
        points, _ = back_project(depth, frames[0].intrinsics)
        world = frames[0].pose.to_world(points)
        if self._table is None:
            fit = fit_plane(world, self._planes, iterations=60)
            self._table = fit.plane.facing(np.array([0.0, 0.0, 1.0]))
        heights = self._table.height(world)
        cells = rope_cells(world, heights)
        return extract(cells, self.cable.length, self._first, cloud=(world, heights))

    # -- reach and execution ----------------------------------------------------------
    def _physical(
        self,
        m: Manipulation,
        estimate: Pose,
        degrees: float,
        arms: tuple[str, str],
        share: float = LEVER_SHARES[0],
    ) -> PhysicsManipulation:
        """Pin at the joint point, take the turning side ``share`` of its length along
        (:data:`LEVER_SHARES`)."""
        turn, hold = arms
        link = self._obj.lengths[0]
        at_arc = self._spotter(estimate)
        along = (m.joint - 1) * link  # the pin's arc length from the first end
        pivot = at_arc(along)[0]
        side = self.cable.length - along if m.side is Side.DOWNSTREAM else along
        reach = max(TURN_REACH, link, side * share if share else LAYING_LEVER)
        if m.side is Side.DOWNSTREAM:
            at = min(along + reach, self.cable.length - END_INSET)
        else:
            at = max(along - reach, END_INSET)
        turn_point, turn_deg = at_arc(at)
        pin_point, pin_deg = at_arc(max(along, 0.02))
        world = self.world
        pin = Grasp(hold, world.nearest_body(pin_point), pin_point, pin_deg)
        grip = Grasp(turn, world.nearest_body(turn_point), turn_point, turn_deg)
        # The pin turns in place with the sweep, so that the cable bends at the joint
        # point, when the side it holds is long enough for the table's friction to keep
        # that side still; a short end would only swing with it.
        held_side = along if m.side is Side.DOWNSTREAM else self.cable.length - along
        # At the rope's end there is nothing to hold: the pin turns with the sweep, or it
        # would keep the first link as it is (measured: a still pin at the first end let
        # turns of j1 bend the cable past it while l1 turned the other way).
        turns = held_side >= PIN_TURNS or held_side < END_INSET
        return PhysicsManipulation(grip, pin, pivot, degrees, hold_turns=turns)

    def _spotter(self, estimate: Pose) -> Callable[[float], tuple[Point, float]]:
        """The point ``s`` metres along the rope and its heading (degrees), on the last
        centreline seen when there is one: the chain of the estimate's links cuts the
        corners of a bend (8 mm off the cable for k = 10 on a 16 cm radius) and carries
        every link's reading error to the far end, where the hand then closes on air."""
        line = self.last_centreline
        if line is not None and line.status is CentrelineStatus.FOUND:
            seen = line.points
            scale = polyline_length(seen) / self.cable.length
            return lambda s: point_along(seen, s * scale)
        link = self._obj.lengths[0]
        points = chain_points(estimate.base, estimate.orientations, link)
        return lambda s: _point_at(points, estimate.orientations, link, s)

    def reach(
        self,
        manipulation: Manipulation,
        estimate: Pose,
        available: Sequence[str],
        command_deg: float,
    ) -> ArmChoice | None:
        """The first lever (:data:`LEVER_SHARES`) and arm pair whose pin and sweep have IK
        solutions and no collision."""
        upstream = (manipulation.joint - 1) * self._obj.lengths[0]
        if manipulation.side is Side.UPSTREAM and upstream > UPSTREAM_LONGEST + 1e-9:
            # The rope's first end is where the goal is laid from: a sweep of a long
            # upstream side moves the shape off its place. Refused, the loop plans
            # around it.
            return None
        pairs = itertools.permutations(available, 2)
        for share, (turn, hold) in itertools.product(LEVER_SHARES, list(pairs)):
            m = self._physical(manipulation, estimate, command_deg, (turn, hold), share)
            if not isinstance(plan_motion(self.world, m), ManipulationResult):
                self._spots[(manipulation, turn, hold)] = (m, share)
                return ArmChoice(turn, hold)
        return None

    def execute(
        self,
        manipulation: Manipulation,
        primitives: Sequence[Primitive],
        *,
        estimate: Pose,
        command_deg: float,
        action_number: int,
    ) -> Execution:
        """Pin, sweep, release, settle; the outcome, frames and the shape error after."""
        turn, hold = primitive_arms(primitives)
        if hold is None:  # the dispatcher's table-held l1: the rope still needs a pin
            hold = next(a for a in ("left", "right") if a != turn)
        m, share = self._spots.pop((manipulation, turn, hold), (None, LEVER_SHARES[0]))
        if m is None:
            m = self._physical(manipulation, estimate, command_deg, (turn, hold), share)
        slip_at = 0.5 if action_number in self._setup.faults.forced_slips else None
        wall, before = time.perf_counter(), self.world.state()
        result = self.executor.execute(m, PhysicsFaults(slip_at))
        regrasps = 0
        while result.outcome is PhysicsOutcome.MISSED_GRASP and regrasps < REGRASPS:
            # The hands are home again with nothing moved: look again, take it where the
            # cable is now seen.
            regrasps += 1
            self.last_centreline = self.centreline()
            m = self._physical(manipulation, estimate, command_deg, (turn, hold), share)
            result = self.executor.execute(m, PhysicsFaults(slip_at))
        # No settling wait: the retreat (2.4 s after the hands open) is the settling.
        wall = time.perf_counter() - wall
        outcome = OUTCOMES[result.outcome]
        unstable = self.world.unstable()
        if unstable:
            # MuJoCo reset a diverged simulation to the model's start: nothing physical
            # is left of the action, so the world goes back to before it, and says so.
            self.world.restore(before)
            self._raw, outcome = [], Outcome.BLOCKED
        if unstable:
            result = replace(result, message="the simulation became unstable: state restored")
        error = self.error()
        caption = (
            f"action {action_number}: {manipulation} - pin {hold}, sweep {turn}; "
            f"error {100 * error.norm_m:.1f} cm"
        )
        alert = unstable or result.outcome is not PhysicsOutcome.DONE
        if alert:
            caption += f" >> {result.outcome.value.upper()}: {result.message}"
        pose = self.pose
        frames = tuple(
            Frame(pose, caption, picture=captioned(image, caption, alert=alert))
            for image in self._raw
        )
        self._raw = []
        details: dict[str, object] = {
            "ik_status": result.ik_status.value,
            "message": result.message,
            "pin": {"body": m.hold.link if m.hold else None, "point": _rounded(m.pivot)},
            "sweep": {"body": m.turn.link, "point": _rounded(m.turn.point)},
            "regrasps": regrasps,
            "shape_error": error.to_dict(),
            "unstable": unstable,
            "simulated_seconds": round(result.seconds, 3),
            "wall_seconds": round(wall, 3),
        }
        return Execution(pose, outcome, (), frames, None, details)

    def snapshot(self, caption: str) -> Frame:
        """The front camera now, the goal drawn over it, captioned with the error."""
        error = self.error()
        caption = f"{caption}; error {100 * error.norm_m:.1f} cm"
        alert = caption.startswith(("replan", "stopped"))
        image = self._overlaid(self.cameras.render(self.world.data, "front"))
        return Frame(self.pose, caption, picture=captioned(image, caption, alert=alert))

    def close(self) -> None:
        """Release the renderers' GL contexts."""
        self.cameras.close()
        self.depth.close()

    def _capture(self, world: ArmWorld) -> None:
        self._raw.append(self._overlaid(self.cameras.render(self.world.data, "front")))

    def _overlaid(self, image: np.ndarray) -> np.ndarray:
        """``image`` of the front camera with the goal centreline drawn on the table."""
        pixels = project(self.world, "front", self.goal_line, image.shape[1], image.shape[0])
        out = np.ascontiguousarray(image)
        cv2.polylines(out, [pixels], False, (40, 200, 60), 2, cv2.LINE_AA)
        return out


def project(world: RopeWorld, camera: str, points: Sequence[Point], width: int, height: int
            ) -> np.ndarray:
    """Pixels (N × 2, int32) of table points seen by MuJoCo camera ``camera``."""
    cam = world.data.camera(camera)
    rotation = np.array(cam.xmat).reshape(3, 3)  # columns: camera x, y (up), −view
    fovy = math.radians(float(world.model.cam_fovy[world.model.camera(camera).id]))
    f = height / 2 / math.tan(fovy / 2)
    xyz = np.column_stack([np.asarray(points), np.full(len(points), 0.01)])
    local = (xyz - np.array(cam.xpos)) @ rotation
    u = width / 2 + f * local[:, 0] / -local[:, 2]
    v = height / 2 - f * local[:, 1] / -local[:, 2]
    return np.column_stack([u, v]).round().astype(np.int32)


def _point_at(points: Sequence[Point], orientations: Sequence[float], link: float, s: float
              ) -> tuple[Point, float]:
    """The point ``s`` metres along the chain and its link's orientation (degrees)."""
    index = min(len(orientations) - 1, max(0, int(s // link)))
    rest = s - index * link
    x, y = points[index]
    theta = orientations[index]
    rad = math.radians(theta)
    return (x + rest * math.cos(rad), y + rest * math.sin(rad)), theta


def _rounded(p: Point) -> list[float]:
    return [round(p[0], 4), round(p[1], 4)]

