"""Perception statistics: the basic model's error grows along the chain, the conditional
model's stays bounded by σ; dropout, ambiguity and discretisation."""

from __future__ import annotations

import random
import statistics

import pytest

from artiplan.errors import InputError
from artiplan.formulations import AngleFrame, Model, formulation
from artiplan.model import Configuration, Grid
from artiplan.perception.chain import ChainPrior
from artiplan.robot.backend import BackendSetup
from artiplan.robot.kinematic import SimulatedTags
from artiplan.robot.perception import ChainTrack, Look, Perception
from artiplan.robot.scene import Pose, angle_error, preset

SIGMA = 3.0


def _frame(model: Model) -> AngleFrame:
    return formulation(model).frame


def _tags(pose: Pose, seed: int, sigma: float = 0.0, dropout: float = 0.0) -> Look:
    """The kinematic backend's tag sensor looking at ``pose``."""
    tags = SimulatedTags(sigma, dropout, random.Random(seed))
    return lambda frame: tags.look(pose, frame)


def _errors(model: Model, samples: int = 400) -> list[float]:
    """Standard deviation of the robot-frame orientation error of every link."""
    obj = preset("seven-stiff").object()
    grid = Grid(90)
    pose = Pose.of(obj, Configuration.from_degrees((0, 90, 90, 0, 0, 270, 0), grid))
    perception = Perception(_frame(model), grid, looks=1)  # one look: no averaging
    look = _tags(pose, 7, sigma=SIGMA)
    per_link: list[list[float]] = [[] for _ in range(obj.joints)]
    for _ in range(samples):
        percept = perception.observe(look, (0.0,) * obj.joints)
        pairs = zip(percept.orientations, pose.orientations, strict=True)
        for i, (estimate, true) in enumerate(pairs):
            signed = (estimate - true + 180.0) % 360.0 - 180.0
            per_link[i].append(signed)
    return [statistics.pstdev(errors) for errors in per_link]


def test_basic_orientation_error_grows_along_the_chain() -> None:
    spread = _errors(Model.BASIC)
    # l_i sums i relative readings: σ√i (√7 ≈ 2.65 times l1's error at l7).
    assert spread[-1] > 2.0 * spread[0]
    assert spread[-1] == pytest.approx(SIGMA * 7**0.5, rel=0.15)
    assert spread[3] > spread[1] > spread[0] * 0.95


def test_conditional_orientation_error_is_bounded_by_sigma() -> None:
    spread = _errors(Model.CONDITIONAL)
    for value in spread:
        assert value == pytest.approx(SIGMA, rel=0.15)


def test_noise_free_perception_discretises_exactly_in_both_models() -> None:
    obj = preset("three-loose").object()
    grid = Grid(90)
    config = Configuration.from_degrees((90, 180, 90), grid)
    for model in Model.planar():
        percept = Perception(_frame(model), grid).observe(_tags(Pose.of(obj, config), 1), None)
        assert percept.configuration == config
        assert not any(percept.ambiguous)


def test_reading_near_a_bin_boundary_is_ambiguous() -> None:
    obj = preset("three-loose").object()
    grid = Grid(90)
    pose = Pose(obj.base, (44.0, 0.0, 0.0))  # 1° from the 45° boundary
    percept = Perception(_frame(Model.CONDITIONAL), grid, margin_deg=5.0, looks=1).observe(
        _tags(pose, 1), None
    )
    assert percept.ambiguous == (True, False, False)
    assert percept.configuration.orientations[0] == 0


def test_missing_tag_keeps_the_previous_estimate_and_is_marked_stale() -> None:
    obj = preset("seven-stiff").object()
    grid = Grid(90)
    pose = Pose.of(obj, Configuration((1,) * 7, grid))
    fallback = tuple(float(v) for v in range(7))
    perception = Perception(_frame(Model.CONDITIONAL), grid, looks=1)
    percept = perception.observe(_tags(pose, 3, dropout=0.6), fallback)
    assert any(percept.stale)
    for i, stale in enumerate(percept.stale):
        expected = fallback[i] if stale else 90.0
        assert angle_error(percept.readings[i], expected) < 1e-9


def test_negative_noise_is_an_input_error() -> None:
    with pytest.raises(InputError, match="noise"):
        BackendSetup(preset("seven-stiff"), noise_deg=-1.0)


def test_a_bend_spread_along_a_rope_is_binned_by_orientation() -> None:
    # A cable turned 16° over ten links, 1.6° a joint: every joint-angle bin reads 0, the
    # orientations' bins see the links past the middle turned by δ.
    grid = Grid(15)
    pose = Pose((0.0, 0.0), tuple(1.6 * (i + 1) for i in range(10)))
    look = _tags(pose, 3)
    by_joint = Perception(AngleFrame.RELATIVE, grid).observe(look, (0.0,) * 10)
    by_link = Perception(AngleFrame.RELATIVE, grid, bin_absolute=True).observe(look, (0.0,) * 10)
    assert by_joint.configuration.degrees() == (0,) * 10
    assert by_link.configuration.degrees() == (0,) * 4 + (15,) * 6
    assert by_link.orientations == pytest.approx(pose.orientations)


def test_the_depth_prior_after_a_step_is_the_expected_pose_and_the_last_look() -> None:
    track = ChainTrack([None, None, None], (0.0, 0.0), stated=(0.0, 90.0, 0.0))
    assert track.prior() == ChainPrior(None, (0.0, 90.0, 0.0))  # before the first look
    track.seen([1.0, 91.0, 359.0])
    track.base = (0.1, 0.2)
    track.expect(Pose((0.1, 0.2), (1.0, 1.0, 269.0)))  # the step turned l2, l3 by −90°
    prior = track.prior()
    assert prior.base == (0.1, 0.2) and prior.orientations == (1.0, 1.0, 269.0)
    # A blocked or slipped step leaves the chain nearer where the last look saw it.
    assert prior.also == (((0.1, 0.2), (1.0, 91.0, 359.0)),)
    track.seen([2.0, 2.0, 270.0])
    assert track.prior().also == ()  # seen again: the look is the prior
