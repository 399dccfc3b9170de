"""3D configurations: absolute and relative forms, forward kinematics, the physical turn."""

from __future__ import annotations

import itertools
import random

import numpy as np
import pytest

from artiplan.errors import InputError
from artiplan.model import (
    ArticulatedObject,
    AxisFrame,
    QuarterTurn,
    Side,
    SpatialConfiguration,
    SpatialTurn,
    spatial_joint_positions,
)
from spatial_checks import physical_turn


def _random(rng: random.Random, n: int) -> SpatialConfiguration:
    return SpatialConfiguration(tuple(rng.randrange(24) for _ in range(n)))


def test_absolute_and_relative_are_inverse() -> None:
    rng = random.Random(1)
    for n in range(1, 7):
        config = _random(rng, n)
        assert SpatialConfiguration.from_relative(config.relative) == config
        assert SpatialConfiguration.from_names(config.names()) == config


def test_forward_kinematics_of_a_known_pose() -> None:
    obj = ArticulatedObject((0.2, 0.3, 0.1), base=(1.0, -1.0))
    # l1 along +x, l2 straight up, l3 along -y.
    config = SpatialConfiguration.from_names(["px-py", "pz-py", "ny-px"])
    got = spatial_joint_positions(obj, config)
    want = [(1.0, -1.0, 0.0), (1.2, -1.0, 0.0), (1.2, -1.0, 0.3), (1.2, -1.1, 0.3)]
    assert np.allclose(got, want)


@pytest.mark.parametrize("frame", list(AxisFrame))
def test_turned_is_the_rigid_rotation_about_the_joint(frame: AxisFrame) -> None:
    rng = random.Random(7)
    obj = ArticulatedObject((0.2, 0.5, 0.3, 0.4), base=(0.3, 0.1))
    for _ in range(20):
        config = _random(rng, obj.joints)
        sides = [(i, Side.DOWNSTREAM) for i in range(1, 5)]
        sides += [(i, Side.UPSTREAM) for i in range(2, 5)]
        for (joint, side), turn in itertools.product(sides, QuarterTurn):
            got = config.turned(obj, SpatialTurn(joint, side, turn, frame))
            want, moved = physical_turn(obj, config, joint, side, turn=turn.value,
                                        held_frame=frame is AxisFrame.HELD_LINK)
            assert got == want
            # Forward kinematics of the result is the rotated chain, up to where it is
            # anchored: the held side stays put, so compare shapes from the pivot.
            fk = np.array(spatial_joint_positions(obj, got))
            rotated = np.array(moved)
            assert np.allclose(fk - fk[joint - 1], rotated - rotated[joint - 1])


def test_a_held_link_turn_leaves_the_other_joints_rotations() -> None:
    rng = random.Random(3)
    obj = ArticulatedObject.uniform(5)
    config = _random(rng, 5)
    after = config.turned(obj, SpatialTurn(3, Side.DOWNSTREAM, QuarterTurn.Y_PLUS))
    changed = [i for i, (a, b) in enumerate(zip(config.relative, after.relative,
                                                strict=True), start=1) if a != b]
    assert changed == [3]


def test_bad_configurations_are_refused() -> None:
    with pytest.raises(InputError, match="not one of the 24"):
        SpatialConfiguration((0, 24))
    with pytest.raises(InputError, match="at least one link"):
        SpatialConfiguration(())
    with pytest.raises(InputError, match="cannot be rotated"):
        SpatialConfiguration((0, 0)).turned(ArticulatedObject.uniform(2),
                                            SpatialTurn(1, Side.UPSTREAM, QuarterTurn.X_PLUS))
