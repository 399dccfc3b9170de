"""Depth perception's figures for ``artiplan bench physics --perception depth``.

For each object (the paper's two and a chain of 20 short links), random configurations
are laid on the table (free of self-contact, away from its edges); each is rendered once
by the depth camera (the arms at home, in the picture) and once by the overhead colour
camera, and both perceptions are compared with the true pose: the chain fitted to the
depth image, and the ArUco tags on the same pose. Errors are per link seen; a link the
perception reports unseen is counted as such, never as an error.
"""

from __future__ import annotations

import math
import random
import statistics
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TextIO

import numpy as np

from artiplan.model import ArticulatedObject
from artiplan.robot.geometry import off_table, self_contact
from artiplan.robot.scene import Pose


@dataclass(frozen=True, slots=True)
class ChainSample:
    """An object of the perception figures and how its random configurations bend."""

    key: str  # as ``--objects`` names it
    name: str
    obj: ArticulatedObject
    right_angles: bool  # bends of 0 or ±90° (± 20°), as the paper's tasks; else ± 40°


SAMPLES = (
    ChainSample("three-loose", "three-loose", ArticulatedObject.uniform(3, 0.40), True),
    ChainSample("seven-stiff", "seven-stiff", ArticulatedObject.uniform(7, 0.20), True),
    ChainSample("twenty", "twenty 7 cm links", ArticulatedObject.uniform(20, 0.07), False),
)


def random_pose(sample: ChainSample, rng: random.Random, table: tuple[float, float]) -> Pose:
    """A configuration of ``sample`` lying on the table, links at least 1 cm apart."""
    width = 0.05
    for _ in range(10000):
        truth = [rng.uniform(0.0, 360.0)]
        for _ in range(sample.obj.joints - 1):
            if sample.right_angles:
                bend = rng.choice((-90.0, 0.0, 0.0, 90.0)) + rng.uniform(-20, 20)
            else:
                bend = rng.uniform(-40, 40)
            truth.append(truth[-1] + bend)
        pose = Pose((rng.uniform(-0.9, 0.9), rng.uniform(-0.5, 0.5)), tuple(truth))
        if off_table(sample.obj, pose, table, 0.05) is None and (
            self_contact(sample.obj, pose, clearance=width + 0.01, fold_deg=30.0) is None
        ):
            return pose
    raise RuntimeError(f"no free configuration of {sample.name} found")  # pragma: no cover


def _angle_error(a: float, b: float) -> float:
    d = (a - b) % 360.0
    return min(d, 360.0 - d)


def _p95(errors: list[float]) -> float:
    ordered = sorted(errors)
    return ordered[min(len(ordered) - 1, math.ceil(0.95 * len(ordered)) - 1)] if ordered else 0.0


@dataclass(slots=True)
class _Tally:
    errors: list[float]
    seen: int = 0
    links: int = 0

    def row(self, name: str, how: str, poses: int) -> list[str]:
        median = statistics.median(self.errors) if self.errors else float("nan")
        return [
            name, how, str(poses), f"{median:.2f}°", f"{_p95(self.errors):.2f}°",
            f"{max(self.errors, default=float('nan')):.1f}°",
            f"{100 * self.seen / max(1, self.links):.1f} %",
        ]


def perception_rows(
    poses: int, noise_scale: float, log: TextIO, samples: Sequence[ChainSample] = SAMPLES
) -> list[list[str]]:
    """Per object: the depth chain fit and the tags on the same ``poses`` configurations."""
    from artiplan.perception.chain import (
        BAND_FLOOR,
        ChainPrior,
        ChainStructure,
        EndChoice,
        perceive_chain,
    )
    from artiplan.physics.camera import Cameras
    from artiplan.physics.depth import DepthCamera, DepthNoise
    from artiplan.physics.scene import JointCharacter
    from artiplan.physics.world import ChainPose, PhysicsWorld

    rows = []
    for sample in samples:
        log.write(f"perception: {sample.name}, {poses} configurations\n")
        world = PhysicsWorld(sample.obj, JointCharacter.STIFF)
        config = world.config
        depth = DepthCamera(world.model, DepthNoise(noise_scale), np.random.default_rng(11))
        colour = Cameras(world.model, {"overhead": config.camera_pixels})
        structure = ChainStructure(sample.obj.lengths, config.link_width, config.link_thickness)
        rng = random.Random(7)
        by_depth, by_tags = _Tally([]), _Tally([])
        ambiguous = 0
        for done in range(poses):
            if done and done % 20 == 0:
                log.write(f"  {done}/{poses}\n")
            pose = random_pose(sample, rng, config.table_half_size)
            world.place(ChainPose(pose.base, pose.orientations))
            # What a person states: the configuration on the grid, which tells l1's end.
            stated = tuple(round(t / 90.0) * 90.0 for t in pose.orientations)
            frame = depth.look(world.data, BAND_FLOOR * structure.thickness)
            fit = perceive_chain(
                frame.depth, frame.intrinsics, frame.pose, structure, ChainPrior(None, stated)
            )
            ambiguous += fit.end is EndChoice.AMBIGUOUS
            by_depth.links += sample.obj.joints
            for found, truth in zip(fit.orientations, pose.orientations, strict=True):
                if found is not None:
                    by_depth.seen += 1
                    by_depth.errors.append(_angle_error(found, truth))
            image = colour.render(world.data, "overhead")
            tags = colour.observe(world.data, image, config.link_thickness + 0.001)
            found_tags = {o.link: o for o in tags if o.link <= sample.obj.joints}
            by_tags.links += sample.obj.joints
            by_tags.seen += len(found_tags)
            by_tags.errors += [
                _angle_error(o.orientation_deg, pose.orientations[o.link - 1])
                for o in found_tags.values()
            ]
        depth.close()
        colour.close()
        rows.append(by_depth.row(sample.name, f"depth (noise × {noise_scale:g})", poses))
        rows.append(by_tags.row(sample.name, "tags, same poses", poses))
        if ambiguous:
            log.write(f"  {ambiguous} fits could not tell l1's end without the prior\n")
    return rows


PERCEPTION_HEADER = [
    "object", "perception", "configurations", "median error", "p95 error", "worst",
    "links seen",
]
