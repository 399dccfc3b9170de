"""Published arm models, loaded into MuJoCo and mounted beside the table.

The one model today is the Franka Emika Panda description that PyPI's ``pybullet`` ships
in ``pybullet_data/franka_panda/`` (``panda.urdf`` and its meshes, Apache-2.0, generated
by xacro from Franka's ``panda_arm_hand.urdf.xacro``). MuJoCo compiles URDF directly; its
``package://`` mesh paths are rewritten to the files beside it. The URDF has no actuators,
so each joint gets a MuJoCo position actuator with the gains MuJoCo Menagerie uses for the
same arm and the URDF's effort limits as force ranges. The arm is gravity-compensated, as
Franka's own controller is.

A new model is one loader function plus one line in :data:`ARM_MODELS`.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco

from artiplan.errors import InputError


@dataclass(frozen=True, slots=True)
class ArmModel:
    """What the rest of :mod:`artiplan.physics` needs to know about one loaded arm model.

    Names are those inside the model, before the mount's prefix is added.
    """

    name: str
    source: str
    arm_joints: tuple[str, ...]
    finger_joints: tuple[str, ...]
    finger_bodies: tuple[str, ...]
    tcp_site: str
    hand_body: str  # the body a grasp weld holds
    base_body: str
    home: tuple[float, ...]  # arm joint angles of the retreated pose, radians
    finger_open: float  # finger joint position when open (each finger, metres)
    tips_below_tcp: float  # how far the fingertips' collision shapes reach below the TCP site
    reach: float  # nominal horizontal reach of the tool centre point, metres (documentation)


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


# Menagerie's franka_emika_panda gains: shoulder/elbow joints, then the wrist joints.
_PANDA_KP = (4500.0, 4500.0, 3500.0, 3500.0, 2000.0, 2000.0, 2000.0)
_PANDA_FORCE = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)  # panda.urdf effort limits
_FINGER_KP = 400.0
_FINGER_FORCE = 20.0  # panda.urdf effort limit of each finger joint (N)

PANDA = ArmModel(
    name="panda",
    source="pybullet_data/franka_panda/panda.urdf (PyPI pybullet)",
    arm_joints=tuple(f"panda_joint{i}" for i in range(1, 8)),
    finger_joints=("panda_finger_joint1", "panda_finger_joint2"),
    finger_bodies=("panda_leftfinger", "panda_rightfinger"),
    tcp_site="tcp",
    hand_body="panda_hand",
    base_body="panda_link0",
    home=(0.0, -0.6, 0.0, -2.4, 0.0, 1.8, 0.785),
    finger_open=0.04,
    tips_below_tcp=0.0074,
    reach=0.855,
)


def _panda_directory() -> Path:
    try:
        import pybullet_data
    except ImportError:
        raise InputError(
            "the physics backend needs the Panda description from PyPI's pybullet: "
            "pip install 'artiplan[physics]'"
        ) from None
    return Path(pybullet_data.getDataPath()) / "franka_panda"


def _load_panda() -> Any:
    """The Panda as a MuJoCo spec, with actuators, gravity compensation and a TCP site."""
    directory = _panda_directory()
    text = (directory / "panda.urdf").read_text(encoding="utf-8").replace("package://", "")
    # Keep the visual meshes (MuJoCo drops them from URDF by default) and every body, so
    # the hand, the fingers and the grasp target keep their published names.
    compiler = (
        f'<mujoco><compiler meshdir="{directory}" discardvisual="false" '
        'fusestatic="false" balanceinertia="true"/></mujoco>'
    )
    text = re.sub(r"(<robot [^>]*>)", lambda m: m.group(1) + compiler, text, count=1)
    spec = mujoco.MjSpec.from_string(text)
    for body in spec.bodies:
        body.gravcomp = 1.0
    for joint_name, kp, force in zip(PANDA.arm_joints, _PANDA_KP, _PANDA_FORCE, strict=True):
        joint = spec.joint(joint_name)
        joint.armature = 0.1
        joint.damping = [1.0, 0.0, 0.0]  # polynomial coefficients: linear damping only
        _position_actuator(spec, joint_name, kp, force, tuple(joint.range))
    for joint_name in PANDA.finger_joints:
        _position_actuator(spec, joint_name, _FINGER_KP, _FINGER_FORCE, (0.0, PANDA.finger_open))
    for finger in PANDA.finger_bodies:
        for geom in spec.body(finger).geoms:
            # The fingertips are what touches the wood: grip it firmly, and resist twisting.
            geom.friction = [1.5, 0.02, 0.001]
            geom.condim = 4
    spec.body("panda_grasptarget").add_site(name=PANDA.tcp_site, size=[0.005, 0.005, 0.005])
    return spec


def _position_actuator(
    spec: Any, joint: str, kp: float, force: float, ctrlrange: tuple[float, float]
) -> None:
    actuator = spec.add_actuator(name=joint, target=joint)
    actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
    actuator.set_to_position(kp=kp, kv=kp / 10.0)  # Menagerie's ratio
    actuator.ctrlrange = list(ctrlrange)
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    actuator.forcerange = [-force, force]
    actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE


#: Every arm model, by name: a loader returning the model's spec, and its description.
ARM_MODELS: dict[str, tuple[Callable[[], Any], ArmModel]] = {
    "panda": (_load_panda, PANDA),
}


def arm_model(name: str) -> tuple[Callable[[], Any], ArmModel]:
    """The loader and description of the arm model called ``name``."""
    try:
        return ARM_MODELS[name]
    except KeyError:
        known = ", ".join(ARM_MODELS)
        raise InputError(f"unknown arm model {name!r} (known: {known})") from None


def load_arm(name: str) -> tuple[Any, ArmModel]:
    """A fresh spec of the arm model ``name``."""
    loader, model = arm_model(name)
    return loader(), model


def compile_spec(spec: Any) -> Any:
    """Compile a spec holding arm models into an ``MjModel``."""
    with warnings.catch_warnings():
        # Two of the Panda's published visual meshes lack some texture coordinates, which
        # MuJoCo drops with a warning; the meshes are untextured anyway.
        warnings.filterwarnings("ignore", message=".*texture coordinate.*")
        return spec.compile()
