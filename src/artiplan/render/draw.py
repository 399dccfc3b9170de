"""Drawing primitives on one matplotlib axes: the table, the arms' reach, the chain."""

from __future__ import annotations

from typing import Any

from artiplan.model import ArticulatedObject
from artiplan.robot.scene import Point, Pose, Workspace

ARM_COLOURS = {"left": "tab:blue", "right": "tab:orange"}


def setup_axes(ax: Any, workspace: Workspace, title: str = "") -> None:
    """Table extent in metres, equal aspect, the two arms' reach zones shaded."""
    w = workspace.half_width
    ax.set_xlim(-w - 0.05, w + 0.05)
    ax.set_ylim(-w - 0.05, w + 0.05)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    for arm in workspace.arms:
        ax.axvspan(arm.x_min, arm.x_max, color=ARM_COLOURS[arm.name], alpha=0.06, lw=0)
    band = workspace.band / 2
    ax.axvline(-band, color="grey", lw=0.5, ls=":")
    ax.axvline(band, color="grey", lw=0.5, ls=":")
    ax.text(-w, -w, "left arm", color=ARM_COLOURS["left"], fontsize=7, va="bottom")
    ax.text(w, -w, "right arm", color=ARM_COLOURS["right"], fontsize=7, va="bottom", ha="right")
    if title:
        ax.set_title(title, fontsize=9)


def draw_chain(
    ax: Any,
    obj: ArticulatedObject,
    pose: Pose,
    *,
    colour: str = "black",
    label: str | None = None,
    alpha: float = 1.0,
    names: bool = False,
    held: int | None = None,
    turned: int | None = None,
) -> None:
    """The links as thick segments, joints as dots; ``held``/``turned`` links highlighted."""
    pts = pose.points(obj)
    for i in range(obj.joints):
        (x0, y0), (x1, y1) = pts[i], pts[i + 1]
        link = i + 1
        c, lw = colour, 4.0
        if link == held:
            c, lw = "tab:green", 6.0
        elif link == turned:
            c, lw = "tab:red", 6.0
        ax.plot(
            [x0, x1],
            [y0, y1],
            color=c,
            lw=lw,
            alpha=alpha,
            solid_capstyle="round",
            label=label if i == 0 else None,
        )
        if names:
            ax.text((x0 + x1) / 2, (y0 + y1) / 2, f" l{link}", fontsize=7, color=c, alpha=alpha)
    xs, ys = zip(*pts[:-1], strict=True)
    ax.plot(xs, ys, "o", color="white", mec=colour, ms=4, alpha=alpha)
    if names:
        for i, (x, y) in enumerate(pts[:-1], start=1):
            ax.text(x, y, f"j{i} ", fontsize=6, color="dimgrey", ha="right", va="top", alpha=alpha)


def draw_grippers(ax: Any, grippers: tuple[tuple[str, Point], ...]) -> None:
    """Each closed gripper as a marker in its arm's colour."""
    for arm, (x, y) in grippers:
        ax.plot([x], [y], marker="s", ms=10, mfc="none", mec=ARM_COLOURS.get(arm, "k"), mew=2)
