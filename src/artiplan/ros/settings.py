"""What every node of one bring-up agrees on: the task, the world and the planner.

Each node declares these as ROS parameters (``declare_parameter``) with the defaults
below; ``artiplan ros up`` passes the same values to all of them (``--ros-args -p``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from artiplan.errors import InputError
from artiplan.formulations import Model
from artiplan.robot.backend import Faults, PerceptionMode
from artiplan.robot.loop import RunConfig
from artiplan.robot.registry import BACKENDS
from artiplan.robot.scene import PRESETS, preset

#: Every name is under this namespace.
NAMESPACE = "/artiplan"
#: The nodes in dependency order: each needs only those before it.
NODES = ("world", "perception", "knowledge", "planner", "executive")


def topic(name: str) -> str:
    """The full name of one of the nodes' topics, services or actions."""
    return f"{NAMESPACE}/{name}"


@dataclass(frozen=True, slots=True)
class Settings:
    """The bring-up's task: preset, world backend, model, step δ, planner, seed, faults,
    and how the object is perceived (tags or depth, the depth sensor's noise scale)."""

    preset: str = "seven-stiff"
    backend: str = "kinematic"
    model: str = "conditional"
    step: int = 90
    planner: str = "builtin"
    seed: int = 1
    noise_deg: float = 2.0
    slip: float = 0.0
    forced_slips: tuple[int, ...] = ()
    max_replans: int = 5
    perception: str = "preset"  # tags, depth, or the preset's own (depth if untagged)
    depth_noise: float = 1.0  # the depth sensor's noise model scaled (0: off)
    camera_rate: float = 0.5  # frames a second published without being asked
    timeout: float = 120.0  # seconds a node waits for another before it gives up

    def __post_init__(self) -> None:
        preset(self.preset)  # an unknown preset is the usual one-line error
        if self.backend not in BACKENDS:
            raise InputError(f"unknown robot backend {self.backend!r} (known: "
                             f"{', '.join(BACKENDS)})")
        Model.parse(self.model)
        if self.perception != "preset":
            PerceptionMode.parse(self.perception)
        if self.perception == "depth" and self.backend != "physics":
            raise InputError("depth perception needs the physics backend's depth camera")
        if not (math.isfinite(self.depth_noise) and self.depth_noise >= 0):
            raise InputError(f"depth noise scale must be finite and ≥ 0, got {self.depth_noise}")
        if self.camera_rate < 0 or self.timeout <= 0:
            raise InputError("camera_rate must be ≥ 0 and timeout > 0")

    @property
    def perceive_by(self) -> PerceptionMode:
        """The camera perception asked for, or the preset's: an untagged object is seen by
        depth (the kinematic world's simulated tag sensor ignores it)."""
        if self.perception != "preset":
            return PerceptionMode.parse(self.perception)
        return PerceptionMode.TAGS if preset(self.preset).tagged else PerceptionMode.DEPTH

    def run_config(self) -> RunConfig:
        """The robot loop's configuration of this task (as ``artiplan run`` makes it)."""
        faults = Faults(slip=self.slip, forced_slips=self.forced_slips)
        return RunConfig(preset(self.preset), step=self.step, model=Model.parse(self.model),
                         noise_deg=self.noise_deg, faults=faults, seed=self.seed,
                         max_replans=self.max_replans, record_frames=False,
                         backend=self.backend, depth_noise=self.depth_noise,
                         perception=None if self.perception == "preset" else self.perceive_by)

    def arguments(self) -> list[str]:
        """These settings as ``--ros-args -p name:=value`` arguments."""
        out = ["--ros-args"]
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                value = "[" + ",".join(map(str, value)) + "]" if value else "[0]"
            out += ["-p", f"{f.name}:={value}"]
        return out


def declare(node: Any) -> Settings:
    """Declare the settings as ``node``'s parameters and read them back."""
    values: dict[str, Any] = {}
    for f in fields(Settings):
        default = getattr(Settings(), f.name)
        if isinstance(default, tuple):
            default = [0]  # an empty integer array cannot be declared: 0 is no action
        node.declare_parameter(f.name, default)
        value = node.get_parameter(f.name).value
        if f.name == "forced_slips":
            value = tuple(int(v) for v in value if int(v) > 0)
        values[f.name] = value
    return Settings(**values)


__all__ = ["NAMESPACE", "NODES", "PRESETS", "Settings", "declare", "topic"]
