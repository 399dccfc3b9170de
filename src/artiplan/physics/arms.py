"""The published arm models the physics world can mount, by name.

Each model is a loader returning a MuJoCo spec of one arm with its gripper, and its
:class:`~artiplan.physics.arm_model.ArmModel` description (joints, gripper, default
layout). A new model is one module with its loader plus one line in :data:`ARM_MODELS`.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

from artiplan.errors import InputError
from artiplan.physics.arm_model import ArmModel
from artiplan.physics.panda import PANDA, load_panda
from artiplan.physics.ur10 import UR10, load_ur10

#: Every arm model, by name: a loader returning the model's spec, and its description.
#: The first is the default (docs/explanation/physics.md: why the UR10).
ARM_MODELS: dict[str, tuple[Callable[[], Any], ArmModel]] = {
    "ur10": (load_ur10, UR10),
    "panda": (load_panda, PANDA),
}

DEFAULT_ARM = next(iter(ARM_MODELS))


def arm_model(name: str) -> tuple[Callable[[], Any], ArmModel]:
    """The loader and description of the arm model called ``name``."""
    try:
        return ARM_MODELS[name]
    except KeyError:
        known = ", ".join(ARM_MODELS)
        raise InputError(f"unknown arm model {name!r} (known: {known})") from None


def load_arm(name: str) -> tuple[Any, ArmModel]:
    """A fresh spec of the arm model ``name``."""
    loader, model = arm_model(name)
    return loader(), model


def compile_spec(spec: Any) -> Any:
    """Compile a spec holding arm models into an ``MjModel``."""
    with warnings.catch_warnings():
        # Two of the Panda's published visual meshes lack some texture coordinates, which
        # MuJoCo drops with a warning; the meshes are untextured anyway.
        warnings.filterwarnings("ignore", message=".*texture coordinate.*")
        return spec.compile()
