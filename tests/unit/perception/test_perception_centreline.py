"""The rope's centreline from a cloud, and its articulated abstraction (no simulator:
synthetic clouds of a table with a depth sensor's noise and a 1 cm rope on it)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

from artiplan.errors import InputError
from artiplan.instances.rope_goals import GoalShape, goal_centreline, placed, shape_error
from artiplan.perception.centreline import (
    CentrelineStatus,
    abstraction,
    chain_points,
    extract,
    point_along,
    resample,
    rope_cells,
)

PIXEL = 0.0035  # the depth camera's pixel on the table, metres
SIGMA = 0.0035  # its axial noise at 1.5 m


def _cloud(lines: list[list[tuple[float, float]]], seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Table points on a pixel grid over 0.9 m × 0.9 m, lifted by a 1 cm rope (a
    half-cylinder profile) along each polyline, with Gaussian depth noise."""
    rng = np.random.default_rng(seed)
    xs = np.arange(-0.45, 0.45, PIXEL)
    x, y = np.meshgrid(xs, xs)
    xy = np.column_stack([x.ravel(), y.ravel()])
    height = np.zeros(len(xy))
    for line in lines:
        gaps, _ = cKDTree(np.array(resample(line, 400))).query(xy)
        profile = np.where(gaps < 0.005, 0.005 + np.sqrt(np.maximum(0.005**2 - gaps**2, 0)), 0)
        height = np.maximum(height, profile)
    noisy = height + rng.normal(0.0, SIGMA, len(xy))
    return np.column_stack([xy, noisy]), noisy


def _s_goal() -> list[tuple[float, float]]:
    return placed(goal_centreline(GoalShape.S, 1.0), (-0.25, -0.3))


def test_the_centreline_of_an_s_follows_the_rope_from_its_first_end() -> None:
    truth = _s_goal()
    points, heights = _cloud([truth])
    line = extract(rope_cells(points, heights), 1.0, first_near=truth[0])
    assert line.status is CentrelineStatus.FOUND
    assert math.dist(line.points[0], truth[0]) < 0.02
    assert math.dist(line.points[-1], truth[-1]) < 0.02
    assert 0.9 < line.length < 1.05
    assert shape_error(line.points, truth).norm_m < 0.04


def test_the_first_end_is_the_one_nearest_the_last_seen() -> None:
    truth = _s_goal()
    points, heights = _cloud([truth])
    line = extract(rope_cells(points, heights), 1.0, first_near=truth[-1])
    assert math.dist(line.points[0], truth[-1]) < 0.02


def test_a_rope_crossing_itself_is_refused() -> None:
    strand = [(-0.35, 0.0), (0.35, 0.0)]
    crossing = [(0.0, -0.35), (0.0, 0.35)]
    points, heights = _cloud([strand, crossing])
    line = extract(rope_cells(points, heights), 1.4)
    assert line.status is CentrelineStatus.CROSSING


def test_a_table_without_a_rope_has_no_centreline() -> None:
    points, heights = _cloud([])
    line = extract(rope_cells(points, heights), 1.0)
    assert line.status in (CentrelineStatus.TOO_FEW_POINTS, CentrelineStatus.TOO_SHORT)
    assert line.status is not CentrelineStatus.FOUND


def test_half_a_rope_seen_is_too_short() -> None:
    points, heights = _cloud([[(-0.3, 0.1), (0.1, 0.1)]])
    line = extract(rope_cells(points, heights), 1.0)
    assert line.status is CentrelineStatus.TOO_SHORT


def test_the_abstraction_of_a_chain_is_its_links() -> None:
    orientations = (0.0, 15.0, 45.0, 90.0, 120.0)
    points = chain_points((0.1, -0.2), orientations, 0.2)
    dense = resample(points, 500)  # the chain's polyline, finely sampled
    a = abstraction(dense, 5)
    assert a.base == pytest.approx((0.1, -0.2))
    assert a.orientations == pytest.approx(orientations, abs=0.5)


def test_abstraction_orientations_are_continuous_past_180_degrees() -> None:
    circle = goal_centreline(GoalShape.CIRCLE, 1.0)
    a = abstraction(circle, 10)
    steps = np.diff(a.orientations)
    assert np.all(steps > 0) and a.orientations[-1] > 270


def test_resampling_nothing_is_an_input_error() -> None:
    with pytest.raises(InputError, match="zero length"):
        resample([(0.0, 0.0), (0.0, 0.0)], 4)


def test_a_misplaced_end_turns_its_link_less_than_its_chord_would() -> None:
    # A straight rope seen with its first end 1.5 cm to the side (a depth camera finds
    # an end to a centimetre or two): the chord of the first 10 cm link turns by 8.5°.
    seen = [(0.0, 0.015), *resample([(0.01, 0.0), (1.0, 0.0)], 99)[1:]]
    chord = math.degrees(math.atan2(-0.015, 0.1))
    first = abstraction(seen, 10).orientations[0]
    assert abs(first) < abs(chord) / 2
    assert abstraction(seen, 10).orientations[1:] == pytest.approx([0.0] * 9, abs=0.5)


def test_a_point_along_a_bend_lies_on_it_with_its_tangent() -> None:
    circle = resample([(math.cos(t), math.sin(t)) for t in np.linspace(0, math.pi, 300)], 100)
    point, heading = point_along(circle, math.pi / 2)
    assert point == pytest.approx((0.0, 1.0), abs=1e-3)
    assert abs((heading - 180.0 + 180.0) % 360.0 - 180.0) < 0.5
    assert point_along(circle, 10.0)[0] == pytest.approx((-1.0, 0.0), abs=1e-6)  # clamped
