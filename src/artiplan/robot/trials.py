"""Robustness trials: both models, many seeded runs per perception noise level.

This is the measured version of the paper's relative-vs-absolute argument: the same
physical tasks (one seed gives the same object, task and fault draws in both models) are
executed with the basic (relative) and the conditional (absolute) knowledge base.
"""

from __future__ import annotations

import enum
import statistics
from collections.abc import Sequence
from dataclasses import dataclass, replace

from artiplan.engines.protocol import Planner
from artiplan.formulations import Model
from artiplan.robot.loop import RunConfig, Stop, run_loop


class NoiseAxis(enum.Enum):
    """What a trial's noise level is: the simulated tag sensor's σ (degrees), or the
    depth sensor's noise model scaled (a camera backend perceiving by depth)."""

    TAG_SIGMA = "noise_deg"
    DEPTH_SCALE = "depth_noise_scale"

    @property
    def label(self) -> str:
        """The axis label of a plot."""
        if self is NoiseAxis.TAG_SIGMA:
            return "perception noise σ (degrees)"
        return "depth sensor noise (× Nguyen et al. 2012)"

    def apply(self, config: RunConfig, level: float) -> RunConfig:
        """``config`` at noise ``level`` on this axis."""
        if self is NoiseAxis.TAG_SIGMA:
            return replace(config, noise_deg=level)
        return replace(config, depth_noise=level)


@dataclass(frozen=True, slots=True)
class TrialRow:
    """Aggregate of ``trials`` runs of one model at one noise level (``noise_deg``, on
    ``axis``: a σ in degrees, or the depth noise scale)."""

    model: Model
    noise_deg: float
    trials: int
    successes: int
    median_error_deg: float
    mean_error_deg: float
    mean_replans: float
    blocked: int
    axis: NoiseAxis = NoiseAxis.TAG_SIGMA

    @property
    def success_rate(self) -> float:
        """Fraction of runs that reached the goal (in truth, not only in belief)."""
        return self.successes / self.trials if self.trials else 0.0

    def to_dict(self) -> dict[str, object]:
        """JSON/CSV-ready form."""
        return {
            "model": self.model.value,
            self.axis.value: self.noise_deg,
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
    *,
    models: Sequence[Model] = (Model.BASIC, Model.CONDITIONAL),
    axis: NoiseAxis = NoiseAxis.TAG_SIGMA,
) -> list[TrialRow]:
    """``trials`` runs (seeds ``base.seed …``) per model and noise level on ``axis``,
    without frames."""
    rows = []
    for model in models:
        for noise in noises:
            errors, replans = [], []
            successes = blocked = 0
            for k in range(trials):
                config = replace(
                    axis.apply(base, noise), model=model, seed=base.seed + k, record_frames=False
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
                    axis,
                )
            )
    return rows
