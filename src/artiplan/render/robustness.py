"""The robustness plot: success rate and final error against perception noise (a tag
sensor's σ, or a depth sensor's noise scale)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from artiplan.fileio import output_path
from artiplan.formulations import Model
from artiplan.robot.trials import NoiseAxis, TrialRow

_STYLE = {
    Model.BASIC: ("tab:red", "s", "basic (relative)"),
    Model.CONDITIONAL: ("tab:blue", "o", "conditional (absolute)"),
}


def robustness_png(rows: Sequence[TrialRow], path: Path, title: str) -> None:
    """Two panels, one curve per model: success rate, and median final error (degrees),
    against the rows' noise axis; with a single noise level, bars side by side."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), dpi=90)
    axis = rows[0].axis if rows else NoiseAxis.TAG_SIGMA
    levels = sorted({r.noise_deg for r in rows})
    for slot, model in enumerate(Model.planar()):
        mine = sorted((r for r in rows if r.model is model), key=lambda r: r.noise_deg)
        if not mine:
            continue
        colour, marker, label = _STYLE[model]
        if len(levels) == 1:
            _bars(left, right, mine[0], slot=slot, colour=colour, label=label)
            continue
        noise = [r.noise_deg for r in mine]
        left.plot(
            noise, [100 * r.success_rate for r in mine], marker=marker, color=colour, label=label
        )
        right.plot(
            noise,
            [r.median_error_deg for r in mine],
            marker=marker,
            color=colour,
            label=f"{label}, median",
        )
        right.plot(
            noise,
            [r.mean_error_deg for r in mine],
            marker=marker,
            color=colour,
            ls=":",
            alpha=0.6,
            label=f"{label}, mean",
        )
    if len(levels) == 1:
        for ax in (left, right):
            ax.set_xticks([0.5], [f"{axis.label}: {levels[0]:g}"])
            ax.set_xlim(-0.5, 1.5)
    else:
        left.set_xlabel(axis.label)
        right.set_xlabel(axis.label)
    left.set_ylabel("runs reaching the goal (%)")
    left.set_ylim(-2, 102)
    right.set_ylabel("final error (degrees, worst link)")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    with output_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)


def _bars(left: Any, right: Any, row: TrialRow, *, slot: int, colour: str, label: str) -> None:
    """One model's bars at a single noise level: success, median and mean final error."""
    left.bar(slot, 100 * row.success_rate, width=0.8, color=colour, label=label)
    right.bar(slot - 0.2, row.median_error_deg, width=0.4, color=colour, label=f"{label}, median")
    right.bar(
        slot + 0.2, row.mean_error_deg, width=0.4, color=colour, alpha=0.5,
        label=f"{label}, mean",
    )
