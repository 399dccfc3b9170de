"""The depth camera: MuJoCo's depth buffer, and the published noise model on it."""

from __future__ import annotations

import numpy as np
import pytest

from artiplan.errors import InputError
from artiplan.perception.cloud import back_project
from artiplan.physics.depth import DepthCamera, DepthNoise, DepthSensor, sensor_of
from artiplan.physics.world import ChainPose, PhysicsWorld

SENSOR = sensor_of()


def _flat(z: float) -> np.ndarray:
    return np.full((SENSOR.height, SENSOR.width), z)


def test_the_sensor_is_a_d435_depth_stream() -> None:
    assert (SENSOR.width, SENSOR.height) == (848, 480)
    fovx, fovy = SENSOR.intrinsics.fov_deg
    assert fovy == pytest.approx(58.0)
    assert 84.0 <= fovx <= 90.0  # the datasheet's 87° ± 3°


@pytest.mark.parametrize(("z", "scale"), [(1.0, 1.0), (1.5, 1.0), (1.5, 2.0), (2.5, 1.0)])
def test_axial_noise_follows_nguyen_2012(z: float, scale: float) -> None:
    depth = DepthNoise(scale=scale).apply(_flat(z), SENSOR, np.random.default_rng(1))
    # Away from the image border the plane is seen within 45° of its normal.
    centre = depth[100:380, 200:650]
    expected = scale * (0.0012 + 0.0019 * (z - 0.4) ** 2)
    assert float(np.nanstd(centre)) == pytest.approx(expected, rel=0.1)
    assert abs(float(np.nanmean(centre)) - z) < 0.001


def test_frames_are_quantised_to_the_depth_unit_and_noise_off_is_exact() -> None:
    noisy = DepthNoise().apply(_flat(1.2345), SENSOR, np.random.default_rng(2))
    counts = noisy[np.isfinite(noisy)] / SENSOR.depth_unit
    assert np.allclose(counts, np.rint(counts), atol=1e-3)
    ideal = DepthNoise(scale=0).apply(_flat(1.2345), SENSOR, np.random.default_rng(2))
    assert np.allclose(ideal, 1.2345) and not np.isnan(ideal).any()


def test_grazing_surfaces_and_depth_steps_drop_out() -> None:
    rng = np.random.default_rng(3)
    # A plane whose normal is 88° off the optical axis, seen just below the image centre
    # at 84–88° from its normal: no return.
    a = np.radians(88.0)
    normal = np.array([0.0, np.sin(a), np.cos(a)])
    steep = 0.1 / (SENSOR.intrinsics.rays() @ normal)
    assert np.isnan(DepthNoise().apply(steep, SENSOR, rng)[244:262, 380:470]).mean() > 0.95
    # A 2 cm step: only pixels along the step drop, about edge_dropout of them.
    step = _flat(1.5)
    step[:, 424:] = 1.48
    depth = DepthNoise(edge_dropout=0.5).apply(step, SENSOR, rng)
    near_step = np.isnan(depth[50:430, 420:428]).mean()
    far = np.isnan(depth[50:430, 100:300]).mean()
    assert near_step > 0.1 and far < 0.01


def test_out_of_range_is_no_return_and_bad_options_are_refused() -> None:
    depth = DepthNoise().apply(_flat(0.1), SENSOR, np.random.default_rng(0))
    assert np.isnan(depth).all()
    with pytest.raises(InputError, match="scale"):
        DepthNoise(scale=-1.0)
    assert isinstance(SENSOR, DepthSensor)


def test_the_rendered_depth_is_the_table_and_the_links_on_it(three_stiff: PhysicsWorld) -> None:
    three_stiff.place(ChainPose((-0.2, -0.1), (0.0, 60.0, 120.0)))
    camera = DepthCamera(three_stiff.model, DepthNoise(scale=0), np.random.default_rng(0))
    try:
        frame = camera.frame(three_stiff.data, arms=False)
        labels = camera.labels(three_stiff.data, arms=False)
    finally:
        camera.close()
    centre = frame.depth[SENSOR.height // 2, SENSOR.width // 2]
    assert centre == pytest.approx(three_stiff.config.depth_camera_height, abs=1e-3)
    points, pixels = back_project(frame.depth, frame.intrinsics)
    world = frame.pose.to_world(points)
    link_ids = {int(three_stiff.model.body(f"l{i}").id) for i in (1, 2, 3)}
    on_links = np.isin(labels[pixels[:, 0], pixels[:, 1]], list(link_ids))
    # The links' tops are 2 cm up (the tags 1 mm more); the table is z = 0.
    # (their sides, seen obliquely, are lower: a few pixels along the edges).
    assert np.mean(np.abs(world[on_links, 2] - 0.02) < 0.0015) > 0.9
    inside = (np.abs(world[:, 0]) < 1.1) & (np.abs(world[:, 1]) < 0.7)
    on_table = (labels[pixels[:, 0], pixels[:, 1]] == 0) & inside
    assert np.abs(world[on_table, 2]).max() < 1e-3
    assert on_links.sum() > 400  # three 20 cm × 5 cm links at ~3.5 mm a pixel
