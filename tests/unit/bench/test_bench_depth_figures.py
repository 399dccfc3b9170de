"""The random configurations of the depth perception figures: on the table, links apart."""

from __future__ import annotations

import random

from artiplan.bench.depth_figures import SAMPLES, random_pose
from artiplan.robot.geometry import off_table, self_contact


def test_random_configurations_lie_on_the_table_with_their_links_apart() -> None:
    rng = random.Random(3)
    for sample in SAMPLES:
        for _ in range(5):
            pose = random_pose(sample, rng, (1.2, 0.8))
            assert off_table(sample.obj, pose, (1.2, 0.8), 0.05) is None
            assert self_contact(sample.obj, pose, clearance=0.06, fold_deg=30.0) is None
    assert [s.key for s in SAMPLES] == ["three-loose", "seven-stiff", "twenty"]
