"""The execution animation: one frame per primitive (rotations in a few sub-frames)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from artiplan.model import ArticulatedObject, Configuration
from artiplan.render.draw import draw_chain, draw_grippers, setup_axes
from artiplan.robot.execute import Frame
from artiplan.robot.scene import Pose, Workspace


def execution_gif(
    obj: ArticulatedObject,
    frames: Sequence[Frame],
    goal: Configuration,
    workspace: Workspace,
    path: Path,
    *,
    frame_ms: int = 250,
) -> int:
    """Write ``frames`` as an animated GIF; held link green, turned link red, grippers as
    squares in their arm's colour, the goal as a faint outline. Returns the frame count."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from PIL import Image

    fig, ax = plt.subplots(figsize=(5, 5), dpi=72)
    images = []
    for number, frame in enumerate(frames, start=1):
        ax.clear()
        setup_axes(ax, workspace, f"{number}/{len(frames)}  {frame.caption}")
        goal_pose = Pose(frame.pose.base, tuple(float(d) for d in goal.degrees()))
        draw_chain(ax, obj, goal_pose, colour="tab:green", alpha=0.25)
        draw_chain(ax, obj, frame.pose, names=True, held=frame.held, turned=frame.turned)
        draw_grippers(ax, frame.grippers)
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
        images.append(
            Image.fromarray(rgba[:, :, :3].copy()).convert("P", palette=Image.Palette.ADAPTIVE)
        )
    plt.close(fig)
    if not images:
        raise ValueError("no frames to animate")
    durations = [frame_ms] * len(images)
    durations[0] = durations[-1] = frame_ms * 4  # linger on the initial and final pictures
    images[0].save(
        path, save_all=True, append_images=images[1:], duration=durations, loop=0, optimize=False
    )
    return len(images)
