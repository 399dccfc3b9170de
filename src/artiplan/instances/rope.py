"""Ropes: long chains with the ``rope`` joint limits and a goal shape (docs/explanation/ropes.md).

A rope of N links bends at most one grid step per joint (preset ``rope``, ±δ). Goal shapes
are built from bends of one step, so each stays within that limit by construction, and
start with ``l1`` pointing along +x:

- ``straight``: no bend;
- ``u``: two arms joined by an arc turning 180°;
- ``s``: an arc turning +180° then one turning −180°;
- ``zigzag``: straight runs joined by alternating corners of ±90° (the nearest whole
  number of steps on grids that 90° does not fit);
- ``circle``: g one-step bends spread evenly, turning 360°: a closed polygon when g
  divides N, otherwise as closed as whole links allow;
- ``spiral``: an Archimedean spiral inward, down to the tightest circle one-step
  bends make, turning up to three times round.

A shape that needs more one-step bends than the rope has joints (a circle of 20 links at
10° needs 36; a spiral needs 2g links), or a turn that is not a whole number of steps (a U
at 40°), is an :class:`InputError`. The initial configuration is a random walk within the
limits: ``l1`` uniform on the grid, every bend uniform in {−1, 0, +1} steps, from
``random.Random(seed)``.
"""

from __future__ import annotations

import enum
import math
import random
from collections.abc import Sequence

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances.instance import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import LimitPreset

#: Length of every generated rope (its links are ROPE_LENGTH_M / N long).
ROPE_LENGTH_M = 2.0
#: Bounds on the number of links ``artiplan generate rope`` accepts.
MIN_LINKS, MAX_LINKS = 20, 200


class Shape(enum.Enum):
    """The goal shapes of a rope (see the module docstring)."""

    STRAIGHT = "straight"
    U = "u"
    S = "s"
    ZIGZAG = "zigzag"
    CIRCLE = "circle"
    SPIRAL = "spiral"

    @classmethod
    def parse(cls, text: str) -> Shape:
        """The shape named ``text``; anything else is an :class:`InputError`."""
        try:
            return cls(text.strip().lower())
        except ValueError:
            known = ", ".join(s.value for s in cls)
            raise InputError(f"unknown rope shape {text!r} (known: {known})") from None


def _steps_of(shape: Shape, degrees: int, grid: Grid) -> int:
    if degrees % grid.step:
        raise InputError(f"the {shape.value} shape turns {degrees}°, which is not a whole "
                         f"number of {grid.step}° steps")
    return degrees // grid.step


def _spread(count: int, span: int) -> list[int]:
    """``count`` distinct positions in ``range(span)``, evenly spaced (centred)."""
    return [int((k + 0.5) * span / count) for k in range(count)]


def _arc(bends: list[int], start: int, span: int, count: int, sign: int) -> None:
    """Put ``count`` bends of ``sign`` evenly over joints ``start … start + span − 1``."""
    for position in _spread(count, span):
        bends[start + position] = sign


def _check_room(shape: Shape, needed: int, joints: int, grid: Grid) -> None:
    if needed > joints:
        raise InputError(
            f"the {shape.value} shape needs {needed} bends of one {grid.step}° step, more than "
            f"the {joints} bending joints of a {joints + 1}-link rope (limit ±{grid.step}° each)"
        )


def _curved(shape: Shape, joints: int, grid: Grid) -> list[int]:
    bends = [0] * joints
    if shape is Shape.U:
        half = _steps_of(shape, 180, grid)
        _check_room(shape, half, joints, grid)
        span = max(half, round(0.4 * joints))
        _arc(bends, (joints - span) // 2, span, half, 1)
    elif shape is Shape.S:
        half = _steps_of(shape, 180, grid)
        _check_room(shape, 2 * half, joints, grid)
        span = max(half, round(0.45 * joints))
        start = (joints - 2 * span) // 2
        _arc(bends, start, span, half, 1)
        _arc(bends, start + span, span, half, -1)
    elif shape is Shape.CIRCLE:
        _check_room(shape, grid.size, joints, grid)
        _arc(bends, 0, joints, grid.size, 1)
    return bends


def _zigzag(joints: int, grid: Grid) -> list[int]:
    corner = max(1, round(90 / grid.step))
    _check_room(Shape.ZIGZAG, corner, joints, grid)
    corners = min(5, joints // corner)
    bends = [0] * joints
    run = joints // corners
    for k in range(corners):
        sign = -1 if k % 2 == 0 else 1
        middle = run * k + run // 2
        for j in range(corner):
            bends[min(joints - 1, middle - corner // 2 + j)] = sign
    return bends


def _spiral(joints: int, grid: Grid) -> list[int]:
    """An Archimedean spiral traversed inward, followed link by link with one-step bends.

    The innermost turn is the tightest circle one-step bends can make (g links round), the
    spiral turns ``(N / g) / 2`` times (at most 3), and the outer radius follows from the
    rope's length; each link takes the grid heading nearest to the spiral's tangent at its
    midpoint, changing by at most one step from the previous link.
    """
    links = joints + 1
    turns = min(3.0, links / grid.size / 2)
    if turns < 1:
        raise InputError(
            f"the spiral shape needs at least {2 * grid.size} links at {grid.step}° (two "
            f"one-step bends per orientation), got {links}"
        )
    # In units of one link: circumference of the innermost turn = g links.
    inner = grid.size / (2 * math.pi)
    sweep = 2 * math.pi * turns
    outer = 2 * links / sweep - inner
    pitch = (outer - inner) / sweep
    samples = 64 * links
    headings, lengths = [], [0.0]
    previous = (outer, 0.0)
    for k in range(1, samples + 1):
        phi = sweep * k / samples
        radius = outer - pitch * phi
        point = (radius * math.cos(phi), radius * math.sin(phi))
        dx, dy = point[0] - previous[0], point[1] - previous[1]
        headings.append(math.atan2(dy, dx))
        lengths.append(lengths[-1] + math.hypot(dx, dy))
        previous = point
    unwrapped = [headings[0]]
    for h in headings[1:]:
        unwrapped.append(unwrapped[-1] + (h - unwrapped[-1] + math.pi) % (2 * math.pi) - math.pi)
    step = math.radians(grid.step)
    bends, current, k = [], 0, 0
    for link in range(1, links):
        middle = (link + 0.5) * lengths[-1] / links
        while k < samples - 1 and lengths[k + 1] < middle:
            k += 1
        wanted = round((unwrapped[k] - unwrapped[0]) / step)
        bend = max(-1, min(1, wanted - current))
        bends.append(bend)
        current += bend
    return bends


def shape_bends(shape: Shape, links: int, grid: Grid) -> tuple[int, ...]:
    """The bends of ``j2 … jn`` (signed steps, each −1, 0 or +1) of a goal shape."""
    joints = links - 1
    if shape is Shape.STRAIGHT:
        return (0,) * joints
    if shape is Shape.ZIGZAG:
        return tuple(_zigzag(joints, grid))
    if shape is Shape.SPIRAL:
        return tuple(_spiral(joints, grid))
    return tuple(_curved(shape, joints, grid))


def _from_bends(first: int, bends: Sequence[int], grid: Grid) -> Configuration:
    return Configuration.from_relative([first, *bends], grid)


def random_walk(rng: random.Random, links: int, grid: Grid) -> Configuration:
    """``l1`` uniform on the grid, then each bend uniform in {−1, 0, +1} steps."""
    first = rng.randrange(grid.size)
    return _from_bends(first, [rng.choice((-1, 0, 1)) for _ in range(links - 1)], grid)


def rope_name(shape: Shape, links: int, step: int, seed: int) -> str:
    """A readable, sortable name such as ``rope-circle-n050-s030-seed1``."""
    return f"rope-{shape.value}-n{links:03d}-s{step:03d}-seed{seed}"


def generate_rope(
    links: int,
    step: int,
    shape: Shape,
    seed: int,
    *,
    model: Model = Model.CONDITIONAL,
    encoding: str | None = None,
) -> Instance:
    """A rope of ``links`` links on a ``step``-degree grid: random walk → ``shape``, its
    limits written in PDDL as ``encoding`` says (None: the model's default)."""
    if isinstance(links, bool) or not isinstance(links, int):
        raise InputError(f"number of links must be a whole number, got {links!r}")
    if not MIN_LINKS <= links <= MAX_LINKS:
        raise InputError(f"a rope has {MIN_LINKS} to {MAX_LINKS} links, got {links}")
    grid = Grid(step)
    goal = _from_bends(0, shape_bends(shape, links, grid), grid)
    rng = random.Random(seed)
    initial = random_walk(rng, links, grid)
    while initial == goal:
        initial = random_walk(rng, links, grid)
    return Instance(
        name=rope_name(shape, links, step, seed),
        obj=ArticulatedObject.uniform(links, ROPE_LENGTH_M / links, name=f"rope-{links}"),
        grid=grid,
        initial=initial,
        goal=goal,
        model=model,
        variant=Variant.EXACT,
        seed=seed,
        limits=LimitPreset.ROPE.limits(links, grid, encoding),
    )
