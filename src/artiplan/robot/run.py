"""What one run of the robot loop is given and what it gives back: the configuration, how
a run ends, and its result (:mod:`artiplan.robot.loop` runs it)."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field, fields

from artiplan.engines.protocol import Limits
from artiplan.formulations import Model
from artiplan.model import ArticulatedObject, Configuration
from artiplan.robot.backend import BackendSetup, Faults, Frame, PerceptionMode
from artiplan.robot.events import Event
from artiplan.robot.scene import Point, Pose, Preset, Workspace


@dataclass(frozen=True, slots=True)
class RunConfig:
    """Everything one run depends on; the run is deterministic given ``seed``."""

    preset: Preset
    step: int = 90
    model: Model = Model.CONDITIONAL
    noise_deg: float = 2.0
    dropout: float = 0.0
    faults: Faults = field(default_factory=Faults)
    seed: int = 1
    max_replans: int = 5
    max_actions: int = 60
    record_frames: bool = True
    validate_plans: bool = False
    workspace: Workspace = field(default_factory=Workspace)
    limits: Limits = field(default_factory=lambda: Limits(cpu_seconds=60.0))
    initial: Configuration | None = None
    goal: Configuration | None = None
    backend: str = "kinematic"
    lay_at: Point | None = None
    plan_around: bool = True  # exclude the steps refused when blocked, and replan around them
    image_noise: tuple[float, float] = (0.0, 0.0)  # a camera's pixel σ and blur σ (px)
    perception: PerceptionMode | None = None  # a camera's tags or depth; None: the preset's
    depth_noise: float = 1.0  # the depth sensor's noise model scaled (0: off)
    goal_line: tuple[Point, ...] = ()  # a rope's goal centreline (BackendSetup.goal_line)
    tolerance_deg: float = 10.0  # success: every link this close to its goal orientation
    # The loop aims this far inside the tolerance: several times the perceptions' p95
    # error (0.3–0.8°, docs/depth-perception.md), so a link measured inside the aim is
    # truly inside the tolerance.
    aim_margin_deg: float = 2.0
    max_corrections: int = 6  # correction primitives at the goal's bin before giving up
    max_slides: int = 5  # repositioning slides toward the arms (robot.reposition) per run


class Stop(enum.Enum):
    """Why a run ended."""

    GOAL_REACHED = "goal reached"
    PLANNER_FAILED = "planner failed"
    REPLAN_LIMIT = "replan limit"
    ACTION_LIMIT = "action limit"
    BLOCKED = "blocked"
    WRONG_BELIEF = "wrong belief"  # believed at the goal, but the object is not
    TOLERANCE = "tolerance"  # at the goal's bin, not within the tolerance, not correctable


@dataclass(frozen=True, slots=True)
class Ending:
    """How a run ends: the kind and the reason in words."""

    stop: Stop
    reason: str


GOAL = Ending(Stop.GOAL_REACHED, "")


@dataclass(slots=True)
class RunResult:
    """How a run ended, with its events, trace (JSON-ready) and animation frames.

    ``reason`` is empty when the goal was reached.
    """

    success: bool
    believed_goal: bool
    actions: int
    replans: int
    final_error_deg: float
    stop: Stop
    reason: str
    obj: ArticulatedObject
    initial: Configuration
    goal: Configuration
    start: Pose
    final: Pose
    events: tuple[Event, ...]
    trace: dict[str, object]
    frames: list[Frame]


def backend_setup(config: RunConfig) -> BackendSetup:
    """What the run's world is made for (the same for a backend in this process and for the
    world node of :mod:`artiplan.ros`): each of the set-up's fields, as the run's config
    has it (a field the set-up gains is one the config must name too)."""
    return BackendSetup(**{f.name: getattr(config, f.name) for f in fields(BackendSetup)})
