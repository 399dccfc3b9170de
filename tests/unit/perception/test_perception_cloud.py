"""Depth images to points, and the plane fit, on synthetic clouds with a known answer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artiplan.errors import InputError
from artiplan.perception.cloud import (
    CameraPose,
    Intrinsics,
    Plane,
    back_project,
    fit_plane,
    incidence,
    plane_frame,
)

CAMERA = Intrinsics.from_fovy(160, 120, 58.0)


def test_a_flat_image_back_projects_to_a_plane_at_its_depth() -> None:
    depth = np.full((120, 160), 1.5, dtype=np.float32)
    depth[10, 20] = np.nan  # no return: no point
    points, pixels = back_project(depth, CAMERA)
    assert len(points) == 160 * 120 - 1
    assert np.allclose(points[:, 2], 1.5)
    # The principal point's ray is the optical axis; a corner is fov/2 off it.
    centre = points[np.all(pixels == (60, 80), axis=1)][0]
    assert centre[0] == pytest.approx((80 - CAMERA.cx) / CAMERA.fx * 1.5)
    top = points[np.all(pixels == (0, 80), axis=1)][0]
    assert math.degrees(math.atan2(-top[1], 1.5)) == pytest.approx(29.0 - 29.0 / 120, abs=0.5)


def test_camera_pose_maps_the_optical_axis_down_onto_the_table() -> None:
    # Straight down from 1.5 m: optical z is the world's −z, optical y the world's −y.
    pose = CameraPose.of(np.diag([1.0, -1.0, -1.0]), np.array([0.0, 0.0, 1.5]))
    world = pose.to_world(np.array([[0.1, 0.2, 1.5]]))
    assert np.allclose(world, [[0.1, -0.2, 0.0]])


def test_the_plane_fit_finds_a_tilted_table_under_clutter() -> None:
    rng = np.random.default_rng(4)
    xy = rng.uniform(-1, 1, (5000, 2))
    normal = np.array([0.05, -0.02, 1.0]) / np.linalg.norm([0.05, -0.02, 1.0])
    z = (0.3 - normal[0] * xy[:, 0] - normal[1] * xy[:, 1]) / normal[2]
    table = np.column_stack([xy, z + rng.normal(0, 0.002, len(z))])
    clutter = rng.uniform([-1, -1, 0.4], [1, 1, 1.2], (1500, 3))
    fit = fit_plane(np.vstack([table, clutter]), rng)
    found = np.array(fit.plane.facing(np.array([0, 0, 1.0])).normal)
    assert math.degrees(math.acos(float(found @ normal))) < 0.2
    assert fit.inliers[:5000].mean() > 0.97
    assert fit.inliers[5000:].mean() < 0.02
    assert fit.rms == pytest.approx(0.002, rel=0.3)


def test_a_plane_frame_measures_heights_along_the_normal() -> None:
    plane = Plane((0.0, 0.0, -1.0), -0.25)  # z = 0.25, normal pointing down
    frame = plane_frame(plane, np.array([0.0, 0.0, 1.0]))
    assert np.allclose(frame[2], [0, 0, 1])
    assert plane.facing(np.array([0, 0, 1.0])).height(np.array([[3.0, 1.0, 0.3]]))[0] == (
        pytest.approx(0.05)
    )


def test_incidence_is_the_angle_between_ray_and_normal() -> None:
    # A plane seen head-on: the angle at each pixel is that pixel's ray angle.
    points = CAMERA.rays() * 2.0
    theta = incidence(points)
    ray = np.arctan(np.hypot(CAMERA.rays()[..., 0], CAMERA.rays()[..., 1]))
    assert np.allclose(theta[5:-5, 5:-5], ray[5:-5, 5:-5], atol=1e-6)


def test_bad_camera_and_too_few_points_are_input_errors() -> None:
    with pytest.raises(InputError, match="not a camera"):
        Intrinsics(0, 10, 1.0, 1.0, 0.0, 0.0)
    with pytest.raises(InputError, match="at least 3 points"):
        fit_plane(np.zeros((2, 3)), np.random.default_rng(0))
    with pytest.raises(InputError, match="depth image is"):
        back_project(np.zeros((3, 3)), CAMERA)
