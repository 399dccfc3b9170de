"""Still pictures: a configuration on the table, and initial / goal / final overlaid."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from artiplan.fileio import output_path
from artiplan.model import ArticulatedObject, Configuration
from artiplan.render.draw import draw_chain, setup_axes
from artiplan.robot.scene import Pose, Workspace


def _figure() -> tuple[Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(6, 6), dpi=90)


def configuration_png(
    obj: ArticulatedObject, pose: Pose, workspace: Workspace, path: Path, title: str = ""
) -> None:
    """One configuration with labelled links and joints and the arms' reach zones."""
    import matplotlib.pyplot as plt

    fig, ax = _figure()
    setup_axes(ax, workspace, title or obj.name)
    draw_chain(ax, obj, pose, names=True)
    fig.tight_layout()
    with output_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)


def outcome_png(
    obj: ArticulatedObject,
    initial: Pose,
    goal: Configuration,
    final: Pose,
    *,
    workspace: Workspace,
    path: Path,
    title: str,
) -> None:
    """Initial (grey), goal (green, dashed, anchored at the final j1) and final (black)."""
    import matplotlib.pyplot as plt

    fig, ax = _figure()
    setup_axes(ax, workspace, title)
    draw_chain(ax, obj, initial, colour="silver", label="initial", alpha=0.8)
    goal_pose = Pose(final.base, tuple(float(d) for d in goal.degrees()))
    draw_chain(ax, obj, goal_pose, colour="tab:green", label="goal", alpha=0.5)
    draw_chain(ax, obj, final, colour="black", label="final (true)", names=True)
    ax.legend(loc="upper right", fontsize=7)
    fig.tight_layout()
    with output_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)
