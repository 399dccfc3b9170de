"""What one manipulation is, and how it ended: the physics layer's typed vocabulary.

A manipulation turns one side of a joint by ±δ while the other side is held
(docs/tutorials/robot-loop.md, "Dispatcher"); :class:`~artiplan.physics.control.Executor` runs it as
the six :class:`Primitive` motions and reports a :class:`ManipulationResult`.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from artiplan.model import ArticulatedObject, Side
from artiplan.physics.ik import IkStatus
from artiplan.physics.world import ChainPose, ContactEvent

Point = tuple[float, float]


class Primitive(enum.Enum):
    """The six motions of one manipulation."""

    APPROACH = "approach"
    DESCEND = "descend"
    CLOSE = "close"
    ROTATE = "rotate"
    OPEN = "open"
    RETREAT = "retreat"


class Outcome(enum.Enum):
    """How a manipulation ended."""

    DONE = "done"
    SLIPPED = "slipped"  # the turning grasp let go during the rotation
    MISSED_GRASP = "missed grasp"  # the fingers closed without the link between them
    GRIPPER_FAILED = "gripper failed"  # a gripper did not close
    JAMMED = "jammed"  # links touched during the rotation; the motion stopped there
    UNREACHABLE = "unreachable"  # a grasp pose is outside an arm's reach
    IK_FAILURE = "ik failure"  # a pose along the rotation arc has no IK solution
    COLLISION = "collision"  # the IK has solutions, but the motion would make the arms collide
    STOPPED = "stopped"  # stopped on request at a phase boundary: hands opened, arms home


@dataclass(frozen=True, slots=True)
class Grasp:
    """Where an arm takes a link: the link, the point on the table, the link's believed
    orientation (degrees; the fingers close across it)."""

    arm: str
    link: int
    point: Point
    link_deg: float


@dataclass(frozen=True, slots=True)
class Manipulation:
    """Turn the link grasped by ``turn`` by ``degrees`` about ``pivot`` (the believed
    joint position) while ``hold`` keeps the other side still (``None``: the table does).
    With ``hold_turns`` the holding hand turns in place with the sweep: a cable's pin,
    so that the bend is made at the joint point and not past the pin.

    A *slide* (``shift`` not zero, ``degrees`` 0) moves both hands by ``shift`` (metres on
    the table) together, the object between them: the repositioning primitive."""

    turn: Grasp
    hold: Grasp | None
    pivot: Point
    degrees: float
    hold_turns: bool = False
    shift: Point = (0.0, 0.0)

    @property
    def slides(self) -> bool:
        """Whether this is a slide of the whole object (both hands move by ``shift``)."""
        return self.shift != (0.0, 0.0)


@dataclass(frozen=True, slots=True)
class Faults:
    """Faults to inject into one manipulation: the turning grasp slips after this fraction
    of the arc (``None``: no slip); these arms' grippers do not close."""

    slip_at: float | None = None
    failed_grippers: frozenset[str] = frozenset()


#: No faults: the manipulation as commanded.
NO_FAULTS = Faults()


@dataclass(frozen=True, slots=True)
class PrimitiveRecord:
    """One primitive as executed: which, by which arm(s), when it ended (simulated s)."""

    primitive: Primitive
    arms: tuple[str, ...]
    time: float


@dataclass(frozen=True, slots=True)
class ManipulationResult:
    """What happened: the outcome, a one-line reason, the IK status of the plan, the
    primitives run, the contacts seen, and the simulated duration."""

    outcome: Outcome
    message: str
    ik_status: IkStatus
    primitives: tuple[PrimitiveRecord, ...] = ()
    contacts: tuple[ContactEvent, ...] = ()
    seconds: float = 0.0


@dataclass(frozen=True, slots=True)
class GraspSpots:
    """Where the hands take the links, as fractions of a link's length measured from the
    joint being turned: ``turn`` on the turned link, ``hold`` on the held one."""

    turn: float = 0.75
    hold: float = 0.5


#: The default spots: the turning hand far out (a longer lever, and clear of the holding
#: hand when the links come to a right angle), the holding hand in the middle of its link.
DEFAULT_SPOTS = GraspSpots()

#: Spots to try when the default has no collision-free motion, in order of preference:
#: the holding hand nearer to or farther from the joint, then the turning hand nearer.
SPOT_CHOICES = (
    DEFAULT_SPOTS,
    GraspSpots(0.75, 0.7),
    GraspSpots(0.75, 0.3),
    GraspSpots(0.55, 0.5),
    GraspSpots(0.55, 0.7),
    GraspSpots(0.55, 0.3),
)


def manipulation_for(
    obj: ArticulatedObject,
    believed: ChainPose,
    rotation: tuple[int, Side, float],
    turn_arm: str,
    hold_arm: str | None,
    *,
    spots: GraspSpots = DEFAULT_SPOTS,
) -> Manipulation:
    """The manipulation turning ``side`` of joint ``j_joint`` by ``degrees`` (the
    ``rotation`` triple), with grasp points at ``spots`` and the pivot taken from the
    ``believed`` pose."""
    joint, side, degrees = rotation
    points = believed.points(obj)
    pivot = points[joint - 1]
    # Fractions along each link from its own upstream end.
    if side is Side.DOWNSTREAM:
        turned, turned_at, held, held_at = joint, spots.turn, joint - 1, 1.0 - spots.hold
    else:
        turned, turned_at, held, held_at = joint - 1, 1.0 - spots.turn, joint, spots.hold
    turn = Grasp(
        turn_arm, turned, believed.along(obj, turned, turned_at), believed.orientations[turned - 1]
    )
    hold = None
    if held >= 1 and hold_arm is not None:
        hold = Grasp(
            hold_arm, held, believed.along(obj, held, held_at), believed.orientations[held - 1]
        )
    return Manipulation(turn, hold, pivot, degrees)


def slide_for(
    obj: ArticulatedObject,
    believed: ChainPose,
    links: tuple[int, int],
    arms: tuple[str, str],
    shift: Point,
) -> Manipulation:
    """The slide moving the object by ``shift``: ``arms[0]`` takes ``l_links[0]`` and
    ``arms[1]`` takes ``l_links[1]``, each at its middle on the ``believed`` pose."""
    (first, second), (first_arm, second_arm) = links, arms
    hold = Grasp(first_arm, first, believed.along(obj, first, 0.5),
                 believed.orientations[first - 1])
    turn = Grasp(second_arm, second, believed.along(obj, second, 0.5),
                 believed.orientations[second - 1])
    return Manipulation(turn, hold, hold.point, 0.0, shift=shift)
