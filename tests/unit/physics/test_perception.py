"""ArUco tags rendered by MuJoCo and read back by OpenCV recover the links' orientations."""

from __future__ import annotations

import random

import numpy as np
import pytest

from artiplan.physics.camera import Cameras, ImageNoise
from artiplan.physics.tags import detect_tags, tag_image
from artiplan.physics.world import ChainPose, PhysicsWorld


def _error(a: float, b: float) -> float:
    d = (a - b) % 360.0
    return min(d, 360.0 - d)


@pytest.fixture(scope="module")
def cameras(three_stiff: PhysicsWorld) -> Cameras:
    cams = Cameras(three_stiff.model, {"overhead": three_stiff.config.camera_pixels})
    yield cams  # type: ignore[misc]
    cams.close()


def test_a_tag_texture_is_its_own_marker() -> None:
    image = np.repeat(np.pad(tag_image(7), 40, constant_values=255)[:, :, None], 3, axis=2)
    assert [d.link for d in detect_tags(image)] == [7]


def test_known_orientations_are_recovered_within_two_degrees(
    three_stiff: PhysicsWorld, cameras: Cameras
) -> None:
    rng = random.Random(3)
    errors = []
    for _ in range(4):
        first = rng.uniform(0.0, 360.0)
        truth = (first, first + rng.choice((-60.0, 0.0, 45.0)), first + rng.uniform(-90, 90))
        three_stiff.place(ChainPose((rng.uniform(-0.3, 0.1), rng.uniform(-0.3, 0.2)), truth))
        image = cameras.render(three_stiff.data, "overhead", arms=False)
        seen = cameras.observe(three_stiff.data, image, three_stiff.config.link_thickness)
        assert sorted(o.link for o in seen) == [1, 2, 3]
        errors += [_error(o.orientation_deg, truth[o.link - 1]) for o in seen]
    assert max(errors) <= 2.0


def test_heavy_blur_loses_tags(three_stiff: PhysicsWorld, cameras: Cameras) -> None:
    three_stiff.place(ChainPose((-0.15, -0.1), (0.0, 30.0, 60.0)))
    image = cameras.render(three_stiff.data, "overhead", arms=False)
    blurred = ImageNoise(blur_sigma=6.0).apply(image, np.random.default_rng(0))
    found = cameras.observe(three_stiff.data, image, three_stiff.config.link_thickness)
    assert len(found) == 3
    assert len(cameras.observe(three_stiff.data, blurred, 0.02)) < 3
