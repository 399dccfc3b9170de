"""The repositioning primitive's choices: how far to slide, which links and arms first."""

from __future__ import annotations

import math

import pytest

from artiplan.model import ArticulatedObject
from artiplan.robot.reposition import SLIDE_MAX_M, Slide, slide_grips, slide_shift
from artiplan.robot.scene import Pose

OBJ = ArticulatedObject.uniform(3, 0.2)


def _centre(pose: Pose) -> tuple[float, float]:
    middles = pose.midpoints(OBJ)
    return (sum(p[0] for p in middles) / 3, sum(p[1] for p in middles) / 3)


def test_a_slide_brings_the_centre_toward_the_arms_by_at_most_its_limit() -> None:
    near = Pose((0.2, 0.1), (0.0, 0.0, 0.0))  # centre (0.5, 0.1)
    shift = slide_shift(OBJ, near, (0.3, 0.0), table=(1.2, 0.8))
    assert shift == pytest.approx((-0.2, -0.1))
    far = Pose((0.6, 0.5), (0.0, 90.0, 90.0))
    shift = slide_shift(OBJ, far, (0.0, 0.0), table=(1.2, 0.8))
    assert shift is not None and math.hypot(*shift) == pytest.approx(SLIDE_MAX_M)
    cx, cy = _centre(far)
    # Along the line to the centre.
    assert shift[0] * cy == pytest.approx(shift[1] * cx)
    assert shift[0] < 0 and shift[1] < 0


def test_no_slide_at_the_centre_or_off_the_table() -> None:
    at = Pose((-0.3, 0.0), (0.0, 0.0, 0.0))  # centre (0, 0)
    assert slide_shift(OBJ, at, (0.0, 0.0), table=(1.2, 0.8)) is None
    # Toward a centre beyond a small table's edge: the slid chain would hang off it.
    assert slide_shift(OBJ, at, (0.3, 0.0), table=(0.4, 0.4)) is None


def test_the_widest_grip_first_the_arms_uncrossed_first() -> None:
    pose = Pose((-0.3, 0.0), (0.0, 0.0, 0.0))  # l1 left, l3 right
    grips = slide_grips(OBJ, pose, ["left", "right"])
    assert grips[0] == ((1, 3), ("left", "right"))
    assert grips[1] == ((1, 3), ("right", "left"))
    assert {links for links, _ in grips[2:]} == {(1, 2), (2, 3)}
    assert slide_grips(OBJ, pose, ["right"]) == []  # one arm cannot slide it
    step = Slide((1, 3), ("left", "right"), (0.1, -0.05)).step
    assert str(step) == "(slide-object l1 l3 +0.100 -0.050)"
