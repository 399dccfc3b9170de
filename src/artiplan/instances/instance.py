"""A planning instance: object, grid, initial and goal configuration, and formulation."""

from __future__ import annotations

import re
from dataclasses import dataclass

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits

# PDDL names: a letter, then letters, digits, '-' or '_'.
_NAME = re.compile(r"[a-z][a-z0-9_-]*\Z")


def check_instance_name(name: object) -> None:
    """An instance's name must be a PDDL name; anything else is an :class:`InputError`."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise InputError(
            f"instance name {name!r} is not a PDDL name "
            "(a lower-case letter, then letters, digits, '-' or '_')"
        )


@dataclass(frozen=True, slots=True)
class Instance:
    """One task, validated on construction; ``seed`` is None for hand-made instances.

    ``limits`` are the joints' bend limits (None: free); initial and goal must keep them.
    """

    name: str
    obj: ArticulatedObject
    grid: Grid
    initial: Configuration
    goal: Configuration
    model: Model
    variant: Variant = Variant.EXACT
    seed: int | None = None
    limits: BendLimits | None = None

    def __post_init__(self) -> None:
        check_instance_name(self.name)
        if not isinstance(self.model, Model) or not isinstance(self.variant, Variant):
            raise InputError("model and variant must be Model and Variant values")
        for label, config in (("initial", self.initial), ("goal", self.goal)):
            if config.grid != self.grid:
                raise InputError(
                    f"{label} configuration is on a {config.grid.step}-degree grid, "
                    f"the instance on {self.grid.step}"
                )
            if config.joints != self.obj.joints:
                raise InputError(
                    f"{label} configuration has {config.joints} links, the object {self.obj.joints}"
                )
        if self.limits is not None:
            self._check_limits(self.limits)
        bad_seed = isinstance(self.seed, bool) or not isinstance(self.seed, int)
        if self.seed is not None and bad_seed:
            raise InputError(f"seed must be an integer or null, got {self.seed!r}")

    def _check_limits(self, limits: BendLimits) -> None:
        if not isinstance(limits, BendLimits):
            raise InputError("limits must be BendLimits or None")
        if limits.grid != self.grid or limits.joints != self.obj.joints:
            raise InputError(
                f"the joint limits are for {limits.joints} joints on a {limits.grid.step}-degree "
                f"grid, the instance has {self.obj.joints} on {self.grid.step}"
            )
        for label, config in (("initial", self.initial), ("goal", self.goal)):
            why = limits.violation(config)
            if why is not None:
                raise InputError(f"the {label} configuration leaves the joint limits: {why}")
        from artiplan.formulations import formulation_of

        formulation_of(self)  # the variant and the encoding must suit the model

    def to_json(self) -> str:
        """The versioned JSON text of this instance (see :mod:`artiplan.instances.jsonio`)."""
        from artiplan.instances.jsonio import instance_to_json

        return instance_to_json(self)

    @classmethod
    def from_json(cls, text: str, source: str = "<string>") -> Instance:
        """Read an instance from JSON text; errors name ``source`` and the cause."""
        from artiplan.instances.jsonio import instance_from_json

        return instance_from_json(text, source)
