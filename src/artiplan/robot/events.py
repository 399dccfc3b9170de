"""What the robot loop records: one dataclass per event, serialised once for ``trace.json``
(docs/tutorials/robot-loop.md: the trace's keys)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.engines.protocol import Status
from artiplan.model import Configuration
from artiplan.plan import PlanStep
from artiplan.robot.backend import Execution
from artiplan.robot.dispatch import Dispatch, Refusal
from artiplan.robot.perception import Percept
from artiplan.robot.reposition import Slide
from artiplan.robot.scene import Pose


def degrees(pose: Pose) -> list[float]:
    """A pose's orientations in [0, 360), rounded for the trace."""
    return [round(v % 360.0, 2) for v in pose.orientations]


@dataclass(frozen=True, slots=True)
class PerceiveEvent:
    """A look at the scene (``when``: ``initial``), with the true pose beside the percept."""

    when: str
    truth: Pose
    percept: Percept

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {
            "event": "perceive",
            "when": self.when,
            "true_deg": degrees(self.truth),
            **self.percept.to_dict(),
        }


@dataclass(frozen=True, slots=True)
class PlanEvent:
    """One planner call on the problem regenerated from the belief.

    ``steps`` is ``None`` unless the planner solved it; ``valid`` is ``None`` unless the
    plan was validated.
    """

    planner: str
    status: Status
    problem: str
    initial: Configuration
    wall_seconds: float
    steps: tuple[PlanStep, ...] | None = None
    valid: bool | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        out: dict[str, object] = {
            "event": "plan",
            "planner": self.planner,
            "status": self.status.value,
            "problem": self.problem,
            "initial_deg": list(self.initial.degrees()),
            "wall_seconds": round(self.wall_seconds, 4),
        }
        if self.steps is not None:
            out["steps"] = [str(step) for step in self.steps]
        if self.valid is not None:
            out["valid"] = self.valid
        return out


@dataclass(frozen=True, slots=True)
class ReplanEvent:
    """The ``number``-th replan, and why."""

    number: int
    reason: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {"event": "replan", "number": self.number, "reason": self.reason}


@dataclass(frozen=True, slots=True)
class BlockedEvent:
    """No remaining rotation could be sent; each refusal says why. ``excluded``: the refused
    steps newly recorded as infeasible, which later plans avoid (reach-aware replanning)."""

    refusals: tuple[Refusal, ...]
    excluded: tuple[PlanStep, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {
            "event": "blocked",
            "refusals": [r.to_dict() for r in self.refusals],
            "excluded": [str(step) for step in self.excluded],
        }


@dataclass(frozen=True, slots=True)
class ActionEvent:
    """One executed action: what was sent, what happened, expected and observed states."""

    number: int
    dispatch: Dispatch
    refused_first: tuple[Refusal, ...]
    execution: Execution
    expected: Configuration
    percept: Percept

    @property
    def match(self) -> bool:
        """Whether the observed state is the expected one."""
        return self.percept.configuration == self.expected

    def mismatch(self) -> str:
        """Why the monitor replans after this action."""
        observed, expected = self.percept.configuration, self.expected
        return (
            f"observed {list(observed.degrees())} ≠ expected {list(expected.degrees())} "
            f"after {self.execution.outcome.value}"
        )

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        arms = self.dispatch.arms
        return {
            "event": "action",
            "number": self.number,
            "step": str(self.dispatch.step),
            **({"merged": [str(s) for s in self.dispatch.steps[1:]]} if self.dispatch.merged
               else {}),
            "manipulation": str(self.dispatch.manipulation),
            "arms": {"turn": arms.turn, "hold": arms.hold},
            "refused_first": [r.to_dict() for r in self.refused_first],
            "primitives": [record.to_dict() for record in self.execution.records],
            "outcome": self.execution.outcome.value,
            "expected_deg": list(self.expected.degrees()),
            "observed_deg": list(self.percept.configuration.degrees()),
            "true_deg": degrees(self.execution.pose),
            "true_base": [round(v, 4) for v in self.execution.pose.base],
            "perception": self.percept.to_dict(),
            "match": self.match,
            **({"execution": dict(self.execution.details)} if self.execution.details else {}),
        }


@dataclass(frozen=True, slots=True)
class SlideEvent:
    """The repositioning primitive executed (:mod:`artiplan.robot.reposition`): the whole
    object slid, then perceived; ``before`` is the belief it was slid in."""

    number: int
    slide: Slide
    execution: Execution
    before: Configuration
    percept: Percept

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {
            "event": "slide",
            "number": self.number,
            "step": str(self.slide.step),
            "arms": {f"l{link}": arm for link, arm in zip(self.slide.links, self.slide.arms,
                                                          strict=True)},
            "shift_m": [round(v, 3) for v in self.slide.shift],
            "outcome": self.execution.outcome.value,
            "before_deg": list(self.before.degrees()),
            "observed_deg": list(self.percept.configuration.degrees()),
            "true_deg": degrees(self.execution.pose),
            "true_base": [round(v, 4) for v in self.execution.pose.base],
            "perception": self.percept.to_dict(),
            **({"execution": dict(self.execution.details)} if self.execution.details else {}),
        }


Event = PerceiveEvent | PlanEvent | ReplanEvent | BlockedEvent | ActionEvent | SlideEvent


def trace_document(
    config: dict[str, object],
    initial: Configuration,
    goal: Configuration,
    events: Sequence[Event],
    summary: dict[str, object],
) -> dict[str, object]:
    """The ``trace.json`` document (format ``artiplan-trace``, version 1)."""
    return {
        "format": "artiplan-trace",
        "version": 1,
        "config": config,
        "initial_deg": list(initial.degrees()),
        "goal_deg": list(goal.degrees()),
        "events": [event.to_dict() for event in events],
        "summary": summary,
    }
