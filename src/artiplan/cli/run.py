"""``artiplan run``: the robot loop on a simulated dual-arm robot, or robustness trials.

One run writes ``trace.json``, ``execution.gif`` and ``final.png`` into the output
directory (all or nothing) and prints a one-line summary. With ``--trials N`` both models
(or the one ``--model`` names) run N seeded tasks per noise level of ``--noise a,b,…``,
and ``robustness.png`` (with ``robustness.csv``) plots success rate and final error
against σ.
"""

from __future__ import annotations

import argparse
import math
from typing import Any

from artiplan.errors import InputError

#: Planners preferred for trials, fastest first (the exact solver plans in microseconds).
TRIAL_PLANNERS = ("exact", "builtin")


def add_parser(subparsers: Any) -> None:
    """Register ``run``."""
    parser = subparsers.add_parser(
        "run",
        help="run the perceive-plan-dispatch-monitor loop on a simulated dual-arm robot",
        description=(
            "Execute a plan on a simulated articulated object with noisy perception and "
            "injected faults, replanning on mismatch. Nothing is written if anything fails."
        ),
    )
    add_run_options(parser)
    parser.add_argument(
        "--trials", metavar="N", help="robustness trials: N tasks per model and noise level"
    )
    parser.add_argument("-o", "--output", metavar="DIR", default="artiplan-run")
    parser.set_defaults(func=run)


def add_run_options(parser: argparse.ArgumentParser) -> None:
    """Options shared with ``demo``; numbers are read as text and checked in :func:`config`."""
    parser.add_argument(
        "--preset", default="seven-stiff", help="seven-stiff, three-loose or rope (docs/rope.md)"
    )
    parser.add_argument("--joints", metavar="N", help="links (default: the preset's; rope: k)")
    parser.add_argument(
        "--step", metavar="DEG", help="angle step δ (default 90; rope 15)"
    )
    parser.add_argument(
        "--goal-shape", metavar="NAME", help="rope: u, s, l, arc, circle or random (default s)"
    )
    parser.add_argument("--goal-file", metavar="FILE", help="rope: a JSON goal centreline")
    from artiplan.formulations import Model

    models = " or ".join(m.value for m in Model.planar())
    parser.add_argument("--model", help=f"{models} (default conditional; with --trials, both "
                        "unless one is named)")
    parser.add_argument(
        "--noise",
        metavar="SIGMA",
        default="2",
        help="perception noise σ in degrees of the kinematic backend's simulated tag sensor "
        "(default 2); the physics backend's camera does not use it (see --image-noise)",
    )
    parser.add_argument(
        "--image-noise",
        metavar="PIXEL[,BLUR]",
        help="physics backend: Gaussian noise σ in grey levels added to each camera frame, "
        "and optionally a Gaussian blur σ in pixels (default none)",
    )
    parser.add_argument(
        "--perception",
        metavar="MODE",
        help="physics backend: tags (ArUco tags in the colour image) or depth (the chain "
        "fitted to the depth camera's image); default tags, depth for an untagged preset "
        "(three-loose)",
    )
    parser.add_argument(
        "--depth-noise",
        metavar="SCALE",
        default="1",
        help="physics backend, depth perception: the depth sensor's noise model scaled "
        "(default 1, 0 = off; with --trials a list a,b,… is the robustness plot's axis)",
    )
    parser.add_argument("--slip", metavar="P", default="0.05", help="grasp-slip probability")
    parser.add_argument("--dropout", metavar="P", default="0", help="tag dropout probability")
    parser.add_argument("--actuation", metavar="DEG", default="1", help="actuation error σ")
    parser.add_argument("--failing-gripper", metavar="ARM", help="left or right: stops closing")
    parser.add_argument(
        "--gripper-fails-at", metavar="K", default="1", help="from action K on (default 1)"
    )
    parser.add_argument(
        "--max-replans", metavar="K", help="abort after K replans (default 5; rope 40)"
    )
    parser.add_argument("--seed", metavar="S", default="1", help="random seed (default 1)")
    parser.add_argument(
        "--planner", help="registered planner (default: builtin; for --trials: exact, the fastest)"
    )
    from artiplan.robot.registry import BACKENDS

    parser.add_argument(
        "--backend",
        default="kinematic",
        help=f"robot backend: {' or '.join(BACKENDS)} (default kinematic)",
    )
    parser.add_argument(
        "--lay-at",
        metavar="X,Y",
        help="lay the object's work at X,Y on the table, metres (default: where both arms reach)",
    )
    parser.add_argument("--force", action="store_true",
                        help="run an object beyond the size limit (docs/explanation/limits.md)")


def number(text: str, option: str, *, whole: bool = False, lo: float = 0.0) -> float:
    """``text`` as a finite number ≥ ``lo``; anything else is a one-line :class:`InputError`."""
    try:
        value = float(int(text)) if whole else float(text)
    except ValueError:
        kind = "a whole number" if whole else "a number"
        raise InputError(f"{option} must be {kind} ≥ {lo:g}, got {text!r}") from None
    if not value >= lo:  # also rejects nan
        raise InputError(f"{option} must be ≥ {lo:g}, got {text}")
    if not math.isfinite(value):
        raise InputError(f"{option} must be finite, got {text}")
    return value


def noise_levels(text: str, option: str = "--noise") -> list[float]:
    """``--noise`` (or ``option``) as a comma-separated list of values, each ≥ 0."""
    return [number(part.strip(), option) for part in text.split(",") if part.strip()] or [
        number(text, option)
    ]


def config(args: argparse.Namespace, noise: float, forced_slips: tuple[int, ...] = ()) -> Any:
    """The :class:`RunConfig` the options describe (validated before anything is written)."""

    from artiplan import values
    from artiplan.cli.values import checked
    from artiplan.formulations import Model, Variant
    from artiplan.instances.size import check_task_size
    from artiplan.robot.backend import Faults, PerceptionMode
    from artiplan.robot.loop import RunConfig
    from artiplan.robot.registry import BACKENDS
    from artiplan.robot.scene import JointKind, preset
    from artiplan.robot.size import check_run_size

    if args.backend not in BACKENDS:  # before anything runs, like every other option
        known = ", ".join(BACKENDS)
        raise InputError(f"unknown robot backend {args.backend!r} (known: {known})")

    chosen = preset(args.preset)
    if args.joints is not None:
        chosen = chosen.with_joints(int(number(args.joints, "--joints", whole=True, lo=1)))
    rope = chosen.kind is JointKind.FLEXIBLE
    step = checked(values.angle_step, args.step or ("15" if rope else "90"), "--step")
    model = Model.parse(args.model or "conditional")
    check_run_size(chosen.joints, chosen.link_length, force=args.force)
    # Every planning call regenerates the task's PDDL.
    check_task_size(model, Variant.EXACT, chosen.joints, step, force=args.force)
    slip = number(args.slip, "--slip")
    if slip > 1:
        raise InputError(f"--slip must be a probability in [0, 1], got {args.slip}")
    dropout = number(args.dropout, "--dropout")
    if dropout >= 1:
        raise InputError(f"--dropout must be a probability in [0, 1), got {args.dropout}")
    faults = Faults(
        actuation_deg=number(args.actuation, "--actuation"),
        slip=slip,
        forced_slips=forced_slips,
        failing_gripper=args.failing_gripper,
        gripper_fails_at=int(number(args.gripper_fails_at, "--gripper-fails-at", whole=True, lo=1)),
    )
    task = _rope_task(args, chosen, step) if rope else {}
    if not rope and (args.goal_shape or args.goal_file):
        raise InputError("--goal-shape and --goal-file are for the rope preset (--preset rope)")
    return RunConfig(
        **task,
        preset=chosen,
        step=step,
        model=model,
        noise_deg=noise,
        dropout=dropout,
        faults=faults,
        seed=int(number(args.seed, "--seed", whole=True)),
        **_replans(args.max_replans, rope),
        backend=args.backend,
        lay_at=_point(args.lay_at, "--lay-at") if args.lay_at is not None else None,
        image_noise=_image_noise(args.image_noise),
        perception=None if args.perception is None else PerceptionMode.parse(args.perception),
        depth_noise=noise_levels(args.depth_noise, "--depth-noise")[0],
    )


def _replans(text: str | None, rope: bool) -> dict[str, Any]:
    """``--max-replans`` as a RunConfig field; a rope run's default is its task's."""
    if rope and text is None:
        return {}
    return {"max_replans": int(number(text or "5", "--max-replans", whole=True))}


def _rope_task(args: argparse.Namespace, chosen: Any, step: int) -> dict[str, Any]:
    """The rope's start, goal configuration and goal centreline, from ``--goal-shape``
    (default ``s``; ``random`` draws from ``--seed``) or ``--goal-file``."""
    from pathlib import Path

    from artiplan.instances.rope_goals import GoalShape, goal_centreline, read_goal
    from artiplan.model import Grid
    from artiplan.robot.backend import BackendSetup
    from artiplan.robot.tasks import rope_limits, rope_task

    if args.backend != "physics":
        raise InputError("the rope preset runs in the physics backend (--backend physics)")
    length = chosen.joints * chosen.link_length
    if args.goal_file is not None:
        if args.goal_shape is not None:
            raise InputError("give --goal-shape or --goal-file, not both")
        line = read_goal(Path(args.goal_file))
    else:
        seed = int(number(args.seed, "--seed", whole=True))
        line = goal_centreline(GoalShape.parse(args.goal_shape or "s"), length, seed)
    initial, goal = rope_task(line, chosen.joints, Grid(step))
    BackendSetup(chosen, goal_line=tuple(line))  # checked like every other option
    limits = rope_limits()
    if args.max_replans is not None:
        limits.pop("max_replans")
    return {"initial": initial, "goal": goal, "goal_line": tuple(line), **limits}


def _image_noise(text: str | None) -> tuple[float, float]:
    if text is None:
        return (0.0, 0.0)
    parts = text.split(",")
    if len(parts) > 2:
        raise InputError(f"--image-noise takes PIXEL or PIXEL,BLUR, got {text!r}")
    pixel = number(parts[0], "--image-noise")
    blur = number(parts[1], "--image-noise") if len(parts) == 2 else 0.0
    return (pixel, blur)


def _point(text: str, option: str) -> tuple[float, float]:
    parts = text.split(",")
    if len(parts) != 2:
        raise InputError(f"{option} takes X,Y in metres, got {text!r}")
    from artiplan import values
    from artiplan.cli.values import checked

    x, y = (checked(values.finite, part, option) for part in parts)
    return (x, y)


def write_run(result: Any, workspace: Any, directory: Any) -> list[str]:
    """``trace.json``, the execution (``execution.mp4`` when the backend rendered camera
    pictures, else ``execution.gif``) and ``final.png`` of one run into ``directory``;
    the names written."""
    import json

    from artiplan.render.animation import execution_gif
    from artiplan.render.pictures import outcome_png

    (directory / "trace.json").write_text(
        json.dumps(result.trace, indent=1, ensure_ascii=False) + "\n", encoding="utf-8"
    )
    if any(frame.picture is not None for frame in result.frames):
        from artiplan.render.video import execution_mp4

        execution_mp4(result.frames, directory / "execution.mp4", directory / "final.png")
        return ["trace.json", "execution.mp4", "final.png"]
    execution_gif(result.obj, result.frames, result.goal, workspace, directory / "execution.gif")
    verdict = "goal reached" if result.success else f"failed: {result.reason}"
    outcome_png(
        result.obj,
        result.start,
        result.goal,
        result.final,
        workspace=workspace,
        path=directory / "final.png",
        title=f"{result.obj.name}: {verdict}; final error {result.final_error_deg:.1f}°",
    )
    return ["trace.json", "execution.gif", "final.png"]


def summary(result: Any) -> str:
    """The one-line summary printed after a run."""
    state = "yes" if result.success else f"no ({result.reason})"
    line = (
        f"success: {state}; actions: {result.actions}; replans: {result.replans}; "
        f"final error: {result.final_error_deg:.1f}°"
    )
    shape = result.trace["summary"].get("shape")
    if shape:  # a rope: the shape error of the cable against the goal centreline
        verdict = "below" if shape["success"] else "not below"
        line += (
            f"; shape error {shape['error_cm']:.1f} cm ({verdict} 5 cm; "
            f"{shape['mean_point_cm']:.1f} cm a feature point)"
        )
    return line


def _trials(args: argparse.Namespace) -> int:
    from artiplan.engines import registry
    from artiplan.fileio import staged_directory
    from artiplan.formulations import Model
    from artiplan.render.robustness import robustness_png
    from artiplan.robot.trials import NoiseAxis, run_trials

    trials = int(number(args.trials, "--trials", whole=True, lo=1))
    noises = noise_levels(args.noise)
    scales = noise_levels(args.depth_noise, "--depth-noise")
    base = config(args, noises[0])
    # A physics run perceiving by depth ignores σ: its noise axis is the depth sensor's.
    axis = NoiseAxis.TAG_SIGMA
    if base.backend != "kinematic" and _perceives_by_depth(base):
        axis, noises = NoiseAxis.DEPTH_SCALE, scales
    name = args.planner or next((p for p in TRIAL_PLANNERS if p in registry.PLANNERS), "builtin")
    planner = registry.create(name)
    models = Model.planar() if args.model is None else (Model.parse(args.model),)
    rows = run_trials(base, planner, noises, trials, models=models, axis=axis)
    with staged_directory(args.output) as stage:
        lines = [",".join(rows[0].to_dict())]
        lines += [",".join(str(v) for v in row.to_dict().values()) for row in rows]
        (stage / "robustness.csv").write_text("\n".join(lines) + "\n", encoding="utf-8")
        title = (
            f"{base.preset.name} ({base.preset.joints} links), δ = {base.step}°, "
            f"slip {base.faults.slip:g}, {trials} tasks per point, planner: {planner.name}"
        )
        robustness_png(rows, stage / "robustness.png", title)
    for row in rows:
        d = row.to_dict()
        print(
            f"{d['model']:>11} {axis.value}={row.noise_deg:<4g} "
            f"success {100 * row.success_rate:5.1f}%  "
            f"median error {d['median_error_deg']:6.2f}°  mean replans {d['mean_replans']}"
        )
    print(f"{args.output}/: robustness.png robustness.csv (planner {planner.name})")
    return 0


def _perceives_by_depth(cfg: Any) -> bool:
    from artiplan.robot.backend import PerceptionMode

    if cfg.perception is not None:
        return bool(cfg.perception is PerceptionMode.DEPTH)
    return not cfg.preset.tagged


def run(args: argparse.Namespace) -> int:
    """One run (or ``--trials``); prints the summary."""
    if args.trials is not None:
        return _trials(args)
    from artiplan.engines import registry
    from artiplan.fileio import staged_directory
    from artiplan.robot.loop import run_loop

    noises = noise_levels(args.noise)
    if len(noises) != 1 or len(noise_levels(args.depth_noise, "--depth-noise")) != 1:
        raise InputError("--noise and --depth-noise take one value unless --trials is given")
    cfg = config(args, noises[0])
    planner = registry.create(args.planner or "builtin")
    result = run_loop(cfg, planner)
    with staged_directory(args.output) as stage:
        written = write_run(result, cfg.workspace, stage)
    print(summary(result))
    print(f"{args.output}/: {' '.join(written)}")
    return 0 if result.success else 1
