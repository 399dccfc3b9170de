"""The dispatcher: a ground plan action becomes the paper's primitive sequence (section 3).

For a step on joint ``j_i`` the robot (1) grasps and holds the link that must keep still,
(2) grasps the link to rotate, (3) rotates it by ±δ about ``j_i``, (4) releases both. Which
link turns is the formulation's physical rotation (docs/explanation/models.md): basic — hold
``l_{i−1}``, turn the downstream side from ``l_i``; conditional — ``?link1`` turns,
``?link2`` is held. Nothing is held when the held link would be ``l0``: the table keeps it
still. Arms are chosen by reach on the grasp points (link midpoints) of the robot's current
estimate; :class:`Dispatcher` also refuses motions that, on that estimate, would bring the
chain into contact with itself (docs/tutorials/robot-loop.md).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass

from artiplan.formulations import Formulation, Rotation, TaskSpec, physical_rotation
from artiplan.model import ArticulatedObject, Configuration, Grid, Side, angle_difference
from artiplan.plan import PlanStep
from artiplan.robot.geometry import Contact, sweep_contact, sweep_off_table
from artiplan.robot.scene import Point, Pose, Workspace


class Kind(enum.Enum):
    """The robot's primitive motions."""

    HOLD = "hold"
    GRASP = "grasp"
    ROTATE = "rotate"
    RELEASE = "release"


@dataclass(frozen=True, slots=True)
class Manipulation:
    """What one plan step means physically: turn ``side`` of ``joint`` by ``direction`` × δ.

    ``turned`` is the link the gripper turns; ``held`` the link kept still (``None``: the
    table, when it would be ``l0``).
    """

    joint: int
    side: Side
    direction: int
    turned: int
    held: int | None

    def __str__(self) -> str:
        sign = "+" if self.direction > 0 else "−"
        hold = f"hold l{self.held}, " if self.held is not None else ""
        return f"{hold}turn l{self.turned} about j{self.joint} by {sign}δ ({self.side.value})"

    @classmethod
    def of(cls, rotation: Rotation) -> Manipulation:
        """The manipulation performing ``rotation``: it turns and holds the joint's links."""
        return cls(
            rotation.joint, rotation.side, rotation.direction, rotation.turned, rotation.held
        )


@dataclass(frozen=True, slots=True)
class Primitive:
    """One motion of one arm: ``kind`` on link ``link`` (rotations: about ``joint``)."""

    kind: Kind
    arm: str
    link: int
    joint: int = 0
    degrees: float = 0.0

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        out: dict[str, object] = {"kind": self.kind.value, "arm": self.arm, "link": f"l{self.link}"}
        if self.kind is Kind.ROTATE:
            out["joint"] = f"j{self.joint}"
            out["degrees"] = self.degrees
        return out

    def __str__(self) -> str:
        about = f" about j{self.joint} by {self.degrees:+g}°" if self.kind is Kind.ROTATE else ""
        return f"{self.arm}: {self.kind.value} l{self.link}{about}"


def manipulation_of(spec: TaskSpec, step: PlanStep) -> Manipulation:
    """What ground step ``step`` makes the robot do (the formulation's physical rotation)."""
    return Manipulation.of(physical_rotation(spec, step))


@dataclass(frozen=True, slots=True)
class ArmChoice:
    """Which arm turns and which holds (``None``: nothing to hold)."""

    turn: str
    hold: str | None


def choose_arms(
    rotation: Manipulation,
    midpoints: Sequence[Point],
    workspace: Workspace,
    available: Sequence[str] = ("left", "right"),
) -> ArmChoice | None:
    """Arms for ``rotation`` by reach on the grasp points; ``None`` if no arm pair reaches.

    Between feasible choices the arm on the grasp point's own side is preferred, so the
    arms do not cross.
    """
    arms = [arm for arm in workspace.arms if arm.name in available]
    turn_point = midpoints[rotation.turned - 1]
    if rotation.held is None:
        reaching = [arm for arm in arms if arm.reaches(turn_point)]
        reaching.sort(key=lambda arm: (turn_point[0] < 0) != (arm.name == "left"))
        return ArmChoice(reaching[0].name, None) if reaching else None
    hold_point = midpoints[rotation.held - 1]
    options: list[tuple[bool, ArmChoice]] = []
    for turn_arm in arms:
        for hold_arm in arms:
            if turn_arm is hold_arm:
                continue
            if turn_arm.reaches(turn_point) and hold_arm.reaches(hold_point):
                crossed = (turn_point[0] < hold_point[0]) != (turn_arm.name == "left")
                options.append((crossed, ArmChoice(turn_arm.name, hold_arm.name)))
    options.sort(key=lambda option: option[0])
    return options[0][1] if options else None


def primitives(
    rotation: Manipulation, arms: ArmChoice, step_deg: int, command: float | None = None
) -> list[Primitive]:
    """The primitive sequence of one rotation: hold, grasp, rotate ±δ (or by ``command``
    degrees, a shape goal's merged sweep), release both."""
    turn = float(rotation.direction * step_deg) if command is None else round(command, 2)
    sequence = []
    if rotation.held is not None and arms.hold is not None:
        sequence.append(Primitive(Kind.HOLD, arms.hold, rotation.held))
    sequence += [
        Primitive(Kind.GRASP, arms.turn, rotation.turned),
        Primitive(
            Kind.ROTATE,
            arms.turn,
            rotation.turned,
            rotation.joint,
            turn,
        ),
        Primitive(Kind.RELEASE, arms.turn, rotation.turned),
    ]
    if rotation.held is not None and arms.hold is not None:
        sequence.append(Primitive(Kind.RELEASE, arms.hold, rotation.held))
    return sequence


def primitive_arms(sequence: Sequence[Primitive]) -> tuple[str, str | None]:
    """The turning arm and the holding one (``None``: no hold) of a primitive sequence."""
    turn = next(p.arm for p in sequence if p.kind is Kind.GRASP)
    return turn, next((p.arm for p in sequence if p.kind is Kind.HOLD), None)


#: Which arms (among the available ones) reach a manipulation's grasp points on a pose,
#: turning by the rotation commanded (degrees).
Reach = Callable[[Manipulation, Pose, Sequence[str], float], ArmChoice | None]


@dataclass(frozen=True, slots=True)
class WorkspaceReach:
    """Reach by the workspace's bands on the table (:func:`choose_arms`)."""

    obj: ArticulatedObject
    workspace: Workspace

    def __call__(
        self, m: Manipulation, estimate: Pose, available: Sequence[str], command_deg: float
    ) -> ArmChoice | None:
        del command_deg  # a band reaches the whole arc of any rotation it reaches
        return choose_arms(m, estimate.midpoints(self.obj), self.workspace, available)


class RefusalKind(enum.Enum):
    """Why the dispatcher did not send a remaining rotation."""

    SELF_CONTACT = "self-intersection"
    NO_ARM_PAIR = "no free arm pair reaches the grasp points"
    OFF_TABLE = "the object would leave the table"


@dataclass(frozen=True, slots=True)
class Refusal:
    """A remaining rotation not sent: its ground step, why, and the contact (or the link
    that would leave the table) if any."""

    step: PlanStep
    kind: RefusalKind
    contact: Contact | None = None
    link: int | None = None

    def __str__(self) -> str:
        if self.contact:
            return f"{self.kind.value}: {self.contact}"
        return f"{self.kind.value}: l{self.link}" if self.link else self.kind.value

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form for the trace."""
        return {"step": str(self.step), "refused": str(self)}


@dataclass(frozen=True, slots=True)
class Dispatch:
    """The rotation sent: its place in the queue, ground step, manipulation, arms, the
    rotation commanded (degrees, from the estimate to the target) and the primitives;
    ``merged`` are the further queue entries the same sweep performs (a shape goal's
    steps of one joint, :data:`MAX_SWEEP_DEG`), as (index, ground step) in order."""

    index: int
    step: PlanStep
    manipulation: Manipulation
    arms: ArmChoice
    command_deg: float
    primitives: tuple[Primitive, ...]
    merged: tuple[tuple[int, PlanStep], ...] = ()

    @property
    def steps(self) -> tuple[PlanStep, ...]:
        """Every ground step this dispatch performs, in order."""
        return (self.step, *(step for _, step in self.merged))

    @property
    def indices(self) -> tuple[int, ...]:
        """The queue entries it performs."""
        return (self.index, *(index for index, _ in self.merged))


#: The longest sweep a shape goal's merged steps make at once (degrees): a larger turn is
#: made in two sweeps, the cable seen again between them.
MAX_SWEEP_DEG = 60.0
#: How far inside the bin it leads to a shape goal's sweep leaves a link (degrees): a
#: link left on the bin's edge reads either side of it.
BIN_MARGIN_DEG = 3.0


@dataclass(frozen=True, slots=True)
class Selection:
    """The dispatcher's answer: the rotation to send (``None``: none can go) and the
    rotations refused before it."""

    chosen: Dispatch | None
    refusals: tuple[Refusal, ...]


@dataclass(frozen=True, slots=True)
class Dispatcher:
    """Chooses the next rotation to execute, the one rule for the loop and the ROS node.

    The remaining rotations commute (each adds ±δ to a prefix or suffix of the orientation
    vector, or to one joint angle), so any of them may go next, re-grounded on the belief.
    The first in plan order whose motion, swept on the robot's estimate, keeps the chain
    free of self-contact (and on the table, when its half-sizes ``table`` are given) and
    whose grasp points an arm pair reaches is sent.

    With a shape goal's ``target`` (each link's goal orientation, absolute degrees,
    :class:`~artiplan.robot.backend.ShapeGoal`), a rotation and the queue's further
    rotations of the same joint, side and direction are one sweep aimed at the turned
    link's target orientation (:meth:`toward_shape`): a flexible object's links are placed
    one sweep each, not one δ at a time (each sweep disturbs the rest of a rope), and at
    the shape's own orientation rather than the middle of its bin.
    """

    formulation: Formulation
    obj: ArticulatedObject
    grid: Grid
    reach: Reach
    table: Point | None = None
    target: tuple[float, ...] | None = None

    def command(self, m: Manipulation, belief: Configuration, readings: Sequence[float]) -> float:
        """The rotation (degrees) that brings the value ``m`` changes (the turned link's
        orientation, or the joint angle) from its reading to the belief's next value."""
        k = self.formulation.frame.controlled(m.joint, m.side)
        target = self.formulation.frame.degrees(belief)[k] + m.direction * self.grid.step
        return angle_difference(target, readings[k])

    def select(  # noqa: PLR0917 - the loop's positional call
        self,
        queue: Sequence[Rotation],
        belief: Configuration,
        readings: Sequence[float],
        estimate: Pose,
        available: Sequence[str],
        excluded: Collection[tuple[PlanStep, Configuration]] = (),
    ) -> Selection:
        """The first rotation of ``queue`` that can go, from the belief and its readings.

        ``excluded`` are the ground steps refused before, each with the belief it was
        refused in (:attr:`~artiplan.robot.knowledge.KnowledgeBase.excluded`): the plan
        avoids them in its own order, and a reorder must too. A step excluded in the belief
        is never sent, nor, out of the plan's order, a step that leads into a belief where
        something was refused (the plan went round that pose: walking back into it would
        meet the refusal again)."""
        refusals: list[Refusal] = []
        refused_in = {where for _, where in excluded}
        for index, rotation in enumerate(queue):
            step = self.formulation.encode_step(self.obj, belief, rotation)
            if (step, belief) in excluded:
                continue
            if index > 0 and refused_in and (
                self.formulation.successor(self.obj, belief, step) in refused_in
            ):
                continue
            m = Manipulation.of(self.formulation.physical_rotation(self.obj, step))
            command = self.command(m, belief, readings)
            options: list[tuple[float, tuple[tuple[int, PlanStep], ...]]] = [(command, ())]
            if self.target is not None:
                # The merged sweep first; one δ when it cannot be made.
                options.insert(0, self.toward_shape(queue, index, belief, estimate, command))
            refusal: Refusal | None = None
            for turn, merged in dict(options).items():
                refusal = self._refusal(step, m, estimate, turn)
                arms = None if refusal else self.reach(m, estimate, available, turn)
                if arms is None:
                    refusal = refusal or Refusal(step, RefusalKind.NO_ARM_PAIR)
                    continue
                sweep = None if self.target is None else turn  # else the nominal ±δ
                sequence = tuple(primitives(m, arms, self.grid.step, sweep))
                chosen = Dispatch(index, step, m, arms, turn, sequence, merged)
                return Selection(chosen, tuple(refusals))
            if refusal is not None:
                refusals.append(refusal)
        return Selection(None, tuple(refusals))

    def _refusal(self, step: PlanStep, m: Manipulation, estimate: Pose, command: float
                 ) -> Refusal | None:
        """Why the sweep of ``m`` by ``command`` on the estimate cannot go: self-contact
        or leaving the table (``None``: neither)."""
        motion = _motion(self.obj, estimate, m, command)
        contact = sweep_contact(self.obj, motion, command)
        if contact is not None:
            return Refusal(step, RefusalKind.SELF_CONTACT, contact)
        if self.table is not None:
            link = sweep_off_table(self.obj, motion, command, self.table)
            if link is not None:
                return Refusal(step, RefusalKind.OFF_TABLE, link=link)
        return None

    def toward_shape(
        self,
        queue: Sequence[Rotation],
        index: int,
        belief: Configuration,
        estimate: Pose,
        command: float,
    ) -> tuple[float, tuple[tuple[int, PlanStep], ...]]:
        """The sweep of ``queue[index]`` aimed at its turned link's target orientation:
        the turn (degrees) and the further queue entries (same joint, side and direction)
        it performs. At most :data:`MAX_SWEEP_DEG` and those steps; and at least
        :data:`BIN_MARGIN_DEG` inside the bin the steps lead to, whatever the target: a
        turn that left the link in its bin would be asked for again and again. The single
        step's ``command`` when the target lies the other way."""
        if self.target is None:
            return command, ()
        rotation = queue[index]
        turned = rotation.turned - 1
        residual = angle_difference(self.target[turned], estimate.orientations[turned])
        if residual * command <= 0:
            return command, ()
        same = [i for i in range(index + 1, len(queue)) if queue[i] == rotation]
        delta = self.grid.step
        turn = min(abs(residual), MAX_SWEEP_DEG, (len(same) + 1) * delta)
        count = max(1, min(len(same) + 1, round((turn - abs(command)) / delta) + 1))
        centre = abs(command) + (count - 1) * delta  # the centre of the bin reached
        low, high = centre - delta / 2 + BIN_MARGIN_DEG, centre + delta / 2 - BIN_MARGIN_DEG
        turn = math.copysign(min(max(turn, low), high), command)
        merged: list[tuple[int, PlanStep]] = []
        here = self.formulation.successor(self.obj, belief, self.formulation.encode_step(
            self.obj, belief, rotation))
        for i in same[: count - 1]:
            step = self.formulation.encode_step(self.obj, here, rotation)
            merged.append((i, step))
            here = self.formulation.successor(self.obj, here, step)
        return turn, tuple(merged)


def from_first_end(
    rotations: Sequence[Rotation], links: int, *, first_upstream: bool = False
) -> list[Rotation]:
    """``rotations`` as downstream turns, from the first joint on, with the same net turn
    of every link: a shape goal's plan laid from the first end (:class:`Dispatcher`).

    Each rotation adds ±δ to the links it turns (a suffix downstream, a prefix upstream),
    so a plan's effect is each link's net turn; joint ``j_i`` then turns by the net turn
    of ``l_i`` less that of ``l_{i-1}``. An upstream turn would sweep the links already
    laid; a downstream turn sweeps only what is still to lay. With ``first_upstream`` (a
    model that turns upstream sides) the net turn of ``l1`` is an upstream turn of ``j2``,
    which turns ``l1`` alone, and ``j2`` turns downstream by the net turn of ``l2``,
    unless that takes more steps: a turn of ``j1`` sweeps the whole object about its first
    end, and putting ``l1`` back after a sweep of ``j2`` swung it would take two such
    sweeps (``j1``, then ``j2`` back)."""
    net = [0] * (links + 1)  # net[i]: the net turn of l_i, in steps
    for r in rotations:
        turned = range(r.joint, links + 1) if r.side is Side.DOWNSTREAM else range(1, r.joint)
        for i in turned:
            net[i] += r.direction
    out: list[Rotation] = []
    upstream_first = (
        first_upstream and links > 1 and abs(net[2]) <= abs(net[2] - net[1]) and net[1] != 0
    )
    if upstream_first:
        out += _turns(2, Side.UPSTREAM, net[1])
    for joint in range(1, links + 1):
        if upstream_first and joint <= 2:
            change = net[joint] if joint == 2 else 0
        else:
            change = net[joint] - net[joint - 1]
        out += _turns(joint, Side.DOWNSTREAM, change)
    return out


def meets_refused(
    made: Formulation,
    obj: ArticulatedObject,
    belief: Configuration,
    rotations: Sequence[Rotation],
    excluded: Collection[tuple[PlanStep, Configuration]],
) -> bool:
    """Whether ``rotations``, made in order from ``belief``, make a step where it was
    refused (``excluded``: the ground steps with the belief each was refused in)."""
    state = belief
    for rotation in rotations:
        step = made.encode_step(obj, state, rotation)
        if (step, state) in excluded:
            return True
        state = made.successor(obj, state, step)
    return False


def _turns(joint: int, side: Side, steps: int) -> list[Rotation]:
    """``|steps|`` rotations of ``joint``'s ``side``, in the direction of ``steps``."""
    return [Rotation(joint, side, 1 if steps > 0 else -1)] * abs(steps)


def _motion(
    obj: ArticulatedObject, start: Pose, m: Manipulation, degrees: float
) -> Callable[[float], Pose]:
    def motion(fraction: float) -> Pose:
        return start.turned(obj, m.joint, m.side, degrees * fraction)

    return motion
