"""What states and plan steps mean physically: decoding, encoding, and the robot's rotation.

Robot meaning of a ground ``increase-angle``/``decrease-angle`` step on ``?joint`` j_i:

* basic (both variants): hold l_{i-1} (the table for j1) and turn l_i … l_n by ±δ,
  whichever of ``?link1``/``?link2`` is which (both bindings are the same manipulation);
* conditional: ``?link1`` turns about j_i and ``?link2`` is held — downstream when
  ``?link1`` is l_i, upstream (l_1 … l_{i-1}) when ``?link1`` is l_{i-1}.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations.kinds import Encoding, Model, TaskSpec, Variant
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.plan import PlanStep

ACTIONS = {"increase-angle": 1, "decrease-angle": -1}


@dataclass(frozen=True, slots=True)
class Rotation:
    """One manipulation: turn ``side`` of joint ``joint`` by ``direction`` × δ (±1)."""

    joint: int
    side: Side
    direction: int


SpecLike = TaskSpec | tuple[Model, Variant, ArticulatedObject, Grid]


def _spec(spec: SpecLike) -> TaskSpec:
    if isinstance(spec, tuple):
        return Encoding(*spec)
    return spec


def _index(name: str, prefix: str, what: str) -> int:
    if len(name) < 2 or name[0] != prefix or not name[1:].isdigit():
        raise InputError(f"{name!r} is not a {what} name ({prefix}0, {prefix}1, …)")
    return int(name[1:])


def decode_state(spec: SpecLike, atoms: Iterable[tuple[str, ...]]) -> Configuration:
    """The configuration a PDDL state encodes; atoms other than ``angle-joint`` are ignored.

    ``spec`` is an instance, an :class:`Encoding`, or a ``(model, variant, obj, grid)``
    tuple. Every joint must have exactly one angle.
    """
    task = _spec(spec)
    n, grid = task.obj.joints, task.grid
    values: dict[int, int] = {}
    for atom in atoms:
        if len(atom) != 3 or atom[0] != "angle-joint":
            continue
        joint = _index(atom[2], "j", "joint")
        degrees = _index(atom[1], "d", "angle")
        if not 1 <= joint <= n:
            raise InputError(f"state names joint {atom[2]} of a {n}-joint object")
        if joint in values:
            raise InputError(f"state gives joint {atom[2]} two angles")
        values[joint] = grid.index(degrees)
    missing = [f"j{i}" for i in range(1, n + 1) if i not in values]
    if missing:
        raise InputError(f"state gives no angle for {', '.join(missing)}")
    ordered = [values[i] for i in range(1, n + 1)]
    if task.model is Model.BASIC:
        return Configuration.from_relative(ordered, grid)
    return Configuration(tuple(ordered), grid)


def physical_rotation(spec: SpecLike, step: PlanStep) -> Rotation:
    """The manipulation the robot performs for plan step ``step`` (see the module docstring).

    The answer is the same for both variants: they differ in what the PDDL effect claims,
    not in what the robot does. Turning the hidden link l0 is an :class:`InputError`.
    """
    task = _spec(spec)
    if step.action not in ACTIONS or len(step.args) != 5:
        raise InputError(f"{step} is not an increase-angle/decrease-angle step")
    link1, link2, joint_name = step.args[:3]
    joint = _index(joint_name, "j", "joint")
    first, second = _index(link1, "l", "link"), _index(link2, "l", "link")
    if not 1 <= joint <= task.obj.joints or {first, second} != {joint - 1, joint}:
        raise InputError(f"{step}: {link1} and {link2} are not the links of {joint_name}")
    direction = ACTIONS[step.action]
    if task.model is Model.BASIC or first == joint:
        return Rotation(joint, Side.DOWNSTREAM, direction)
    if joint == 1:
        raise InputError(f"{step}: the hidden reference link l0 cannot be turned")
    return Rotation(joint, Side.UPSTREAM, direction)


def encode_step(spec: SpecLike, configuration: Configuration, rotation: Rotation) -> PlanStep:
    """The ground action that performs ``rotation`` from ``configuration``.

    ``?link1`` is the turning link and ``?link2`` the held one (in the basic model, l_i and
    l_{i-1}); ``?a1``/``?a2`` are the current and next ``angle-joint`` value of ``?joint``.
    """
    spec = _spec(spec)
    i, grid = rotation.joint, configuration.grid
    if spec.model is Model.BASIC and rotation.side is Side.UPSTREAM:
        raise InputError("the basic model turns only the downstream side of a joint")
    spec.obj.moving_links(i, rotation.side)  # validates the joint and l0
    if rotation.direction not in (1, -1):
        raise InputError(f"rotation direction must be +1 or -1, got {rotation.direction!r}")
    values = configuration.relative if spec.model is Model.BASIC else configuration.orientations
    current = values[i - 1]
    action = "increase-angle" if rotation.direction == 1 else "decrease-angle"
    turning, held = (i, i - 1) if rotation.side is Side.DOWNSTREAM else (i - 1, i)
    return PlanStep(
        action,
        (
            f"l{turning}",
            f"l{held}",
            f"j{i}",
            grid.angle_name(current),
            grid.angle_name(current + rotation.direction),
        ),
    )


def successor_configuration(
    spec: SpecLike, configuration: Configuration, step: PlanStep
) -> Configuration:
    """The physical configuration after ``step`` (the robot meaning, for either variant)."""
    spec = _spec(spec)
    rotation = physical_rotation(spec, step)
    return configuration.rotated(spec.obj, rotation.joint, rotation.side, rotation.direction)
