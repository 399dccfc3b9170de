"""A Universal Robots UR10 carrying a Franka Hand: the default arm of the physics world.

The arm is ``ur_description/urdf/ur10_robot.urdf`` of PyPI's
``example-robot-data`` (BSD-3-Clause, from ROS-Industrial's ``universal_robot``); the
gripper is the Franka Hand of :mod:`artiplan.physics.panda`, attached at the UR10's
``tool0`` flange (no adapter plate is modelled). Why this pair: with the tool pointing
down at table height a Panda reaches ~0.78 m and a Baxter arm ~0.8 m, too little for the
1.4 m seven-link object; the UR10 reaches ~1.3 m (docs/explanation/physics.md, reach study).

The UR10's visual meshes are Collada (``.dae``), which MuJoCo cannot read; its
collision meshes are STL and are what is drawn. They are the published collision shapes,
close to the real outline, and need no converter at load time.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from importlib import metadata
from pathlib import Path
from typing import Any

import mujoco

from artiplan.errors import InputError
from artiplan.physics import panda
from artiplan.physics.arm_model import ArmModel, Mount, compiler_tag, position_actuator

_ROBOTS = "cmeel.prefix/share/example-robot-data/robots"
_URDF = "ur_description/urdf/ur10_robot.urdf"
_PACKAGE = "package://example-robot-data/robots/ur_description/"
_HAND = "hand/"  # the Franka Hand's names inside the UR10 model
_KP = (5000.0, 5000.0, 3000.0, 1000.0, 1000.0, 1000.0)
_FORCE = (330.0, 330.0, 150.0, 54.0, 54.0, 54.0)  # the URDF's effort limits, N·m

UR10 = ArmModel(
    name="ur10",
    source=(
        "ur_description/urdf/ur10_robot.urdf (PyPI example-robot-data) with the Franka "
        "Hand of pybullet_data/franka_panda/panda.urdf (PyPI pybullet)"
    ),
    arm_joints=(
        "shoulder_pan_joint",
        "shoulder_lift_joint",
        "elbow_joint",
        "wrist_1_joint",
        "wrist_2_joint",
        "wrist_3_joint",
    ),
    finger_joints=tuple(_HAND + name for name in panda.FINGER_JOINTS),
    finger_bodies=tuple(_HAND + name for name in panda.FINGER_BODIES),
    tcp_site=_HAND + panda.TCP_SITE,
    hand_body=_HAND + panda.HAND_BODY,
    base_body="base_link",
    home=(0.0, -1.2, 1.8, -2.17, -1.5708, 0.0),
    reaching=(0.0, -0.6, 1.2, -2.17, -1.5708, 0.0),
    finger_open=panda.FINGER_OPEN,
    tips_below_tcp=panda.TIPS_BELOW_TCP,
    # On either side of the table, facing each other across it, on posts just beyond its
    # long edges with the bases 0.2 m above the top: side by side the forearms collide
    # whenever both hands work close together, and 0.2 m up gives the most reach at table
    # height (docs/explanation/physics.md, reach study).
    layout=(
        Mount("left", 0.0, -0.85, 0.2, yaw_deg=90.0),
        Mount("right", 0.0, 0.85, 0.2, yaw_deg=-90.0),
    ),
    work_centre=(0.0, 0.0),
    # Up over its own edge, the arm hides only the table's outer 5 cm from the overhead
    # camera; at home (0.35 m in, 0.45 m up) it hides a patch 0.45 m wide reaching 0.18 m
    # onto the table, where a tag can go unseen (docs/explanation/physics.md, perception).
    clear_view=(0.25, 0.8),
)


def _ur_description() -> Path:
    try:
        distribution = metadata.distribution("example-robot-data")
    except metadata.PackageNotFoundError:
        raise InputError(
            "the physics backend needs the UR10 description from PyPI's example-robot-data: "
            "pip install 'artiplan[physics]'"
        ) from None
    return Path(str(distribution.locate_file(f"{_ROBOTS}/ur_description")))


def load_ur10() -> Any:
    """The UR10 with the Franka Hand as a MuJoCo spec: actuators, gravity compensation,
    and the hand's TCP site and finger actuators."""
    directory = _ur_description()
    root = ET.parse(directory.parent / _URDF).getroot()
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)  # Collada, unreadable by MuJoCo: the collision STL is drawn
    root.insert(0, ET.fromstring(compiler_tag(str(directory))))
    text = ET.tostring(root, encoding="unicode").replace(_PACKAGE, "")
    spec = mujoco.MjSpec.from_string(text)
    # The hand's subtree comes with its finger actuators and TCP site.
    hand_spec = panda.load_panda().body(panda.HAND_BODY)
    spec.body("tool0").add_frame().attach_body(hand_spec, _HAND, "")
    hand = spec.body(UR10.hand_body)
    hand.pos, hand.quat = [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]
    for body in spec.bodies:
        body.gravcomp = 1.0
    for joint_name, kp, force in zip(UR10.arm_joints, _KP, _FORCE, strict=True):
        joint = spec.joint(joint_name)
        joint.armature = 0.1
        joint.damping = [2.0, 0.0, 0.0]
        position_actuator(spec, joint_name, kp, force, tuple(joint.range))
    return spec
