"""``artiplan bench ros``: the same trials through the ROS 2 nodes and through the
in-process loop, in one run.

For each seed, the in-process loop (:func:`artiplan.robot.loop.run_loop`) runs the task,
then ``artiplan ros up`` brings the five nodes up for the same seed and a client sends
``ExecuteTask``; the nodes' bring-up is not timed, the task is (goal sent → result). The
report gives the success rates side by side (they should agree: the nodes run the same
loop on the same random numbers), the median wall times and their ratio, and two message
latencies measured on the same bring-up after the task: a frame asked of the world until
its ``object_state`` arrives (capture → perception → subscriber), and a ``Manipulate``
round trip (goal sent → result) of one rotation of the last link. The nodes use a DDS
domain of their own, discovery on localhost only.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from artiplan import values
from artiplan.bench.options import option


@dataclass(frozen=True, slots=True)
class RosOptions:
    """The options of ``bench ros``."""

    backend: str = option("kinematic", choices=("kinematic", "physics"))
    preset: str = option("seven-stiff", choices=("seven-stiff", "three-loose"))
    planner: str = option("builtin", "registered planner (default builtin)")
    seeds: int = option(5, "trials, seeds 1..N (default 5)", parse=values.count)
    latency_samples: int = option(20, "frames asked per bring-up for the latency",
                                  parse=values.count)
    output: Path | None = option(None, "also write the report to this file", short="-o")


@dataclass(frozen=True, slots=True)
class Trial:
    """One seed's two runs: success and wall seconds, and the latencies (seconds)."""

    seed: int
    loop_success: bool
    loop_wall: float
    ros_success: bool
    ros_wall: float
    ros_reason: str
    state_latency: tuple[float, ...]
    manipulate_latency: float | None


def _in_process(options: RosOptions, seed: int) -> tuple[bool, float]:
    from artiplan.engines.registry import create
    from artiplan.robot.loop import RobotLoop
    from artiplan.ros.settings import Settings

    settings = Settings(preset=options.preset, backend=options.backend,
                        planner=options.planner, seed=seed)
    loop = RobotLoop(settings.run_config(), create(options.planner))
    start = time.perf_counter()
    result = loop.run()
    wall = time.perf_counter() - start
    close = getattr(loop.backend, "close", None)
    if close is not None:
        close()
    return result.success, wall


class _Up:
    """``artiplan ros up`` for one seed, until stopped."""

    def __init__(self, options: RosOptions, seed: int, env: dict[str, str]) -> None:
        command = [sys.executable, "-m", "artiplan.cli.main", "ros", "up", "--backend",
                   options.backend, "--preset", options.preset, "--planner", options.planner,
                   "--seed", str(seed), "--camera-rate", "0"]
        self.process = subprocess.Popen(command, stdout=subprocess.PIPE,
                                        stderr=subprocess.DEVNULL, text=True, env=env)
        self.ready = threading.Event()
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            if "ros up: ready" in line:
                self.ready.set()

    def stop(self) -> None:
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.wait(60)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


def _wait(future: Any, seconds: float) -> Any:
    end = time.monotonic() + seconds
    while not future.done():
        if time.monotonic() > end:
            raise TimeoutError("no answer")
        time.sleep(0.001)
    return future.result()


def _through_ros(node: Any, samples: int) -> tuple[bool, float, str, list[float], float | None]:
    from artiplan_interfaces.action import ExecuteTask, Manipulate
    from artiplan_interfaces.msg import ObjectState
    from artiplan_interfaces.srv import Capture

    from artiplan.ros.node import action_client
    from artiplan.ros.remote import nanoseconds
    from artiplan.ros.settings import topic

    task: Any = action_client(node, ExecuteTask, topic("execute_task"))
    if not task.wait_for_server(timeout_sec=120):
        raise TimeoutError("no executive")
    start = time.perf_counter()
    handle = _wait(task.send_goal_async(ExecuteTask.Goal()), 60)
    answer = _wait(handle.get_result_async(), 1800)
    wall = time.perf_counter() - start
    result = answer.result
    # Latency of a frame asked for, until its object state is heard.
    arrived: dict[int, float] = {}
    last: list[Any] = []

    def heard(msg: Any) -> None:
        arrived.setdefault(nanoseconds(msg.header.stamp), time.perf_counter())
        last[:] = [msg]

    node.create_subscription(ObjectState, topic("object_state"), heard, 10)
    capture = node.create_client(Capture, topic("world/capture"))
    capture.wait_for_service(timeout_sec=30)
    time.sleep(0.5)
    latencies: list[float] = []
    for _ in range(samples):
        asked = time.perf_counter()
        stamp = nanoseconds(_wait(capture.call_async(Capture.Request()), 30).stamp)
        end = time.monotonic() + 30
        while stamp not in arrived and time.monotonic() < end:
            time.sleep(0.0005)
        if stamp in arrived:
            latencies.append(arrived[stamp] - asked)
    manipulate = _manipulate_round_trip(node, last[0] if last else None, Manipulate)
    return bool(result.success), wall, result.reason, latencies, manipulate


def _manipulate_round_trip(node: Any, state: Any, manipulate: Any) -> float | None:
    """One rotation of the last link about its joint (downstream, nothing held by an arm
    other than at the joint) sent to the world, timed to its result."""

    from artiplan.ros.node import action_client
    from artiplan.ros.settings import topic

    if state is None:
        return None
    from artiplan_interfaces.msg import PlanStep
    from artiplan_interfaces.srv import Reach

    joints = len(state.links)
    step = PlanStep(joint=joints, rotation_deg=90.0, side=0, turned_link=joints,
                    held_link=joints - 1)
    reach = node.create_client(Reach, topic("world/reach"))
    reach.wait_for_service(timeout_sec=30)
    arms = _wait(reach.call_async(Reach.Request(step=step, estimate=state,
                                                available_arms=["left", "right"],
                                                command_deg=90.0)), 60)
    if not arms.reachable:
        return None
    client: Any = action_client(node, manipulate, topic("manipulate"))
    client.wait_for_server(timeout_sec=30)
    goal = manipulate.Goal(step=step, estimate=state, turn_arm=arms.turn_arm,
                           hold_arm=arms.hold_arm, command_deg=90.0, action_number=999)
    start = time.perf_counter()
    handle = _wait(client.send_goal_async(goal), 60)
    _wait(handle.get_result_async(), 600)
    return time.perf_counter() - start


def _trial(options: RosOptions, seed: int, env: dict[str, str], log: TextIO) -> Trial:
    import rclpy

    loop_success, loop_wall = _in_process(options, seed)
    up = _Up(options, seed, env)
    try:
        if not up.ready.wait(300):
            raise TimeoutError(f"seed {seed}: the nodes did not come up")
        rclpy.init()
        node = rclpy.create_node("bench_ros")
        from rclpy.executors import SingleThreadedExecutor

        executor = SingleThreadedExecutor()
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        try:
            success, wall, reason, latencies, manipulate = _through_ros(
                node, options.latency_samples)
        finally:
            executor.shutdown(timeout_sec=1.0)
            spinner.join(2.0)  # destroyed under a spinning thread, the node's handles fail
            node.destroy_node()
            rclpy.try_shutdown()
    finally:
        up.stop()
    print(f"seed {seed}: loop {loop_success} {loop_wall:.3f} s, ros {success} {wall:.3f} s",
          file=log, flush=True)
    return Trial(seed, loop_success, loop_wall, success, wall, reason, tuple(latencies),
                 manipulate)


def run(options: RosOptions, log: TextIO) -> str:
    """Run the trials both ways; returns the report (also written to ``--output``)."""
    from artiplan.bench.stats import median
    from artiplan.fileio import atomic_write_text
    from artiplan.ros.up import check_environment

    check_environment()
    # A domain of our own: other ROS graphs on this machine neither see nor disturb ours.
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
           "ROS_DOMAIN_ID": os.environ.get("ROS_DOMAIN_ID", str(1 + os.getpid() % 100))}
    os.environ.update(env)
    trials = [_trial(options, seed, env, log) for seed in range(1, options.seeds + 1)]
    loop_wall = median([t.loop_wall for t in trials]) or 0.0
    ros_wall = median([t.ros_wall for t in trials]) or 0.0
    states = [x for t in trials for x in t.state_latency]
    manipulations = [t.manipulate_latency for t in trials if t.manipulate_latency is not None]
    agree = sum(t.loop_success == t.ros_success for t in trials)
    n = len(trials)
    lines = [
        f"# ros: {options.backend}, {options.preset}, planner {options.planner}, seeds "
        f"1..{options.seeds}; the same trials in process and through the ROS 2 nodes",
        "",
        "| seed | in-process | wall s | ROS nodes | wall s | ratio |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for t in trials:
        ratio = t.ros_wall / t.loop_wall if t.loop_wall else float("nan")
        lines.append(f"| {t.seed} | {'success' if t.loop_success else 'failure'} | "
                     f"{t.loop_wall:.3f} | {'success' if t.ros_success else 'failure'} | "
                     f"{t.ros_wall:.3f} | {ratio:.2f}x |")
    ratio = ros_wall / loop_wall if loop_wall else float("nan")
    lines += [
        "",
        f"- success: in-process {sum(t.loop_success for t in trials)}/{n}, ROS nodes "
        f"{sum(t.ros_success for t in trials)}/{n}; the two agree on {agree}/{n} trials",
        f"- median wall time: in-process {loop_wall:.3f} s, ROS nodes {ros_wall:.3f} s: "
        f"ratio {ratio:.2f}x (goal ≤ 1.3x)",
        f"- object_state latency (frame asked → state heard): median "
        f"{1000 * (median(states) or 0):.1f} ms over {len(states)} frames",
        f"- Manipulate round trip (goal → result, one rotation): median "
        f"{1000 * (median(manipulations) or 0):.1f} ms over {len(manipulations)}",
    ]
    report = "\n".join(lines) + "\n"
    if options.output is not None:
        atomic_write_text(options.output, report)
    return report
