"""``artiplan ros``: run the ROSPlan-style planning node (optional extra ``ros``).

The node keeps DDS discovery on this machine: ``ROS_AUTOMATIC_DISCOVERY_RANGE`` defaults
to ``LOCALHOST`` (these wheels ignore ``ROS_LOCALHOST_ONLY``).
"""

from __future__ import annotations

import argparse
import os
import time
from typing import Any

from artiplan.errors import InputError


def add_parser(subparsers: Any) -> None:
    """Register ``ros``."""
    parser = subparsers.add_parser(
        "ros",
        help="serve planning and dispatch over ROS 2 topics and services (extra 'ros')",
        description="Topics and services under /artiplan; see artiplan.robot.ros_node.",
    )
    parser.add_argument("--goal", required=True, metavar="DEG,…", help="goal orientations")
    parser.add_argument("--step", default="90", metavar="DEG", help="angle step (default 90)")
    from artiplan.formulations import Model

    models = " or ".join(m.value for m in Model.planar())
    parser.add_argument("--model", default="conditional", help=models)
    parser.add_argument("--link-length", default="0.2", metavar="M", help="metres (default 0.2)")
    parser.add_argument("--planner", default="builtin", help="registered planner")
    parser.add_argument("--duration", metavar="S", help="stop after S seconds (default: never)")
    parser.add_argument("--force", action="store_true",
                        help="an object beyond the robot loop's size limit (README, Limits)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Spin the node until interrupted (or ``--duration`` elapses)."""
    from artiplan import values
    from artiplan.cli.run import number
    from artiplan.cli.values import checked
    from artiplan.formulations import Model
    from artiplan.model import ArticulatedObject, Configuration, Grid
    from artiplan.robot.size import check_run_size

    grid = Grid(checked(values.angle_step, args.step, "--step"))
    try:
        goal_deg = [int(part) % 360 for part in args.goal.split(",")]
    except ValueError:
        raise InputError(
            f"--goal must be comma-separated whole degrees, got {args.goal!r}"
        ) from None
    goal = Configuration.from_degrees(goal_deg, grid)
    length = number(args.link_length, "--link-length")
    check_run_size(len(goal_deg), length, force=args.force)  # the node runs the loop's steps
    obj = ArticulatedObject.uniform(len(goal_deg), length, name="ros-object")
    duration = checked(values.seconds, args.duration, "--duration") if args.duration else None
    from artiplan.engines import registry

    if args.planner not in registry.PLANNERS:
        registry.create(args.planner)  # the usual one-line unknown-planner error
    try:
        import rclpy
        from rclpy.executors import ExternalShutdownException
    except ImportError as exc:
        raise InputError(f"ROS 2 is not available ({exc}); install the 'ros' extra") from None
    from artiplan.robot.ros_node import NodeConfig, make_node

    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    rclpy.init()
    node = make_node(NodeConfig(obj, grid, Model.parse(args.model), goal, args.planner))
    print(
        f"artiplan ros: node {node.get_name()} serving /artiplan/plan and /artiplan/dispatch",
        flush=True,
    )
    end = None if duration is None else time.monotonic() + duration
    try:
        while rclpy.ok() and (end is None or time.monotonic() < end):
            rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
