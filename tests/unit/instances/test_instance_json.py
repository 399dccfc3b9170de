"""The instance file: exact round trip, versioning, and one clear error per malformed file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from artiplan.errors import InputError
from artiplan.formulations import Model, Variant
from artiplan.instances import Instance, generate_instance, load_instance, save_instance


@settings(max_examples=40, deadline=None)
@given(
    model=st.sampled_from(list(Model.planar())),
    variant=st.sampled_from(list(Variant)),
    joints=st.integers(1, 8),
    step=st.sampled_from([10, 30, 45, 60, 90, 120, 180, 360]),
    seed=st.integers(0, 2**32),
)
def test_round_trip_is_exact(
    model: Model, variant: Variant, joints: int, step: int, seed: int
) -> None:
    inst = generate_instance(model, joints, step, seed, variant)
    text = inst.to_json()
    again = Instance.from_json(text)
    assert again == inst
    assert again.to_json() == text


def test_file_format_fields(tmp_path: Path) -> None:
    inst = generate_instance(Model.BASIC, 3, 60, seed=5)
    path = tmp_path / "i.json"
    save_instance(inst, path)
    document = json.loads(path.read_text())
    assert document["format"] == "artiplan-instance" and document["version"] == 1
    assert document["initial"]["orientations"] == list(inst.initial.degrees())
    assert document["initial"]["joint_angles"] == list(inst.initial.relative_degrees())
    assert load_instance(path) == inst


def _broken(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "instance.json"
    path.write_text(text)
    return path


def test_malformed_json_names_file_and_line(tmp_path: Path) -> None:
    path = _broken(tmp_path, '{\n  "format": "artiplan-instance",\n  "version": 1,,\n}\n')
    with pytest.raises(InputError) as info:
        load_instance(path)
    assert info.value.file == str(path) and info.value.line == 3
    assert str(info.value).startswith(f"{path}:3: malformed JSON")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: d.update(version=3), "unsupported instance version 3"),
        (lambda d: d.update(format="other"), "not an artiplan instance"),
        (lambda d: d.update(step=7), "does not divide 360"),
        (lambda d: d.update(model="fancy"), "unknown model 'fancy'"),
        (lambda d: d.pop("goal"), "missing field goal"),
        (lambda d: d["initial"].update(orientations=[45, 0, 0]), "not on the 90-degree grid"),
        (lambda d: d["initial"].update(joint_angles=[0, 0, 0]), "disagree"),
        (lambda d: d["object"].update(lengths=[0.2, -1, 0.2]), "positive length"),
        (lambda d: d.update(goal={"orientations": [0, 90]}), "goal configuration has 2 links"),
    ],
)
def test_schema_errors_name_the_file(tmp_path: Path, edit: object, message: str) -> None:
    document = json.loads(generate_instance(Model.CONDITIONAL, 3, 90, seed=1).to_json())
    edit(document)  # type: ignore[operator]
    path = _broken(tmp_path, json.dumps(document))
    with pytest.raises(InputError, match=message) as info:
        load_instance(path)
    assert info.value.file == str(path)


def test_missing_file_is_an_input_error(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        load_instance(tmp_path / "absent.json")
