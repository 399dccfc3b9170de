"""``artiplan ros up|run|node``: the paper's architecture as ROS 2 nodes (extra ``ros``;
docs/ros.md). DDS discovery stays on this machine: ``ROS_AUTOMATIC_DISCOVERY_RANGE``
defaults to ``LOCALHOST``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from artiplan.errors import InputError


def add_parser(subparsers: Any) -> None:
    """Register ``ros`` and its commands."""
    parser = subparsers.add_parser(
        "ros", help="the robot as ROS 2 nodes: bring them up, run a task (extra 'ros')",
        description="World, perception, knowledge, planner and executive as ROS 2 nodes "
                    "under /artiplan (docs/ros.md).")
    commands = parser.add_subparsers(dest="ros_command", metavar="COMMAND", required=True)
    up = commands.add_parser("up", help="start every node, restart one that dies")
    from artiplan.robot.registry import BACKENDS
    from artiplan.robot.scene import PRESETS

    up.add_argument("--backend", default="kinematic", help=" or ".join(BACKENDS))
    up.add_argument("--preset", default="seven-stiff", help=" or ".join(PRESETS))
    up.add_argument("--planner", default="builtin", help="registered planner (default builtin)")
    up.add_argument("--model", default="conditional", help="basic or conditional")
    up.add_argument("--step", default="90", metavar="DEG", help="angle step δ (default 90)")
    up.add_argument("--seed", default="1", help="the task's seed (default 1)")
    up.add_argument("--noise", default="2", metavar="DEG",
                    help="kinematic tag noise σ (default 2)")
    up.add_argument("--slip", default="0", metavar="P", help="slip probability per grasp")
    up.add_argument("--perception", default="preset", metavar="tags|depth",
                    help="physics: perceive by the tags or by the depth camera (default: the "
                    "preset's, depth for the untagged three-loose)")
    up.add_argument("--depth-noise", default="1", metavar="SCALE",
                    help="the depth sensor's noise model scaled (default 1; 0: off)")
    up.add_argument("--camera-rate", default="0.5", metavar="HZ",
                    help="frames a second without being asked (default 0.5; 0: on demand only)")
    up.add_argument("--timeout", default="120", metavar="S",
                    help="wall-clock seconds a node waits for another before it gives up "
                         "(default 120)")
    up.add_argument("--bag", metavar="DIR", help="record every topic to a rosbag2 directory")
    up.set_defaults(func=run_up, end_without_teardown=True)
    run = commands.add_parser("run", help="send ExecuteTask, show progress, print the result")
    run.add_argument("--goal", metavar="DEG,…", help="goal orientations (default: the task's)")
    run.add_argument("--model", default="", help="basic or conditional (default: the nodes')")
    run.add_argument("--planner", default="", help="registered planner (default: the nodes')")
    run.add_argument("--wait", default="60", metavar="S", help="seconds to wait for the nodes")
    run.set_defaults(func=run_task, end_without_teardown=True)
    graph = commands.add_parser("graph", help="print the table of every topic, service and "
                                              "action; draw the node graph")
    graph.add_argument("-o", "--output", metavar="PNG", help="write the node graph picture")
    graph.set_defaults(func=run_graph)
    node = commands.add_parser("node", help="run one node (ros up does this)")
    node.add_argument("name", choices=["world", "perception", "knowledge", "planner",
                                       "executive", "recorder"])
    node.add_argument("--bag", metavar="DIR", help="the recorder's directory")
    node.add_argument("ros_args", nargs=argparse.REMAINDER,
                      help="--ros-args and ROS arguments (ros up passes the parameters)")
    node.set_defaults(func=run_node, end_without_teardown=True)


def _settings(args: argparse.Namespace) -> Any:
    from artiplan import values
    from artiplan.cli.values import checked
    from artiplan.ros.settings import Settings

    def number(text: str, option: str) -> float:
        try:
            return float(text)
        except ValueError:
            raise InputError(f"{option} must be a number, got {text!r}") from None

    slip = number(args.slip, "--slip")
    if not 0 <= slip <= 1:
        raise InputError(f"--slip must be in [0, 1], got {args.slip}")
    noise = number(args.noise, "--noise")
    if not noise >= 0:
        raise InputError(f"--noise must be ≥ 0, got {args.noise}")
    depth_noise = number(args.depth_noise, "--depth-noise")
    if not 0 <= depth_noise <= 100:
        raise InputError(f"--depth-noise must be in [0, 100], got {args.depth_noise}")
    if args.perception not in ("preset", "tags", "depth"):
        raise InputError(f"--perception must be tags or depth, got {args.perception!r}")
    rate = number(args.camera_rate, "--camera-rate")
    if not 0 <= rate <= 30:
        raise InputError(f"--camera-rate must be in [0, 30], got {args.camera_rate}")
    timeout = number(args.timeout, "--timeout")
    if not 0 < timeout <= 3600:
        raise InputError(f"--timeout must be in (0, 3600] seconds, got {args.timeout}")
    try:
        seed = int(args.seed)
    except ValueError:
        raise InputError(f"--seed must be an integer, got {args.seed!r}") from None
    step = int(checked(values.angle_step, args.step, "--step"))
    from artiplan.engines import registry

    if args.planner not in registry.PLANNERS:
        registry.create(args.planner)  # the usual one-line unknown-planner error
    return Settings(preset=args.preset, backend=args.backend, model=args.model, step=step,
                    planner=args.planner, seed=seed, noise_deg=noise, slip=slip,
                    perception=args.perception, depth_noise=depth_noise,
                    camera_rate=rate, timeout=timeout)


def run_up(args: argparse.Namespace) -> int:
    """``ros up``."""
    from artiplan.ros.up import UpConfig, bring_up, check_environment

    settings = _settings(args)
    bag = Path(args.bag) if args.bag else None
    if bag is not None and bag.exists():
        raise InputError(f"{bag}: the bag directory exists already")
    check_environment()
    return bring_up(UpConfig(settings, bag))


def run_task(args: argparse.Namespace) -> int:
    """``ros run``."""
    from artiplan.ros.client import Task, run_task
    from artiplan.ros.up import check_environment

    goal: tuple[float, ...] = ()
    if args.goal:
        try:
            goal = tuple(float(int(part)) for part in args.goal.split(","))
        except ValueError:
            raise InputError(f"--goal must be comma-separated whole degrees, "
                             f"got {args.goal!r}") from None
    try:
        wait = float(args.wait)
    except ValueError:
        raise InputError(f"--wait must be a number, got {args.wait!r}") from None
    check_environment()
    return run_task(Task(goal, args.model, args.planner, wait), sys.stdout)


def run_graph(args: argparse.Namespace) -> int:
    """``ros graph``: the interface table on stdout, the picture to ``--output``."""
    from artiplan.ros.graph import draw, table

    if args.output:
        draw(Path(args.output))
    print(table(), end="")
    return 0


def run_node(args: argparse.Namespace) -> int:
    """``ros node NAME``: one node in this process."""
    import importlib

    from artiplan.ros.up import check_environment

    ros_args = list(args.ros_args)
    if ros_args and ros_args[0] != "--ros-args":
        raise InputError(f"unexpected arguments {' '.join(ros_args)} (ROS arguments start "
                         "with --ros-args)")
    check_environment()
    if args.name == "recorder":
        if not args.bag:
            raise InputError("the recorder needs --bag DIR")
        from artiplan.ros.bag import main as record

        return record(Path(args.bag), ros_args)
    if args.name == "world" and "backend:=physics" in ros_args:
        from artiplan.physics.camera import use_headless_rendering

        use_headless_rendering()
    module = importlib.import_module(f"artiplan.ros.{args.name}")
    code: int = module.main(ros_args)
    return code
