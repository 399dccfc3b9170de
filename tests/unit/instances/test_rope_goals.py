"""Goal centrelines of a real rope and the shape error (Yu et al., T-RO 2023)."""

from __future__ import annotations

import json
import math
import random
from pathlib import Path

import pytest

from artiplan.errors import InputError
from artiplan.instances.rope_goals import (
    STEER_LIMIT_DEG,
    SUCCESS_M,
    GoalShape,
    clear_of_itself,
    feature_points,
    goal_centreline,
    random_goal,
    read_goal,
    shape_error,
    steered,
)
from artiplan.perception.centreline import polyline_length


@pytest.mark.parametrize("shape", list(GoalShape))
def test_every_goal_is_a_rope_long_from_the_origin_along_x(shape: GoalShape) -> None:
    line = goal_centreline(shape, 1.0, seed=3)
    assert line[0] == (0.0, 0.0)
    assert polyline_length(line) == pytest.approx(1.0, rel=1e-3)
    (x0, y0), (x1, y1) = line[0], line[1]
    assert math.atan2(y1 - y0, x1 - x0) == pytest.approx(0.0, abs=0.1)
    assert clear_of_itself(line, 0.05)


def test_a_u_comes_back_parallel_and_an_s_ends_as_it_began() -> None:
    def end_heading(line: list[tuple[float, float]]) -> float:
        (x0, y0), (x1, y1) = line[-2], line[-1]
        return math.degrees(math.atan2(y1 - y0, x1 - x0))

    assert abs(end_heading(goal_centreline(GoalShape.U, 1.0))) == pytest.approx(180, abs=1)
    assert end_heading(goal_centreline(GoalShape.S, 1.0)) == pytest.approx(0, abs=1)
    assert end_heading(goal_centreline(GoalShape.L, 1.0)) == pytest.approx(90, abs=1)


def test_random_goals_differ_by_seed_and_repeat_by_seed() -> None:
    a = random_goal(random.Random(1), 1.0)
    assert a == random_goal(random.Random(1), 1.0)
    assert a != random_goal(random.Random(2), 1.0)


def test_the_error_is_the_norm_of_ten_stacked_distances() -> None:
    goal = goal_centreline(GoalShape.U, 1.0)
    assert shape_error(goal, goal).norm_m == pytest.approx(0.0, abs=1e-12)
    shifted = [(x, y + 0.01) for x, y in goal]
    error = shape_error(shifted, goal)
    assert error.mean_point_m == pytest.approx(0.01)
    assert error.norm_m == pytest.approx(0.01 * math.sqrt(10))
    assert error.success
    far = [(x + 0.02, y) for x, y in goal]
    assert shape_error(far, goal).norm_m > SUCCESS_M
    assert not shape_error(far, goal).success
    assert len(feature_points(goal)) == 10


def test_a_reversed_rope_is_far_from_its_goal() -> None:
    goal = goal_centreline(GoalShape.L, 1.0)
    assert shape_error(goal[::-1], goal).norm_m > 0.5


def test_a_json_goal_is_read(tmp_path: Path) -> None:
    path = tmp_path / "goal.json"
    path.write_text(json.dumps(
        {"format": "artiplan-rope-goal", "version": 1, "points": [[0, 0], [0.5, 0], [0.5, 0.5]]}
    ))
    assert read_goal(path) == [(0.0, 0.0), (0.5, 0.0), (0.5, 0.5)]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("{", "goal.json:1: not JSON"),
        ('{"format": "x"}', "not an artiplan rope goal"),
        ('{"format": "artiplan-rope-goal", "version": 2}', "version 2"),
        ('{"format": "artiplan-rope-goal", "version": 1, "points": [[0, 0]]}', "at least two"),
        ('{"format": "artiplan-rope-goal", "version": 1, "points": [[0, 0], [1, true]]}',
         "point 1"),
        ('{"format": "artiplan-rope-goal", "version": 1, "points": [[0, 0], [0, 0]]}',
         "zero length"),
    ],
)
def test_bad_goal_files_are_one_line_errors_naming_the_file(
    tmp_path: Path, text: str, message: str
) -> None:
    path = tmp_path / "goal.json"
    path.write_text(text)
    with pytest.raises(InputError, match=message) as raised:
        read_goal(path)
    assert str(path) in str(raised.value) and "\n" not in str(raised.value)


def test_an_unknown_shape_names_the_known_ones() -> None:
    with pytest.raises(InputError, match="known: u, s, l"):
        GoalShape.parse("zigzag")


def test_a_link_is_steered_back_toward_the_goal_from_where_its_joint_lies() -> None:
    goal = goal_centreline(GoalShape.parse("u"), 1.0)
    own = (0.0, 0.0, 4.0, 36.0, 72.0, 108.0, 144.0, 176.0, 180.0, 180.0)
    # On its goal: the goal's own orientations.
    assert steered(own, goal, goal) == pytest.approx(own, abs=1e-6)
    # The rope 2 cm to the right of the goal (−y): every link aims back to the left, the
    # turn about atan(2 / 20) where the goal runs straight along +x (l1: its joint and the
    # one two links on both on the first straight arm).
    right = [(x, y - 0.02) for x, y in goal]
    turned = steered(own, right, goal)
    assert turned[0] - own[0] == pytest.approx(math.degrees(math.atan2(0.02, 0.2)), abs=0.3)
    assert all(t > o for t, o in zip(turned[:3], own[:3], strict=True))
    # Far off: at most a bin.
    far = [(x, y - 0.5) for x, y in goal]
    assert max(abs(t - o) for t, o in zip(steered(own, far, goal), own, strict=True)) == (
        pytest.approx(STEER_LIMIT_DEG)
    )
