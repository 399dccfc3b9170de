"""The physics backend: the robot loop's world in MuJoCo (docs/explanation/physics.md).

A thin adapter over :mod:`artiplan.physics`: the object is a MuJoCo body chain, two
published arms (:data:`artiplan.physics.arms.ARM_MODELS`) reach by their kinematics (IK),
the tag sensor is the overhead camera read by ``cv2.aruco``, and a manipulation runs as the
six primitives through contact dynamics. Frames are pictures from the ``front`` camera,
captioned with the action and its outcome.

The object is laid as a person who knows the task would lay it
(:mod:`artiplan.robot.laying`). Reach is still the arms' own: the loop's plans come from
its perception and may differ.
"""

from __future__ import annotations

import itertools
import random
import time
from collections.abc import Sequence

import numpy as np

from artiplan.formulations import AngleFrame
from artiplan.model import ArticulatedObject, Configuration
from artiplan.perception.chain import BAND_FLOOR, ChainEstimate, ChainStructure, perceive_chain
from artiplan.physics.arm_model import Mount
from artiplan.physics.arms import DEFAULT_ARM
from artiplan.physics.camera import Cameras, ImageNoise, TagObservation
from artiplan.physics.control import Executor
from artiplan.physics.depth import DepthCamera, DepthNoise
from artiplan.physics.manipulation import (
    DEFAULT_SPOTS,
    SPOT_CHOICES,
    Grasp,
    GraspSpots,
    ManipulationResult,
    manipulation_for,
    slide_for,
)
from artiplan.physics.manipulation import Faults as PhysicsFaults
from artiplan.physics.manipulation import Manipulation as PhysicsManipulation
from artiplan.physics.manipulation import Outcome as PhysicsOutcome
from artiplan.physics.motion import plan_motion
from artiplan.physics.scene import JointCharacter
from artiplan.physics.video import VIDEO_PIXELS, captioned
from artiplan.physics.world import ArmWorld, PhysicsWorld
from artiplan.robot.backend import (
    BackendSetup,
    Execution,
    Frame,
    Outcome,
    PerceptionMode,
    PrimitiveRecord,
    TagLook,
    TagSighting,
)
from artiplan.robot.dispatch import ArmChoice, Kind, Manipulation, Primitive, primitive_arms
from artiplan.robot.laying import chain_pose, laid_for_task
from artiplan.robot.perception import ChainTrack, base_from_first, in_frame
from artiplan.robot.reposition import Slide, slide_grips, slide_shift
from artiplan.robot.scene import JointKind, Point, Pose

#: Grips a slide tries before giving up (each is a motion plan).
SLIDE_TRIES = 12

#: The robot's joint kinds as the physics scene's joint characters.
CHARACTERS = {JointKind.STIFF: JointCharacter.STIFF, JointKind.LOOSE: JointCharacter.LOOSE}

#: The physics layer's outcomes as the loop's.
OUTCOMES = {
    PhysicsOutcome.DONE: Outcome.DONE,
    PhysicsOutcome.SLIPPED: Outcome.SLIPPED,
    PhysicsOutcome.MISSED_GRASP: Outcome.MISSED,
    PhysicsOutcome.GRIPPER_FAILED: Outcome.GRIPPER_FAILED,
    PhysicsOutcome.JAMMED: Outcome.BLOCKED,
    PhysicsOutcome.UNREACHABLE: Outcome.UNREACHABLE,
    PhysicsOutcome.IK_FAILURE: Outcome.IK_FAILED,
    PhysicsOutcome.COLLISION: Outcome.IK_FAILED,  # no collision-free joint trajectory
    PhysicsOutcome.STOPPED: Outcome.STOPPED,
}


class PhysicalWorld:
    """The physics backend (the :class:`~artiplan.robot.backend.RobotBackend` protocol):
    the arm model ``arm`` at ``mounts`` (its default layout unless given)."""

    def __init__(
        self,
        setup: BackendSetup,
        rng: random.Random,
        arm: str = DEFAULT_ARM,
        mounts: tuple[Mount, ...] | None = None,
    ) -> None:
        self._setup, self._rng = setup, rng
        self._obj = setup.preset.object()
        self.world = PhysicsWorld(self._obj, CHARACTERS[setup.preset.kind], arm, mounts)
        pixels = self.world.config.camera_pixels
        self.cameras = Cameras(self.world.model, {"overhead": pixels, "front": VIDEO_PIXELS})
        self._raw: list[np.ndarray] = []  # this action's frames, captioned when it ends
        self._caption = ""
        self._looking: list[Frame] = []  # frames of the arms raised to look, before an action
        hook = self._capture if setup.record_frames else None
        self.executor = Executor(self.world, on_frame=hook)
        self._track = ChainTrack([None] * self._obj.joints, self._obj.base)
        self._spots: dict[tuple[Manipulation, str, str | None], GraspSpots] = {}
        self._noise = ImageNoise(*setup.image_noise)
        # Drawn only when there is noise, so that a run without it keeps its fault draws.
        active = any(setup.image_noise)
        self._pixels = np.random.default_rng(rng.getrandbits(64) if active else 0)
        self._depth: DepthCamera | None = None
        if setup.perceive_by is PerceptionMode.DEPTH:
            # Its own generator, drawn once: the run's fault draws stay as they were.
            noise = np.random.default_rng(rng.getrandbits(64))
            self._depth = DepthCamera(self.world.model, DepthNoise(setup.depth_noise), noise)

    @property
    def obj(self) -> ArticulatedObject:
        """The object manipulated."""
        return self._obj

    @property
    def depth_camera(self) -> DepthCamera | None:
        """The depth camera the object is perceived by (``None``: it is seen by tags)."""
        return self._depth

    @property
    def table(self) -> Point:
        """The table top's half-sizes: nothing may push the object over its edges."""
        return self.world.config.table_half_size

    @property
    def pose(self) -> Pose:
        """The true pose, read off the simulator."""
        true = self.world.pose()
        return Pose(true.base, true.orientations)

    def reset(self, configuration: Configuration, goal: Configuration) -> None:
        """Lay the object for the task (module docstring) and let it settle."""
        world, lay_at = self.world, self._setup.lay_at
        table = world.config.table_half_size
        centre = world.arm.work_centre if lay_at is None else lay_at
        pose = laid_for_task(
            self._obj,
            configuration,
            goal,
            self._setup.model,
            centre=centre,
            table=table,
            strict=lay_at is not None,
        )
        self.world.place(chain_pose(pose))
        self.world.step(100)
        # As a person states it: which end is l1 of an object that looks the same from
        # both (depth perception of a symmetric chain needs it before the first look).
        stated = tuple(float(d) for d in configuration.degrees())
        self._track = ChainTrack([None] * self._obj.joints, self._track.base, stated)

    # -- sensing ----------------------------------------------------------------------
    def look(self, frame: AngleFrame) -> TagLook:
        """One overhead frame, its tags detected: readings in ``frame``, ``None`` for a tag
        not found (or, relative, whose upstream neighbour was not found).

        The arms wait at home, where each hides a patch of the table by its own edge: when
        a tag is missing the robot raises them out of the camera's view, looks again and
        brings them back."""
        if self._depth is not None:
            return self._look_by_depth(frame, self._depth)
        seen = self._tags()
        if len(seen) < self._obj.joints and self.executor.clear_view():
            seen = self._tags()
            self._back_home(
                "a tag hidden: the arms rise out of the camera's view and it looks again"
            )
        orientations = self._track.seen([
            o.orientation_deg if (o := seen.get(link)) is not None else None
            for link in range(1, self._obj.joints + 1)
        ])
        first = seen.get(1)
        if first is not None and orientations[0] is not None:
            self._track.base = base_from_first(first.centre, orientations[0],
                                               self._obj.lengths[0])
        sightings = tuple(TagSighting(o.link, o.orientation_deg, o.centre) for o in seen.values())
        return TagLook(self._track.base, in_frame(frame, orientations), sightings)

    def _back_home(self, caption: str) -> None:
        """Bring the raised arms home; the frames of looking, captioned."""
        self.executor.go_home()
        pose = self.pose
        self._looking += [Frame(pose, caption, picture=captioned(i, caption)) for i in self._raw]
        self._raw = []

    def _look_by_depth(self, frame: AngleFrame, camera: DepthCamera) -> TagLook:
        """One depth frame, the chain fitted to it; when a link is unseen the arms rise out
        of the view and the camera looks again, as for a hidden tag."""
        fit = self._chain(camera)
        if None in fit.orientations and self.executor.clear_view():
            fit = self._chain(camera)
            self._back_home("a link hidden: the arms rise out of the depth camera's view")
        orientations = self._track.seen(fit.orientations)
        if fit.orientations[0] is not None:
            self._track.base = fit.base
        return TagLook(self._track.base, in_frame(frame, orientations))

    def _chain(self, camera: DepthCamera) -> ChainEstimate:
        """The chain in one depth frame; the belief (or, before the first look, the
        stated configuration) tells which end is ``l1``."""
        config = self.world.config
        structure = ChainStructure(self._obj.lengths, config.link_width, config.link_thickness)
        shot = camera.look(self.world.data, BAND_FLOOR * structure.thickness)
        return perceive_chain(shot.depth, shot.intrinsics, shot.pose, structure,
                              self._track.prior())

    def _tags(self) -> dict[int, TagObservation]:
        """The object's tags found in one overhead frame (with the setup's image noise)."""
        image = self._noise.apply(self.cameras.render(self.world.data, "overhead"), self._pixels)
        tag_height = self.world.config.link_thickness + 0.001
        found = self.cameras.observe(self.world.data, image, tag_height)
        return {o.link: o for o in found if o.link <= self._obj.joints}

    # -- reach and execution ----------------------------------------------------------
    def reach(
        self,
        manipulation: Manipulation,
        estimate: Pose,
        available: Sequence[str],
        command_deg: float,
    ) -> ArmChoice | None:
        """The first arm pair (arms on their own side first) and grasp spots for which every
        IK target of the manipulation, arc included, has a solution and the motion is free
        of collisions; the spots are kept for :meth:`execute`."""
        pairs = _pairs(manipulation, estimate, self._obj, available)
        for spots, (turn, hold) in itertools.product(SPOT_CHOICES, pairs):
            m = self._physical(manipulation, estimate, command_deg, turn, hold, spots=spots)
            if not isinstance(plan_motion(self.world, m), ManipulationResult):
                self._spots[(manipulation, turn, hold)] = spots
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
        """Run the six primitives in the simulator; the outcome, records and frames."""
        turn, hold = primitive_arms(primitives)
        spots = self._spots.pop((manipulation, turn, hold), DEFAULT_SPOTS)
        m = self._physical(manipulation, estimate, command_deg, turn, hold, spots=spots)
        faults = self._faults(action_number)
        before, wall = self.pose, time.perf_counter()
        self._caption = f"action {action_number}: {manipulation} — {turn} arm turns"
        result = self.executor.execute(m, faults)
        wall = time.perf_counter() - wall
        after = self.pose
        outcome = OUTCOMES[result.outcome]
        if self._depth is not None:
            self._track.expect(estimate.turned(self._obj, manipulation.joint,
                                               manipulation.side, command_deg))
        frames = self._captioned_frames(after, result)
        actual = _turned_by(before, after, manipulation)
        records = tuple(_record(p, m, command_deg, actual, outcome) for p in primitives)
        failed = None
        if outcome is Outcome.GRIPPER_FAILED:
            failed = next(iter(faults.failed_grippers), None)
        details: dict[str, object] = {
            "ik_status": result.ik_status.value,
            "message": result.message,
            "contacts": [
                {"kind": c.kind.name.lower(), "between": [c.first, c.second], "t": round(c.time, 3)}
                for c in result.contacts
            ],
            "primitives": [
                {"primitive": r.primitive.value, "arms": list(r.arms), "t": round(r.time, 3)}
                for r in result.primitives
            ],
            "simulated_seconds": round(result.seconds, 3),
            "wall_seconds": round(wall, 3),
        }
        return Execution(after, outcome, records, frames, failed, details)

    def slide(
        self, estimate: Pose, available: Sequence[str], action_number: int
    ) -> tuple[Slide, Execution] | None:
        """The repositioning primitive (:mod:`artiplan.robot.reposition`): two arms slide
        the object toward the arms' work centre, the first grip whose motion is free."""
        centre = self.world.arm.work_centre
        shift = slide_shift(self._obj, estimate, centre, self.table)
        if shift is None:
            return None
        believed = chain_pose(estimate)
        for links, arms in slide_grips(self._obj, estimate, available)[:SLIDE_TRIES]:
            m = slide_for(self._obj, believed, links, arms, shift)
            if not isinstance(plan_motion(self.world, m), ManipulationResult):
                break
        else:
            return None
        faults = self._faults(action_number)
        wall = time.perf_counter()
        chosen = Slide(links, arms, shift)
        self._caption = f"action {action_number}: slide l{links[0]}, l{links[1]} toward the arms"
        result = self.executor.execute(m, faults)
        wall = time.perf_counter() - wall
        outcome = OUTCOMES[result.outcome]
        failed = None
        if outcome is Outcome.GRIPPER_FAILED:
            failed = next(iter(faults.failed_grippers), None)
        details: dict[str, object] = {
            "message": result.message,
            "shift_m": [round(v, 3) for v in shift],
            "simulated_seconds": round(result.seconds, 3),
            "wall_seconds": round(wall, 3),
        }
        if self._depth is not None:  # the next look's prior: the chain slid
            slid = (estimate.base[0] + shift[0], estimate.base[1] + shift[1])
            self._track.expect(Pose(slid, estimate.orientations))
        frames = self._captioned_frames(self.pose, result)
        return chosen, Execution(self.pose, outcome, (), frames, failed, details)

    def judge(self) -> dict[str, object]:
        """Nothing beyond the configuration is measured."""
        return {}

    def snapshot(self, caption: str) -> Frame:
        """A picture of the front camera now, captioned."""
        image = self.cameras.render(self.world.data, "front")
        alert = caption.startswith(("replan", "stopped"))
        return Frame(self.pose, caption, picture=captioned(image, caption, alert=alert))

    def close(self) -> None:
        """Release the renderers' GL contexts."""
        self.cameras.close()
        if self._depth is not None:
            self._depth.close()

    # -- helpers ----------------------------------------------------------------------
    def _physical(
        self,
        m: Manipulation,
        estimate: Pose,
        degrees: float,
        turn: str,
        hold: str | None,
        *,
        spots: GraspSpots,
    ) -> PhysicsManipulation:
        rotation = (m.joint, m.side, degrees)
        held = hold if m.held is not None else None
        return manipulation_for(self._obj, chain_pose(estimate), rotation, turn, held, spots=spots)

    def _faults(self, action_number: int) -> PhysicsFaults:
        faults = self._setup.faults
        slip_at = None
        if action_number in faults.forced_slips:
            slip_at = 0.5
        elif faults.slip > 0 and self._rng.random() < faults.slip:
            slip_at = self._rng.uniform(0.3, 0.7)
        failed: frozenset[str] = frozenset()
        if faults.failing_gripper is not None and action_number >= faults.gripper_fails_at:
            failed = frozenset({faults.failing_gripper})
        return PhysicsFaults(slip_at, failed)

    def _capture(self, world: ArmWorld) -> None:
        self._raw.append(self.cameras.render(world.data, "front"))

    def _captioned_frames(self, pose: Pose, result: ManipulationResult) -> tuple[Frame, ...]:
        """The action's frames, captioned once its outcome is known (an outcome other than
        done is stamped in red on all of them: the video then shows where it happened)."""
        caption, alert = self._caption, result.outcome is not PhysicsOutcome.DONE
        if alert:
            caption = f"{caption} >> {result.outcome.value.upper()}: {result.message}"
        frames = tuple(
            Frame(pose, caption, picture=captioned(image, caption, alert=alert))
            for image in self._raw
        )
        self._raw = []
        looking, self._looking = tuple(self._looking), []
        return looking + frames


def _pairs(
    m: Manipulation, estimate: Pose, obj: ArticulatedObject, available: Sequence[str]
) -> list[tuple[str, str | None]]:
    """Arm assignments to try, uncrossed first (the turning arm on its link's side)."""
    points = estimate.midpoints(obj)
    turn_x = points[m.turned - 1][0]
    if m.held is None:
        return sorted(
            ((a, None) for a in available), key=lambda p: (turn_x < 0) != (p[0] == "left")
        )
    hold_x = points[m.held - 1][0]
    pairs: list[tuple[str, str | None]] = list(itertools.permutations(available, 2))
    return sorted(pairs, key=lambda p: (turn_x < hold_x) != (p[0] == "left"))


def _turned_by(before: Pose, after: Pose, m: Manipulation) -> float:
    """How far the turned link turned relative to the held one (degrees)."""
    turned = after.orientations[m.turned - 1] - before.orientations[m.turned - 1]
    if m.held is not None:
        turned -= after.orientations[m.held - 1] - before.orientations[m.held - 1]
    return turned


def _record(
    p: Primitive, m: PhysicsManipulation, commanded: float, actual: float, outcome: Outcome
) -> PrimitiveRecord:
    grasp: Grasp | None = m.turn if p.arm == m.turn.arm else m.hold
    if p.kind is Kind.ROTATE:
        ended = None if outcome is Outcome.DONE else outcome
        return PrimitiveRecord(p, grasp.point if grasp else None, commanded, actual, ended)
    if p.kind in (Kind.HOLD, Kind.GRASP) and grasp is not None:
        return PrimitiveRecord(p, grasp.point)
    return PrimitiveRecord(p)
