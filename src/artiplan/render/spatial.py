"""Pictures of chains in space: matplotlib 3D views of configurations and a plan GIF.

Links are thick segments from joint to joint; a short spike from each link's middle along
its own z axis (its top face, where the tag is) shows the roll about the link, which the
segment alone would hide. The table is the grey square at z = 0 under ``j1``. In the GIF
the held link is green and the turned link red, each quarter turn in a few sub-frames.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

from artiplan.fileio import output_path
from artiplan.model import CUBE_GROUP, ArticulatedObject, Side, SpatialConfiguration, SpatialTurn
from artiplan.model.spatial import spatial_joint_positions

if TYPE_CHECKING:
    import numpy as np

_HELD, _TURNED, _LINK, _GOAL = "tab:green", "tab:red", "#333333", "#9fd39f"
_SUBFRAMES = 3  # per quarter turn, besides the pose it ends in


@dataclass(frozen=True)
class Pose3:
    """Where a chain is: joint points (n + 1, metres) and each link's tag normal."""

    points: np.ndarray
    normals: np.ndarray

    @classmethod
    def of(cls, obj: ArticulatedObject, config: SpatialConfiguration) -> Pose3:
        """The chain in ``config`` with ``j1`` at the object's base on the table."""
        import numpy as np

        normals = np.array([CUBE_GROUP[r].column(2) for r in config.orientations], dtype=float)
        return cls(np.array(spatial_joint_positions(obj, config)), normals)

    def turned(self, turn: SpatialTurn, axis: np.ndarray, degrees: float, joints: int) -> Pose3:
        """The moving side rotated by ``degrees`` about ``axis`` through the joint."""
        import numpy as np

        rotation = _rodrigues(axis, degrees)
        pivot = self.points[turn.joint - 1]
        points, normals = self.points.copy(), self.normals.copy()
        if turn.side is Side.DOWNSTREAM:
            point_range, links = range(turn.joint, joints + 1), range(turn.joint - 1, joints)
        else:
            point_range, links = range(turn.joint - 1), range(turn.joint - 1)
        for k in point_range:
            points[k] = pivot + rotation @ (self.points[k] - pivot)
        for k in links:
            normals[k] = rotation @ self.normals[k]
        return Pose3(np.asarray(points), np.asarray(normals))


def _rodrigues(axis: np.ndarray, degrees: float) -> np.ndarray:
    import numpy as np

    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    a = math.radians(degrees)
    rotation: np.ndarray = np.eye(3) + math.sin(a) * k + (1 - math.cos(a)) * (k @ k)
    return rotation


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _limits(poses: Sequence[Pose3]) -> tuple[np.ndarray, float]:
    """A cube around every pose (and the table under j1), so that nothing jumps."""
    import numpy as np

    everything = np.concatenate([p.points for p in poses])
    low, high = everything.min(axis=0), everything.max(axis=0)
    low[2], high[2] = min(low[2], 0.0), max(high[2], 0.0)
    return (low + high) / 2, max(float((high - low).max()) / 2 * 1.05, 0.1)


def _setup(ax: Any, centre: np.ndarray, half: float, title: str) -> None:
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1), zoom=1.2)
    ax.set_xlabel("x (m)", fontsize=8, labelpad=-4)
    ax.set_ylabel("y (m)", fontsize=8, labelpad=-4)
    ax.set_zlabel("z (m)", fontsize=8, labelpad=-4)
    ax.tick_params(labelsize=6, pad=-2)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.pane.set_alpha(0.0)
        axis._axinfo["grid"]["color"] = (0.85, 0.85, 0.85, 1.0)  # lighter than the chain
    ax.view_init(elev=24, azim=-58)
    x0, x1 = centre[0] - half, centre[0] + half
    y0, y1 = centre[1] - half, centre[1] + half
    ax.plot_surface(*_table(x0, x1, y0, y1), color="0.8", alpha=0.18, linewidth=0)
    ax.set_title(title, fontsize=10, pad=0)


def _table(x0: float, x1: float, y0: float, y1: float) -> tuple[Any, Any, Any]:
    import numpy as np

    xs, ys = np.meshgrid([x0, x1], [y0, y1])
    return xs, ys, np.zeros_like(xs)


def _draw(ax: Any, pose: Pose3, obj: ArticulatedObject, *, colour: str = _LINK,
          held: int | None = None, turned: int | None = None, names: bool = True,
          spike: float = 0.4) -> None:
    """Links, joints, tag normals; ``held``/``turned`` links highlighted; ``j1`` a square."""
    p = pose.points
    for i in range(obj.joints):
        link = i + 1
        c = _HELD if link == held else _TURNED if link == turned else colour
        ax.plot(*zip(p[i], p[i + 1], strict=True), color=c, lw=6, solid_capstyle="round")
        middle = (p[i] + p[i + 1]) / 2
        tip = middle + spike * obj.lengths[i] * pose.normals[i]
        ax.plot(*zip(middle, tip, strict=True), color=c, lw=1.5, marker="o", ms=2.5,
                markevery=[1])
        if names:
            ax.text(*middle, f" l{link}", fontsize=9, color=c, fontweight="bold")
    ax.scatter(p[1:-1, 0], p[1:-1, 1], p[1:-1, 2], s=22, c="white", edgecolors=colour,
               depthshade=False)
    ax.scatter([p[0, 0]], [p[0, 1]], [p[0, 2]], s=40, c=colour, marker="s", depthshade=False)
    if names:
        ax.text(*p[0], "j1  ", fontsize=8, color=colour, ha="right")


def shapes_png(obj: ArticulatedObject, initial: SpatialConfiguration,
                       goal: SpatialConfiguration, path: Path, title: str) -> None:
    """Initial and goal configuration side by side, on the same axes."""
    plt = _pyplot()
    poses = [Pose3.of(obj, initial), Pose3.of(obj, goal)]
    fig = plt.figure(figsize=(11, 5.8), dpi=90)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.05, top=0.88, wspace=0.0)
    for k, (pose, label) in enumerate(zip(poses, ("initial", "goal"), strict=True), start=1):
        ax = fig.add_subplot(1, 2, k, projection="3d")
        # Each view fits its own configuration, so that both are large; j1 is at the
        # same base in both.
        _setup(ax, *_limits([pose]), label)
        _draw(ax, pose, obj, colour=_LINK if k == 1 else "tab:green")
    fig.suptitle(title, fontsize=12, y=0.985)
    fig.text(0.5, 0.915, "j1 is the square; the spike on each link is its top face's normal "
             "(its roll); the grey square is the table plane z = 0", ha="center", fontsize=9,
             color="0.3")
    with output_path(path) as tmp:
        fig.savefig(tmp)
    plt.close(fig)


@dataclass(frozen=True)
class PlanFrame:
    """One picture of the plan GIF: the pose, its caption, the turn under way (if any)."""

    pose: Pose3
    caption: str
    turn: SpatialTurn | None


def plan_frames(obj: ArticulatedObject, initial: SpatialConfiguration,
                turns: Sequence[tuple[SpatialTurn, str]]) -> list[PlanFrame]:
    """The initial pose, a few sub-frames per turn (about the joint, held side still), and
    the pose the plan ends in."""
    import numpy as np

    pose, config = Pose3.of(obj, initial), initial
    frames = [PlanFrame(pose, "initial", None)]
    for number, (turn, caption) in enumerate(turns, start=1):
        world = config.table_turn(turn)
        axis = np.eye(3)[:, world.axis]
        label = f"{number}/{len(turns)} {caption}"
        for sub in range(1, _SUBFRAMES + 1):
            degrees = 90.0 * world.sign * sub / _SUBFRAMES
            frames.append(PlanFrame(pose.turned(turn, axis, degrees, obj.joints), label, turn))
        pose, config = frames[-1].pose, config.turned(obj, turn)
    frames.append(PlanFrame(pose, "goal reached", None))
    return frames


def plan_gif(obj: ArticulatedObject, initial: SpatialConfiguration,
             goal: SpatialConfiguration, turns: Sequence[tuple[SpatialTurn, str]], path: Path,
             *, frame_ms: int = 300) -> int:
    """The plan as an animated GIF (``turns``: each manipulation and its plan step's
    text); returns the frame count."""
    import numpy as np
    from PIL import Image

    plt = _pyplot()
    frames = plan_frames(obj, initial, turns)
    goal_pose = Pose3.of(obj, goal)
    shift = frames[-1].pose.points[0] - goal_pose.points[0]  # the goal where the plan ends
    goal_pose = Pose3(goal_pose.points + shift, goal_pose.normals)
    centre, half = _limits([f.pose for f in frames] + [goal_pose])
    fig = plt.figure(figsize=(6.5, 6.5), dpi=80)
    images = []
    for frame in frames:
        fig.clear()
        fig.subplots_adjust(left=0.0, right=1.0, bottom=0.05, top=0.92)
        ax = fig.add_subplot(projection="3d")
        _setup(ax, centre, half, f"{frame.caption}\nheld link green, turned red, goal pale green")
        _draw(ax, goal_pose, obj, colour=_GOAL, names=False)
        turn = frame.turn
        _draw(ax, frame.pose, obj, held=turn.held if turn else None,
              turned=turn.turned if turn else None)
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[:, :, :3].copy()).convert(
            "P", palette=Image.Palette.ADAPTIVE, colors=64, dither=Image.Dither.NONE))
    plt.close(fig)
    durations = [frame_ms] * len(images)
    durations[0] = durations[-1] = frame_ms * 5  # linger on the initial and final pictures
    with output_path(path) as tmp:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                       duration=durations, loop=0)
    return len(images)
