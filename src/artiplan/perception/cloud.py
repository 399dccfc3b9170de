"""Depth images to point clouds, and planes fitted to them.

Conventions are ROS's (REP 103, REP 118): a depth image holds metres along the optical
axis, ``NaN`` where the sensor had no return; the optical frame has x right, y down and
z forward; pixel ``(u, v)`` is column ``u``, row ``v`` from the top-left, its centre at
integer coordinates. Everything here takes points in and gives points or planes out, so
that any object (a chain, a rope) can be segmented with the same steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from artiplan.errors import InputError


@dataclass(frozen=True, slots=True)
class Intrinsics:
    """A pinhole camera model: image size in pixels, focal lengths and principal point
    in pixels (the ``K`` of a ROS ``CameraInfo``)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    def __post_init__(self) -> None:
        if self.width < 1 or self.height < 1 or not (self.fx > 0 and self.fy > 0):
            raise InputError(
                f"camera model: {self.width}×{self.height} px with focal lengths "
                f"{self.fx}, {self.fy} is not a camera (sizes ≥ 1, focal lengths > 0)"
            )

    @classmethod
    def from_fovy(cls, width: int, height: int, fovy_deg: float) -> Intrinsics:
        """Square pixels, the principal point at the image centre, vertical field of view
        ``fovy_deg`` (how MuJoCo and OpenGL define a camera)."""
        if not 0 < fovy_deg < 180:
            raise InputError(f"camera model: vertical field of view {fovy_deg}° not in (0, 180)")
        focal = (height / 2) / math.tan(math.radians(fovy_deg) / 2)
        return cls(width, height, focal, focal, width / 2 - 0.5, height / 2 - 0.5)

    @property
    def fov_deg(self) -> tuple[float, float]:
        """Horizontal and vertical field of view, degrees."""
        return (
            2 * math.degrees(math.atan(self.width / 2 / self.fx)),
            2 * math.degrees(math.atan(self.height / 2 / self.fy)),
        )

    def matrix(self) -> np.ndarray:
        """The 3×3 camera matrix ``K``."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    def rays(self) -> np.ndarray:
        """Per pixel (height × width × 3) the optical-frame point at depth 1 m."""
        u, v = np.meshgrid(np.arange(self.width), np.arange(self.height))
        return np.stack(
            [(u - self.cx) / self.fx, (v - self.cy) / self.fy, np.ones(u.shape)], axis=-1
        )


@dataclass(frozen=True, slots=True)
class CameraPose:
    """Where the optical frame is in a world frame: ``rotation`` (row-major 3×3, its
    columns the optical axes) and ``position`` (metres)."""

    rotation: tuple[tuple[float, float, float], ...]
    position: tuple[float, float, float]

    @classmethod
    def of(cls, rotation: np.ndarray, position: np.ndarray) -> CameraPose:
        """From numpy arrays (a 3×3 rotation and a 3-vector)."""
        r = np.asarray(rotation, dtype=float).reshape(3, 3)
        rows = tuple((float(a), float(b), float(c)) for a, b, c in r)
        x, y, z = (float(p) for p in np.asarray(position, dtype=float).reshape(3))
        return cls(rows, (x, y, z))

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Optical-frame points (N × 3) in the world frame."""
        return np.asarray(np.asarray(points) @ np.array(self.rotation).T + self.position)


def image_points(depth: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    """The optical-frame point of every pixel (height × width × 3), ``NaN`` where
    ``depth`` is (no return)."""
    _check_shape(depth, intrinsics)
    return np.asarray(intrinsics.rays() * np.asarray(depth, dtype=float)[:, :, None])


def back_project(depth: np.ndarray, intrinsics: Intrinsics) -> tuple[np.ndarray, np.ndarray]:
    """The points of the pixels with a return: optical-frame points (N × 3) and their
    pixels (N × 2, rows of ``(v, u)``)."""
    points = image_points(depth, intrinsics)
    valid = np.isfinite(depth) & (depth > 0)
    return points[valid], np.argwhere(valid)


def incidence(points: np.ndarray) -> np.ndarray:
    """Per pixel of an organised cloud (height × width × 3, optical frame) the angle in
    radians between the viewing ray and the surface normal (from the neighbouring
    points; ``NaN`` where a neighbour has no return)."""
    du = np.gradient(points, axis=1)
    dv = np.gradient(points, axis=0)
    normal = np.cross(du, dv)
    norm = np.linalg.norm(normal, axis=-1) * np.linalg.norm(points, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        cosine = np.abs(np.sum(normal * points, axis=-1)) / norm
    return np.asarray(np.arccos(np.clip(cosine, 0.0, 1.0)))


@dataclass(frozen=True, slots=True)
class Plane:
    """The plane ``normal · p = offset`` (unit normal)."""

    normal: tuple[float, float, float]
    offset: float

    def height(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of each point (N × 3) from the plane, along the normal."""
        return np.asarray(np.asarray(points) @ np.array(self.normal) - self.offset)

    def facing(self, direction: np.ndarray) -> Plane:
        """The same plane with its normal on the side of ``direction``."""
        n = np.array(self.normal)
        if float(n @ np.asarray(direction)) >= 0:
            return self
        return Plane((-self.normal[0], -self.normal[1], -self.normal[2]), -self.offset)


@dataclass(frozen=True, slots=True)
class PlaneFit:
    """A fitted plane, which points are its inliers, and their RMS distance (metres)."""

    plane: Plane
    inliers: np.ndarray  # boolean mask over the points given
    rms: float


def _least_squares_plane(points: np.ndarray) -> Plane:
    centre = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - centre, full_matrices=False)
    normal = vt[-1] / np.linalg.norm(vt[-1])
    return Plane((float(normal[0]), float(normal[1]), float(normal[2])), float(normal @ centre))


def fit_plane(
    points: np.ndarray,
    rng: np.random.Generator,
    *,
    threshold: float = 0.006,
    iterations: int = 200,
    sample: int = 20000,
) -> PlaneFit:
    """The dominant plane of ``points`` (N × 3): RANSAC on three-point samples (inliers
    within ``threshold`` metres), refined by least squares on the inliers.

    RANSAC hypotheses are scored on at most ``sample`` of the points (drawn from
    ``rng``); the final inliers are over all of them.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 3:
        raise InputError(f"plane fit: needs at least 3 points (N × 3), got shape {pts.shape}")
    subset = pts if len(pts) <= sample else pts[rng.choice(len(pts), sample, replace=False)]
    best: Plane | None = None
    best_count = -1
    for _ in range(iterations):
        a, b, c = subset[rng.choice(len(subset), 3, replace=False)]
        normal = np.cross(b - a, c - a)
        length = float(np.linalg.norm(normal))
        if length < 1e-12:
            continue
        normal /= length
        count = int(np.count_nonzero(np.abs(subset @ normal - normal @ a) < threshold))
        if count > best_count:
            best_count = count
            best = Plane((float(normal[0]), float(normal[1]), float(normal[2])), float(normal @ a))
    if best is None:
        raise InputError("plane fit: every sample of three points was collinear")
    plane = best
    for _ in range(3):  # refit on the inliers; they move a little as the plane does
        inliers = np.abs(plane.height(pts)) < threshold
        plane = _least_squares_plane(pts[inliers])
    inliers = np.abs(plane.height(pts)) < threshold
    rms = float(np.sqrt(np.mean(plane.height(pts[inliers]) ** 2)))
    return PlaneFit(plane, inliers, rms)


def plane_frame(plane: Plane, up: np.ndarray) -> np.ndarray:
    """A rotation (3×3, rows the axes) taking world coordinates to a frame whose z is the
    plane's normal on the side of ``up`` and whose x is the world x projected onto the
    plane: heights above a table and directions on it, in one step."""
    normal = np.array(plane.facing(up).normal)
    x = np.array([1.0, 0.0, 0.0]) - normal[0] * normal
    if np.linalg.norm(x) < 1e-6:
        x = np.array([0.0, 1.0, 0.0]) - normal[1] * normal
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(normal, x), normal])


def _check_shape(depth: np.ndarray, intrinsics: Intrinsics) -> None:
    if np.shape(depth) != (intrinsics.height, intrinsics.width):
        raise InputError(
            f"depth image is {np.shape(depth)}, the camera model "
            f"{intrinsics.height} × {intrinsics.width} (rows × columns)"
        )
