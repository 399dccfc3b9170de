"""3D instances: the seeded generator, the versioned JSON file, and ``artiplan generate``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.errors import InputError
from artiplan.formulations import Model
from artiplan.instances import (
    SpatialInstance,
    generate_spatial_instance,
    load_task,
    write_instance_files,
)
from artiplan.instances.spatial import spatial_from_json


def _files(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for p in root.rglob("*"))


def test_same_seed_same_bytes_and_the_same_task_in_both_models(tmp_path: Path) -> None:
    a = generate_spatial_instance(Model.BASIC3D, 5, 4)
    b = generate_spatial_instance(Model.CONDITIONAL3D, 5, 4)
    assert (a.initial, a.goal) == (b.initial, b.goal)
    assert a.initial != a.goal
    assert a.name == "basic3d-j05-s090-seed4"
    write_instance_files(a, tmp_path / "one")
    write_instance_files(generate_spatial_instance(Model.BASIC3D, 5, 4), tmp_path / "two")
    for name in ("domain.pddl", "problem.pddl", "instance.json"):
        assert (tmp_path / "one" / name).read_bytes() == (tmp_path / "two" / name).read_bytes()
    assert generate_spatial_instance(Model.BASIC3D, 5, 5).initial != a.initial


def test_json_round_trip_through_load_task(tmp_path: Path) -> None:
    instance = generate_spatial_instance(Model.CONDITIONAL3D, 3, 2)
    write_instance_files(instance, tmp_path / "t")
    loaded = load_task(tmp_path / "t" / "instance.json")
    assert isinstance(loaded, SpatialInstance)
    assert loaded == instance
    document = json.loads(instance.to_json())
    assert (document["format"], document["version"], document["step"]) == (
        "artiplan-instance-3d", 1, 90)
    assert document["initial"]["orientations"] == list(instance.initial.names())
    assert '"orientations": ["' in instance.to_json()  # one configuration, one line


def _document(**changes: object) -> str:
    document = json.loads(generate_spatial_instance(Model.BASIC3D, 2, 1).to_json())
    for dotted, value in changes.items():
        table = document
        *path, last = dotted.split("__")
        for key in path:
            table = table[key]
        table[last] = value
    return json.dumps(document)


@pytest.mark.parametrize(("changes", "message"), [
    ({"step": 60}, "need --step 90"),
    ({"version": 2}, "unsupported 3D instance version 2"),
    ({"model": "basic"}, "unknown 3D model"),
    ({"initial__orientations": ["px-py", "px-px"]}, "initial.orientations: 'px-px' is not"),
    ({"goal__joint_rotations": ["px-py", "px-py"]}, "goal.joint_rotations disagree"),
    ({"initial__orientations": ["px-py"], "initial__joint_rotations": ["px-py"]},
     "initial configuration has 1 links"),
])
def test_malformed_files_name_the_file_and_the_cause(changes: dict[str, object],
                                                      message: str) -> None:
    with pytest.raises(InputError, match=message) as caught:
        spatial_from_json(_document(**changes), "task.json")
    assert caught.value.file == "task.json"


def test_generate_a_3d_task(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "task"
    assert main(["generate", "conditional3d", "--joints", "4", "--seed", "3", "-o",
                 str(out)]) == 0
    assert _files(out) == ["domain.pddl", "instance.json", "problem.pddl"]
    assert "conditional3d-j04-s090-seed3" in capsys.readouterr().out
    again = tmp_path / "again"
    assert main(["generate", "--from", str(out / "instance.json"), "-o", str(again)]) == 0
    assert (again / "problem.pddl").read_bytes() == (out / "problem.pddl").read_bytes()


@pytest.mark.parametrize(("argv", "message"), [
    (["basic3d", "--joints", "3", "--step", "60"], "the 3D models need --step 90"),
    (["conditional3d", "--joints", "3", "--variant", "paper"], "--variant does not apply"),
    (["basic3d", "--joints", "0"], "at least 1"),
])
def test_bad_3d_requests_are_one_line_exit_2_no_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    out = tmp_path / "task"
    assert main(["generate", *argv, "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err
    assert len(err.strip().splitlines()) == 1
    assert not out.exists()
