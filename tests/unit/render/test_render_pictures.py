"""Rendering: the execution GIF has one frame per recorded frame, the pictures are PNGs,
and the robustness plot draws both models."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from artiplan.engines import registry
from artiplan.formulations import Model
from artiplan.render.animation import execution_gif
from artiplan.render.pictures import configuration_png, outcome_png
from artiplan.render.robustness import robustness_png
from artiplan.robot.backend import Faults
from artiplan.robot.loop import RunConfig, run_loop
from artiplan.robot.scene import Workspace, preset
from artiplan.robot.trials import TrialRow


def test_execution_gif_and_final_png(tmp_path: Path) -> None:
    config = RunConfig(preset("three-loose"), seed=4, faults=Faults(forced_slips=(1,)))
    result = run_loop(config, registry.create("exact"))
    gif = tmp_path / "execution.gif"
    count = execution_gif(result.obj, result.frames, result.goal, Workspace(), gif)
    with Image.open(gif) as image:
        assert image.format == "GIF"
        assert image.n_frames == count == len(result.frames) > 5
    png = tmp_path / "final.png"
    outcome_png(
        result.obj,
        result.start,
        result.goal,
        result.final,
        workspace=Workspace(),
        path=png,
        title="t",
    )
    with Image.open(png) as image:
        assert image.format == "PNG" and image.size[0] > 300


def test_configuration_png(tmp_path: Path) -> None:
    obj = preset("seven-stiff").object()
    config = RunConfig(preset("seven-stiff"), seed=1, record_frames=False)
    result = run_loop(config, registry.create("exact"))
    path = tmp_path / "object.png"
    configuration_png(obj, result.start, Workspace(), path)
    assert path.stat().st_size > 5000


def test_robustness_png_draws_both_models(tmp_path: Path) -> None:
    rows = [
        TrialRow(model, noise, 10, 10 - int(noise), noise, noise, 0.5, 0)
        for model in Model.planar()
        for noise in (0.0, 2.0, 4.0)
    ]
    path = tmp_path / "robustness.png"
    robustness_png(rows, path, "test")
    with Image.open(path) as image:
        assert image.format == "PNG"
        # the two curves have distinct colours: blue and red pixels are both present
        pixels = np.asarray(image.convert("RGB")).reshape(-1, 3)
        colours = {tuple(int(c) for c in pixel) for pixel in np.unique(pixels, axis=0)}
    assert any(r < 80 and b > 150 for r, _, b in colours)
    assert any(r > 180 and g < 80 and b < 80 for r, g, b in colours)
