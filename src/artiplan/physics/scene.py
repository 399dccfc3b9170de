"""The MJCF scene: a table, the articulated object built from its lengths, two mounted
arms, lights and cameras.

The table top is the plane z = 0 of the table frame, which is also the frame of the hidden
link ``l0`` (docs/explanation/models.md). Link ``l1`` lies free on the table (a free joint:
it slides and turns with friction); each further link hangs on a hinge about the table
normal at its joint ``j_i``. Joint damping and friction loss give the ``stiff`` and
``loose`` objects their character: a stiff joint's static friction exceeds the table's drag
on everything downstream, so dragged links follow rigidly; a loose joint gives way.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import mujoco

from artiplan.errors import InputError
from artiplan.model import ArticulatedObject
from artiplan.physics.arm_model import Mount
from artiplan.physics.arms import load_arm
from artiplan.physics.tags import TAG_TEXTURE_PIXELS, tag_pixels

#: Geom groups: what each camera may hide (MuJoCo renders groups 0–2 by default).
OBJECT_GROUP, ARM_GROUP, TABLE_GROUP = 0, 1, 2


class JointCharacter(enum.Enum):
    """How the object's wooden joints give: the paper's two objects (section 3)."""

    STIFF = "stiff"
    LOOSE = "loose"

    @property
    def frictionloss(self) -> float:
        """Static friction torque of each joint, N·m."""
        return 2.5 if self is JointCharacter.STIFF else 0.08

    @property
    def damping(self) -> float:
        """Viscous damping of each joint, N·m·s/rad."""
        return 2.0 if self is JointCharacter.STIFF else 0.05


@dataclass(frozen=True, slots=True)
class SceneConfig:
    """Physical constants of the scene (SI units)."""

    link_width: float = 0.05
    link_thickness: float = 0.02
    wood_density: float = 600.0  # kg/m³, a medium hardwood
    table_friction: float = 0.4  # wood on a laminated table top
    table_half_size: tuple[float, float] = (1.2, 0.8)  # a 2.4 m × 1.6 m table
    tag_size: float = 0.046  # side of the printed tag, its white margin included
    camera_height: float = 2.2  # overhead camera above the table top
    camera_pixels: tuple[int, int] = (2400, 1600)  # the whole table top, ~1 mm a pixel
    # The depth camera: an Intel RealSense D435's depth stream (848 × 480, 58° vertical
    # field of view; square pixels make it 88.8° wide, the datasheet's 87° ± 3°), looking
    # straight down from 1.5 m, where the table just fills its view (physics.depth).
    depth_pixels: tuple[int, int] = (848, 480)
    depth_fovy_deg: float = 58.0
    depth_camera_height: float = 1.5
    timestep: float = 0.002


DEFAULT_CONFIG = SceneConfig()


def link_body(link: int) -> str:
    """The scene name of link ``l_i`` (1-based)."""
    return f"l{link}"


def hinge(joint: int) -> str:
    """The scene name of the hinge at joint ``j_i`` (``i ≥ 2``; ``j1`` is the free joint)."""
    return f"j{joint}"


def build_scene(
    obj: ArticulatedObject,
    character: JointCharacter,
    arm_model: str,
    mounts: tuple[Mount, ...],
    config: SceneConfig = DEFAULT_CONFIG,
) -> Any:
    """A MuJoCo spec of the whole scene, the object straight along +x from ``obj.base``.

    The caller places the object by writing ``qpos`` (see :mod:`artiplan.physics.world`).
    """
    if config.link_width >= 0.08:
        raise InputError("links wider than 8 cm do not fit between the Franka Hand's fingers")
    spec = room_spec(f"artiplan-{obj.name}", arm_model, mounts, config)
    _add_object(spec, obj, character, config)
    return spec


def room_spec(
    name: str, arm_model: str, mounts: tuple[Mount, ...], config: SceneConfig = DEFAULT_CONFIG
) -> Any:
    """A MuJoCo spec of the room without an object: table, lights, the mounted arms and
    the cameras (every scene's shared part; the object is added by its builder)."""
    spec = mujoco.MjSpec()
    spec.modelname = name
    spec.option.timestep = config.timestep
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.visual.global_.offwidth, spec.visual.global_.offheight = config.camera_pixels
    # No shadow maps: on a CPU-only machine (Mesa llvmpipe) they cost ~8× per frame.
    spec.visual.quality.shadowsize = 0
    _add_room(spec, config)
    for mount in mounts:
        _add_arm(spec, arm_model, mount)
    _add_cameras(spec, config)
    return spec


def _add_room(spec: Any, config: SceneConfig) -> None:
    hx, hy = config.table_half_size
    spec.visual.headlight.diffuse = [0.25] * 3
    spec.visual.headlight.ambient = [0.25] * 3
    for pos, direction, level in (
        ((0.0, -0.6, 3.0), (0.0, 0.25, -1.0), 0.35),
        ((0.0, 0.8, 3.0), (0.0, -0.3, -1.0), 0.2),
    ):
        light = spec.worldbody.add_light(pos=list(pos), dir=list(direction), diffuse=[level] * 3)
        light.castshadow = False
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        pos=[0.0, 0.0, -0.75],
        size=[4.0, 4.0, 0.1],
        rgba=[0.32, 0.34, 0.38, 1.0],
        group=TABLE_GROUP,
    )
    spec.worldbody.add_geom(
        name="table",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[0.0, 0.0, -0.02],
        size=[hx, hy, 0.02],
        rgba=[0.82, 0.8, 0.74, 1.0],
        friction=[config.table_friction, 0.005, 0.0001],
        group=TABLE_GROUP,
    )


def _add_object(
    spec: Any, obj: ArticulatedObject, character: JointCharacter, config: SceneConfig
) -> None:
    parent = spec.worldbody
    half_t = config.link_thickness / 2
    for i, length in enumerate(obj.lengths, start=1):
        if i == 1:
            body = parent.add_body(name=link_body(1), pos=[obj.base[0], obj.base[1], half_t])
            body.add_freejoint(name="j1")
        else:
            body = parent.add_body(name=link_body(i), pos=[obj.lengths[i - 2], 0.0, 0.0])
            joint = body.add_joint(name=hinge(i), type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
            joint.damping = [character.damping, 0.0, 0.0]
            joint.frictionloss = character.frictionloss
            # MuJoCo's dry friction is a soft constraint that creeps under a load below
            # its limit; a hard one (impedance near 1, fast time constant) makes a stiff
            # joint hold when dragged links pull on it, as wood clamped by a bolt does.
            joint.solimp_friction = [0.99, 0.999, 0.001, 0.5, 2.0]
            joint.solref_friction = [2 * config.timestep, 1.0]
        shade = 0.62 + 0.1 * (i % 2)
        body.add_geom(
            name=f"{link_body(i)}/wood",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[length / 2, 0.0, 0.0],
            size=[length / 2, config.link_width / 2, half_t],
            density=config.wood_density,
            friction=[config.table_friction, 0.005, 0.0001],
            rgba=[shade, 0.45, 0.25, 1.0],
            group=OBJECT_GROUP,
        )
        _add_tag(spec, body, i, length, config)
        parent = body


def _add_tag(spec: Any, body: Any, link: int, length: float, config: SceneConfig) -> None:
    """A printed ArUco tag glued on top of the link's middle, its x axis along the link."""
    name = f"tag{link}"
    spec.add_texture(
        name=name,
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        width=TAG_TEXTURE_PIXELS,
        height=TAG_TEXTURE_PIXELS,
        nchannel=3,
        data=tag_pixels(link),
    )
    material = spec.add_material(name=name)
    material.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = name
    half = config.tag_size / 2
    body.add_geom(
        name=f"{link_body(link)}/tag",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[length / 2, 0.0, config.link_thickness / 2 + 0.0005],
        size=[half, half, 0.0005],
        material=name,
        contype=0,
        conaffinity=0,
        density=0.0,
        group=OBJECT_GROUP,
    )


def _add_arm(spec: Any, arm_model: str, mount: Mount) -> None:
    arm, _ = load_arm(arm_model)
    for geom in arm.geoms:
        geom.group = ARM_GROUP
    frame = spec.worldbody.add_frame(pos=[mount.x, mount.y, mount.z], quat=list(mount.quat()))
    spec.attach(arm, prefix=mount.prefix, frame=frame)
    # The post the arm is bolted to, from the floor up to the base.
    spec.worldbody.add_geom(
        name=f"{mount.prefix}post",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        pos=[mount.x, mount.y, (mount.z - 0.75) / 2 - 0.001],
        size=[0.06, 0.06, (mount.z + 0.75) / 2],
        rgba=[0.25, 0.25, 0.28, 1.0],
        contype=0,  # the arm's own mount: never in the way of the object
        conaffinity=0,
        group=TABLE_GROUP,
    )


def _add_cameras(spec: Any, config: SceneConfig) -> None:
    hx, hy = config.table_half_size
    # Overhead: straight down, the image's x axis along the table's x axis; the field of
    # view just covers the table top.
    fovy = 2 * math.degrees(math.atan(hy * 1.05 / config.camera_height))
    spec.worldbody.add_camera(
        name="overhead", pos=[0.0, 0.0, config.camera_height], quat=[1, 0, 0, 0], fovy=fovy
    )
    spec.worldbody.add_camera(
        name="depth",
        pos=[0.0, 0.0, config.depth_camera_height],
        quat=[1, 0, 0, 0],
        fovy=config.depth_fovy_deg,
    )
    # The video camera: beyond the table's short end, looking down over it, the two arms
    # (facing each other across the table) left and right in the picture. Pitched 45° down
    # with a 55° field of view, its lowest ray meets the table top at the near end, so
    # an object laid anywhere on the table (out of reach too) is in the picture.
    spec.worldbody.add_camera(
        name="front",
        pos=[hx + 0.45, 0.0, 1.45],
        xyaxes=[0, 1, 0, -math.sqrt(0.5), 0, math.sqrt(0.5)],
        fovy=55.0,
    )
