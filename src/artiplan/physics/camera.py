"""Rendering the scene's cameras headless, and reading link poses off the overhead image.

Frames come from MuJoCo's offscreen renderer; on a machine without a display that needs
EGL (``MUJOCO_GL=egl``, set by :func:`use_headless_rendering` at the physics entry
points). Perception error comes from the image itself: resolution, lighting, and the arms
hiding tags; an optional pixel-noise and blur knob (:class:`ImageNoise`) degrades it more.
"""

from __future__ import annotations

import atexit
import enum
import math
import os
import weakref
from dataclasses import dataclass
from typing import Any

import cv2
import mujoco
import numpy as np

from artiplan.physics.scene import ARM_GROUP
from artiplan.physics.tags import TagDetection, detect_tags


def use_headless_rendering() -> None:
    """Select EGL for MuJoCo's renderer unless the user chose another back-end.

    Must run before :mod:`mujoco` first creates a context; the physics entry points call it.
    """
    os.environ.setdefault("MUJOCO_GL", "egl")


_REGISTERED: set[int] = set()


def _close_before_egl_exits(finalizer: weakref.finalize) -> None:  # type: ignore[type-arg]
    """Close the contexts at exit before MuJoCo terminates EGL: its exit hook is registered
    when the first context is made, and exit hooks run last-registered first."""
    if id(finalizer) not in _REGISTERED:
        _REGISTERED.add(id(finalizer))
        atexit.register(finalizer)


def _close_all(renderers: dict[tuple[int, int, RenderMode], Any]) -> None:
    for renderer in renderers.values():
        renderer.close()
    renderers.clear()


class RenderMode(enum.Enum):
    """What a frame holds: colour, depth (metres along the optical axis) or, per pixel,
    the geom seen (for measuring perception against the truth, never for perceiving)."""

    RGB = "rgb"
    DEPTH = "depth"
    SEGMENTATION = "segmentation"


@dataclass(frozen=True, slots=True)
class ImageNoise:
    """Optional degradation of rendered frames: Gaussian pixel noise (σ in grey levels)
    and a Gaussian blur (σ in pixels); zero means none."""

    pixel_sigma: float = 0.0
    blur_sigma: float = 0.0

    def apply(self, image: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """``image`` degraded by this noise, drawn from ``rng``."""
        out = image
        if self.blur_sigma > 0:
            out = np.asarray(cv2.GaussianBlur(out, (0, 0), self.blur_sigma))
        if self.pixel_sigma > 0:
            noisy = out.astype(np.float64) + rng.normal(0.0, self.pixel_sigma, out.shape)
            out = np.clip(noisy, 0, 255).astype(np.uint8)
        return out


@dataclass(frozen=True, slots=True)
class TagObservation:
    """One link seen through its tag: orientation in the table frame (degrees, [0, 360)),
    the tag's centre on the table (metres), and the raw detection."""

    link: int
    orientation_deg: float
    centre: tuple[float, float]
    detection: TagDetection


class Cameras:
    """The scene's renderers: RGB frames from the named cameras, each at its own size
    (``sizes`` maps a camera to width × height), optionally without the arms."""

    def __init__(self, model: Any, sizes: dict[str, tuple[int, int]]) -> None:
        use_headless_rendering()
        self._model = model
        self._sizes = dict(sizes)
        self._renderers: dict[tuple[int, int, RenderMode], Any] = {}
        self.width, self.height = self._sizes["overhead"]
        self._finalizer = weakref.finalize(self, _close_all, self._renderers)

    def close(self) -> None:
        """Release the GL contexts now (otherwise when collected, or at exit)."""
        self._finalizer()

    def render(
        self, data: Any, camera: str, *, arms: bool = True, mode: RenderMode = RenderMode.RGB
    ) -> np.ndarray:
        """A frame from ``camera``: RGB (height × width × 3, uint8), depth (height × width,
        float32 metres along the optical axis) or segmentation (height × width × 2: geom
        id, object type; id −1 where nothing is seen)."""
        width, height = self._sizes[camera]
        key = (width, height, mode)
        renderer = self._renderers.get(key)
        if renderer is None:
            renderer = mujoco.Renderer(self._model, height=height, width=width)
            if mode is RenderMode.DEPTH:
                renderer.enable_depth_rendering()
            elif mode is RenderMode.SEGMENTATION:
                renderer.enable_segmentation_rendering()
            self._renderers[key] = renderer
            _close_before_egl_exits(self._finalizer)
        option = mujoco.MjvOption()
        option.geomgroup[ARM_GROUP] = 1 if arms else 0
        if mode is not RenderMode.RGB:
            option.sitegroup[:] = 0  # sites (the arms' tool frames) are not surfaces
        renderer.update_scene(data, camera=camera, scene_option=option)
        return np.array(renderer.render(), copy=True)

    def observe(self, data: Any, image: np.ndarray, tag_height: float) -> list[TagObservation]:
        """The tags found in an overhead ``image``, back-projected onto the plane of the
        tags (``tag_height`` above the table) through the overhead camera's pinhole."""
        camera = self._model.camera("overhead")
        cam = data.camera("overhead")
        focal = (self.height / 2) / math.tan(math.radians(float(camera.fovy[0])) / 2)
        origin = np.array(cam.xpos, dtype=float)
        rotation = np.array(cam.xmat, dtype=float).reshape(3, 3)

        def to_table(u: float, v: float) -> np.ndarray:
            ray = rotation @ np.array(
                [(u + 0.5 - self.width / 2) / focal, -(v + 0.5 - self.height / 2) / focal, -1.0]
            )
            t = (tag_height - origin[2]) / ray[2]
            return np.asarray(origin + t * ray, dtype=float)

        observations = []
        for detection in detect_tags(image):
            corners = [to_table(u, v) for u, v in detection.corners]
            # Top and bottom edges (0 → 1, 3 → 2) run along the link, the left and right
            # edges (0 → 3, 1 → 2) across it: all four, the side ones turned by 90°.
            across = (corners[3] - corners[0]) + (corners[2] - corners[1])
            along = (corners[1] - corners[0]) + (corners[2] - corners[3])
            along = along + np.array([-across[1], across[0], 0.0])
            theta = math.degrees(math.atan2(along[1], along[0])) % 360.0
            centre = np.mean(corners, axis=0)
            observations.append(
                TagObservation(
                    detection.link, theta, (float(centre[0]), float(centre[1])), detection
                )
            )
        return observations
