"""Instances with joint limits: the generator keeps them, the file (version 2) round-trips,
and a limit that excludes the initial or goal configuration is one clear error."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances import Instance, generate_instance, load_instance
from artiplan.model import Grid
from artiplan.model.limits import BendLimits, LimitPreset


@pytest.mark.parametrize(("preset", "step"), [(LimitPreset.WOODEN, 90),
                                              (LimitPreset.WOODEN, 30),
                                              (LimitPreset.STIFF_CABLE, 30),
                                              (LimitPreset.ROPE, 45)])
def test_generated_tasks_keep_their_limits(preset: LimitPreset, step: int) -> None:
    for seed in range(1, 21):
        instance = generate_instance(Model.CONDITIONAL, 12, step, seed, limits=preset)
        assert instance.limits is not None
        assert instance.limits.violation(instance.initial) is None
        assert instance.limits.violation(instance.goal) is None
        assert instance.initial != instance.goal
        assert instance.name == f"conditional-exact-{preset.value}-j12-s{step:03d}-seed{seed}"


def test_the_sampling_still_follows_the_paper_s_distribution() -> None:
    # l1 is free, so it is drawn exactly as without limits: the same first orientation.
    for seed in range(1, 11):
        free = generate_instance(Model.BASIC, 6, 30, seed)
        limited = generate_instance(Model.BASIC, 6, 30, seed, limits=LimitPreset.WOODEN)
        assert free.initial.orientations[0] == limited.initial.orientations[0]


def test_limited_files_are_version_2_and_round_trip(tmp_path: Path) -> None:
    instance = generate_instance(Model.BASIC, 5, 60, 3, limits=LimitPreset.WOODEN)
    document = json.loads(instance.to_json())
    assert document["version"] == 2
    assert document["limits"] == {"preset": "wooden", "degrees": [None, 60, 60, 60, 60]}
    assert Instance.from_json(instance.to_json()) == instance
    assert json.loads(generate_instance(Model.BASIC, 5, 60, 3).to_json())["version"] == 1


def _write(tmp_path: Path, change: dict[str, object]) -> Path:
    document = json.loads(
        generate_instance(Model.CONDITIONAL, 4, 90, 1, limits=LimitPreset.WOODEN).to_json())
    document.update(change)
    path = tmp_path / "instance.json"
    path.write_text(json.dumps(document))
    return path


@pytest.mark.parametrize(("change", "message"), [
    ({"limits": {"preset": "custom", "degrees": [None, 0, 0, 0]}},
     "the (initial|goal) configuration leaves the joint limits: j. bends"),
    ({"version": 1}, "limits need instance version 2"),
    ({"limits": {"preset": "wooden", "degrees": [None, 90, 90]}}, "3 entries for 4 joints"),
    ({"limits": {"preset": "wooden", "degrees": [None, 90, 90, 45]}}, "not on the 90-degree"),
    ({"limits": {"preset": "rope", "degrees": [None, 90, 90, 180]}}, "disagree with limits.preset"),
    ({"limits": {"preset": "custom", "degrees": [90, 90, 90, 90]}}, "j1 places the object"),
])
def test_bad_limits_name_the_file(tmp_path: Path, change: dict[str, object],
                                  message: str) -> None:
    path = _write(tmp_path, change)
    with pytest.raises(InputError, match=message) as caught:
        load_instance(path)
    assert caught.value.file == str(path)


@pytest.mark.parametrize(("model", "encoding"), [(Model.BASIC, "within-limit"),
                                                 (Model.CONDITIONAL, "bends"),
                                                 (Model.CONDITIONAL, "neighbour"),
                                                 (Model.CONDITIONAL, "derived"),
                                                 (Model.CONDITIONAL, "derived-bends")])
def test_the_size_estimate_bounds_a_limited_task(model: Model, encoding: str) -> None:
    from artiplan.formulations import formulation_of
    from artiplan.instances.size import task_size

    for preset, joints, step in ((LimitPreset.WOODEN, 6, 30), (LimitPreset.ROPE, 12, 10),
                                 (LimitPreset.STIFF_CABLE, 4, 15)):
        instance = generate_instance(model, joints, step, 1, limits=preset, encoding=encoding)
        made = formulation_of(instance).problem(instance)
        real = len(made.init) + len(made.objects) + joints
        estimate = task_size(model, instance.variant, joints, step, instance.limits)
        assert real <= estimate <= 2 * real + 8


def test_limited_generation_goes_through_the_size_guard(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from artiplan.cli.main import main

    # 30 joints at 1° are small without limits; neighbour's bend-ok makes them ~3.8 M facts.
    argv = ["generate", "conditional", "--joints", "30", "--step", "1", "--limits", "wooden",
            "--encoding", "neighbour", "-o", str(tmp_path / "big")]
    assert main(argv) == 2
    assert "refused: the conditional problem for 30 joints at 1°" in capsys.readouterr().err
    assert not (tmp_path / "big").exists()


def test_derived_orientations_grow_linearly_in_the_size_estimate() -> None:
    from artiplan.instances.size import MAX_PROBLEM_SIZE, task_size

    # 3000 joints: the affected facts alone are 9 M; derived orientations stay linear.
    limits = {e: BendLimits((None,) + (1,) * 2999, Grid(90), preset="rope", encoding=e)
              for e in ("bends", "derived")}
    small = task_size(Model.CONDITIONAL, Variant.EXACT, 3000, 90, limits["derived"])
    assert small < 100 * 3000 < MAX_PROBLEM_SIZE
    assert task_size(Model.CONDITIONAL, Variant.EXACT, 3000, 90, limits["bends"]) > 3000**2
