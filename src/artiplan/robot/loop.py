"""The robot loop (paper sections 2.1 and 3): perceive → knowledge base → plan → dispatch →
execute → perceive and compare with the expected effects → continue or replan.

A step is dispatched only if its motion, checked on the robot's estimate, keeps the chain
free of self-contact and both grasp points are in reach. Otherwise another remaining
rotation is tried first: every step adds ±δ to a prefix or suffix of the orientation
vector (or to one joint angle), so the remaining rotations commute and may be re-grounded
in any order. When none can go, or the observed state differs from the expected one, the
loop replans from the perceived state; it aborts after ``max_replans`` replans, or at
once when the same belief is blocked twice.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import dataclass, field

from artiplan.engines.protocol import Limits, Planner, Status
from artiplan.errors import InternalError
from artiplan.formulations import Encoding, Model, Rotation, Variant, encode_step, physical_rotation
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.plan import Plan, PlanStep
from artiplan.robot.dispatch import (
    ArmChoice,
    Manipulation,
    choose_arms,
    manipulation_of,
    primitives,
)
from artiplan.robot.execute import Executor, Faults, Frame
from artiplan.robot.geometry import sweep_contact
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.perception import Percept, Perception, belief_readings
from artiplan.robot.scene import Pose, Preset, Workspace, final_error
from artiplan.robot.tasks import centred_pose, lying_task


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


@dataclass(slots=True)
class RunResult:
    """How a run ended, with its trace (JSON-ready) and animation frames."""

    success: bool
    believed_goal: bool
    actions: int
    replans: int
    final_error_deg: float
    reason: str
    obj: ArticulatedObject
    initial: Configuration
    goal: Configuration
    start: Pose
    final: Pose
    trace: dict[str, object]
    frames: list[Frame]


def _degrees(values: tuple[float, ...]) -> list[float]:
    return [round(v % 360.0, 2) for v in values]


@dataclass(slots=True)
class _Candidate:
    index: int
    step: PlanStep
    manipulation: Manipulation
    arms: ArmChoice
    command_deg: float


def _motion(
    obj: ArticulatedObject, start: Pose, m: Manipulation, degrees: float
) -> Callable[[float], Pose]:
    def motion(fraction: float) -> Pose:
        return start.turned(obj, m.joint, m.side, degrees * fraction)

    return motion


class RobotLoop:
    """One run of the loop for ``config`` with ``planner``."""

    def __init__(self, config: RunConfig, planner: Planner) -> None:
        self.config = config
        self.planner = planner
        self.rng = random.Random(config.seed)
        self.grid = Grid(config.step)
        self.obj = config.preset.object()
        self.spec = Encoding(config.model, Variant.EXACT, self.obj, self.grid)
        self.perception = Perception(config.model, self.grid, config.noise_deg, config.dropout)
        self.executor = Executor(self.obj, config.preset.kind, config.faults)
        self.events: list[dict[str, object]] = []
        self.frames: list[Frame] = []
        self.arms = ["left", "right"]
        self.actions = 0
        self.replans = 0
        self.pose = self.start = Pose((0.0, 0.0), ())  # set when the run starts
        self.percept: Percept

    # -- planning -------------------------------------------------------------------
    def _plan(self, kb: KnowledgeBase) -> list[Rotation] | str:
        instance, result = kb.plan(self.planner, self.config.limits)
        event: dict[str, object] = {
            "event": "plan",
            "planner": result.planner,
            "status": result.status.value,
            "problem": instance.name,
            "initial_deg": list(kb.belief.degrees()),
            "wall_seconds": round(result.wall_seconds, 4),
        }
        self.events.append(event)
        if result.status is not Status.SOLVED or result.plan is None:
            return f"planner {result.planner}: {result.status.value} {result.message}".strip()
        event["steps"] = [str(step) for step in result.plan]
        if self.config.validate_plans:
            event["valid"] = self._validate(instance, result.plan)
        return [physical_rotation(self.spec, step) for step in result.plan]

    def _validate(self, instance: Instance, plan: Plan) -> bool:
        from artiplan.formulations import domain_pddl, problem_pddl
        from artiplan.pddl.parser import parse_domain, parse_problem
        from artiplan.validate import validate

        report = validate(
            parse_domain(domain_pddl(self.spec.model, self.spec.variant), "<domain>"),
            parse_problem(problem_pddl(instance), "<problem>"),
            plan,
        )
        if not report.valid:
            raise InternalError(f"the planner's plan does not validate: {report.to_text()}")
        return True

    # -- dispatch -------------------------------------------------------------------
    def _command(self, m: Manipulation, kb: KnowledgeBase, percept: Percept) -> float:
        """Rotation that brings the turned link (basic: the joint) from its estimate to target."""
        if self.config.model is Model.CONDITIONAL:
            current = percept.readings[m.turned - 1]
            target = kb.belief.degrees()[m.turned - 1] + m.direction * self.grid.step
        else:
            current = percept.readings[m.joint - 1]
            target = kb.belief.relative_degrees()[m.joint - 1] + m.direction * self.grid.step
        return (target - current + 180.0) % 360.0 - 180.0

    def _select(
        self,
        queue: list[Rotation],
        kb: KnowledgeBase,
        percept: Percept,
        pose: Pose,
        refusals: list[object],
    ) -> _Candidate | None:
        estimate = Pose(pose.base, percept.orientations)
        midpoints = estimate.midpoints(self.obj)
        for index, rotation in enumerate(queue):
            step = encode_step(self.spec, kb.belief, rotation)
            m = manipulation_of(self.spec, step)
            command = self._command(m, kb, percept)
            contact = sweep_contact(self.obj, _motion(self.obj, estimate, m, command), command)
            if contact is not None:
                refusals.append({"step": str(step), "refused": f"self-intersection: {contact}"})
                continue
            arms = choose_arms(m, midpoints, self.config.workspace, self.arms)
            if arms is None:
                refusals.append(
                    {"step": str(step), "refused": "no free arm pair reaches the grasp points"}
                )
                continue
            return _Candidate(index, step, m, arms, command)
        return None

    # -- the loop -------------------------------------------------------------------
    def _replan(self, kb: KnowledgeBase, why: str) -> list[Rotation] | str:
        """Count a replan and plan again from the belief; a string says why to abort."""
        if self.replans >= self.config.max_replans:
            return f"replan limit ({self.config.max_replans}) reached"
        self.replans += 1
        self.events.append({"event": "replan", "number": self.replans, "reason": why})
        return self._plan(kb)

    def _act(self, kb: KnowledgeBase, candidate: _Candidate, refusals: list[object]) -> str:
        """Execute one step, perceive, and compare; returns "" on a match, else why not."""
        expected = kb.expected(candidate.step)
        self.actions += 1
        execution = self.executor.execute(
            self.pose,
            candidate.manipulation,
            primitives(candidate.manipulation, candidate.arms, self.grid.step),
            estimate=Pose(self.pose.base, self.percept.orientations),
            command_deg=candidate.command_deg,
            action_number=self.actions,
            rng=self.rng,
        )
        self.pose = execution.pose
        if self.config.record_frames:
            self.frames.extend(execution.frames)
        if execution.failed_arm in self.arms:
            self.arms.remove(execution.failed_arm)
        fallback = belief_readings(self.config.model, expected)
        self.percept = self.perception.observe(self.pose, self.rng, fallback)
        observed = self.percept.configuration
        self.events.append(
            {
                "event": "action",
                "number": self.actions,
                "step": str(candidate.step),
                "manipulation": str(candidate.manipulation),
                "arms": {"turn": candidate.arms.turn, "hold": candidate.arms.hold},
                "refused_first": refusals,
                "primitives": execution.events,
                "outcome": execution.outcome,
                "expected_deg": list(expected.degrees()),
                "observed_deg": list(observed.degrees()),
                "true_deg": _degrees(self.pose.orientations),
                "perception": self.percept.to_dict(),
                "match": observed == expected,
            }
        )
        kb.belief = observed
        if observed == expected:
            return ""
        return (
            f"observed {list(observed.degrees())} ≠ expected {list(expected.degrees())} "
            f"after {execution.outcome}"
        )

    def run(self) -> RunResult:
        """Run the loop to the goal, or until it aborts."""
        config, obj, grid = self.config, self.obj, self.grid
        initial, goal = lying_task(obj, grid, self.rng)
        initial, goal = config.initial or initial, config.goal or goal
        self.pose = self.start = centred_pose(obj, initial)
        if config.record_frames:
            self.frames.append(Frame(self.pose, "initial configuration"))
        self.percept = self.perception.observe(self.pose, self.rng, None)
        self._perceived(self.percept, self.pose, "initial")
        kb = KnowledgeBase(obj, grid, config.model, goal, self.percept.configuration)
        planned = self._plan(kb)
        reason = ""
        blocked_belief: Configuration | None = None
        while not kb.at_goal:
            if isinstance(planned, str):
                reason = planned
                break
            if self.actions >= config.max_actions:
                reason = f"action limit ({config.max_actions}) reached"
                break
            refusals: list[object] = []
            candidate = self._select(planned, kb, self.percept, self.pose, refusals)
            if candidate is None:
                self.events.append({"event": "blocked", "refusals": refusals})
                if blocked_belief == kb.belief:
                    reason = "blocked: no remaining rotation can be executed"
                    break
                blocked_belief = kb.belief
                planned = self._replan(kb, "blocked: no remaining rotation can be executed")
                continue
            mismatch = self._act(kb, candidate, refusals)
            if not mismatch:
                planned.pop(candidate.index)
            else:
                planned = self._replan(kb, mismatch)
        return self._result(kb, initial, goal, reason)

    def _result(
        self, kb: KnowledgeBase, initial: Configuration, goal: Configuration, reason: str
    ) -> RunResult:
        pose = self.pose
        success = kb.at_goal and pose.nearest(self.grid) == goal
        if kb.at_goal and not success:
            reason = "believed at the goal, but the true configuration differs"
        error = final_error(pose, goal)
        summary = {
            "success": success,
            "believed_goal": kb.at_goal,
            "actions": self.actions,
            "replans": self.replans,
            "final_error_deg": round(error, 2),
            "reason": reason or "goal reached",
            "final_true_deg": _degrees(pose.orientations),
        }
        if self.config.record_frames:
            caption = "final configuration" if success else f"stopped: {reason}"
            self.frames.append(Frame(pose, caption))
        return RunResult(
            success=success,
            believed_goal=kb.at_goal,
            actions=self.actions,
            replans=self.replans,
            final_error_deg=error,
            reason=reason,
            obj=self.obj,
            initial=initial,
            goal=goal,
            start=self.start,
            final=pose,
            trace=self._trace(initial, goal, summary),
            frames=self.frames,
        )

    def _perceived(self, percept: Percept, pose: Pose, when: str) -> None:
        self.events.append(
            {
                "event": "perceive",
                "when": when,
                "true_deg": _degrees(pose.orientations),
                **percept.to_dict(),
            }
        )

    def _trace(
        self, initial: Configuration, goal: Configuration, summary: dict[str, object]
    ) -> dict[str, object]:
        c = self.config
        return {
            "format": "artiplan-trace",
            "version": 1,
            "config": {
                "preset": c.preset.name,
                "joints": self.obj.joints,
                "link_length_m": self.obj.lengths[0],
                "joint_kind": c.preset.kind.value,
                "step": c.step,
                "model": c.model.value,
                "variant": "exact",
                "noise_deg": c.noise_deg,
                "dropout": c.dropout,
                "slip": c.faults.slip,
                "forced_slips": list(c.faults.forced_slips),
                "actuation_deg": c.faults.actuation_deg,
                "failing_gripper": c.faults.failing_gripper,
                "seed": c.seed,
                "planner": self.planner.name,
                "max_replans": c.max_replans,
            },
            "initial_deg": list(initial.degrees()),
            "goal_deg": list(goal.degrees()),
            "events": self.events,
            "summary": summary,
        }


def run_loop(config: RunConfig, planner: Planner) -> RunResult:
    """Run the robot loop once (see :class:`RobotLoop`)."""
    return RobotLoop(config, planner).run()
