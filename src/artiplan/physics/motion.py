"""Motion planning of one manipulation: every IK target solved before anything moves.

For each hand: a pose high above its grasp point, one just above it, and the grasp itself
(top-down, the fingers across the link, trying both finger directions); for the turning
hand also the arc about the joint, every ``ARC_STEP_DEG``. If any of them has no IK
solution the manipulation is refused with the world untouched: ``UNREACHABLE`` when a
grasp pose itself is out of reach, ``IK_FAILURE`` when the grasp is reachable but the arc
is not.

The waypoints are then checked against collisions on a scratch copy of the world: the arms
touching each other or the table, or an arm touching the object anywhere but the grasping
fingers on their link, along the joint-space path (sampled) and the arc; along the arc the
links the hand drags turn with it, swept against both arms. Such a plan is refused as
``COLLISION``: the IK has solutions, but no collision-free joint trajectory was found.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field

import numpy as np

from artiplan.physics.ik import GripperTarget, IkStatus
from artiplan.physics.manipulation import Grasp, Manipulation, ManipulationResult, Outcome
from artiplan.physics.world import ArmWorld, ContactKind

APPROACH_HEIGHT = 0.12  # metres above the grasp point
ARC_STEP_DEG = 5.0
SLIDE_STEP = 0.01  # metres between two waypoints of a slide
#: The most any joint may turn between two poses of the arc (radians). A 5° step of the
#: hand needs about 0.1 rad; a solution farther away is another IK branch — typically the
#: last wrist joint wrapped by 2π at its limit — which the arm cannot reach without letting
#: go, so that finger direction cannot follow the arc.
MAX_ARC_JOINT_STEP = 0.5

Joints = tuple[float, ...]


@dataclass
class MotionPlan:
    """Joint-space waypoints of every arm involved, solved before moving."""

    high: dict[str, Joints] = field(default_factory=dict)
    above: dict[str, Joints] = field(default_factory=dict)
    at: dict[str, Joints] = field(default_factory=dict)
    arc: list[Joints] = field(default_factory=list)
    hold_arc: list[Joints] = field(default_factory=list)  # a pin turning in place


def grasp_height(world: ArmWorld) -> float:
    """Tool-centre height for a grasp: fingertips 4 mm above the table, so the finger
    pads close on the link's sides."""
    return 0.006 + world.arm.tips_below_tcp


#: IK restarts from spread seeds when the grasp found from home has the arm touching
#: itself or the table (a grasp near the arm's own base folds it onto its base).
OTHER_BRANCH_SEEDS = 12

Candidate = tuple[Joints, Joints, Joints, list[Joints]]  # high, above, at, arc


def plan_motion(world: ArmWorld, m: Manipulation) -> MotionPlan | ManipulationResult:
    """The waypoints of ``m``, or the refusal (``UNREACHABLE``/``IK_FAILURE``) if some
    pose has no IK solution."""
    plan = MotionPlan()
    for grasp in (m.hold, m.turn):
        if grasp is None:
            continue
        best = _grasp_motion(world, m, grasp)
        if best is None:
            return _unreachable(world, grasp, m)
        plan.high[grasp.arm], plan.above[grasp.arm], plan.at[grasp.arm], arc_q = best
        if grasp is m.turn:
            plan.arc = arc_q
        else:
            plan.hold_arc = arc_q
    clash = _collision(world, m, plan)
    if clash is not None:
        return ManipulationResult(Outcome.COLLISION, clash, IkStatus.SOLVED)
    return plan


def _grasp_motion(world: ArmWorld, m: Manipulation, grasp: Grasp) -> Candidate | None:
    """The first solved motion of one grasp's arm, from home first; when that one has the
    arm touching itself or the table, the first from a spread seed that does not."""
    kin = world.kinematics[grasp.arm]
    first = None
    for yaw in (grasp.link_deg + 90.0, grasp.link_deg - 90.0):
        found = _candidate(world, m, grasp, yaw, None)
        if found is not None:
            if not _arm_clash(world, grasp, found):
                return found
            first = first or found
    if first is None:
        return None
    for seed in kin.spread_seeds(OTHER_BRANCH_SEEDS):
        for yaw in (grasp.link_deg + 90.0, grasp.link_deg - 90.0):
            found = _candidate(world, m, grasp, yaw, seed)
            if found is not None and not _arm_clash(world, grasp, found):
                return found
    return first  # the whole plan's check will say what it touches


def _candidate(
    world: ArmWorld, m: Manipulation, grasp: Grasp, yaw: float, seed: Joints | None
) -> Candidate | None:
    """High, above, at the grasp and (turning hand) the arc, each on the branch of the one
    before; from ``seed``, or from home with :meth:`~ArmKinematics.solve`'s fallbacks."""
    kin, z = world.kinematics[grasp.arm], grasp_height(world)
    target = GripperTarget(*grasp.point, z, yaw)
    at = kin.solve(target, kin.home) if seed is None else kin.solve_from(target, seed)
    if at.status is not IkStatus.SOLVED:
        return None
    above = kin.solve(GripperTarget(*grasp.point, z + APPROACH_HEIGHT, yaw), at.q)
    high = kin.solve(GripperTarget(*grasp.point, z + 3 * APPROACH_HEIGHT, yaw), above.q)
    # Straight up and down the hand keeps its IK branch: no joint turns half a turn.
    if not (
        above.status is IkStatus.SOLVED
        and high.status is IkStatus.SOLVED
        and continuous(above.q, at.q, math.pi)
        and continuous(high.q, above.q, math.pi)
    ):
        return None
    turns = grasp is m.turn or m.hold_turns or m.slides
    arc = _arc(world, m, grasp, yaw, at.q) if turns else []
    return None if arc is None else (high.q, above.q, at.q, arc)


def _arm_clash(world: ArmWorld, grasp: Grasp, found: Candidate) -> bool:
    """Whether the arm touches itself or the table at a waypoint of ``found``."""
    high, above, at, arc = found
    own = (ContactKind.ARM_SELF, ContactKind.ARM_TABLE)
    return any(
        e.kind in own
        for q in (high, above, at, *arc)
        for e in world.contacts_at({grasp.arm: q}, {grasp.arm: grasp.link})
    )


_SAMPLES = 4  # configurations checked per joint-space segment


def _collision(world: ArmWorld, m: Manipulation, plan: MotionPlan) -> str | None:
    """The first unintended contact along the plan, in words (``None``: there is none)."""
    grasps = [g for g in (m.hold, m.turn) if g is not None]
    grasped = {g.arm: g.link for g in grasps}
    home = {g.arm: world.kinematics[g.arm].home for g in grasps}
    path = [home, plan.high, plan.above, plan.at]
    configurations: list[dict[str, Joints]] = []
    for start, end in itertools.pairwise(path):
        for k in range(1, _SAMPLES + 1):
            s = k / _SAMPLES
            configurations.append(
                {
                    arm: tuple(a + s * (b - a) for a, b in zip(start[arm], end[arm], strict=True))
                    for arm in start
                }
            )
    states: list[np.ndarray | None] = [None] * len(configurations)
    for index, q in enumerate(plan.arc):
        arms = {**plan.at, m.turn.arm: q}
        if m.hold is not None and plan.hold_arc:
            arms[m.hold.arm] = plan.hold_arc[index]
        configurations.append(arms)
        # The links the turning hand drags sweep with it: against both arms (the holding
        # one, the other at home) as well as the hands.
        f = (index + 1) / len(plan.arc)
        shift = (f * m.shift[0], f * m.shift[1])
        states.append(world.dragged(m.turn.link, m.pivot, m.degrees * f, shift))
    for arms, state in zip(configurations, states, strict=True):
        events = [
            e
            for e in world.contacts_at(arms, grasped, state)
            if e.kind is not ContactKind.SELF  # the object's own links: the loop's check
        ]
        if events:
            return f"the motion would collide: {events[0].first} touches {events[0].second}"
    return None


def _unreachable(world: ArmWorld, grasp: Grasp, m: Manipulation) -> ManipulationResult:
    kin = world.kinematics[grasp.arm]
    z = grasp_height(world)
    reach = any(
        kin.solve(GripperTarget(*grasp.point, z, y), kin.home).status is IkStatus.SOLVED
        for y in (grasp.link_deg + 90.0, grasp.link_deg - 90.0)
    )
    outcome = Outcome.IK_FAILURE if reach and grasp is m.turn else Outcome.UNREACHABLE
    where = f"({grasp.point[0]:.2f}, {grasp.point[1]:.2f})"
    message = (
        f"the {grasp.arm} arm cannot follow the arc turning l{grasp.link}"
        if outcome is Outcome.IK_FAILURE
        else f"the {grasp.arm} arm cannot reach l{grasp.link} at {where}"
    )
    return ManipulationResult(outcome, message, IkStatus.UNREACHABLE)


def _arc(
    world: ArmWorld, m: Manipulation, grasp: Grasp, yaw: float, q0: Joints
) -> list[Joints] | None:
    """IK along the arc of ``grasp``'s hand about the pivot, every ``ARC_STEP_DEG`` (a
    slide: along its line, every ``SLIDE_STEP``); ``None`` if any pose along it has no
    solution, or none within ``MAX_ARC_JOINT_STEP`` of the one before."""
    kin = world.kinematics[grasp.arm]
    steps = max(1, math.ceil(abs(m.degrees) / ARC_STEP_DEG))
    if m.slides:
        steps = max(1, math.ceil(math.hypot(*m.shift) / SLIDE_STEP))
    px, py = m.pivot
    dx, dy = grasp.point[0] - px, grasp.point[1] - py
    z = grasp_height(world)
    q, waypoints = q0, []
    for k in range(1, steps + 1):
        a = math.radians(m.degrees * k / steps)
        c, s = math.cos(a), math.sin(a)
        x = px + c * dx - s * dy + m.shift[0] * k / steps
        y = py + s * dx + c * dy + m.shift[1] * k / steps
        target = GripperTarget(x, y, z, yaw + math.degrees(a))
        solution = kin.solve(target, q)
        if solution.status is not IkStatus.SOLVED:
            return None
        if not continuous(solution.q, q, MAX_ARC_JOINT_STEP):
            return None
        q = solution.q
        waypoints.append(q)
    return waypoints


def continuous(q: Joints, previous: Joints, limit: float) -> bool:
    """Whether no joint turns more than ``limit`` (radians) from ``previous`` to ``q``: the
    same IK branch, so that interpolating between them moves the hand where it should."""
    return max(abs(a - b) for a, b in zip(q, previous, strict=True)) <= limit
