"""Robot backends by name: ``artiplan run --backend`` derives its choices from here.

A new backend is one module (or package) implementing
:class:`~artiplan.robot.backend.RobotBackend` plus one line in :data:`BACKENDS`. Factories
import their backend when called, so that listing the names (``artiplan --help``) loads
nothing, and a backend's heavy dependencies load only when it is chosen.
"""

from __future__ import annotations

import random
from typing import TYPE_CHECKING

from artiplan.errors import InputError

if TYPE_CHECKING:
    from artiplan.robot.backend import BackendFactory, BackendSetup, RobotBackend


def kinematic(setup: BackendSetup, rng: random.Random) -> RobotBackend:
    """The world simulated in this project (:mod:`artiplan.robot.kinematic`)."""
    from artiplan.robot.kinematic import KinematicWorld

    return KinematicWorld(setup, rng)


def physics(setup: BackendSetup, rng: random.Random) -> RobotBackend:
    """MuJoCo, two published arms, camera and ArUco tags (:mod:`artiplan.robot.physical`);
    a flexible preset's cable and depth camera (:mod:`artiplan.robot.rope`)."""
    from artiplan.robot.scene import JointKind

    if setup.preset.kind is JointKind.FLEXIBLE:
        from artiplan.robot.rope import RopeBackend

        return RopeBackend(setup, rng)
    from artiplan.robot.physical import PhysicalWorld

    return PhysicalWorld(setup, rng)


#: Backend name → factory.
BACKENDS: dict[str, BackendFactory] = {
    "kinematic": kinematic,
    "physics": physics,
}


def make_backend(name: str, setup: BackendSetup, rng: random.Random) -> RobotBackend:
    """The backend called ``name`` for ``setup``; an unknown name is an :class:`InputError`."""
    try:
        factory = BACKENDS[name]
    except KeyError:
        raise InputError(f"unknown robot backend {name!r} (known: {', '.join(BACKENDS)})") from None
    return factory(setup, rng)
