"""Decoding states to configurations, encoding steps, and the robot meaning of a step."""

from __future__ import annotations

import pytest

from artiplan.errors import InputError
from artiplan.formulations import (
    Encoding,
    Model,
    Rotation,
    Variant,
    angle_atoms,
    decode_state,
    encode_step,
    formulation,
    physical_rotation,
)
from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.plan import PlanStep

OBJ = ArticulatedObject.uniform(3)
GRID = Grid(90)


@pytest.mark.parametrize("model", list(Model.planar()))
def test_decode_inverts_angle_atoms(model: Model) -> None:
    config = Configuration((1, 3, 0), GRID)
    atoms = angle_atoms(model, config) | {("connected", "j1", "l0")}
    assert decode_state(Encoding(model, Variant.EXACT, OBJ, GRID), atoms) == config
    assert decode_state((model, Variant.PAPER, OBJ, GRID), atoms) == config


def test_decode_rejects_incomplete_or_ambiguous_states() -> None:
    spec = Encoding(Model.CONDITIONAL, Variant.EXACT, OBJ, GRID)
    with pytest.raises(InputError, match="no angle for j3"):
        decode_state(spec, {("angle-joint", "d0", "j1"), ("angle-joint", "d0", "j2")})
    with pytest.raises(InputError, match="two angles"):
        decode_state(
            spec,
            {
                ("angle-joint", "d0", "j1"),
                ("angle-joint", "d90", "j1"),
                ("angle-joint", "d0", "j2"),
                ("angle-joint", "d0", "j3"),
            },
        )


def test_physical_rotation_follows_the_gripper_rule() -> None:
    basic = Encoding(Model.BASIC, Variant.EXACT, OBJ, GRID)
    cond = Encoding(Model.CONDITIONAL, Variant.EXACT, OBJ, GRID)
    up = PlanStep("increase-angle", ("l1", "l2", "j2", "d0", "d90"))
    down = PlanStep("decrease-angle", ("l2", "l1", "j2", "d90", "d0"))
    # basic: both bindings hold l1 and turn l2..l3
    assert physical_rotation(basic, up) == Rotation(2, Side.DOWNSTREAM, 1)
    assert physical_rotation(basic, down) == Rotation(2, Side.DOWNSTREAM, -1)
    # conditional: ?link1 turns
    assert physical_rotation(cond, up) == Rotation(2, Side.UPSTREAM, 1)
    assert physical_rotation(cond, down) == Rotation(2, Side.DOWNSTREAM, -1)
    with pytest.raises(InputError, match="l0"):
        physical_rotation(cond, PlanStep("increase-angle", ("l0", "l1", "j1", "d0", "d90")))
    with pytest.raises(InputError, match="not the links"):
        physical_rotation(cond, PlanStep("increase-angle", ("l1", "l3", "j2", "d0", "d90")))


def test_the_same_manipulation_is_both_bindings_in_basic_and_one_in_conditional() -> None:
    basic, cond = formulation(Model.BASIC), formulation(Model.CONDITIONAL)
    down = PlanStep("decrease-angle", ("l2", "l1", "j2", "d90", "d0"))
    twin = PlanStep("decrease-angle", ("l1", "l2", "j2", "d90", "d0"))
    assert basic.same_manipulation(OBJ, down) == (down, twin)
    assert cond.same_manipulation(OBJ, down) == (down,)  # the twin turns l1, not l2..l3
    first = PlanStep("increase-angle", ("l1", "l0", "j1", "d0", "d90"))
    assert cond.same_manipulation(OBJ, first) == (first,)  # l0, the table, never turns
    assert len(basic.same_manipulation(OBJ, first)) == 2


@pytest.mark.parametrize("model", list(Model.planar()))
def test_encode_step_round_trips_through_physical_rotation(model: Model) -> None:
    spec = Encoding(model, Variant.EXACT, OBJ, GRID)
    config = Configuration((1, 2, 3), GRID)
    sides = [Side.DOWNSTREAM] if model is Model.BASIC else list(Side)
    for joint in (1, 2, 3):
        for side in sides:
            if side is Side.UPSTREAM and joint == 1:
                continue
            for direction in (1, -1):
                rotation = Rotation(joint, side, direction)
                step = encode_step(spec, config, rotation)
                assert physical_rotation(spec, step) == rotation
    basic = Encoding(Model.BASIC, Variant.EXACT, OBJ, GRID)
    with pytest.raises(InputError, match="downstream"):
        encode_step(basic, config, Rotation(2, Side.UPSTREAM, 1))
