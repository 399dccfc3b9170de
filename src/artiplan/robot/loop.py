"""The robot loop (paper sections 2.1 and 3): perceive → knowledge base → plan → dispatch →
execute → perceive and compare with the expected effects → continue or replan.

A step is dispatched only if its motion, checked on the robot's estimate, keeps the chain
free of self-contact and both grasp points are in reach; otherwise another remaining
rotation is tried first (:class:`~artiplan.robot.dispatch.Dispatcher`). When none can go,
or the observed state differs from the expected one, the loop replans from the perceived
state. When none can go, the refused ground steps are recorded in the knowledge base as
infeasible where the object lies, and the replan plans around them (reach-aware
replanning, ``plan_around``). It aborts after ``max_replans`` replans, or when the same
belief is blocked twice with nothing new to exclude. A replan around newly excluded steps
is counted in the trace but not against ``max_replans``: nothing was executed, and each one
forbids at least one more of the task's finitely many ground actions, so they end by
themselves. The world — true state, sensing, reach and execution — is a
:class:`~artiplan.robot.backend.RobotBackend` chosen by name.
"""

from __future__ import annotations

import random
from collections.abc import Callable
from dataclasses import replace

from artiplan.engines.protocol import Planner, Status
from artiplan.errors import InternalError
from artiplan.formulations import Rotation, formulation
from artiplan.instances import Instance
from artiplan.model import Configuration, Grid, Side
from artiplan.plan import Plan, PlanStep
from artiplan.robot.backend import Frame, Outcome, RobotBackend, ShapeGoal
from artiplan.robot.correction import Tolerance, at_shape, correction
from artiplan.robot.dispatch import (
    Dispatch,
    Dispatcher,
    Manipulation,
    Refusal,
    RefusalKind,
    from_first_end,
    meets_refused,
)
from artiplan.robot.events import (
    ActionEvent,
    BlockedEvent,
    Event,
    PerceiveEvent,
    PlanEvent,
    ReplanEvent,
    SlideEvent,
    degrees,
    trace_document,
)
from artiplan.robot.knowledge import KnowledgeBase
from artiplan.robot.perception import Percept, Perception, belief_readings
from artiplan.robot.registry import make_backend
from artiplan.robot.reposition import Repositioning
from artiplan.robot.run import GOAL, Ending, RunConfig, RunResult, Stop, backend_setup
from artiplan.robot.scene import Pose, final_error
from artiplan.robot.tasks import lying_task

__all__ = [
    "RobotLoop", "RunConfig", "RunResult", "Stop", "around_planner", "backend_setup", "run_loop"
]

BLOCKED = "blocked: no remaining rotation can be executed"


class RobotLoop:
    """One run of the loop for ``config`` with ``planner``, in the backend named by the
    config unless ``backend`` is given (a world elsewhere, as the ROS executive's);
    ``on_event`` hears every event as it is recorded."""

    def __init__(
        self,
        config: RunConfig,
        planner: Planner,
        backend: RobotBackend | None = None,
        on_event: Callable[[Event], None] | None = None,
    ) -> None:
        self.config = config
        self.planner = planner
        self.rng = random.Random(config.seed)
        self.grid = Grid(config.step)
        self.formulation = formulation(config.model)
        if backend is None:
            backend = make_backend(config.backend, backend_setup(config), self.rng)
        self.backend = backend
        self.shape = backend if isinstance(backend, ShapeGoal) else None
        self.on_event = on_event
        self.obj = self.backend.obj
        self.perception = Perception(
            self.formulation.frame, self.grid, bin_absolute=self.shape is not None
        )
        self.dispatcher = Dispatcher(
            self.formulation, self.obj, self.grid, self.backend.reach, self.backend.table
        )
        self.events: list[Event] = []
        self.frames: list[Frame] = []
        self.arms = ["left", "right"]
        self.actions = 0
        self.replans = 0
        self.replans_around = 0  # of which planned around newly excluded steps
        self.blocked_on: Configuration | None = None  # the belief last blocked on
        self.blocked_why = BLOCKED  # and why
        self.tolerance = Tolerance(config.tolerance_deg)
        # A shape goal is judged by its own threshold; a pose is aimed at inside the
        # tolerance, so that the perception's error never decides it at the edge.
        margin = 0.0 if self.shape is not None else config.aim_margin_deg
        self.aim = self.tolerance.aim(margin)
        self.corrections = 0
        self.last_correction: Manipulation | None = None  # the correction just made
        self.slides = 0
        self.slid_at = -1  # the action count when the object was last slid
        self.percept: Percept
        self.goal: Configuration
        self.forgot_at: Configuration | None = None  # the belief refusals were last forgotten at
        self._fallback: Planner | None = None

    def _note(self, event: Event) -> None:
        self.events.append(event)
        if self.on_event is not None:
            self.on_event(event)

    @property
    def fallback(self) -> Planner:
        """The planner of tasks with excluded steps when the run's planner refuses them (the
        exact solver reads only the chain pattern): :func:`around_planner`."""
        if self._fallback is None:
            self._fallback = around_planner(shape=self.shape is not None)
        return self._fallback

    # -- planning -------------------------------------------------------------------
    def _plan(self, kb: KnowledgeBase) -> list[Rotation] | Ending:
        instance, result = kb.plan(self.planner, self.config.limits)
        if result.status is Status.UNSUPPORTED and kb.excluded:
            instance, result = kb.plan(self.fallback, self.config.limits)
            if result.status is Status.TIMEOUT and self._may_forget(kb):
                # Should even the shape goal's fallback run out of time, the run's planner
                # plans as if nothing were refused, and the dispatcher sends what can go.
                kb.excluded.clear()
                instance, result = kb.plan(self.planner, self.config.limits)
        event = PlanEvent(
            result.planner, result.status, instance.name, kb.belief, result.wall_seconds
        )
        if result.status is not Status.SOLVED or result.plan is None:
            self._note(event)
            if result.status is Status.UNSOLVABLE and kb.forget_elsewhere():
                return self._plan(kb)  # what was refused where the object lay before may go
            if result.status is Status.UNSOLVABLE and kb.excluded:
                reason = f"{self.blocked_why}: no plan avoids the {len(kb.excluded)} steps refused"
                return Ending(Stop.BLOCKED, reason)
            reason = f"planner {result.planner}: {result.status.value} {result.message}"
            return Ending(Stop.PLANNER_FAILED, reason.strip())
        valid = self._validate(instance, result.plan) if self.config.validate_plans else None
        self._note(replace(event, steps=result.plan.steps, valid=valid))
        rotations = [self.formulation.physical_rotation(self.obj, step) for step in result.plan]
        if self.shape is not None:
            # A shape is laid from the first end: a turn sweeps the cable past its joint,
            # which keeps its shape only roughly (friction bows it), so only what is still
            # to lay is swept: the plan's net turn of every link, as downstream turns from
            # the first joint on (the rotations commute; the dispatcher checks each on
            # the belief of its turn).
            # With l1 turned about j2 where the model can, else about j1; the plan that
            # goes round refused steps is kept as it is only where both would meet one
            # of them again.
            for upstream in sorted({Side.UPSTREAM in self.formulation.sides, False},
                                   reverse=True):
                laid = from_first_end(rotations, self.obj.joints, first_upstream=upstream)
                if not meets_refused(self.formulation, self.obj, kb.belief, laid, kb.excluded):
                    return laid
            rotations.sort(key=lambda r: r.joint)
        return rotations

    def _may_forget(self, kb: KnowledgeBase) -> bool:
        """Whether a shape goal's refused steps may be forgotten when planning around them
        fails: once per belief, so that forgetting cannot go round for ever."""
        if self.shape is None or kb.belief == self.forgot_at:
            return False
        self.forgot_at = kb.belief
        return True

    def _validate(self, instance: Instance, plan: Plan) -> bool:
        from artiplan.pddl.parser import parse_domain, parse_problem
        from artiplan.validate import validate

        report = validate(
            parse_domain(self.formulation.domain_text(), "<domain>"),
            parse_problem(self.formulation.problem_text(instance), "<problem>"),
            plan,
        )
        if not report.valid:
            raise InternalError(f"the planner's plan does not validate: {report.to_text()}")
        return True

    def _replan(self, kb: KnowledgeBase, why: str, around: bool = False) -> list[Rotation] | Ending:
        """Count a replan and plan again from the belief, unless the limit is reached (a
        replan ``around`` newly excluded steps does not count against it)."""
        counted = self.replans - self.replans_around
        if not around and counted >= self.config.max_replans:
            return Ending(Stop.REPLAN_LIMIT, f"replan limit ({self.config.max_replans}) reached")
        self.replans += 1
        self.replans_around += around
        self._note(ReplanEvent(self.replans, why))
        if self.config.record_frames:
            self.frames.append(self.backend.snapshot(f"replan {self.replans}: {why}"))
        return self._plan(kb)

    # -- acting ---------------------------------------------------------------------
    def _perceive(self, fallback: Configuration | None) -> Percept:
        readings = None if fallback is None else belief_readings(self.formulation.frame, fallback)
        percept = self.perception.observe(self.backend.look, readings)
        if self.shape is None:
            return percept
        # The shape's targets, steered from where this look saw the object.
        target = self.shape.target_degrees()
        self.dispatcher = replace(self.dispatcher, target=target)
        believed = at_shape(percept.configuration, percept.orientations, target, self.goal,
                            self.tolerance)
        return replace(percept, configuration=believed)

    def _act(
        self,
        kb: KnowledgeBase,
        chosen: Dispatch,
        refusals: tuple[Refusal, ...],
        expected: Configuration | None = None,
    ) -> ActionEvent:
        """Execute one step (a correction has its ``expected`` state given), perceive, and
        compare with the expected state."""
        expected = kb.expected(*chosen.steps) if expected is None else expected
        self.actions += 1
        execution = self.backend.execute(
            chosen.manipulation,
            chosen.primitives,
            estimate=self.percept.estimate,
            command_deg=chosen.command_deg,
            action_number=self.actions,
        )
        if self.config.record_frames:
            self.frames.extend(execution.frames)
        if execution.failed_arm in self.arms:
            self.arms.remove(execution.failed_arm)
        self.percept = self._perceive(expected)
        event = ActionEvent(self.actions, chosen, refusals, execution, expected, self.percept)
        self._note(event)
        kb.belief = self.percept.configuration
        return event

    def _step(self, kb: KnowledgeBase, planned: list[Rotation]) -> list[Rotation] | Ending:
        """Send one rotation (or replan when none can go); what remains to do, or the end."""
        percept = self.percept
        selection = self.dispatcher.select(
            planned, kb.belief, percept.readings, percept.estimate, self.arms, kb.excluded
        )
        if selection.chosen is None:
            if self._may_slide(selection.refusals):
                slid = self._slide(kb, planned)
                if slid is not None:
                    return slid
            # With an arm out of service a refusal says nothing about where the object
            # lies (one arm cannot hold and turn anywhere): nothing is planned around.
            around = self.config.plan_around and len(self.arms) > 1
            refused = (
                twin
                for r in selection.refusals
                for twin in self.formulation.same_manipulation(self.obj, r.step)
            )
            new = kb.exclude(refused) if around else ()
            self._note(BlockedEvent(selection.refusals, new))
            why = sorted({r.kind.value for r in selection.refusals})
            reason = f"{BLOCKED} ({'; '.join(why)})" if why else BLOCKED
            self.blocked_why = reason
            if new:
                reason += f"; {len(new)} steps excluded, planning around them"
            elif kb.belief == self.blocked_on:
                return Ending(Stop.BLOCKED, reason)
            self.blocked_on = kb.belief
            return self._replan(kb, reason, around=bool(new))
        before = kb.belief
        event = self._act(kb, selection.chosen, selection.refusals)
        self.last_correction = None
        if event.execution.outcome is Outcome.BLOCKED and kb.belief == before:
            jammed = self._jammed(kb, selection.chosen.step)
            if jammed is not None:
                return jammed
        if kb.deviations():  # the monitor, as a query over the ontology
            return self._replan(kb, event.mismatch())
        for index in sorted(selection.chosen.indices, reverse=True):
            planned.pop(index)
        return planned

    def _jammed(self, kb: KnowledgeBase, step: PlanStep) -> list[Rotation] | Ending | None:
        """The links jammed where the motion check (on the estimate) saw room, and the pose
        holds: the step is refused in this pose, as the check would have refused it, and
        the plan goes around it (``None``: nothing new to plan around). Without this the
        planner sends the same step from the same pose until the replans run out."""
        if not self.config.plan_around or len(self.arms) < 2:
            return None
        new = kb.exclude(self.formulation.same_manipulation(self.obj, step))
        if not new:
            return None
        why = f"{step} jammed (links touched); {len(new)} steps excluded, planning around them"
        return self._replan(kb, why, around=True)

    def _may_slide(self, refusals: tuple[Refusal, ...] | None) -> bool:
        """Whether to try the repositioning primitive: a step was out of reach or would
        leave the table (``None``: a correction could not be made), both arms work, a slide
        is left, and something was done since the last one (sliding again from where a
        slide left the object gains nothing)."""
        reasons = {RefusalKind.NO_ARM_PAIR, RefusalKind.OFF_TABLE}
        return (
            self.config.max_slides > self.slides
            and len(self.arms) > 1
            and self.slid_at != self.actions
            and (refusals is None or any(r.kind in reasons for r in refusals))
        )

    def _slide(self, kb: KnowledgeBase, planned: list[Rotation]) -> list[Rotation] | Ending | None:
        """Slide the object toward the arms and re-perceive; the same plan goes on unless
        the slide bent a joint out of its bin (then a replan). ``None``: no slide."""
        backend = self.backend
        if not isinstance(backend, Repositioning):
            return None
        done = backend.slide(self.percept.estimate, self.arms, self.actions + 1)
        if done is None:
            return None
        slide, execution = done
        self.actions += 1
        self.slides += 1
        self.slid_at = self.actions
        if self.config.record_frames:
            self.frames.extend(execution.frames)
        if execution.failed_arm in self.arms:
            self.arms.remove(execution.failed_arm)
        before = kb.belief
        self.percept = self._perceive(before)
        self._note(SlideEvent(self.actions, slide, execution, before, self.percept))
        kb.belief = self.percept.configuration
        if kb.belief != before:
            return self._replan(kb, f"the slide moved the object out of {list(before.degrees())}")
        return planned

    def _correct(self, kb: KnowledgeBase) -> list[Rotation] | Ending:
        """At the goal's bin but not within the aim: turn a link outside it by the measured
        residual about one of its own joints; when none can be made, slide the object in
        first, then try the joints farther out; replan if that leaves the bin."""
        if self.corrections >= self.config.max_corrections:
            limit = self.config.max_corrections
            return Ending(Stop.TOLERANCE, f"not within {self.tolerance.degrees:g}° of the goal "
                          f"after {limit} corrections")
        target = None if self.shape is None else self.shape.target_degrees()
        estimate = self.percept.estimate
        chosen = correction(
            self.dispatcher, estimate, kb.goal, self.aim, self.arms, target=target, far=False
        )
        if chosen is None and self._may_slide(None):
            # Out of reach, most often: slide the object in and try again from there.
            slid = self._slide(kb, [])
            if slid is not None:
                return slid
        if chosen is None:
            chosen = correction(self.dispatcher, estimate, kb.goal, self.aim, self.arms,
                                target=target, last=self.last_correction)
        if chosen is None:
            return Ending(Stop.TOLERANCE, f"not within {self.tolerance.degrees:g}° of the goal, "
                          "and no correction can be made")
        self.corrections += 1
        self.last_correction = chosen.manipulation
        self._act(kb, chosen, (), expected=kb.goal)
        return [] if kb.at_goal else self._replan(kb, "a correction left the goal's bin")

    def run(self) -> RunResult:
        """Run the loop to the goal, or until it aborts."""
        config = self.config
        initial, goal = lying_task(self.obj, self.grid, self.rng)
        initial, goal = config.initial or initial, config.goal or goal
        self.goal = goal
        self.backend.reset(initial, goal)
        start = self.backend.pose
        if config.record_frames:
            self.frames.append(self.backend.snapshot("initial configuration"))
        self.percept = self._perceive(None)
        self._note(PerceiveEvent("initial", start, self.percept))
        kb = KnowledgeBase(self.obj, self.grid, config.model, goal, self.percept.configuration,
                           joint_kind=config.preset.kind.value)
        planned = self._plan(kb)
        while not isinstance(planned, Ending):
            if self._reached(kb, goal):
                break
            if self.actions >= config.max_actions:
                planned = Ending(Stop.ACTION_LIMIT, f"action limit ({config.max_actions}) reached")
                break
            planned = self._correct(kb) if kb.at_goal else self._step(kb, planned)
        # At the goal, a replan that could not happen any more does not matter; nor, when
        # no correction is left, being inside the tolerance but not inside the aim.
        done = self._reached(kb, goal, aim=False)
        ending = planned if isinstance(planned, Ending) and not done else GOAL
        return self._result(kb, initial, goal, start, ending)

    def _reached(self, kb: KnowledgeBase, goal: Configuration, aim: bool = True) -> bool:
        """The goal as perceived: the shape seen within its threshold for a shape goal
        (the abstraction's bins then only guide the plan), else the belief at the goal
        with every measured orientation within the aim (or, ``aim`` unset, the
        tolerance)."""
        if self.shape is not None:
            return self.shape.shape_seen_reached()
        tolerance = self.aim if aim else self.tolerance
        return kb.at_goal and tolerance.met(self.percept.orientations, goal)

    def _result(
        self,
        kb: KnowledgeBase,
        initial: Configuration,
        goal: Configuration,
        start: Pose,
        ending: Ending,
    ) -> RunResult:
        pose = self.backend.pose
        # Judged by angles, not bins: believed within the tolerance, and truly so.
        believed = self._reached(kb, goal, aim=False)
        success = believed and (
            self.shape.shape_truly_reached() if self.shape is not None
            else self.tolerance.met(pose.orientations, goal)
        )
        if believed and not success:
            tolerance = self.tolerance.degrees
            reason = f"believed within {tolerance:g}° of the goal, but the object is not"
            ending = Ending(Stop.WRONG_BELIEF, reason)
        error = final_error(pose, goal)
        summary = {
            "success": success,
            "believed_goal": kb.at_goal,
            "actions": self.actions,
            "replans": self.replans,
            "final_error_deg": round(error, 2),
            "reason": ending.reason or "goal reached",
            "final_true_deg": degrees(pose),
            **self.backend.judge(),
        }
        if self.config.record_frames:
            caption = "final configuration" if success else f"stopped: {ending.reason}"
            self.frames.append(self.backend.snapshot(caption))
        trace = trace_document(self._config_record(), initial, goal, self.events, summary)
        return RunResult(
            success=success,
            believed_goal=kb.at_goal,
            actions=self.actions,
            replans=self.replans,
            final_error_deg=error,
            stop=ending.stop,
            reason=ending.reason,
            obj=self.obj,
            initial=initial,
            goal=goal,
            start=start,
            final=pose,
            events=tuple(self.events),
            trace=trace,
            frames=self.frames,
        )

    def _config_record(self) -> dict[str, object]:
        c = self.config
        return {
            "preset": c.preset.name,
            "joints": self.obj.joints,
            "link_length_m": self.obj.lengths[0],
            "joint_kind": c.preset.kind.value,
            "step": c.step,
            "model": c.model.value,
            "variant": self.formulation.variant.value,
            "noise_deg": c.noise_deg,
            "image_noise": list(c.image_noise),
            "perception": None if c.perception is None else c.perception.value,
            "depth_noise": c.depth_noise,
            "dropout": c.dropout,
            "slip": c.faults.slip,
            "forced_slips": list(c.faults.forced_slips),
            "actuation_deg": c.faults.actuation_deg,
            "failing_gripper": c.faults.failing_gripper,
            "seed": c.seed,
            "planner": self.planner.name,
            "max_replans": c.max_replans,
            "plan_around": c.plan_around,
            "tolerance_deg": c.tolerance_deg,
            "aim_margin_deg": c.aim_margin_deg,
            "max_slides": c.max_slides,
        }


def around_planner(*, shape: bool) -> Planner:
    """The planner of a task with excluded steps: the built-in optimal A*, or, for a shape
    goal, the built-in satisficing search. A rope's 24 bins a link are too many for A*
    once steps are excluded (it timed out at 60 CPU-s on the S with one joint's sweep
    refused, where the satisficing search planned round it in 2-6 s): a shape goal's
    plan is redone after nearly every action anyway, so its length matters less than
    having one."""
    from artiplan.engines.registry import create

    return create("builtin", search="default" if shape else "astar")


def run_loop(config: RunConfig, planner: Planner) -> RunResult:
    """Run the robot loop once (see :class:`RobotLoop`)."""
    return RobotLoop(config, planner).run()
