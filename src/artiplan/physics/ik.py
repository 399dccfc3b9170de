"""Inverse kinematics of one mounted arm, with ``mink`` (differential IK on MuJoCo).

Each arm gets its own small MuJoCo model — the arm alone, at its mount — so that solving
for one arm never moves the other or the object. The gripper always works top-down: the
tool axis points at the table and the fingers close across the link, so a target is a
point and the yaw of the finger axis.
"""

from __future__ import annotations

import enum
import math
import random
from dataclasses import dataclass
from typing import Any

import mink
import mujoco
import numpy as np

from artiplan.physics.arm_model import ArmModel, Mount
from artiplan.physics.arms import compile_spec, load_arm

_DT = 1.0  # mink integrates v·dt; with gain 1 one iteration is one Gauss–Newton step
_MAX_ITERATIONS = 60
_POSITION_TOLERANCE = 0.003  # metres
_ORIENTATION_TOLERANCE = math.radians(1.5)


class IkStatus(enum.Enum):
    """How an IK query ended."""

    SOLVED = "solved"
    UNREACHABLE = "unreachable"  # no joint configuration within tolerance of the target


@dataclass(frozen=True, slots=True)
class GripperTarget:
    """A top-down gripper pose: the tool centre point (table frame, metres) and the
    direction of the finger axis on the table, in degrees."""

    x: float
    y: float
    z: float
    finger_yaw_deg: float

    def rotation(self) -> np.ndarray:
        """The tool frame as a rotation matrix: z down, y along the finger axis."""
        yaw = math.radians(self.finger_yaw_deg)
        y_axis = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        z_axis = np.array([0.0, 0.0, -1.0])
        return np.column_stack([np.cross(y_axis, z_axis), y_axis, z_axis])


@dataclass(frozen=True, slots=True)
class IkSolution:
    """The result of one IK query: status, arm joint angles (radians), remaining errors."""

    status: IkStatus
    q: tuple[float, ...]
    position_error: float
    orientation_error: float


class ArmKinematics:
    """IK for one arm model at one mount, warm-started from a given joint configuration."""

    def __init__(self, model: ArmModel, mount: Mount) -> None:
        spec, self.arm = load_arm(model.name)
        self.mount = mount
        root = mujoco.MjSpec()
        frame = root.worldbody.add_frame(pos=[mount.x, mount.y, mount.z], quat=list(mount.quat()))
        root.attach(spec, prefix=mount.prefix, frame=frame)
        self._model: Any = compile_spec(root)
        self._configuration = mink.Configuration(self._model)
        self._tcp = mount.prefix + model.tcp_site
        self._task = mink.FrameTask(
            frame_name=self._tcp,
            frame_type="site",
            position_cost=1.0,
            orientation_cost=0.5,
            lm_damping=1e-2,
        )
        self._posture = mink.PostureTask(self._model, cost=1e-3)
        self._limits = [mink.ConfigurationLimit(self._model)]
        self._arm_dofs = [
            int(self._model.joint(mount.prefix + name).qposadr[0]) for name in model.arm_joints
        ]
        self._posture.set_target(self.full_q(model.home))
        self.home = self._find_pose(mount, 0.35, 0.45) or self.arm.home
        view = model.clear_view
        #: The arm out of the overhead camera's view (``None``: the model has no such pose).
        self.clear = None if view is None else self._find_pose(mount, *view)
        self._posture.set_target(self.full_q(self.home))

    def _find_pose(self, mount: Mount, inward: float, height: float) -> tuple[float, ...] | None:
        """The hand ``inward`` from the base towards the table and ``height`` above it,
        pointing down, found by IK from the model's upright home and a reaching pose: for
        ``home``, the retreated pose, high above the table near the arm's own edge."""
        facing = math.radians(mount.yaw_deg)
        target = GripperTarget(
            mount.x + inward * math.cos(facing), mount.y + inward * math.sin(facing), height, 0.0
        )
        for seed in (self.arm.home, self.arm.reaching):
            solution = self.solve_from(target, seed)
            if solution.status is IkStatus.SOLVED:
                return solution.q
        return None

    def spread_seeds(self, count: int) -> tuple[tuple[float, ...], ...]:
        """``count`` joint configurations spread over the arm's joint ranges (the same ones
        every time): IK started from them finds the arm's other branches — elbow up or
        down, wrist flipped — that a search from home never reaches."""
        rng = random.Random(count)
        ranges = [
            self._model.jnt_range[self._model.joint(self.mount.prefix + name).id]
            for name in self.arm.arm_joints
        ]
        # An unlimited joint's range reads (0, 0); a full turn covers it.
        spans = [
            (max(lo, -math.pi), min(hi, math.pi)) if hi > lo else (-math.pi, math.pi)
            for lo, hi in ranges
        ]
        return tuple(tuple(rng.uniform(lo, hi) for lo, hi in spans) for _ in range(count))

    def full_q(self, arm_q: tuple[float, ...]) -> np.ndarray:
        """A full configuration of the IK model with the arm at ``arm_q``, fingers open."""
        q = np.array(self._model.qpos0, dtype=float)
        for adr, value in zip(self._arm_dofs, arm_q, strict=True):
            q[adr] = value
        return q

    def tcp(self, arm_q: tuple[float, ...]) -> tuple[np.ndarray, np.ndarray]:
        """Forward kinematics: the tool centre point and its rotation at ``arm_q``."""
        self._configuration.update(self.full_q(arm_q))
        pose = self._configuration.get_transform_frame_to_world(self._tcp, "site")
        return np.array(pose.translation()), np.array(pose.rotation().as_matrix())

    def solve(self, target: GripperTarget, seed: tuple[float, ...]) -> IkSolution:
        """Joint angles that put the tool at ``target``: from ``seed`` first, then from
        the arm's home and a stretched-out pose if the first search does not converge."""
        best = self.solve_from(target, seed)
        if best.status is IkStatus.SOLVED or not hasattr(self, "home"):
            return best
        for start in (self.home, self.arm.reaching):
            if start == seed:
                continue
            solution = self.solve_from(target, start)
            if solution.status is IkStatus.SOLVED:
                return solution
        return best

    def solve_from(self, target: GripperTarget, seed: tuple[float, ...]) -> IkSolution:
        """Joint angles that put the tool at ``target``, searching from ``seed`` only."""
        self._configuration.update(self.full_q(seed))
        goal = mink.SE3.from_rotation_and_translation(
            mink.SO3.from_matrix(target.rotation()), np.array([target.x, target.y, target.z])
        )
        self._task.set_target(goal)
        tasks = [self._task, self._posture]
        error = np.full(6, np.inf)
        for _ in range(_MAX_ITERATIONS):
            error = self._task.compute_error(self._configuration)
            if _within(error):
                break
            velocity = mink.solve_ik(
                self._configuration, tasks, _DT, solver="daqp", damping=1e-3, limits=self._limits
            )
            self._configuration.integrate_inplace(velocity, _DT)
        error = self._task.compute_error(self._configuration)
        q = tuple(float(self._configuration.q[adr]) for adr in self._arm_dofs)
        status = IkStatus.SOLVED if _within(error) else IkStatus.UNREACHABLE
        return IkSolution(
            status, q, float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:]))
        )


def _within(error: np.ndarray) -> bool:
    return bool(
        np.linalg.norm(error[:3]) < _POSITION_TOLERANCE
        and np.linalg.norm(error[3:]) < _ORIENTATION_TOLERANCE
    )
