"""Ropes: every goal shape keeps the rope limits and is the shape it says; the initial random
walk is seeded; shapes that need more bends than the rope has joints are refused."""

from __future__ import annotations

import math

import pytest

from artiplan.errors import InputError
from artiplan.instances.rope import Shape, generate_rope, shape_bends
from artiplan.model import Grid, joint_positions

SIZES = [(20, 30), (50, 30), (100, 45), (200, 10), (37, 20)]


def _fits(shape: Shape, links: int, step: int) -> bool:
    try:
        shape_bends(shape, links, Grid(step))
    except InputError:
        return False
    return True


@pytest.mark.parametrize(("shape", "links", "step"), [
    (shape, links, step) for shape in Shape for links, step in SIZES if _fits(shape, links, step)
])
def test_shapes_keep_the_rope_limits(shape: Shape, links: int, step: int) -> None:
    rope = generate_rope(links, step, shape, seed=7)
    assert rope.limits is not None and rope.limits.preset == "rope"
    assert rope.limits.violation(rope.goal) is None
    assert rope.limits.violation(rope.initial) is None
    assert rope.goal.orientations[0] == 0 and rope.obj.joints == links
    assert math.isclose(sum(rope.obj.lengths), 2.0)


@pytest.mark.parametrize(("links", "step"), SIZES)
def test_each_shape_turns_as_its_name_says(links: int, step: int) -> None:
    grid = Grid(step)
    turn = {shape: sum(shape_bends(shape, links, grid)) * step
            for shape in Shape if _fits(shape, links, step)}
    corner = max(1, round(90 / step)) * step  # the nearest whole-step right angle
    assert turn[Shape.STRAIGHT] == 0 and turn[Shape.ZIGZAG] in (0, -corner)
    if Shape.U in turn:
        assert turn[Shape.U] == 180 and turn[Shape.S] == 0
    if Shape.CIRCLE in turn:
        assert turn[Shape.CIRCLE] == 360
    if Shape.SPIRAL in turn:
        assert turn[Shape.SPIRAL] >= 360


@pytest.mark.parametrize(("links", "step"), [(24, 30), (48, 30), (96, 45)])
def test_a_circle_closes_when_the_orientations_divide_the_links(links: int, step: int) -> None:
    rope = generate_rope(links, step, Shape.CIRCLE, seed=1)
    points = joint_positions(rope.obj, rope.goal.degrees())
    assert math.dist(points[0], points[-1]) < 1e-9


def test_the_random_walk_is_seeded() -> None:
    first = generate_rope(60, 30, Shape.U, seed=3)
    assert first == generate_rope(60, 30, Shape.U, seed=3)
    assert first.initial != generate_rope(60, 30, Shape.U, seed=4).initial
    assert first.name == "rope-u-n060-s030-seed3"


@pytest.mark.parametrize(("links", "step", "shape", "message"), [
    (20, 10, Shape.CIRCLE, "needs 36 bends of one 10° step, more than the 19 bending joints"),
    (20, 30, Shape.SPIRAL, "needs at least 24 links"),
    (40, 40, Shape.U, "turns 180°, which is not a whole number of 40° steps"),
    (19, 30, Shape.STRAIGHT, "20 to 200 links"),
    (201, 30, Shape.STRAIGHT, "20 to 200 links"),
])
def test_shapes_that_do_not_fit_are_refused(links: int, step: int, shape: Shape,
                                            message: str) -> None:
    with pytest.raises(InputError, match=message):
        generate_rope(links, step, shape, seed=1)
