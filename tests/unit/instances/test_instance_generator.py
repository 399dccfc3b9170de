"""The generator: determinism, the sampling distribution, the suites, and the files."""

from __future__ import annotations

import collections
import random
from pathlib import Path

import pytest

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances import (
    cap_suite,
    generate_instance,
    paper_suite,
    sample_configuration,
    write_instance_files,
    write_suite,
)
from artiplan.model import Grid


def test_same_seed_same_bytes(tmp_path: Path) -> None:
    for model in Model.planar():
        a = write_instance_files(generate_instance(model, 7, 30, 11), tmp_path / "a")
        b = write_instance_files(generate_instance(model, 7, 30, 11), tmp_path / "b")
        for name in ("domain.pddl", "problem.pddl", "instance.json"):
            assert (a / name).read_bytes() == (b / name).read_bytes()
    other = generate_instance(Model.BASIC, 7, 30, 12)
    assert other.initial != generate_instance(Model.BASIC, 7, 30, 11).initial


def test_orientations_are_a_discretised_normal_around_180() -> None:
    grid = Grid(90)
    counts: collections.Counter[int] = collections.Counter()
    rng = random.Random(0)
    for _ in range(2000):
        counts.update(sample_configuration(rng, 5, grid).orientations)
    # N(180, 90) rounded to 90-degree steps: 180 most likely, 0 (= 360 or below -45) least.
    assert counts[2] > counts[1] > counts[0]
    assert counts[2] > counts[3] > counts[0]


def test_goal_differs_from_initial() -> None:
    for seed in range(50):
        inst = generate_instance(Model.BASIC, 1, 180, seed)
        assert inst.goal != inst.initial


@pytest.mark.parametrize(
    ("joints", "step", "message"),
    [(0, 90, "at least 1"), (3, 7, "does not divide 360"), (3, 0, "does not divide 360")],
)
def test_bad_parameters(joints: int, step: int, message: str) -> None:
    with pytest.raises(InputError, match=message):
        generate_instance(Model.BASIC, joints, step, 1)


def test_paper_suite_cells() -> None:
    suite = list(paper_suite())
    names = [i.name for i in suite]
    assert len(names) == len(set(names)) == 156
    cells = collections.Counter((i.obj.joints, i.grid.step, i.model) for i in suite)
    assert set(cells.values()) == {3}
    assert {(j, s) for j, s, _ in cells} == {(j, 90) for j in range(3, 21)} | {
        (j, s) for j in (5, 10, 15, 20) for s in (90, 60, 30)
    }
    assert {i.variant for i in suite} == {Variant.EXACT}
    assert "conditional-exact-j05-s090-seed1" in names


def test_cap_suite_cells() -> None:
    suite = list(cap_suite(variant=Variant.PAPER, seeds=(1,)))
    assert len(suite) == 12 * 8 * 2
    assert sorted({i.grid.size for i in suite}) == [2, 4, 6, 8, 9, 12, 18, 36]
    assert sorted({i.obj.joints for i in suite}) == list(range(3, 15))


def test_write_suite_and_failure_leaves_nothing(tmp_path: Path) -> None:
    instances = [generate_instance(m, 3, 90, 1) for m in Model.planar()]
    paths = write_suite(instances, tmp_path / "suite")
    assert [p.name for p in paths] == [i.name for i in instances]
    assert sorted(f.name for f in paths[0].iterdir()) == [
        "domain.pddl",
        "instance.json",
        "problem.pddl",
    ]
    with pytest.raises(InputError, match="two instances"):
        write_suite(instances + instances[:1], tmp_path / "again")
    assert not (tmp_path / "again").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["suite"]
