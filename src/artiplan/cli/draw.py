"""``artiplan draw INSTANCE.json [--plan PLAN] -o DIR``: pictures of a task, planar or 3D.

Writes ``DIR/shapes.png`` (initial and goal side by side: for a planar task on axes fitted
to the object, so that a 2 m rope is as legible as a 60 cm chain; for a 3D task in
matplotlib 3D) and, with ``--plan``, ``DIR/plan.gif`` (the plan step by step). The plan is
validated against the instance's PDDL first; an invalid plan is bad input (exit 2) and
nothing is written.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from artiplan.instances import Instance, SpatialInstance
    from artiplan.plan import Plan


def add_parser(subparsers: Any) -> None:
    """Register ``draw``."""
    parser = subparsers.add_parser(
        "draw",
        help="draw a task (initial and goal) and, with --plan, its plan as a GIF",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("task", metavar="INSTANCE.json", help="an instance file (planar or 3D)")
    parser.add_argument("--plan", metavar="PLAN", help="a plan file for the task (IPC form)")
    parser.add_argument("-o", "--output", metavar="DIR", required=True, help="output directory")
    parser.set_defaults(func=run)


def _planar(instance: Instance, plan: Plan | None, stage: Path) -> int | None:
    from artiplan.formulations import formulation_of
    from artiplan.render.chains import plan_gif, plan_poses, shapes_png

    limits = "free joints" if instance.limits is None else f"{instance.limits.preset} limits"
    title = (f"{instance.name}: {instance.obj.joints} links, δ = {instance.grid.step}°, "
             f"{limits}")
    shapes_png(instance.obj, instance.initial, instance.goal, stage / "shapes.png", title)
    if plan is None:
        return None
    steps = list(plan)
    poses = plan_poses(formulation_of(instance), instance.obj, instance.initial, steps)
    return plan_gif(poses, instance.goal, instance.obj, stage / "plan.gif",
                    captions=["initial", *(str(step) for step in steps)])


def _spatial(instance: SpatialInstance, plan: Plan | None, stage: Path) -> int | None:
    from artiplan.formulations import spatial_formulation
    from artiplan.render.spatial import plan_gif, shapes_png

    shapes_png(instance.obj, instance.initial, instance.goal, stage / "shapes.png",
               instance.name)
    if plan is None:
        return None
    made = spatial_formulation(instance.model)
    turns = [(made.physical_turn(instance.obj, step), str(step)) for step in plan]
    return plan_gif(instance.obj, instance.initial, instance.goal, turns, stage / "plan.gif")


def run(args: argparse.Namespace) -> int:
    """Draw; prints the files written."""
    from artiplan.errors import InputError
    from artiplan.fileio import staged_directory
    from artiplan.instances import SpatialInstance, load_task, task_texts
    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.validate import validate
    from artiplan.validate.planfile import load_plan

    instance = load_task(args.task)
    plan = load_plan(args.plan) if args.plan is not None else None
    if plan is not None:
        domain_text, problem_text = task_texts(instance)
        domain = parse_domain(domain_text, f"{args.task} (domain)")
        report = validate(domain, parse_problem(problem_text, f"{args.task} (problem)", domain),
                          plan)
        if not report.valid:
            first = report.to_text().strip().splitlines()[0]
            raise InputError(f"the plan does not solve the task: {first}", file=args.plan)
    with staged_directory(args.output) as stage:
        if isinstance(instance, SpatialInstance):
            frames = _spatial(instance, plan, stage)
        else:
            frames = _planar(instance, plan, stage)
    written = ["shapes.png", *([] if frames is None else [f"plan.gif ({frames} frames)"])]
    print(f"wrote {args.output}/: {', '.join(written)}")
    return 0
