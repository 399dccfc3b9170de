"""A real rope: a MuJoCo cable on the table, grasped by the two arms (docs/explanation/ropes.md;
docs/rope.md).

The cable is MuJoCo's ``<composite type="cable">`` with the ``mujoco.elasticity.cable``
plugin (bending and twisting stiffness in Pa, a Cosserat rod): a chain of capsule bodies
joined by ball joints, the first one free. It is built from its own MJCF text and attached
to the room of :func:`artiplan.physics.scene.room_spec`, so the arms, IK, motion checks
and primitives of the articulated object serve it unchanged (:class:`ArmWorld`: body ``i``
of the cable is grasp target ``i``).

The values (:class:`CableConfig`) are chosen so that a shape stays where the hands leave
it: the plugin's rest shape is the straight cable it was compiled in, so every bend
springs back with a moment E·I·κ, and the table's friction on the cable must exceed it.
At E = 2·10⁵ Pa (a soft rubber cord) and a 1 cm thick cable, a bend of 15 cm radius
(the tightest of the named goals) pushes back with ~1.3·10⁻³ N·m, while friction
(μ = 0.8, a rubber cord on laminate, 94 g/m) holds ~8·10⁻³ N·m over the 15 cm a
bend spans: the bend holds, measured in ``tests/unit/physics/test_cable.py``. 1 cm rather
than a few millimetres, because the Franka Hand's fingertips stop 4 mm above the table
(:func:`artiplan.physics.motion.grasp_height`) and must close on the cable's sides.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from artiplan.errors import InputError
from artiplan.perception.centreline import resample
from artiplan.physics.arm_model import Mount
from artiplan.physics.arms import DEFAULT_ARM, arm_model
from artiplan.physics.scene import DEFAULT_CONFIG, SceneConfig, room_spec
from artiplan.physics.world import ArmWorld

Point = tuple[float, float]

#: The prefix of the cable's elements in the scene.
PREFIX = "rope/"


@dataclass(frozen=True, slots=True)
class CableConfig:
    """The cable's physical constants (SI units); see the module docstring for why."""

    length: float = 1.0
    bodies: int = 30
    radius: float = 0.005
    bend_pa: float = 2e5
    twist_pa: float = 1e5
    density: float = 1200.0  # kg/m³: a rubber-cored cord, 94 g per metre at 1 cm
    friction: float = 0.8
    damping: float = 0.02  # N·m·s/rad per ball joint: the cord's internal losses

    def __post_init__(self) -> None:
        if not 0.2 <= self.length <= 2.0:
            raise InputError(f"a cable is 0.2 to 2 m long, got {self.length} m")
        if not 10 <= self.bodies <= 100:
            raise InputError(f"a cable has 10 to 100 bodies, got {self.bodies}")
        if not 0.002 <= self.radius <= 0.02:
            raise InputError(f"a cable's radius is 2 to 20 mm, got {self.radius * 1000:g} mm")

    @property
    def segment(self) -> float:
        """The length of one body, metres."""
        return self.length / self.bodies


DEFAULT_CABLE = CableConfig()


def cable_mjcf(cable: CableConfig) -> str:
    """The cable's MJCF: straight along +x from the origin, lying on the table."""
    return f"""<mujoco model="cable">
  <extension><plugin plugin="mujoco.elasticity.cable"/></extension>
  <worldbody>
    <composite prefix="c" type="cable" curve="s" count="{cable.bodies + 1} 1 1"
               size="{cable.length}" offset="0 0 {cable.radius}" initial="free">
      <plugin plugin="mujoco.elasticity.cable">
        <config key="twist" value="{cable.twist_pa:g}"/>
        <config key="bend" value="{cable.bend_pa:g}"/>
        <config key="vmax" value="0"/>
      </plugin>
      <joint kind="main" damping="{cable.damping:g}"/>
      <geom type="capsule" size="{cable.radius}" rgba=".85 .3 .1 1" condim="4"
            friction="{cable.friction:g} 0.005 0.0001" density="{cable.density:g}"/>
    </composite>
  </worldbody>
</mujoco>"""


def cable_bodies(cable: CableConfig) -> tuple[str, ...]:
    """The scene names of the cable's bodies, from its first end to its last."""
    inner = tuple(f"{PREFIX}cB_{i}" for i in range(1, cable.bodies - 1))
    return (f"{PREFIX}cB_first", *inner, f"{PREFIX}cB_last")


def rope_scene(
    cable: CableConfig, arm: str, mounts: tuple[Mount, ...], config: SceneConfig
) -> Any:
    """The room (table, arms, cameras) with the cable attached."""
    spec = room_spec("artiplan-rope", arm, mounts, config)
    frame = spec.worldbody.add_frame(pos=[0.0, 0.0, 0.0])
    spec.attach(mujoco.MjSpec.from_string(cable_mjcf(cable)), prefix=PREFIX, frame=frame)
    return spec


class RopeWorld(ArmWorld):
    """The room with the cable and both arms (the arm model's layout unless ``mounts``)."""

    def __init__(
        self,
        cable: CableConfig = DEFAULT_CABLE,
        arm: str = DEFAULT_ARM,
        mounts: tuple[Mount, ...] | None = None,
        config: SceneConfig = DEFAULT_CONFIG,
    ) -> None:
        model = arm_model(arm)[1]
        mounts = model.layout if mounts is None else mounts
        self.cable = cable
        bodies = cable_bodies(cable)
        super().__init__(rope_scene(cable, arm, mounts, config), model, mounts, bodies, config)
        # Dense Jacobians: with the cable's ~140 degrees of freedom MuJoCo picks sparse
        # ones, which measured 3-4x slower per step here (80 cable-table contacts).
        self.model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
        self.grasp_span = max(1, math.ceil(0.04 / cable.segment))
        free = self.model.body(bodies[0]).jntadr[0]
        self._free_qpos = int(self.model.jnt_qposadr[free])
        self._ball_qpos = [
            int(self.model.jnt_qposadr[self.model.body(b).jntadr[0]]) for b in bodies[1:]
        ]
        # The grasp welds are as stiff as a wooden link's (a 4 ms time constant): at 20 ms
        # (the first session's, against the solver diverging when two hands' paths
        # disagree by millimetres) a +15° turn of j2, its end swept, let the pinned body
        # turn and the 10 cm beyond it swing by -11°; at 4 ms it stayed within 2°
        # (a diverging simulation is still rolled back, robot/rope.py).
        self.model.eq_solref[:] = [0.004, 1.0]
        self.model.eq_solimp[:] = [0.9, 0.95, 0.001, 0.5, 2.0]

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """The simulation's state (positions, velocities, controls, time), to restore."""
        d = self.data
        return (d.qpos.copy(), d.qvel.copy(), d.ctrl.copy(), float(d.time))

    def restore(self, state: tuple[np.ndarray, np.ndarray, np.ndarray, float]) -> None:
        """Go back to a :meth:`state`, every grasp weld off."""
        d = self.data
        d.qpos[:], d.qvel[:], d.ctrl[:] = state[0], state[1], state[2]
        d.time = state[3]
        d.eq_active[:] = 0
        d.warning[mujoco.mjtWarning.mjWARN_BADQACC].number = 0
        mujoco.mj_forward(self.model, d)

    def unstable(self) -> bool:
        """Whether MuJoCo found the simulation unstable (and reset it) since the last
        :meth:`restore` or placement."""
        return int(self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number) > 0

    def place(self, centreline: Sequence[Point]) -> None:
        """Lay the cable along the polyline ``centreline`` (resampled to its bodies; the
        cable keeps its own length, so a longer polyline is followed only as far as the
        cable reaches), at rest, both arms at home with their fingers open."""
        mujoco.mj_resetData(self.model, self.data)
        points = resample(centreline, self.cable.bodies)
        headings = [
            math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in itertools.pairwise(points)
        ]
        adr = self._free_qpos
        self.data.qpos[adr : adr + 3] = [points[0][0], points[0][1], self.cable.radius]
        self.data.qpos[adr + 3 : adr + 7] = _yaw_quat(headings[0])
        for qadr, (a, b) in zip(self._ball_qpos, itertools.pairwise(headings),
                                strict=True):
            self.data.qpos[qadr : qadr + 4] = _yaw_quat(b - a)
        for mount in self.mounts:
            self.set_arm(mount.name, self.kinematics[mount.name].home, qpos=True)
            self.set_fingers(mount.name, self.arm.finger_open, qpos=True)
        mujoco.mj_forward(self.model, self.data)

    def centreline(self) -> list[Point]:
        """The cable's true centreline on the table: its bodies' origins and its far end."""
        ids = self._body_ids
        points = [(float(self.data.xpos[b][0]), float(self.data.xpos[b][1])) for b in ids]
        last = ids[-1]
        end = self.data.xpos[last] + self.data.xmat[last].reshape(3, 3)[:, 0] * self.cable.segment
        return [*points, (float(end[0]), float(end[1]))]

    def body_point(self, index: int) -> tuple[Point, float]:
        """The middle of body ``index`` (1-based) on the table and its heading in degrees."""
        body = self._body_ids[index - 1]
        axis = self.data.xmat[body].reshape(3, 3)[:, 0]
        middle = self.data.xpos[body] + axis * self.cable.segment / 2
        return (float(middle[0]), float(middle[1])), math.degrees(math.atan2(axis[1], axis[0]))

    def nearest_body(self, point: Point) -> int:
        """The body (1-based) whose middle is nearest to ``point``."""
        distances = [
            math.dist(self.body_point(i)[0], point) for i in range(1, self.cable.bodies + 1)
        ]
        return int(np.argmin(distances)) + 1

    def height(self) -> float:
        """The highest point of the cable's axis above the table (metres): it lies flat
        when this is its radius."""
        return float(max(self.data.xpos[b][2] for b in self._body_ids))


def _yaw_quat(radians: float) -> list[float]:
    return [math.cos(radians / 2), 0.0, 0.0, math.sin(radians / 2)]
