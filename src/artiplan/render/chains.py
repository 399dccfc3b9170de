"""Pictures of a planar task without the robot's table: initial and goal shapes side by side,
and a plan as a GIF, on axes fitted to the object (ropes are metres long, the table is not).

A plan's poses follow the robot's meaning of each step (:meth:`Formulation.successor`):
the held side stays where it is, so after an upstream turn the end at ``j1`` moves too.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from artiplan.formulations import Formulation
from artiplan.model import ArticulatedObject, Configuration, joint_positions
from artiplan.plan import PlanStep

Point = tuple[float, float]
_INK = (20, 20, 20)
_GOAL = (150, 200, 150)
_TURNED = (214, 39, 40)
_FRAME_PX = 640


def _points(obj: ArticulatedObject, config: Configuration, pin: int, at: Point) -> list[Point]:
    """Joint positions of ``config`` with point ``pin`` (0 = ``j1``) placed at ``at``."""
    points = joint_positions(obj, [float(d) for d in config.degrees()])
    dx, dy = at[0] - points[pin][0], at[1] - points[pin][1]
    return [(x + dx, y + dy) for x, y in points]


def plan_poses(
    made: Formulation, obj: ArticulatedObject, initial: Configuration, steps: Sequence[PlanStep]
) -> list[tuple[list[Point], int | None]]:
    """The joint positions after each step (the initial pose first), with the turned link."""
    config = initial
    points = _points(obj, config, 0, obj.base)
    poses: list[tuple[list[Point], int | None]] = [(points, None)]
    for step in steps:
        rotation = made.physical_rotation(obj, step)
        config = made.successor(obj, config, step)
        # The turn is about j_i, which stays put; so does everything on the held side.
        pivot = rotation.joint - 1
        points = _points(obj, config, pivot, points[pivot])
        poses.append((points, rotation.turned))
    return poses


def _bounds(point_sets: Sequence[Sequence[Point]]) -> tuple[float, float, float, float]:
    xs = [x for points in point_sets for x, _ in points]
    ys = [y for points in point_sets for _, y in points]
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1e-6)
    cx, cy = (max(xs) + min(xs)) / 2, (max(ys) + min(ys)) / 2
    half = span * 0.55
    return cx - half, cx + half, cy - half, cy + half


def _draw_shape(ax: Any, points: Sequence[Point], colour: str, title: str) -> None:
    xs, ys = zip(*points, strict=True)
    ax.plot(xs, ys, color=colour, lw=2.5, solid_capstyle="round")
    ax.plot(xs[:-1], ys[:-1], "o", ms=2.5, color=colour)
    ax.plot([xs[0]], [ys[0]], "s", ms=7, color="black", label="j1 (first joint)")
    ax.set_title(title, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, lw=0.3, alpha=0.5)


def shapes_png(
    obj: ArticulatedObject, initial: Configuration, goal: Configuration, path: Path, title: str
) -> None:
    """Initial (left) and goal (right) shapes, each on its own fitted axes, j1 marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 5.2), dpi=90)
    for ax, config, colour, label in (
        (axes[0], initial, "tab:blue", "initial"),
        (axes[1], goal, "tab:green", "goal"),
    ):
        points = _points(obj, config, 0, obj.base)
        _draw_shape(ax, points, colour, label)
        x0, x1, y0, y1 = _bounds([points])
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
    axes[0].legend(loc="upper right", fontsize=8)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plan_gif(
    poses: Sequence[tuple[list[Point], int | None]],
    goal: Configuration,
    obj: ArticulatedObject,
    path: Path,
    *,
    captions: Sequence[str],
    frame_ms: int = 150,
) -> int:
    """The plan as a GIF: one frame per step, the turned link red, the goal shape faint
    (placed at the final pose's ``j1``). Returns the number of frames."""
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default(size=14)  # scalable since pillow 10.1
    final = poses[-1][0]
    goal_points = _points(obj, goal, 0, final[0])
    x0, x1, y0, _ = _bounds([p for p, _ in poses] + [goal_points])
    scale = _FRAME_PX / (x1 - x0)

    def pixel(point: Point) -> tuple[float, float]:
        return (point[0] - x0) * scale, _FRAME_PX - (point[1] - y0) * scale

    width = max(2, min(6, math.ceil(_FRAME_PX / (3 * obj.joints))))
    images = []
    for number, ((points, turned), caption) in enumerate(zip(poses, captions, strict=True)):
        image = Image.new("RGB", (_FRAME_PX, _FRAME_PX + 28), (255, 255, 255))
        draw = ImageDraw.Draw(image)
        draw.line([pixel(p) for p in goal_points], fill=_GOAL, width=width + 2)
        for link in range(1, obj.joints + 1):
            draw.line([pixel(points[link - 1]), pixel(points[link])], fill=_INK, width=width)
        if turned is not None:  # on top, thicker: one link of a long rope is short
            ends = [pixel(points[turned - 1]), pixel(points[turned])]
            draw.line(ends, fill=_TURNED, width=width + 4)
        x, y = pixel(points[0])
        draw.rectangle([x - 4, y - 4, x + 4, y + 4], fill=_INK)
        _draw_key(draw, font)
        draw.text((8, _FRAME_PX + 6), f"{number}/{len(poses) - 1}  {caption}", fill=_INK,
                  font=font)
        images.append(image.convert("P", palette=Image.Palette.ADAPTIVE, colors=16))
    durations = [frame_ms] * len(images)
    durations[0] = durations[-1] = frame_ms * 8  # linger on the initial and final shapes
    images[0].save(path, save_all=True, append_images=images[1:], duration=durations, loop=0)
    return len(images)


#: The GIF's key: what each colour means (a frame has no axes to carry a legend).
_KEY = ((_INK, "object"), (_TURNED, "link turned by this step"),
        (_GOAL, "goal, placed at the final j1"))


def _draw_key(draw: Any, font: Any) -> None:
    """The key in the top-left corner: a swatch and its meaning per colour, and j1's mark."""
    y = 8
    for colour, label in _KEY:
        draw.line([(8, y + 8), (30, y + 8)], fill=colour, width=5)
        draw.text((38, y), label, fill=_INK, font=font)
        y += 20
    draw.rectangle([15, y + 4, 23, y + 12], fill=_INK)
    draw.text((38, y), "j1, the first joint", fill=_INK, font=font)
