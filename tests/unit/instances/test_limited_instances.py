"""Instances with joint limits: the generator keeps them, the file (version 2) round-trips,
and a limit that excludes the initial or goal configuration is one clear error."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.errors import InputError
from artiplan.formulations import Model
from artiplan.instances import Instance, generate_instance, load_instance
from artiplan.model.limits import LimitPreset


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
