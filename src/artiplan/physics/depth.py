"""The depth camera: MuJoCo's depth buffer with a real sensor's geometry and noise.

The sensor is an Intel RealSense D435's depth stream: 848 × 480 pixels, 58° vertical
field of view (square pixels: 88.8° across, the datasheet's 87° ± 3°), 1 mm depth unit
(its ``z16`` format), minimum range 0.28 m at this resolution. It looks straight down
from 1.5 m (``SceneConfig.depth_camera_height``), where the 1.6 m table just fills its
view; MuJoCo's depth is metres from the camera plane, which is the sensor's z.

Every frame gets the noise model of Nguyen, Izadi and Lovell (*Modeling Kinect sensor
noise for improved 3D reconstruction and tracking*, 3DIMPVT 2012), measured on a
structured-light sensor and the usual model for the D4xx family too:

* axial σz(z, θ) = 1.2 mm + 1.9 mm·(z − 0.4 m)² (z in metres), plus
  0.1 mm/√z · θ²/(π/2 − θ)² when the surface is seen at θ > 60° from its normal;
* lateral σL = 0.8 px + 0.035 px · θ/(π/2 − θ): each pixel reads the depth of a pixel
  displaced by N(0, σL) in each direction (edges fray);
* dropouts: no return (``NaN``) where the surface is seen beyond ``grazing_deg`` from
  its normal (the links' sides), and with probability ``edge_dropout`` on a pixel next
  to a depth step of more than ``edge_step`` (the stereo shadow at object edges);
* quantisation to the 1 mm depth unit, and no return outside the sensor's range.

:class:`DepthNoise` ``scale`` multiplies both σ and the edge-dropout probability
(``scale=0``: the ideal sensor, no noise, no dropouts, no quantisation).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from artiplan.errors import InputError
from artiplan.perception.cloud import CameraPose, Intrinsics, image_points, incidence
from artiplan.perception.temporal import frames_for, temporal_mean
from artiplan.physics.camera import Cameras, RenderMode
from artiplan.physics.scene import DEFAULT_CONFIG, SceneConfig

DEPTH_CAMERA = "depth"


@dataclass(frozen=True, slots=True)
class DepthSensor:
    """A depth sensor's geometry and format: pixels, vertical field of view, range
    (metres) and depth unit (metres per count)."""

    name: str
    width: int
    height: int
    fovy_deg: float
    min_range: float
    max_range: float
    depth_unit: float

    @property
    def intrinsics(self) -> Intrinsics:
        """The pinhole model MuJoCo renders with (square pixels, centred)."""
        return Intrinsics.from_fovy(self.width, self.height, self.fovy_deg)


def sensor_of(config: SceneConfig = DEFAULT_CONFIG) -> DepthSensor:
    """The scene's depth sensor (a RealSense D435's depth stream, module docstring)."""
    width, height = config.depth_pixels
    return DepthSensor("RealSense D435", width, height, config.depth_fovy_deg, 0.28, 10.0, 0.001)


@dataclass(frozen=True, slots=True)
class DepthNoise:
    """The sensor noise model of the module docstring, scaled by ``scale`` (0: off)."""

    scale: float = 1.0
    grazing_deg: float = 80.0
    edge_dropout: float = 0.3
    edge_step: float = 0.008  # metres: a step the stereo matcher loses, ~ half a link

    def __post_init__(self) -> None:
        if not (self.scale >= 0 and np.isfinite(self.scale)):
            raise InputError(f"depth noise scale must be a finite number ≥ 0, got {self.scale}")
        if not 0 <= self.edge_dropout <= 1:
            raise InputError(f"edge dropout must be in [0, 1], got {self.edge_dropout}")

    @staticmethod
    def axial_sigma(z: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """σz in metres at depth ``z`` (metres) seen at ``theta`` (radians) from the normal."""
        sigma = 0.0012 + 0.0019 * (z - 0.4) ** 2
        steep = np.clip(theta, 0.0, np.pi / 2 - 1e-3)
        extra = 0.0001 / np.sqrt(np.maximum(z, 1e-3)) * steep**2 / (np.pi / 2 - steep) ** 2
        return np.asarray(np.where(steep > np.radians(60.0), sigma + extra, sigma))

    @staticmethod
    def lateral_sigma(theta: np.ndarray) -> np.ndarray:
        """σL in pixels at ``theta`` (radians) from the normal."""
        steep = np.clip(theta, 0.0, np.pi / 2 - 1e-3)
        return np.asarray(0.8 + 0.035 * steep / (np.pi / 2 - steep))

    def apply(
        self,
        depth: np.ndarray,
        sensor: DepthSensor,
        rng: np.random.Generator,
        frames: int = 1,
    ) -> np.ndarray:
        """``depth`` (metres, height × width) as the sensor would report it: float32,
        ``NaN`` where there is no return; with ``frames`` > 1, that many frames of the
        still scene (a fresh draw each), stacked."""
        scene = self.scene(depth, sensor)
        shots = [self.draw(scene, sensor, rng) for _ in range(frames)]
        return shots[0] if frames == 1 else np.stack(shots)

    def scene(self, depth: np.ndarray, sensor: DepthSensor) -> _Scene:
        """What the noise model reads of a clean depth image (its range, and without
        noise off the incidence and the depth steps), to draw frame after frame on."""
        clean = np.asarray(depth, dtype=np.float64)
        out_of_range = ~np.isfinite(clean) | (clean < sensor.min_range) | (clean > sensor.max_range)
        if self.scale == 0:
            return _Scene(clean, out_of_range, None, None)
        theta = incidence(image_points(clean, sensor.intrinsics))
        return _Scene(clean, out_of_range, np.where(np.isfinite(theta), theta, 0.0),
                      _depth_steps(clean, self.edge_step))

    def draw(self, scene: _Scene, sensor: DepthSensor, rng: np.random.Generator) -> np.ndarray:
        """One frame as the sensor reports ``scene``: float32, ``NaN`` where no return."""
        clean = scene.clean
        if scene.theta is None or scene.edges is None:  # noise off
            return np.asarray(np.where(scene.out_of_range, np.nan, clean), dtype=np.float32)
        h, w = clean.shape
        # Lateral: read the (clean) depth of a displaced pixel.
        sigma_l = self.scale * self.lateral_sigma(scene.theta)
        rows = np.arange(h)[:, None] + np.rint(rng.normal(0.0, 1.0, (h, w)) * sigma_l)
        cols = np.arange(w)[None, :] + np.rint(rng.normal(0.0, 1.0, (h, w)) * sigma_l)
        rows = np.clip(rows, 0, h - 1).astype(int)
        cols = np.clip(cols, 0, w - 1).astype(int)
        shifted, theta = clean[rows, cols], scene.theta[rows, cols]
        sigma_z = self.scale * self.axial_sigma(shifted, theta)
        noisy = shifted + rng.normal(0.0, 1.0, (h, w)) * sigma_z
        dropped = scene.out_of_range[rows, cols] | (theta > np.radians(self.grazing_deg))
        edges = scene.edges[rows, cols]
        dropped |= edges & (rng.random((h, w)) < min(1.0, self.scale * self.edge_dropout))
        noisy = np.rint(noisy / sensor.depth_unit) * sensor.depth_unit
        return np.asarray(np.where(dropped, np.nan, noisy), dtype=np.float32)


@dataclass(frozen=True, slots=True)
class _Scene:
    """A clean depth image and what the noise model reads of it, drawn on frame by frame."""

    clean: np.ndarray
    out_of_range: np.ndarray
    theta: np.ndarray | None  # incidence (radians), 0 where unknown; None: noise off
    edges: np.ndarray | None  # next to a depth step; None: noise off


def _depth_steps(depth: np.ndarray, step: float) -> np.ndarray:
    """Pixels with a 4-neighbour whose depth differs by more than ``step``."""
    padded = np.pad(depth, 1, mode="edge")
    centre = padded[1:-1, 1:-1]
    jump = np.zeros(depth.shape, dtype=bool)
    for dv, du in ((0, 1), (2, 1), (1, 0), (1, 2)):
        neighbour = padded[dv : dv + depth.shape[0], du : du + depth.shape[1]]
        jump |= np.abs(neighbour - centre) > step
    return jump


@dataclass(frozen=True, slots=True)
class DepthFrame:
    """One depth image with the camera model and where the camera was (table frame):
    what perception needs, and what a ROS ``32FC1`` image and its ``CameraInfo`` carry."""

    depth: np.ndarray  # float32 metres along the optical axis, NaN: no return
    intrinsics: Intrinsics
    pose: CameraPose  # the optical frame (x right, y down, z forward) in the table frame


def camera_pose(data: Any, camera: str = DEPTH_CAMERA) -> CameraPose:
    """The optical frame of MuJoCo camera ``camera`` in the world (table) frame.

    A MuJoCo camera looks along its −z with y up; the optical frame flips y and z."""
    cam = data.camera(camera)
    rotation = np.array(cam.xmat, dtype=float).reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
    return CameraPose.of(rotation, np.array(cam.xpos, dtype=float))


class DepthCamera:
    """The scene's depth camera: noisy frames, and (for measuring only) which link each
    pixel shows."""

    def __init__(
        self,
        model: Any,
        noise: DepthNoise,
        rng: np.random.Generator,
        config: SceneConfig = DEFAULT_CONFIG,
    ) -> None:
        self.sensor = sensor_of(config)
        self.noise, self._rng, self._model = noise, rng, model
        size = (self.sensor.width, self.sensor.height)
        self._cameras = Cameras(model, {"overhead": config.camera_pixels, DEPTH_CAMERA: size})

    def close(self) -> None:
        """Release the GL contexts."""
        self._cameras.close()

    def clean(self, data: Any, *, arms: bool = True) -> np.ndarray:
        """The depth buffer as rendered (metres), no sensor model."""
        return self._cameras.render(data, DEPTH_CAMERA, arms=arms, mode=RenderMode.DEPTH)

    def frame(self, data: Any, *, arms: bool = True, frames: int = 1) -> DepthFrame:
        """One frame as the sensor reports it (noise drawn from the camera's generator),
        or the temporal mean of ``frames`` of them (the scene is still while it looks)."""
        # The render of a still scene is the same every time: one render, a fresh noise
        # draw per frame, as the sensor would give frame after frame.
        shots = self.noise.apply(self.clean(data, arms=arms), self.sensor, self._rng, frames)
        return self._averaged(data, [shots] if frames == 1 else list(shots))

    def look(self, data: Any, floor: float, *, arms: bool = True) -> DepthFrame:
        """What the perception takes: as many frames averaged as put the table's noise
        well below ``floor`` (metres above the table; :func:`artiplan.perception.temporal.
        frames_for`), σ from the noise model at the range the first frame reads."""
        scene = self.noise.scene(self.clean(data, arms=arms), self.sensor)
        first = self.noise.draw(scene, self.sensor, self._rng)
        frames = frames_for(self.sigma_at(float(np.nanmedian(first))), floor)
        more = [self.noise.draw(scene, self.sensor, self._rng) for _ in range(frames - 1)]
        return self._averaged(data, [first, *more])

    def _averaged(self, data: Any, shots: list[np.ndarray]) -> DepthFrame:
        return DepthFrame(temporal_mean(shots), self.sensor.intrinsics, camera_pose(data))

    def sigma_at(self, z: float) -> float:
        """The noise model's axial σ (metres) at range ``z`` metres, face on."""
        return self.noise.scale * float(DepthNoise.axial_sigma(np.array(z), np.array(0.0)))

    def labels(self, data: Any, *, arms: bool = True) -> np.ndarray:
        """Per pixel the body id MuJoCo drew there (−1: nothing): the truth a measurement
        compares with, never an input to perception."""
        seg = self._cameras.render(data, DEPTH_CAMERA, arms=arms, mode=RenderMode.SEGMENTATION)
        geoms = seg[:, :, 0].astype(int)
        bodies = np.where(geoms >= 0, self._model.geom_bodyid[np.maximum(geoms, 0)], -1)
        return np.asarray(bodies)
