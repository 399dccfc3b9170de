"""Robustness trials: both models, many seeded runs per perception noise level.

This is the measured version of the paper's relative-vs-absolute argument: the same
physical tasks (one seed gives the same object, task and fault draws in both models) are
executed with the basic (relative) and the conditional (absolute) knowledge base.
"""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass, replace

from artiplan.engines.protocol import Planner
from artiplan.formulations import Model
from artiplan.robot.loop import RunConfig, Stop, run_loop


@dataclass(frozen=True, slots=True)
class TrialRow:
    """Aggregate of ``trials`` runs of one model at one noise level."""

    model: Model
    noise_deg: float
    trials: int
    successes: int
    median_error_deg: float
    mean_error_deg: float
    mean_replans: float
    blocked: int

    @property
    def success_rate(self) -> float:
        """Fraction of runs that reached the goal (in truth, not only in belief)."""
        return self.successes / self.trials if self.trials else 0.0

    def to_dict(self) -> dict[str, object]:
        """JSON/CSV-ready form."""
        return {
            "model": self.model.value,
            "noise_deg": self.noise_deg,
            "trials": self.trials,
            "successes": self.successes,
            "success_rate": round(self.success_rate, 4),
            "median_error_deg": round(self.median_error_deg, 3),
            "mean_error_deg": round(self.mean_error_deg, 3),
            "mean_replans": round(self.mean_replans, 3),
            "blocked": self.blocked,
        }


def run_trials(
    base: RunConfig,
    planner: Planner,
    noises: Sequence[float],
    trials: int,
    models: Sequence[Model] = (Model.BASIC, Model.CONDITIONAL),
) -> list[TrialRow]:
    """``trials`` runs (seeds ``base.seed …``) per model and noise level, without frames."""
    rows = []
    for model in models:
        for noise in noises:
            errors, replans = [], []
            successes = blocked = 0
            for k in range(trials):
                config = replace(
                    base, model=model, noise_deg=noise, seed=base.seed + k, record_frames=False
                )
                result = run_loop(config, planner)
                successes += result.success
                blocked += result.stop is Stop.BLOCKED
                errors.append(result.final_error_deg)
                replans.append(result.replans)
            rows.append(
                TrialRow(
                    model,
                    noise,
                    trials,
                    successes,
                    statistics.median(errors),
                    statistics.fmean(errors),
                    statistics.fmean(replans),
                    blocked,
                )
            )
    return rows
