"""The kinematic backend: the world simulated in this project (docs/tutorials/robot-loop.md).

Links are rigid segments that snap to the commanded rotation with the faults of
:mod:`artiplan.robot.execute`; each arm reaches a band of the table
(:class:`~artiplan.robot.scene.Workspace`); the tag sensor reads each link's orientation in
the requested frame with Gaussian noise σ and misses a tag with probability ``dropout``.
The object is laid centred in front of the robot, where both arms reach.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations import AngleFrame
from artiplan.model import ArticulatedObject, Configuration
from artiplan.robot.backend import BackendSetup, Execution, Frame, PerceptionMode, TagLook
from artiplan.robot.dispatch import ArmChoice, Manipulation, Primitive, WorkspaceReach
from artiplan.robot.execute import Executor
from artiplan.robot.scene import Point, Pose
from artiplan.robot.tasks import centred_pose


@dataclass(frozen=True, slots=True)
class SimulatedTags:
    """QR tags read with noise ``sigma`` (degrees) and missed with probability ``dropout``."""

    sigma: float
    dropout: float
    rng: random.Random

    def look(self, pose: Pose, frame: AngleFrame) -> TagLook:
        """One look at ``pose``: ``θ + N(0, σ)`` per link in ``frame``, or not detected."""
        readings: list[float | None] = []
        for value in frame.readings(pose.orientations):
            if self.rng.random() < self.dropout:
                readings.append(None)
            else:
                readings.append(value + self.rng.gauss(0.0, self.sigma))
        return TagLook(pose.base, tuple(readings))


class KinematicWorld:
    """The kinematic backend (the :class:`~artiplan.robot.backend.RobotBackend` protocol)."""

    def __init__(self, setup: BackendSetup, rng: random.Random) -> None:
        if any(setup.image_noise):
            raise InputError(
                "image noise needs a camera; the kinematic backend's tag sensor has none "
                "(its error is the noise σ)"
            )
        if setup.perception is PerceptionMode.DEPTH:
            raise InputError(
                "depth perception needs a camera; the kinematic backend has only its "
                "simulated tag sensor (use --backend physics)"
            )
        self._obj = setup.preset.object()
        self._rng = rng
        self._executor = Executor(self._obj, setup.preset.kind, setup.faults)
        self._tags = SimulatedTags(setup.noise_deg, setup.dropout, rng)
        self._reach = WorkspaceReach(self._obj, setup.workspace)
        self._pose = Pose(self._obj.base, (0.0,) * self._obj.joints)
        self._lay_at = setup.lay_at

    @property
    def obj(self) -> ArticulatedObject:
        """The object manipulated."""
        return self._obj

    @property
    def table(self) -> Point | None:
        """Nothing bounds the object: the simulated table is as large as it needs."""
        return None

    @property
    def pose(self) -> Pose:
        """The true pose."""
        return self._pose

    def reset(self, configuration: Configuration, goal: Configuration) -> None:
        """Lay the object in ``configuration``, its extent centred in front of the robot
        (the arms' bands have no depth: the goal does not matter), or at ``lay_at``."""
        del goal
        pose = centred_pose(self._obj, configuration)
        if self._lay_at is not None:
            base = (pose.base[0] + self._lay_at[0], pose.base[1] + self._lay_at[1])
            pose = Pose(base, pose.orientations)
        self._pose = pose

    def place(self, pose: Pose) -> None:
        """Put the object at exactly ``pose`` (for experiments on the sensor)."""
        self._pose = pose

    def look(self, frame: AngleFrame) -> TagLook:
        """One look of the simulated tags."""
        return self._tags.look(self._pose, frame)

    def reach(
        self,
        manipulation: Manipulation,
        estimate: Pose,
        available: Sequence[str],
        command_deg: float,
    ) -> ArmChoice | None:
        """Arms by the workspace bands, on the estimated grasp points."""
        return self._reach(manipulation, estimate, available, command_deg)

    def execute(
        self,
        manipulation: Manipulation,
        primitives: Sequence[Primitive],
        *,
        estimate: Pose,
        command_deg: float,
        action_number: int,
    ) -> Execution:
        """Run the primitives on the true pose with the injected faults."""
        execution = self._executor.execute(
            self._pose,
            manipulation,
            primitives,
            estimate=estimate,
            command_deg=command_deg,
            action_number=action_number,
            rng=self._rng,
        )
        self._pose = execution.pose
        return execution

    def judge(self) -> dict[str, object]:
        """Nothing beyond the configuration is measured."""
        return {}

    def snapshot(self, caption: str) -> Frame:
        """A picture of the true pose."""
        return Frame(self._pose, caption)
