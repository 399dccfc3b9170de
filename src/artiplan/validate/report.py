"""The validator's verdict: valid or not, and where and why a plan fails."""

from __future__ import annotations

from dataclasses import dataclass, field

from artiplan.plan import PlanStep
from artiplan.validate.explain import FalseCondition


@dataclass(frozen=True, slots=True)
class StepFailure:
    """The first step that cannot be applied (``number`` is 1-based)."""

    number: int
    step: PlanStep
    kind: str  # one of artiplan.validate.semantics.STEP_ERRORS
    message: str
    false_conditions: tuple[FalseCondition, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {
            "number": self.number,
            "action": str(self.step),
            "plan_line": self.step.line,
            "kind": self.kind,
            "message": self.message,
            "false_conditions": [f.to_dict() for f in self.false_conditions],
        }


@dataclass(frozen=True, slots=True)
class ValidationReport:
    """Result of validating a plan; ``valid`` is the verdict.

    ``cost`` is the plan's value as VAL reports it ("Final value") for a valid plan: the
    final total-cost when the problem has ``(:metric minimize (total-cost))`` (``metric``),
    otherwise the number of steps; None for an invalid plan.
    """

    valid: bool
    plan_length: int
    steps_applied: int
    failure: StepFailure | None = None
    unmet_goals: tuple[FalseCondition, ...] = ()
    warnings: tuple[str, ...] = ()
    sources: tuple[str, str, str] = field(default=("<domain>", "<problem>", "<plan>"))
    cost: int | None = None
    metric: bool = False

    def to_dict(self) -> dict[str, object]:
        """JSON-ready form (the CLI's ``--json``)."""
        return {
            "valid": self.valid,
            "plan_length": self.plan_length,
            "steps_applied": self.steps_applied,
            "failure": self.failure.to_dict() if self.failure else None,
            "unmet_goals": [g.to_dict() for g in self.unmet_goals],
            "warnings": list(self.warnings),
            "cost": self.cost,
            "metric": self.metric,
            "domain": self.sources[0],
            "problem": self.sources[1],
            "plan": self.sources[2],
        }

    def to_text(self) -> str:
        """A human-readable verdict, one fact per line."""
        lines = [f"warning: {w}" for w in self.warnings]
        if self.valid:
            total = f", total-cost {self.cost}" if self.metric else ""
            lines.append(f"plan valid: {self.plan_length} step(s), goal reached{total}")
            return "\n".join(lines) + "\n"
        failure = self.failure
        if failure is not None:
            where = f" (plan line {failure.step.line})" if failure.step.line else ""
            lines.append(f"plan invalid: step {failure.number}{where} {failure.step}")
            lines.append(f"  {failure.message}")
            for cond in failure.false_conditions:
                lines += _condition_lines(cond, "false")
        else:
            lines.append(
                f"plan invalid: all {self.plan_length} step(s) apply but the goal is not reached"
            )
            for cond in self.unmet_goals:
                lines += _condition_lines(cond, "unmet goal")
        return "\n".join(lines) + "\n"


def _condition_lines(cond: FalseCondition, label: str) -> list[str]:
    binding = ", ".join(f"{k} = {v}" for k, v in cond.binding)
    suffix = f" (for {binding})" if binding else ""
    at = f" [domain line {cond.line}]" if cond.line and label == "false" else ""
    lines = [f"  {label}: {cond.condition}{suffix}{at}"]
    if cond.holds_instead:
        lines.append(f"    true instead: {' '.join(cond.holds_instead)}")
    return lines
