"""``artiplan draw INSTANCE.json [--plan PLAN] -o DIR``: pictures of a 3D task.

Writes ``DIR/shapes.png`` (initial and goal side by side, matplotlib 3D) and, with
``--plan``, ``DIR/plan.gif`` (the plan step by step). The plan is validated against the instance's
PDDL first; an invalid plan is bad input (exit 2) and nothing is written.
"""

from __future__ import annotations

import argparse
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register ``draw``."""
    parser = subparsers.add_parser(
        "draw",
        help="draw a 3D task (initial and goal) and, with --plan, its plan as a GIF",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("task", metavar="INSTANCE.json", help="a 3D instance file")
    parser.add_argument("--plan", metavar="PLAN", help="a plan file for the task (IPC form)")
    parser.add_argument("-o", "--output", metavar="DIR", required=True, help="output directory")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Draw; prints the files written."""
    from artiplan.errors import InputError
    from artiplan.fileio import staged_directory
    from artiplan.formulations import spatial_formulation
    from artiplan.instances import SpatialInstance, load_task, task_texts
    from artiplan.pddl.parser import parse_domain, parse_problem
    from artiplan.render.spatial import plan_gif, shapes_png
    from artiplan.validate import validate
    from artiplan.validate.planfile import load_plan

    instance = load_task(args.task)
    if not isinstance(instance, SpatialInstance):
        raise InputError("artiplan draw takes 3D instances (planar tasks are drawn by "
                         "artiplan run)", file=args.task)
    plan = load_plan(args.plan) if args.plan is not None else None
    if plan is not None:
        domain_text, problem_text = task_texts(instance)
        domain = parse_domain(domain_text, f"{args.task} (domain)")
        report = validate(domain, parse_problem(problem_text, f"{args.task} (problem)", domain),
                          plan)
        if not report.valid:
            first = report.to_text().strip().splitlines()[0]
            raise InputError(f"the plan does not solve the task: {first}", file=args.plan)
    written = ["shapes.png"]
    with staged_directory(args.output) as stage:
        shapes_png(instance.obj, instance.initial, instance.goal, stage / "shapes.png",
                           instance.name)
        if plan is not None:
            made = spatial_formulation(instance.model)
            turns = [(made.physical_turn(instance.obj, step), str(step)) for step in plan]
            frames = plan_gif(instance.obj, instance.initial, instance.goal, turns,
                              stage / "plan.gif")
            written.append(f"plan.gif ({frames} frames)")
    print(f"wrote {args.output}/: {', '.join(written)}")
    return 0
