"""The untagged chain perceived from rendered, noisy depth frames of the physics scene."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artiplan.model import ArticulatedObject
from artiplan.perception.chain import (
    BAND_FLOOR,
    ChainPrior,
    ChainStructure,
    LinkStatus,
    perceive_chain,
)
from artiplan.physics.depth import DepthCamera, DepthNoise
from artiplan.physics.scene import JointCharacter
from artiplan.physics.world import ChainPose, PhysicsWorld

pytestmark = pytest.mark.slow


def _errors(found: tuple[float | None, ...], truth: tuple[float, ...]) -> list[float]:
    pairs = zip(found, truth, strict=True)
    return [abs((f - t + 180) % 360 - 180) for f, t in pairs if f is not None]


@pytest.mark.parametrize(
    ("links", "length", "pose"),
    [
        (3, 0.4, ChainPose((-0.45, -0.25), (15.0, 100.0, 20.0))),
        (7, 0.2, ChainPose((-0.5, -0.1), (5.0, 0.0, 90.0, 100.0, 10.0, -80.0, -5.0))),
    ],
)
def test_the_paper_objects_are_perceived_within_a_degree(
    links: int, length: float, pose: ChainPose
) -> None:
    obj = ArticulatedObject.uniform(links, length)
    world = PhysicsWorld(obj, JointCharacter.STIFF)
    world.place(pose)
    camera = DepthCamera(world.model, DepthNoise(), np.random.default_rng(links))
    try:
        frame = camera.frame(world.data)  # the arms at home, in the picture
    finally:
        camera.close()
    prior = ChainPrior(None, tuple(round(t / 90) * 90.0 for t in pose.orientations))
    fit = perceive_chain(frame.depth, frame.intrinsics, frame.pose, ChainStructure(obj.lengths),
                         prior)
    assert all(link.status is LinkStatus.SEEN for link in fit.links)
    errors = _errors(fit.orientations, pose.orientations)
    assert len(errors) == links and max(errors) < 1.5
    assert math.dist(fit.base, pose.base) < 0.01
    assert fit.table_rms < 0.006  # the table's returns are the sensor's σz, ~3.5 mm here


def test_a_chain_of_twenty_short_links_is_perceived() -> None:
    obj = ArticulatedObject.uniform(20, 0.07)
    world = PhysicsWorld(obj, JointCharacter.STIFF)
    bends = [0, 25, 30, -20, -35, 0, 15, 30, 30, -10, -40, -30, 0, 20, 25, 10, -15, -30, 0, 20]
    truth = tuple(float(t) for t in np.cumsum(bends))
    world.place(ChainPose((-0.6, -0.25), truth))
    camera = DepthCamera(world.model, DepthNoise(), np.random.default_rng(20))
    try:
        frame = camera.frame(world.data)
    finally:
        camera.close()
    fit = perceive_chain(frame.depth, frame.intrinsics, frame.pose, ChainStructure(obj.lengths),
                         ChainPrior((-0.6, -0.25), (None,) * 20))
    errors = _errors(fit.orientations, truth)
    assert len(errors) == 20
    assert float(np.median(errors)) < 2.0 and max(errors) < 6.0


def test_at_four_times_the_noise_the_averaged_look_still_perceives_the_chain() -> None:
    # σz 14 mm at 1.5 m: one frame's table fills the band the links' points come from.
    obj = ArticulatedObject.uniform(3, 0.4)
    pose = ChainPose((-0.4, -0.2), (30.0, 120.0, 35.0))
    world = PhysicsWorld(obj, JointCharacter.STIFF)
    world.place(pose)
    structure = ChainStructure(obj.lengths)
    camera = DepthCamera(world.model, DepthNoise(4.0), np.random.default_rng(4))
    try:
        assert camera.sigma_at(1.5) == pytest.approx(4 * 0.0035, abs=2e-4)
        frame = camera.look(world.data, BAND_FLOOR * structure.thickness)
    finally:
        camera.close()
    prior = ChainPrior(None, (0.0, 90.0, 0.0))
    fit = perceive_chain(frame.depth, frame.intrinsics, frame.pose, structure, prior)
    assert fit.table_rms < 0.006  # 14 frames: 14 mm / √14 ≈ 3.7 mm
    errors = _errors(fit.orientations, pose.orientations)
    assert len(errors) == 3 and max(errors) < 1.5
