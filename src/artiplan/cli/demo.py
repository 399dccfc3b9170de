"""``artiplan demo``: the robot loop on the paper's 7-link object at 90°, end to end.

The built-in planner plans from the perceived scene (each plan validated), the dual-arm
robot executes it with perception noise and one injected grasp slip, the monitor sees the
mismatch and replans, and the run reaches the goal. ``artiplan-demo/`` receives
``execution.gif``, ``final.png``, ``trace.json``, and the first task's ``domain.pddl``,
``problem.pddl`` and ``plan.ipc`` (all or nothing).
"""

from __future__ import annotations

import argparse
import time
from typing import Any

#: The demo task: seven 20 cm links with stiff joints, 90° steps, the conditional model;
#: seed 28 draws a 7-step task, and the slip is injected on the 2nd action.
PRESET, STEP, SEED, NOISE_DEG, SLIP_ON_ACTION = "seven-stiff", 90, 28, 2.0, 2
#: With ``--physics`` (docs/explanation/physics.md): seed 4 draws a 4-step task the two UR10s reach;
#: the camera's own error replaces the simulated σ.
PHYSICS_SEED = 4


def add_parser(subparsers: Any) -> None:
    """Register ``demo``."""
    parser = subparsers.add_parser(
        "demo",
        help="the robot loop on the 7-link object: plan, execute with a slip, replan, reach",
    )
    parser.add_argument("-o", "--output", default="artiplan-demo", metavar="DIR",
                        help="output directory, written all or nothing (default artiplan-demo)")
    parser.add_argument("--planner", default="builtin", help="registered planner (default builtin)")
    parser.add_argument(
        "--physics",
        action="store_true",
        help="in MuJoCo with two UR10 arms and camera perception (writes execution.mp4)",
    )
    parser.add_argument(
        "--perception",
        default="tags",
        metavar="MODE",
        help="with --physics: tags (default) or depth (the chain fitted to the depth image)",
    )
    parser.set_defaults(func=run)


def _first_task(result: Any, model: Any) -> tuple[Any, list[str]]:
    """The instance and plan of the loop's first planning call."""
    from artiplan.formulations import Variant
    from artiplan.instances import Instance
    from artiplan.robot.events import PlanEvent

    plan = next(e for e in result.events if isinstance(e, PlanEvent))
    instance = Instance(
        name=plan.problem,
        obj=result.obj,
        grid=plan.initial.grid,
        initial=plan.initial,
        goal=result.goal,
        model=model,
        variant=Variant.EXACT,
    )
    return instance, [str(step) for step in plan.steps or ()]


def _report(events: Any) -> None:
    """One line per plan, action and replan."""
    from artiplan.robot.events import ActionEvent, PlanEvent, ReplanEvent

    for event in events:
        if isinstance(event, PlanEvent):
            valid = "validated" if event.valid else "NOT validated"
            print(f"plan ({event.planner}, {len(event.steps or ())} steps, {valid})")
        elif isinstance(event, ActionEvent):
            verdict = "as expected" if event.match else "MISMATCH"
            outcome = event.execution.outcome.value
            print(f"  {event.number:2d}. {event.dispatch.manipulation}: {outcome}, {verdict}")
        elif isinstance(event, ReplanEvent):
            print(f"  replan {event.number}: {event.reason}")


def run(args: argparse.Namespace) -> int:
    """Run the demo; prints the plan, every action and the summary."""
    from artiplan.cli.run import summary, write_run
    from artiplan.engines import registry
    from artiplan.fileio import staged_directory
    from artiplan.formulations import Model, formulation
    from artiplan.robot.backend import Faults, PerceptionMode
    from artiplan.robot.loop import RunConfig, run_loop
    from artiplan.robot.scene import preset

    start = time.perf_counter()
    config = RunConfig(
        preset(PRESET),
        step=STEP,
        model=Model.CONDITIONAL,
        noise_deg=0.0 if args.physics else NOISE_DEG,
        faults=Faults(slip=0.0, forced_slips=(SLIP_ON_ACTION,)),
        seed=PHYSICS_SEED if args.physics else SEED,
        validate_plans=True,
        backend="physics" if args.physics else "kinematic",
        perception=PerceptionMode.parse(args.perception) if args.physics else None,
    )
    planner = registry.create(args.planner)
    result = run_loop(config, planner)
    instance, steps = _first_task(result, config.model)
    with staged_directory(args.output) as stage:
        written = write_run(result, config.workspace, stage)
        made = formulation(instance.model, instance.variant)
        (stage / "domain.pddl").write_text(made.domain_text(), encoding="utf-8")
        (stage / "problem.pddl").write_text(made.problem_text(instance), encoding="utf-8")
        (stage / "plan.ipc").write_text("\n".join(steps) + "\n", encoding="utf-8")
    camera = "depth camera, chain fit" if args.perception == "depth" else "camera + ArUco tags"
    sensing = camera if args.physics else f"perception σ = {NOISE_DEG:g}°"
    print(
        f"object: {PRESET} ({result.obj.joints} × {result.obj.lengths[0] * 100:.0f} cm links), "
        f"δ = {STEP}°, conditional model, backend {config.backend}, {sensing}, "
        f"slip injected on action {SLIP_ON_ACTION}"
    )
    print(f"initial (deg): {list(result.initial.degrees())}")
    print(f"goal    (deg): {list(result.goal.degrees())}")
    _report(result.events)
    print(summary(result))
    wall = time.perf_counter() - start
    print(f"{args.output}/: {' '.join(written)} domain.pddl problem.pddl plan.ipc")
    print(f"demo wall time: {wall:.1f} s")
    if not args.physics:
        print("in physics (MuJoCo, two UR10 arms, camera): artiplan demo --physics")
    return 0 if result.success and result.replans >= 1 else 1
