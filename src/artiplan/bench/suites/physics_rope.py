"""The ``rope`` part of ``artiplan bench physics`` (docs/rope.md): the robot loop laying
a real cable into goal shapes, per abstraction size k and model.

Each run is ``artiplan run --backend physics --preset rope`` for one goal: the named
shapes and random smooth ones whose seeds are drawn from a fixed hidden generator
(``random.Random(HIDDEN)``: nobody tuned anything on them). Success is the shape error
below 5 cm (Yu et al.) at the end of the run.
"""

from __future__ import annotations

import random
import statistics
import time
from collections.abc import Sequence
from typing import Any, TextIO

#: The generator of the random goals' seeds.
HIDDEN = 20260421
#: δ per abstraction size: the finest grid whose optimal plans stay quick to find, and
#: whose quantisation (δ/2 per link) stays under the success threshold.
STEPS = {5: 15, 10: 15, 20: 15}


def goal_list(named: Sequence[str], randoms: int) -> list[tuple[str, int]]:
    """The (shape, seed) pairs of a table: the named shapes, then ``randoms`` random ones."""
    rng = random.Random(HIDDEN)
    return [(name, 1) for name in named] + [("random", rng.randrange(1, 10**6))
                                            for _ in range(randoms)]


def run_one(links: int, model: str, shape: str, seed: int) -> dict[str, Any]:
    """One run of the loop; its shape error, actions, replans and wall time."""
    from artiplan.engines import registry
    from artiplan.formulations import Model
    from artiplan.instances.rope_goals import GoalShape, goal_centreline
    from artiplan.model import Grid
    from artiplan.robot.backend import Faults
    from artiplan.robot.loop import RunConfig, run_loop
    from artiplan.robot.scene import preset
    from artiplan.robot.tasks import rope_limits, rope_task

    chosen = preset("rope").with_joints(links)
    step = STEPS.get(links, 15)
    line = goal_centreline(GoalShape.parse(shape), chosen.joints * chosen.link_length, seed)
    initial, goal = rope_task(line, links, Grid(step))
    config = RunConfig(
        chosen, step=step, model=Model.parse(model), noise_deg=0.0, seed=seed,
        faults=Faults(slip=0.0), backend="physics", record_frames=False, **rope_limits(),
        initial=initial, goal=goal, goal_line=tuple(line),
    )
    wall = time.perf_counter()
    result = run_loop(config, registry.create("exact"))
    shape_error: Any = result.trace["summary"]
    error = shape_error.get("shape", {})
    return {
        "error_cm": float(error.get("error_cm", float("nan"))),
        "mean_point_cm": float(error.get("mean_point_cm", float("nan"))),
        "success": bool(error.get("success", False)),
        "actions": result.actions,
        "replans": result.replans,
        "wall_s": time.perf_counter() - wall,
        "reason": result.reason or "goal reached",
    }


def rope_rows(
    links: Sequence[int], models: Sequence[str], goals: list[tuple[str, int]], log: TextIO
) -> list[list[str]]:
    """One row per (k, model): success, median error, mean per-point error, actions, wall."""
    rows = []
    for k in links:
        for model in models:
            runs = []
            for shape, seed in goals:
                run = run_one(k, model, shape, seed)
                log.write(f"rope k={k} {model} {shape} seed {seed}: {run}\n")
                log.flush()
                runs.append(run)
            wins = sum(r["success"] for r in runs)
            rows.append([
                str(k), model, f"{wins}/{len(runs)}", f"{100 * wins / max(1, len(runs)):.0f} %",
                f"{statistics.median(r['error_cm'] for r in runs):.1f} cm",
                f"{statistics.median(r['mean_point_cm'] for r in runs):.1f} cm",
                f"{statistics.median(r['actions'] for r in runs):g}",
                f"{statistics.median(r['wall_s'] for r in runs):.0f} s",
            ])
    return rows


ROPE_HEADER = ["k", "model", "success", "rate", "median error", "median mean per-point error",
               "median actions", "median wall per run"]
