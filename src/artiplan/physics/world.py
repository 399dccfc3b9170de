"""The simulated world: the compiled scene, its state, and what can be read off it.

:class:`PhysicsWorld` owns the MuJoCo model and data. It places the object, reads its
true pose, drives the arms' position actuators and fingers, switches grasp welds, and
classifies contacts. Motion planning lives in :mod:`artiplan.physics.motion`, the
primitives in :mod:`artiplan.physics.control`.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, replace
from typing import Any

import mujoco
import numpy as np

from artiplan.model import ArticulatedObject, joint_positions
from artiplan.physics.arm_model import ArmModel, Mount
from artiplan.physics.arms import DEFAULT_ARM, arm_model, compile_spec
from artiplan.physics.ik import ArmKinematics
from artiplan.physics.scene import (
    DEFAULT_CONFIG,
    JointCharacter,
    SceneConfig,
    build_scene,
    hinge,
    link_body,
)

Point = tuple[float, float]


@dataclass(frozen=True, slots=True)
class ChainPose:
    """A continuous pose of the object on the table: where ``j1`` is (metres) and every
    link's absolute orientation (degrees, any range)."""

    base: Point
    orientations: tuple[float, ...]

    def points(self, obj: ArticulatedObject) -> list[Point]:
        """``j1 … jn`` and the free end of ``ln``."""
        return joint_positions(replace(obj, base=self.base), self.orientations)

    def along(self, obj: ArticulatedObject, link: int, fraction: float) -> Point:
        """The point ``fraction`` of the way along link ``l_link`` from its joint."""
        pts = self.points(obj)
        (x0, y0), (x1, y1) = pts[link - 1], pts[link]
        return (x0 + fraction * (x1 - x0), y0 + fraction * (y1 - y0))


class ContactKind(enum.Enum):
    """Contacts that matter to the loop (finger-on-grasped-link and object-on-table are
    the intended ones and not reported)."""

    SELF = "object links touch"
    ARM_OBJECT = "an arm touches the object"
    ARM_ARM = "the arms touch"
    ARM_TABLE = "an arm touches the table"
    ARM_SELF = "an arm touches itself"


@dataclass(frozen=True, slots=True)
class ContactEvent:
    """One contact: its kind, the two things touching, and the simulated time (s)."""

    kind: ContactKind
    first: str
    second: str
    time: float

    def __str__(self) -> str:
        return f"{self.first} touches {self.second} at t = {self.time:.2f} s"


class ArmWorld:
    """A compiled scene with both arms (``mounts``) and graspable ``bodies`` (the object's,
    named in the scene; body ``i`` is grasp target ``i``, 1-based), ready to step: what
    motion planning and the primitives need, whatever the object is (a chain of links,
    a cable).

    One inactive weld per hand and body is declared before compiling (MuJoCo cannot add
    an equality constraint at run time); a grasp switches one on.
    """

    def __init__(
        self,
        spec: Any,
        arm: ArmModel,
        mounts: tuple[Mount, ...],
        bodies: tuple[str, ...],
        config: SceneConfig = DEFAULT_CONFIG,
    ) -> None:
        self.arm, self.mounts, self.config, self.bodies = arm, mounts, config, bodies
        for mount in mounts:
            for index, body in enumerate(bodies, start=1):
                spec.add_equality(
                    name=_weld_name(mount.name, index),
                    type=mujoco.mjtEq.mjEQ_WELD,
                    objtype=mujoco.mjtObj.mjOBJ_BODY,
                    name1=mount.prefix + self.arm.hand_body,
                    name2=body,
                    active=False,
                )
        self.model: Any = compile_spec(spec)
        # A stiff grasp: the fastest time constant that is stable at the time step.
        self.model.eq_solref[:] = [2 * config.timestep, 1.0]
        self.model.eq_solimp[:] = [0.95, 0.99, 0.001, 0.5, 2.0]
        self.data: Any = mujoco.MjData(self.model)
        self._scratch: Any = mujoco.MjData(self.model)
        owners = {body: link_body(i) for i, body in enumerate(bodies, start=1)}
        self._body_owner = [
            self._owner(self.model.body(b).name, owners) for b in range(self.model.nbody)
        ]
        self._body_ids = [int(self.model.body(b).id) for b in bodies]
        # Per geom: does it belong to the table (0), the object (1) or an arm (2)? An
        # object-on-table contact is never reported, and a cable has dozens every step.
        kinds = [0 if o == "table" else 1 if o in owners.values() else 2 for o in self._body_owner]
        self._geom_kind = np.array(kinds, dtype=np.int8)[self.model.geom_bodyid]
        self._arm_qpos = {m.name: self._addresses(m, self.arm.arm_joints) for m in mounts}
        self._finger_qpos = {m.name: self._addresses(m, self.arm.finger_joints) for m in mounts}
        self._arm_ctrl = {m.name: self._actuators(m, self.arm.arm_joints) for m in mounts}
        self._finger_ctrl = {m.name: self._actuators(m, self.arm.finger_joints) for m in mounts}
        self.kinematics = {m.name: ArmKinematics(self.arm, m) for m in mounts}
        #: Fingers on a body this close to the grasped one are part of the grasp: a cable's
        #: bodies are shorter than the finger pads are wide.
        self.grasp_span = 0

    def _addresses(self, mount: Mount, joints: tuple[str, ...]) -> list[int]:
        return [int(self.model.joint(mount.prefix + j).qposadr[0]) for j in joints]

    def _actuators(self, mount: Mount, joints: tuple[str, ...]) -> list[int]:
        return [int(self.model.actuator(mount.prefix + j).id) for j in joints]

    def _owner(self, body: str, owners: dict[str, str]) -> str:
        """Who a scene body belongs to: an arm (its prefix), object body ``i`` (``l<i>``),
        or the table (everything else)."""
        if body in owners:
            return owners[body]
        if "/" in body:
            return body.split("/", 1)[0]
        return "table"

    @property
    def time(self) -> float:
        """Simulated time since the world was made, in seconds."""
        return float(self.data.time)

    def arm_q(self, arm: str) -> tuple[float, ...]:
        """The arm's measured joint angles, radians."""
        return tuple(float(self.data.qpos[a]) for a in self._arm_qpos[arm])

    def arm_command(self, arm: str) -> tuple[float, ...]:
        """The arm's current position set-points, radians."""
        return tuple(float(self.data.ctrl[a]) for a in self._arm_ctrl[arm])

    def finger_opening(self, arm: str) -> float:
        """The mean finger joint position of the arm (metres, 0 = closed)."""
        return float(np.mean([self.data.qpos[a] for a in self._finger_qpos[arm]]))

    def set_arm(self, arm: str, q: tuple[float, ...], *, qpos: bool = False) -> None:
        """Command the arm's position actuators to ``q`` (and teleport there if ``qpos``)."""
        for act, adr, value in zip(self._arm_ctrl[arm], self._arm_qpos[arm], q, strict=True):
            self.data.ctrl[act] = value
            if qpos:
                self.data.qpos[adr] = value

    def set_fingers(self, arm: str, opening: float, *, qpos: bool = False) -> None:
        """Command both fingers of the arm to ``opening`` (metres each)."""
        for act, adr in zip(self._finger_ctrl[arm], self._finger_qpos[arm], strict=True):
            self.data.ctrl[act] = opening
            if qpos:
                self.data.qpos[adr] = opening

    def step(self, steps: int = 1) -> None:
        """Advance the simulation ``steps`` time steps."""
        mujoco.mj_step(self.model, self.data, nstep=steps)

    def fingers_on(self, arm: str, link: int) -> bool:
        """Whether both of the arm's fingers touch object body ``link`` (a pinch, not a
        poke), or a body within :attr:`grasp_span` of it (a cable's short bodies)."""
        fingers = {self.model.body(self.arm_body(arm, f)).id for f in self.arm.finger_bodies}
        lo, hi = max(0, link - 1 - self.grasp_span), link + self.grasp_span
        targets = set(self._body_ids[lo:hi])
        touching: set[int] = set()
        for contact in self.data.contact[: self.data.ncon]:
            b1 = int(self.model.geom_bodyid[contact.geom1])
            b2 = int(self.model.geom_bodyid[contact.geom2])
            if b1 in targets and b2 in fingers:
                touching.add(b2)
            elif b2 in targets and b1 in fingers:
                touching.add(b1)
        return touching == fingers

    def held_body(self, arm: str, link: int) -> int:
        """The object body (1-based) the arm's closed fingers hold when told to take
        ``link``: ``link`` itself, or on a cable (:attr:`grasp_span`) the body within the
        span whose origin is nearest the middle between the fingertips, so the weld
        locks the body that is really in the pinch rather than one a few centimetres off."""
        if self.grasp_span == 0:
            return link
        tips = [self.data.xpos[self.model.body(self.arm_body(arm, f)).id]
                for f in self.arm.finger_bodies]
        centre = np.mean(tips, axis=0)[:2]
        lo, hi = max(1, link - self.grasp_span), min(len(self.bodies), link + self.grasp_span)
        return min(range(lo, hi + 1), key=lambda i: float(
            np.linalg.norm(self.data.xpos[self._body_ids[i - 1]][:2] - centre)))

    def arm_body(self, arm: str, body: str) -> str:
        """The scene name of body ``body`` of the arm."""
        return f"{arm}/{body}"

    def weld(self, arm: str, link: int, on: bool) -> None:
        """Lock (or free) the arm's hand to link ``l_link`` at their current relative pose."""
        eq = self.model.equality(_weld_name(arm, link)).id
        if on:
            hand = self.model.body(self.arm_body(arm, self.arm.hand_body)).id
            target = self._body_ids[link - 1]
            self.model.eq_data[eq, :10] = _relative_pose(self.data, hand, target)
        self.data.eq_active[eq] = 1 if on else 0

    def welded(self) -> list[tuple[str, int]]:
        """The (arm, link) grasp welds switched on now."""
        return [
            (m.name, link)
            for m in self.mounts
            for link in range(1, len(self.bodies) + 1)
            if self.data.eq_active[self.model.equality(_weld_name(m.name, link)).id]
        ]

    def contacts_at(
        self,
        arms: dict[str, tuple[float, ...]],
        grasped: dict[str, int],
        qpos: np.ndarray | None = None,
    ) -> list[ContactEvent]:
        """The contacts :meth:`contacts` would report with the arms at joint angles
        ``arms`` and everything else as it is now (or as in ``qpos``: the object moved,
        :meth:`dragged`), computed on a scratch copy of the state (for checking a motion
        before making it)."""
        scratch = self._scratch
        scratch.qpos[:] = self.data.qpos if qpos is None else qpos
        for arm, q in arms.items():
            for adr, value in zip(self._arm_qpos[arm], q, strict=True):
                scratch.qpos[adr] = value
        mujoco.mj_fwdPosition(self.model, scratch)
        return self._events(scratch, grasped)

    def dragged(
        self, link: int, pivot: Point, degrees: float, shift: Point = (0.0, 0.0)
    ) -> np.ndarray | None:
        """The state (``qpos``) with the side of the object that turning body ``link``
        about ``pivot`` drags turned by ``degrees``, then all of it moved by ``shift`` (a
        slide); ``None`` when this world cannot tell (its bodies are not a chain of
        hinges): the motion check then sees them still."""
        del link, pivot, degrees, shift
        return None

    def contacts(self, grasped: dict[str, int]) -> list[ContactEvent]:
        """Contacts other than the intended ones (fingers on their grasped link, the
        object on the table, adjacent links at their joint)."""
        return self._events(self.data, grasped)

    def _events(self, data: Any, grasped: dict[str, int]) -> list[ContactEvent]:
        events: list[ContactEvent] = []
        if data.ncon == 0:
            return events
        pairs = data.contact.geom[: data.ncon]
        kinds = self._geom_kind[pairs]
        # Only contacts with an arm, or between two object bodies, can be reported.
        wanted = (kinds.max(axis=1) == 2) | (kinds.min(axis=1) == 1)
        for g1, g2 in pairs[wanted].tolist():
            b1, b2 = int(self.model.geom_bodyid[g1]), int(self.model.geom_bodyid[g2])
            kind = self._classify(b1, b2, grasped)
            if kind is not None:
                events.append(
                    ContactEvent(
                        kind, self.model.body(b1).name, self.model.body(b2).name, self.time
                    )
                )
        return events

    def _classify(self, b1: int, b2: int, grasped: dict[str, int]) -> ContactKind | None:
        o1, o2 = self._body_owner[b1], self._body_owner[b2]
        links = [o for o in (o1, o2) if o.startswith("l") and o[1:].isdigit()]
        arms = [o for o in (o1, o2) if o in self._arm_qpos]
        if len(links) == 2:
            return ContactKind.SELF if abs(int(o1[1:]) - int(o2[1:])) > 1 else None
        if len(arms) == 2:
            if o1 != o2:
                return ContactKind.ARM_ARM
            # MuJoCo already leaves out a body and its parent, and closed fingers touch
            # each other; any other pair of one arm touching is the arm folded into
            # itself (a UR10's forearm on its base).
            names = {self.model.body(b).name.split("/", 1)[1] for b in (b1, b2)}
            if names <= set(self.arm.finger_bodies):
                return None
            return ContactKind.ARM_SELF
        if arms and links:
            arm, link = arms[0], int(links[0][1:])
            body = self.model.body(b1 if o1 == arm else b2).name.split("/", 1)[1]
            held = grasped.get(arm)
            near = held is not None and abs(held - link) <= self.grasp_span
            if near and body in self.arm.finger_bodies:
                return None
            return ContactKind.ARM_OBJECT
        if arms:
            return ContactKind.ARM_TABLE
        return None


class PhysicsWorld(ArmWorld):
    """The compiled scene for one articulated object (:mod:`artiplan.physics.scene`), with
    both arms (``mounts``: the arm model's layout unless given), ready to step."""

    def __init__(
        self,
        obj: ArticulatedObject,
        character: JointCharacter,
        arm: str = DEFAULT_ARM,
        mounts: tuple[Mount, ...] | None = None,
        config: SceneConfig = DEFAULT_CONFIG,
    ) -> None:
        model = arm_model(arm)[1]
        mounts = model.layout if mounts is None else mounts
        self.obj, self.character = obj, character
        spec = build_scene(obj, character, arm, mounts, config)
        links = tuple(link_body(i) for i in range(1, obj.joints + 1))
        super().__init__(spec, model, mounts, links, config)
        self._hinge_qpos = [
            int(self.model.joint(hinge(i)).qposadr[0]) for i in range(2, obj.joints + 1)
        ]
        self._free_qpos = int(self.model.joint("j1").qposadr[0])

    def place(self, pose: ChainPose) -> None:
        """Put the object at ``pose`` (at rest) and both arms at home, fingers open."""
        mujoco.mj_resetData(self.model, self.data)
        self._write_chain(self.data.qpos, pose)
        for mount in self.mounts:
            self.set_arm(mount.name, self.kinematics[mount.name].home, qpos=True)
            self.set_fingers(mount.name, self.arm.finger_open, qpos=True)
        mujoco.mj_forward(self.model, self.data)

    def _write_chain(self, qpos: np.ndarray, pose: ChainPose) -> None:
        """Write ``pose`` into ``qpos``: ``j1``'s free joint on the table and the hinges."""
        yaw = math.radians(pose.orientations[0])
        adr = self._free_qpos
        qpos[adr : adr + 3] = [pose.base[0], pose.base[1], self.config.link_thickness / 2]
        qpos[adr + 3 : adr + 7] = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
        for adr, (a, b) in zip(
            self._hinge_qpos,
            zip(pose.orientations, pose.orientations[1:], strict=False),
            strict=True,
        ):
            qpos[adr] = math.radians(b - a)

    def dragged(
        self, link: int, pivot: Point, degrees: float, shift: Point = (0.0, 0.0)
    ) -> np.ndarray | None:
        """The state with the side of the chain that turning ``l_link`` about the joint
        nearest ``pivot`` drags (``l_link`` and everything beyond that joint) turned by
        ``degrees`` about that joint, as it truly lies, then the whole chain moved by
        ``shift``; the arms as they are."""
        now = self.pose()
        points = now.points(self.obj)
        start, end = points[link - 1], points[link]
        downstream = math.dist(pivot, start) <= math.dist(pivot, end)
        orientations = list(now.orientations)
        base = now.base
        if downstream:  # l_link … l_n turn about j_link; j1 stays unless l1 turns about it
            for i in range(link - 1, len(orientations)):
                orientations[i] += degrees
        else:  # l1 … l_link turn about j_{link+1}, which carries j1 round it
            for i in range(link):
                orientations[i] += degrees
            a = math.radians(degrees)
            dx, dy = base[0] - end[0], base[1] - end[1]
            base = (
                end[0] + math.cos(a) * dx - math.sin(a) * dy,
                end[1] + math.sin(a) * dx + math.cos(a) * dy,
            )
        qpos: np.ndarray = np.array(self.data.qpos)
        base = (base[0] + shift[0], base[1] + shift[1])
        self._write_chain(qpos, ChainPose(base, tuple(orientations)))
        return qpos

    def pose(self) -> ChainPose:
        """The object's true pose, orientations continuous from ``l1``'s yaw and the hinges."""
        adr = self._free_qpos
        w, _, _, z = self.data.qpos[adr + 3 : adr + 7]
        theta = math.degrees(2 * math.atan2(z, w))
        orientations = [theta]
        for hinge_adr in self._hinge_qpos:
            theta += math.degrees(float(self.data.qpos[hinge_adr]))
            orientations.append(theta)
        base = (float(self.data.qpos[adr]), float(self.data.qpos[adr + 1]))
        return ChainPose(base, tuple(orientations))


def _weld_name(arm: str, link: int) -> str:
    return f"{arm}/grasp-l{link}"


def _relative_pose(data: Any, body1: int, body2: int) -> np.ndarray:
    """MuJoCo's weld data for keeping ``body2`` where it is now relative to ``body1``:
    anchor (origin of body2), relative position and relative quaternion."""
    q1, q2 = np.array(data.xquat[body1]), np.array(data.xquat[body2])
    p1, p2 = np.array(data.xpos[body1]), np.array(data.xpos[body2])
    inverse = np.zeros(4)
    mujoco.mju_negQuat(inverse, q1)
    rel_pos = np.zeros(3)
    mujoco.mju_rotVecQuat(rel_pos, p2 - p1, inverse)
    rel_quat = np.zeros(4)
    mujoco.mju_mulQuat(rel_quat, inverse, q2)
    return np.concatenate([np.zeros(3), rel_pos, rel_quat])
