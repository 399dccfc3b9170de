"""The robustness plot: success rate and final error against perception noise σ."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from artiplan.fileio import output_path
from artiplan.formulations import Model
from artiplan.robot.trials import TrialRow

_STYLE = {
    Model.BASIC: ("tab:red", "s", "basic (relative)"),
    Model.CONDITIONAL: ("tab:blue", "o", "conditional (absolute)"),
}


def robustness_png(rows: Sequence[TrialRow], path: Path, title: str) -> None:
    """Two panels, one curve per model: success rate, and median final error (degrees)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.2), dpi=90)
    for model in Model.planar():
        mine = sorted((r for r in rows if r.model is model), key=lambda r: r.noise_deg)
        if not mine:
            continue
        colour, marker, label = _STYLE[model]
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
    left.set_xlabel("perception noise σ (degrees)")
    left.set_ylabel("runs reaching the goal (%)")
    left.set_ylim(-2, 102)
    right.set_xlabel("perception noise σ (degrees)")
    right.set_ylabel("final error (degrees, worst link)")
    for ax in (left, right):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    with output_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)
