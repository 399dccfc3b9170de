"""The robot backend interface: the world the loop acts in (docs/tutorials/robot-loop.md).

A backend owns the true state of the object (reset to a configuration), the tag sensor
(one look: a reading per link, or not detected), which arm pair can reach a
manipulation's grasp points, the execution of one manipulation as its primitives (a typed
:class:`Outcome`), and frames for pictures. The loop, the knowledge base, the monitor,
replanning, the dispatcher and the perception post-processing (averaging looks,
discretisation, ambiguity, stale tags) are shared by every backend; backends are made by
name from :data:`artiplan.robot.registry.BACKENDS`.
"""

from __future__ import annotations

import enum
import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from artiplan.errors import InputError
from artiplan.formulations import AngleFrame, Model
from artiplan.model import ArticulatedObject, Configuration
from artiplan.robot.dispatch import ArmChoice, Manipulation, Primitive
from artiplan.robot.geometry import Contact
from artiplan.robot.scene import Point, Pose, Preset, Workspace


class Outcome(enum.Enum):
    """How executing one manipulation ended."""

    DONE = "done"
    SLIPPED = "slipped"  # the turning gripper slipped: only part of the rotation happened
    MISSED = "missed"  # a gripper closed on nothing: the link was not where estimated
    GRIPPER_FAILED = "gripper-failed"  # a gripper did not close
    BLOCKED = "blocked"  # contact: the links jammed and the motion stopped
    UNREACHABLE = "unreachable"  # a grasp point is out of the assigned arm's reach
    IK_FAILED = "ik-failed"  # no joint trajectory was found for a primitive
    STOPPED = "stopped"  # stopped on request before the rotation: hands opened, arms home


class PerceptionMode(enum.Enum):
    """How a camera backend perceives the object: its links' tags in a colour image, or
    the chain fitted to a depth image (no tags needed; docs/explanation/physics.md)."""

    TAGS = "tags"
    DEPTH = "depth"

    @classmethod
    def parse(cls, text: str) -> PerceptionMode:
        """The mode called ``text``; anything else is an :class:`InputError`."""
        try:
            return cls(text)
        except ValueError:
            known = " or ".join(m.value for m in cls)
            raise InputError(f"--perception must be {known}, got {text!r}") from None


@dataclass(frozen=True, slots=True)
class Faults:
    """Faults injected into execution (what each backend supports of them, it documents).

    Actuation error σ in degrees; slip probability per grasp, and action numbers on which
    the grasp slips for sure; a gripper (``left``/``right``) that stops closing from action
    ``gripper_fails_at`` on; how far (metres) a gripper may close from the link and still
    grasp it.
    """

    actuation_deg: float = 1.0
    slip: float = 0.0
    forced_slips: tuple[int, ...] = ()
    failing_gripper: str | None = None
    gripper_fails_at: int = 1
    grasp_tolerance: float = 0.06

    def __post_init__(self) -> None:
        if not self.actuation_deg >= 0:
            raise InputError(f"actuation error must be ≥ 0 degrees, got {self.actuation_deg}")
        if not 0 <= self.slip <= 1:
            raise InputError(f"slip probability must be in [0, 1], got {self.slip}")
        if self.failing_gripper not in (None, "left", "right"):
            raise InputError(f"no gripper called {self.failing_gripper!r} (left, right)")


@dataclass(frozen=True, slots=True)
class BackendSetup:
    """What a backend is made for: the object and its joints, faults, tag noise, the table,
    the loop's formulation model and angle step δ (degrees), whether frames are kept, and
    (``lay_at``, metres) a point to lay the object's work at instead of where the arms
    reach best, to try a task out of reach.

    ``noise_deg`` (σ of a tag reading) and ``dropout`` (probability a tag is not detected
    in a look) are the simulated sensor's; an image-based sensor may ignore them.
    ``image_noise`` is a camera's: Gaussian pixel noise (σ in grey levels) and blur (σ in
    pixels) added to each frame before the tags are read; a simulated sensor ignores it.
    ``perception`` chooses a camera backend's tags or depth (``None``: depth for an
    untagged preset), ``depth_noise`` scales the depth sensor's noise model.
    """

    preset: Preset
    faults: Faults = field(default_factory=Faults)
    noise_deg: float = 0.0
    dropout: float = 0.0
    workspace: Workspace = field(default_factory=Workspace)
    model: Model = Model.CONDITIONAL
    step: int = 90
    record_frames: bool = True
    lay_at: Point | None = None  # where to lay the object instead of where both arms reach
    image_noise: tuple[float, float] = (0.0, 0.0)  # (pixel σ, blur σ px), cameras only
    #: A flexible object's goal centreline (metres, from its first end; empty: the goal
    #: configuration's chain).
    goal_line: tuple[Point, ...] = ()
    perception: PerceptionMode | None = None  # None: the preset's own (depth if untagged)
    depth_noise: float = 1.0  # the depth sensor's noise model scaled (0: off), depth only

    @property
    def perceive_by(self) -> PerceptionMode:
        """The perception asked for, or the preset's: an untagged object is seen by depth."""
        if self.perception is not None:
            return self.perception
        return PerceptionMode.TAGS if self.preset.tagged else PerceptionMode.DEPTH

    def __post_init__(self) -> None:
        if not (self.depth_noise >= 0 and math.isfinite(self.depth_noise)):
            raise InputError(f"depth noise scale must be finite and ≥ 0, got {self.depth_noise}")
        if not self.noise_deg >= 0:
            raise InputError(f"perception noise must be ≥ 0 degrees, got {self.noise_deg}")
        if not all(v >= 0 for v in self.image_noise):
            raise InputError(f"image noise must be ≥ 0, got {self.image_noise}")
        if not 0 <= self.dropout < 1:
            raise InputError(f"tag dropout must be in [0, 1), got {self.dropout}")


@dataclass(frozen=True, slots=True)
class TagSighting:
    """One tag found in a camera image: its link, the link's orientation in the table
    frame (degrees) and the tag's centre on the table (metres)."""

    link: int
    orientation_deg: float
    centre: Point

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        return {
            "link": f"l{self.link}",
            "orientation_deg": round(self.orientation_deg, 2),
            "centre": [round(self.centre[0], 4), round(self.centre[1], 4)],
        }


@dataclass(frozen=True, slots=True)
class TagLook:
    """One look of the camera: where ``j1`` is, and each link's reading in the requested
    frame, in degrees (``None``: that tag was not detected); an image-based sensor also
    gives the tags it found."""

    base: Point
    readings: tuple[float | None, ...]
    sightings: tuple[TagSighting, ...] = ()


@dataclass(frozen=True, slots=True)
class Frame:
    """One picture of the execution: the true pose, highlighted links, gripper positions;
    a backend that renders a camera also gives the image (PNG bytes)."""

    pose: Pose
    caption: str
    held: int | None = None
    turned: int | None = None
    grippers: tuple[tuple[str, Point], ...] = ()
    picture: bytes | None = None


@dataclass(frozen=True, slots=True)
class PrimitiveRecord:
    """What one primitive did: its grasp target, the rotation commanded and achieved, and
    the outcome if it ended the manipulation (or slipped)."""

    primitive: Primitive
    target: Point | None = None
    commanded: float | None = None
    actual: float | None = None
    outcome: Outcome | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        out = self.primitive.to_dict()
        if self.target is not None:
            out["target"] = [round(self.target[0], 3), round(self.target[1], 3)]
        if self.commanded is not None and self.actual is not None:
            out.update(commanded=round(self.commanded, 2), actual=round(self.actual, 2))
        if self.outcome is not None:
            out["outcome"] = self.outcome.value
        return out


@dataclass(frozen=True, slots=True)
class ContactRecord:
    """A contact that stopped a motion, ``at_fraction`` of the way through it."""

    contact: Contact
    at_fraction: float

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        return {"contact": str(self.contact), "at_fraction": round(self.at_fraction, 3)}


Record = PrimitiveRecord | ContactRecord


@dataclass(frozen=True, slots=True)
class Execution:
    """What executing one manipulation did: the new true pose, records, frames, the arm
    whose gripper failed (the loop takes it out of service), and what else the backend
    measured, JSON-ready for the trace (physics: IK status, contact events, times)."""

    pose: Pose
    outcome: Outcome = Outcome.DONE
    records: tuple[Record, ...] = ()
    frames: tuple[Frame, ...] = ()
    failed_arm: str | None = None
    details: Mapping[str, object] = field(default_factory=dict)


class RobotBackend(Protocol):
    """A robot and its world (see the module docstring). Randomness, if any, comes from the
    run's one ``random.Random``, given to the factory."""

    @property
    def obj(self) -> ArticulatedObject:
        """The object manipulated."""
        ...

    @property
    def pose(self) -> Pose:
        """The true state: for judging success and for traces, never for decisions."""
        ...

    @property
    def table(self) -> Point | None:
        """The half-sizes of the table the object must stay on (centred on the origin of
        the pose frame), or ``None`` when nothing bounds it."""
        ...

    def reset(self, configuration: Configuration, goal: Configuration) -> None:
        """Lay the object in ``configuration`` where both arms reach, as a person would who
        knows the task is to bring it to ``goal``."""
        ...

    def look(self, frame: AngleFrame) -> TagLook:
        """One look of the tag sensor, readings in ``frame`` (the formulation's)."""
        ...

    def reach(
        self,
        manipulation: Manipulation,
        estimate: Pose,
        available: Sequence[str],
        command_deg: float,
    ) -> ArmChoice | None:
        """The arms (among ``available``) that can turn and hold the grasp points of
        ``manipulation`` on the estimated pose, turning by ``command_deg``; ``None`` if no
        pair reaches."""
        ...

    def execute(
        self,
        manipulation: Manipulation,
        primitives: Sequence[Primitive],
        *,
        estimate: Pose,
        command_deg: float,
        action_number: int,
    ) -> Execution:
        """Run ``primitives`` (grasp targets from ``estimate``, turning by ``command_deg``)."""
        ...

    def snapshot(self, caption: str) -> Frame:
        """A picture of the current true state."""
        ...

    def judge(self) -> Mapping[str, object]:
        """What the backend measures of the final state beyond the configuration, for
        the trace's summary (a rope: the shape error); empty when nothing."""
        ...


@runtime_checkable
class ShapeGoal(Protocol):
    """A backend whose goal is a shape rather than a configuration (a rope's goal
    centreline, :mod:`artiplan.robot.rope`): the loop stops when the shape is seen
    reached, whatever the abstraction's bins say, and its corrections aim at the shape's
    own orientations, not at the goal configuration's bins."""

    def shape_seen_reached(self) -> bool:
        """Whether the last look saw the object within the shape goal's threshold."""
        ...

    def shape_truly_reached(self) -> bool:
        """Whether the true object is within it (for judging only)."""
        ...

    def target_degrees(self) -> tuple[float, ...]:
        """Each link's orientation to lay it at (absolute degrees, continuous): the
        shape's own, steered from where the last look saw the object."""
        ...


class BackendFactory(Protocol):
    """Makes a backend for ``setup``; it draws random numbers from ``rng`` only."""

    def __call__(self, setup: BackendSetup, rng: random.Random) -> RobotBackend: ...
