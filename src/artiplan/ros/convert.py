"""Between the typed ROS messages and the robot loop's values (no rclpy here, only the
generated message classes, so it is testable without a running graph).

Every message that comes in is checked first (:func:`check_object_state`,
:func:`manipulation_of_step`): a malformed one is a :class:`Rejected` with the reason,
which the receiving node logs; it never reaches the logic.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from artiplan.errors import ArtiplanError
from artiplan.formulations import Rotation
from artiplan.model import ArticulatedObject, Side, angle_difference
from artiplan.plan import PlanStep
from artiplan.robot.backend import Outcome, TagLook
from artiplan.robot.dispatch import Manipulation
from artiplan.robot.scene import Point, Pose

_SIDES = {Side.DOWNSTREAM: 0, Side.UPSTREAM: 1}

#: The world's outcomes as the ``Manipulate`` result's constants, and back.
OUTCOME_CODES = {
    Outcome.DONE: 0,
    Outcome.SLIPPED: 1,
    Outcome.MISSED: 2,
    Outcome.GRIPPER_FAILED: 3,
    Outcome.BLOCKED: 4,
    Outcome.UNREACHABLE: 5,
    Outcome.IK_FAILED: 6,
    Outcome.STOPPED: 7,  # the goal cancelled: stopped at a phase boundary before the rotation
}
OUTCOMES = {code: outcome for outcome, code in OUTCOME_CODES.items()}
#: The ``Manipulate`` outcomes of a goal that moved nothing.
MANIPULATE_ABORTED, MANIPULATE_REJECTED = 7, 8


class Rejected(ArtiplanError):
    """A message that cannot be used, with the reason (logged by the node that got it)."""


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def object_state(msg_type: Any, obj: ArticulatedObject, base: Point,
                 orientations: Sequence[float | None], centres: Sequence[Point | None], *,
                 source: int) -> Any:
    """An ``ObjectState``: each link's orientation (``None``: not seen) and tag centre."""
    from artiplan_interfaces.msg import LinkState

    msg = msg_type()
    msg.object_id = obj.name
    msg.base_x, msg.base_y = float(base[0]), float(base[1])
    msg.source = source
    previous: float | None = 0.0
    angles: list[float] = []
    for i, (theta, centre) in enumerate(zip(orientations, centres, strict=True), 1):
        link = LinkState(name=f"l{i}", seen=theta is not None,
                         confidence=1.0 if theta is not None else 0.0)
        if theta is not None:
            link.orientation_deg = float(theta)
        if centre is not None:
            link.x, link.y = float(centre[0]), float(centre[1])
        msg.links.append(link)
        if theta is not None and previous is not None:
            angles.append(float(angle_difference(theta, previous)))
        else:
            angles.append(0.0)
        previous = theta
    msg.joint_angles_deg = angles
    return msg


def state_of_pose(msg_type: Any, obj: ArticulatedObject, pose: Pose, source: int) -> Any:
    """An ``ObjectState`` of a continuous pose, every link seen (truth, or an estimate)."""
    return object_state(msg_type, obj, pose.base, pose.orientations, pose.midpoints(obj),
                        source=source)


#: ``ObjectState.SOURCE_EXPECTED``: a state predicted, never perceived.
SOURCE_EXPECTED = 3


def check_object_state(msg: Any, joints: int, *, expected: bool = False) -> None:
    """Raise :class:`Rejected` unless ``msg`` is an ``ObjectState`` of ``joints`` links with
    finite values, perceived (or true), or, with ``expected``, the executive's expectation."""
    if type(msg).__name__ != "ObjectState":
        raise Rejected(f"expected an ObjectState, got {type(msg).__name__}")
    if len(msg.links) != joints:
        raise Rejected(f"expected {joints} links, got {len(msg.links)}")
    if not _finite(msg.base_x, msg.base_y):
        raise Rejected("the base position is not finite")
    for number, link in enumerate(msg.links, 1):
        if link.seen and not _finite(link.x, link.y, link.orientation_deg):
            raise Rejected(f"link {number} has a value that is not finite")
        if link.name and link.name != f"l{number}":
            raise Rejected(f"link {number} is called {link.name!r}, expected 'l{number}'")
    if expected != (msg.source == SOURCE_EXPECTED) and msg.source <= SOURCE_EXPECTED:
        raise Rejected(f"source {msg.source} where {'an expected' if expected else 'a perceived'}"
                       " state was wanted")
    if msg.source > SOURCE_EXPECTED:
        raise Rejected(f"unknown source {msg.source}")


def orientations(msg: Any) -> tuple[float | None, ...]:
    """Each link's absolute orientation in a checked ``ObjectState`` (``None``: not seen)."""
    return tuple(float(link.orientation_deg) if link.seen else None for link in msg.links)


def pose_of_state(msg: Any) -> Pose:
    """The continuous pose of a checked ``ObjectState`` whose links were all seen."""
    seen = orientations(msg)
    if any(o is None for o in seen):
        raise Rejected("not every link was seen")
    return Pose((msg.base_x, msg.base_y), tuple(o for o in seen if o is not None))


def tag_look(msg: Any, readings: tuple[float | None, ...]) -> TagLook:
    """A backend's ``TagLook`` from a checked ``ObjectState`` and readings in a frame."""
    return TagLook((msg.base_x, msg.base_y), readings)


def plan_step(msg_type: Any, index: int, step: PlanStep, m: Manipulation | None, *,
              step_deg: int, dispatch_id: int = 0) -> Any:
    """A ``PlanStep`` of a ground step and (if known) the manipulation performing it."""
    msg = msg_type(index=index, dispatch_id=dispatch_id, action=step.action,
                   arguments=list(step.args))
    if m is not None:
        msg.joint, msg.side = m.joint, _SIDES[m.side]
        msg.rotation_deg = float(m.direction * step_deg)
        msg.turned_link, msg.held_link = m.turned, m.held or 0
    return msg


def manipulation_of_step(msg: Any, obj: ArticulatedObject) -> Manipulation:
    """The manipulation a ``PlanStep`` asks for, checked against the object."""
    if not 1 <= msg.joint <= obj.joints:
        raise Rejected(f"joint {msg.joint} is not a joint of the object (1–{obj.joints})")
    if msg.side not in (0, 1):
        raise Rejected(f"unknown side {msg.side}")
    if not _finite(msg.rotation_deg) or msg.rotation_deg == 0:
        raise Rejected(f"rotation {msg.rotation_deg} is not a finite, non-zero angle")
    side = Side.DOWNSTREAM if msg.side == 0 else Side.UPSTREAM
    m = Manipulation.of(Rotation(msg.joint, side, 1 if msg.rotation_deg > 0 else -1))
    if m.turned < 1:
        raise Rejected(f"joint {msg.joint} has no upstream link to turn")
    if (msg.turned_link, msg.held_link) != (m.turned, m.held or 0):
        raise Rejected(f"links l{msg.turned_link}/l{msg.held_link} do not match joint "
                       f"j{msg.joint} turned {side.value}")
    return m


def check_image(msg: Any, encoding: str, pixel_bytes: int, what: str = "image") -> None:
    """That a ``sensor_msgs/Image`` has ``encoding``, a size, rows of ``pixel_bytes`` a
    pixel and all its data; else :class:`Rejected` with the reason."""
    if msg.encoding != encoding:
        raise Rejected(f"expected {encoding} for the {what}, got encoding {msg.encoding!r}")
    if msg.width == 0 or msg.height == 0 or msg.step != pixel_bytes * msg.width:
        raise Rejected(f"{what} {msg.width}×{msg.height} with step {msg.step}")
    if len(msg.data) != msg.step * msg.height:
        raise Rejected(f"{what} data has {len(msg.data)} bytes, expected "
                       f"{msg.step * msg.height}")
