"""What :mod:`artiplan.physics` knows about one arm model, and where an arm is mounted.

The loaders of the published models (:mod:`artiplan.physics.ur10`,
:mod:`artiplan.physics.panda`) return a MuJoCo spec of one arm with its gripper; this
module holds the description they share and the helpers they build actuators with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import mujoco


@dataclass(frozen=True, slots=True)
class Mount:
    """Where one arm is mounted: its name (``left``/``right``), the base position in the
    table frame (metres; the table top is z = 0), and the base orientation: ``pitch_deg``
    about the table's y axis (90° turns the base's up axis to +x, a side mount), then
    ``yaw_deg`` about the table normal."""

    name: str
    x: float
    y: float
    z: float = 0.0
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0

    @property
    def prefix(self) -> str:
        """The prefix every element of this arm gets in the scene (``left/``)."""
        return f"{self.name}/"

    def quat(self) -> tuple[float, float, float, float]:
        """The base orientation as a MuJoCo quaternion (w, x, y, z): yaw after pitch."""
        cy, sy = math.cos(math.radians(self.yaw_deg) / 2), math.sin(math.radians(self.yaw_deg) / 2)
        cp = math.cos(math.radians(self.pitch_deg) / 2)
        sp = math.sin(math.radians(self.pitch_deg) / 2)
        # (cy, 0, 0, sy) ⊗ (cp, 0, sp, 0)
        return (cy * cp, -sy * sp, cy * sp, sy * cp)


@dataclass(frozen=True, slots=True)
class ArmModel:
    """What the rest of :mod:`artiplan.physics` needs to know about one loaded arm model.

    Names are those inside the model, before the mount's prefix is added. ``layout`` is
    where the two arms stand by default, ``work_centre`` the point of the table (metres)
    both reach best: the object is laid with its work centred there.
    """

    name: str
    source: str
    arm_joints: tuple[str, ...]
    finger_joints: tuple[str, ...]
    finger_bodies: tuple[str, ...]
    tcp_site: str
    hand_body: str  # the body a grasp weld holds
    base_body: str
    home: tuple[float, ...]  # arm joint angles of an upright pose, radians
    reaching: tuple[float, ...]  # a second IK seed: the arm stretched out over the table
    finger_open: float  # finger joint position when open (each finger, metres)
    tips_below_tcp: float  # how far the fingertips' collision shapes reach below the TCP site
    layout: tuple[Mount, Mount]
    work_centre: tuple[float, float]
    #: Where the hand goes, pointing down, when the overhead camera must see the whole
    #: table: this far in from the base towards the table and this high above it (metres);
    #: ``None``: the model has no such pose.
    clear_view: tuple[float, float] | None = None


def position_actuator(
    spec: Any, joint: str, kp: float, force: float, ctrlrange: tuple[float, float]
) -> None:
    """A MuJoCo position actuator on ``joint`` with gain ``kp`` and damping ``kp/10``
    (MuJoCo Menagerie's ratio), clamped to ``ctrlrange`` and to ±``force``."""
    actuator = spec.add_actuator(name=joint, target=joint)
    actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
    actuator.set_to_position(kp=kp, kv=kp / 10.0)
    actuator.ctrlrange = list(ctrlrange)
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    actuator.forcerange = [-force, force]
    actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE


def compiler_tag(meshdir: str) -> str:
    """The ``<mujoco>`` block a URDF needs so MuJoCo keeps its visual meshes and every
    body (the hand, the fingers and the grasp target keep their published names)."""
    return (
        f'<mujoco><compiler meshdir="{meshdir}" discardvisual="false" '
        'fusestatic="false" balanceinertia="true"/></mujoco>'
    )
