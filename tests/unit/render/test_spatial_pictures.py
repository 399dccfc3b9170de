"""3D pictures: initial and goal side by side, the plan's frames and GIF, ``artiplan draw``."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from artiplan.cli.main import main
from artiplan.exact.spatial import SpatialOptimum, spatial_optimum
from artiplan.formulations import Model, spatial_formulation
from artiplan.instances import (
    SpatialInstance,
    generate_instance,
    generate_spatial_instance,
    write_instance_files,
)
from artiplan.model import SpatialTurn
from artiplan.render.spatial import Pose3, plan_frames, plan_gif, shapes_png


def _turns(model: Model, joints: int, seed: int
           ) -> tuple[SpatialInstance, SpatialOptimum, list[tuple[SpatialTurn, str]]]:
    instance = generate_spatial_instance(model, joints, seed)
    optimum = spatial_optimum(instance)
    assert optimum is not None
    made = spatial_formulation(model)
    return instance, optimum, [(made.physical_turn(instance.obj, s), str(s))
                               for s in optimum.plan]


def test_configurations_png(tmp_path: Path) -> None:
    instance = generate_spatial_instance(Model.CONDITIONAL3D, 5, 1)
    path = tmp_path / "c.png"
    shapes_png(instance.obj, instance.initial, instance.goal, path, instance.name)
    with Image.open(path) as image:
        assert image.format == "PNG"
        assert image.size == (990, 522)
        pixels = np.asarray(image.convert("RGB"))
    assert (pixels.min(axis=2) < 100).mean() > 0.005  # dark chain and labels were drawn


@pytest.mark.parametrize("model", list(Model.spatial_models()))
def test_the_last_frame_is_the_goal_where_the_held_sides_left_it(model: Model) -> None:
    instance, optimum, turns = _turns(model, 4, 2)
    frames = plan_frames(instance.obj, instance.initial, turns)
    assert len(frames) == 2 + 3 * optimum.length
    goal = Pose3.of(instance.obj, instance.goal)
    end = frames[-1].pose
    assert np.allclose(end.points - end.points[0], goal.points - goal.points[0], atol=1e-9)
    assert np.allclose(end.normals, goal.normals, atol=1e-9)
    # Each turn keeps its held side still: the pivot joint never moves during a turn.
    for before, after in itertools.pairwise(frames):
        if after.turn is not None:
            pivot = after.turn.joint - 1
            assert np.allclose(before.pose.points[pivot], after.pose.points[pivot])


def test_plan_gif(tmp_path: Path) -> None:
    instance, optimum, turns = _turns(Model.BASIC3D, 2, 1)
    path = tmp_path / "plan.gif"
    count = plan_gif(instance.obj, instance.initial, instance.goal, turns, path)
    with Image.open(path) as image:
        assert image.format == "GIF"
        assert image.n_frames == count == 2 + 3 * optimum.length


def test_draw_writes_the_pictures_and_refuses_bad_input(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    instance, optimum, _ = _turns(Model.CONDITIONAL3D, 2, 3)
    folder = write_instance_files(instance, tmp_path / "task")
    plan = tmp_path / "plan.ipc"
    plan.write_text(optimum.plan.to_ipc())
    out = tmp_path / "pics"
    assert main(["draw", str(folder / "instance.json"), "--plan", str(plan), "-o",
                 str(out)]) == 0
    assert sorted(p.name for p in out.iterdir()) == ["plan.gif", "shapes.png"]
    capsys.readouterr()
    plan.write_text(optimum.plan.to_ipc().splitlines()[0] + "\n")  # one step short
    assert main(["draw", str(folder / "instance.json"), "--plan", str(plan), "-o",
                 str(tmp_path / "none")]) == 2
    err = capsys.readouterr().err
    assert "the plan does not solve the task" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "none").exists()
    # The same command draws planar tasks (README, "Ropes"), with the same file names.
    planar = write_instance_files(generate_instance(Model.BASIC, 2, 90, 1), tmp_path / "flat")
    assert main(["draw", str(planar / "instance.json"), "-o", str(tmp_path / "flat-pics")]) == 0
    assert sorted(p.name for p in (tmp_path / "flat-pics").iterdir()) == ["shapes.png"]
