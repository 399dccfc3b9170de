"""The execution animation: one frame per primitive (rotations in a few sub-frames).

The table, the reach zones and the axes are drawn once with matplotlib (Agg); every frame
then draws the chain onto a copy of that picture with pillow, which keeps a 60-frame GIF
well under a second of drawing.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from artiplan.fileio import output_path
from artiplan.model import ArticulatedObject, Configuration
from artiplan.render.draw import ARM_COLOURS, setup_axes
from artiplan.robot.backend import Frame
from artiplan.robot.scene import Point, Pose, Workspace

_RGB = {
    "black": (20, 20, 20),
    "held": (44, 160, 44),
    "turned": (214, 39, 40),
    "goal": (190, 225, 190),
    "tab:blue": (31, 119, 180),
    "tab:orange": (255, 127, 14),
}


def _background(workspace: Workspace) -> tuple[Any, Callable[[Point], tuple[float, float]]]:
    """The static picture and the map from table metres to its pixels."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from PIL import Image

    fig, ax = plt.subplots(figsize=(5, 5.3), dpi=80)
    setup_axes(ax, workspace, " ")
    fig.tight_layout()
    fig.canvas.draw()
    rgba = np.asarray(fig.canvas.buffer_rgba())  # type: ignore[attr-defined]
    height = rgba.shape[0]
    transform = ax.transData

    def to_pixel(point: Point) -> tuple[float, float]:
        x, y = transform.transform(point)
        return float(x), float(height - y)

    image = Image.fromarray(rgba[:, :, :3].copy())
    plt.close(fig)
    return image, to_pixel


def _chain(
    draw: Any,
    obj: ArticulatedObject,
    pose: Pose,
    to_pixel: Callable[[Point], tuple[float, float]],
    frame: Frame | None,
) -> None:
    points = [to_pixel(p) for p in pose.points(obj)]
    for i in range(obj.joints):
        link = i + 1
        colour, width = (_RGB["goal"], 5) if frame is None else (_RGB["black"], 5)
        if frame is not None and link == frame.held:
            colour, width = _RGB["held"], 8
        elif frame is not None and link == frame.turned:
            colour, width = _RGB["turned"], 8
        draw.line([points[i], points[i + 1]], fill=colour, width=width)
        if frame is not None:
            mx = (points[i][0] + points[i + 1][0]) / 2
            my = (points[i][1] + points[i + 1][1]) / 2
            draw.text((mx + 4, my - 10), f"l{link}", fill=colour)
    if frame is None:
        return
    for x, y in points[:-1]:
        draw.ellipse([x - 3, y - 3, x + 3, y + 3], fill=(255, 255, 255), outline=_RGB["black"])
    for arm, point in frame.grippers:
        x, y = to_pixel(point)
        colour = _RGB[ARM_COLOURS.get(arm, "black")]
        draw.rectangle([x - 7, y - 7, x + 7, y + 7], outline=colour, width=3)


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
    from PIL import Image, ImageDraw

    if not frames:
        raise ValueError("no frames to animate")
    background, to_pixel = _background(workspace)
    goal_degrees = tuple(float(d) for d in goal.degrees())
    images = []
    for number, frame in enumerate(frames, start=1):
        image = background.copy()
        draw = ImageDraw.Draw(image)
        _chain(draw, obj, Pose(frame.pose.base, goal_degrees), to_pixel, None)
        _chain(draw, obj, frame.pose, to_pixel, frame)
        draw.text((10, 6), f"{number}/{len(frames)}  {frame.caption}", fill=_RGB["black"])
        images.append(
            image.convert("P", palette=Image.Palette.ADAPTIVE, colors=64, dither=Image.Dither.NONE)
        )
    durations = [frame_ms] * len(images)
    durations[0] = durations[-1] = frame_ms * 4  # linger on the initial and final pictures
    with output_path(path) as tmp:
        images[0].save(tmp, format="GIF", save_all=True, append_images=images[1:],
                       duration=durations, loop=0)
    return len(images)
