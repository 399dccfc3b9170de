"""Shared fixtures of the physics tests: one compiled world per object, reused."""

from __future__ import annotations

import pytest

import artiplan.physics  # noqa: F401  (selects EGL before mujoco is first imported)

pytest.importorskip("mujoco", reason="the physics extra is not installed")
pytest.importorskip("mink", reason="the physics extra is not installed")

from artiplan.model import ArticulatedObject
from artiplan.physics.scene import JointCharacter
from artiplan.physics.world import PhysicsWorld


@pytest.fixture(scope="module")
def three_stiff() -> PhysicsWorld:
    """A 3-link object of 20 cm links with stiff joints, both Pandas beside it."""
    return PhysicsWorld(ArticulatedObject.uniform(3, 0.2, name="three"), JointCharacter.STIFF)
