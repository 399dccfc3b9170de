"""Recording what the front camera sees: ``execution.mp4`` and ``final.png``.

Frames are rendered by MuJoCo from the scene's ``front`` camera, which shows both arms and
the object, and written with ``imageio`` through its ``imageio-ffmpeg`` plugin (the
ffmpeg binary ships inside that wheel).
"""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from artiplan.physics.camera import Cameras
from artiplan.physics.world import PhysicsWorld

VIDEO_PIXELS = (960, 720)
FPS = 10  # frames are 0.2 simulated seconds apart: the video plays at twice real time


class VideoRecorder:
    """Collects front-camera frames while the world runs; call it as a frame hook."""

    def __init__(self, world: PhysicsWorld, cameras: Cameras) -> None:
        self._world = world
        self._cameras = cameras
        self.frames: list[np.ndarray] = []

    def __call__(self, world: PhysicsWorld) -> None:
        """Render one frame of ``world`` (the executor calls this at the video rate)."""
        self.frames.append(self._cameras.render(world.data, "front"))

    def write(self, directory: Path) -> tuple[Path, Path]:
        """Write ``execution.mp4`` (every frame so far) and ``final.png`` (the world now)."""
        directory.mkdir(parents=True, exist_ok=True)
        final = self._cameras.render(self._world.data, "front")
        video = directory / "execution.mp4"
        frames = [*self.frames, final]
        # yuv420p needs even sizes; the default codec (libx264) plays everywhere.
        imageio.mimwrite(video, frames, fps=FPS, macro_block_size=8)  # type: ignore[arg-type]
        picture = directory / "final.png"
        imageio.imwrite(picture, final)
        return video, picture
