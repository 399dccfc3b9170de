"""``artiplan bench ros``: the same trials through the ROS 2 nodes and through the
in-process loop, in one run.

For each seed, the in-process loop (:func:`artiplan.robot.loop.run_loop`) runs the task
(in a process of its own), then ``artiplan ros up`` brings the five nodes up for the same
seed and a client sends ``ExecuteTask``; the nodes' bring-up is not timed, the task is
(goal sent → result). Both paths' processes run with the same string hash seed
(:data:`HASH_SEED`): a trial's course depends on it, in process as through the nodes. The
report gives the success rates side by side (they should agree: the nodes run the same
loop on the same random numbers), the median wall times and their ratio, and two message
latencies measured on the same bring-up after the task: a frame asked of the world until
its ``object_state`` arrives (capture → perception → subscriber), and a ``Manipulate``
round trip (goal sent → result) of one rotation of the last link. The nodes use a DDS
domain of their own, discovery on localhost only.

Both paths are timed warm: the nodes load their code (planner, ontology, renderer, tag
detector) while they come up, so the in-process loop's process first runs one untimed
trial, and each trial's new physics backend renders one frame before it is
timed, as the world node does when configured (the renderer's GL context and textures).
Besides wall time, each path's CPU seconds over the task are reported (the in-process
loop's process; every node process of ``ros up``, the launcher included, the bench's
client not): on a machine shared with other work the wall time of each path follows the
share of the cores it gets, the CPU time does not.
"""

from __future__ import annotations

import json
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
class _Measured:
    """One bring-up's figures: the task's success, wall and CPU seconds and reason, the
    frames' latencies and the ``Manipulate`` round trip."""

    success: bool
    wall: float
    cpu: float
    course: tuple[int, int]
    reason: str
    latencies: tuple[float, ...]
    manipulate: float | None


@dataclass(frozen=True, slots=True)
class Trial:
    """One seed's two runs: success, course (actions, replans), wall and CPU seconds in
    process, and the bring-up's figures."""

    seed: int
    loop_success: bool
    loop_course: tuple[int, int]  # actions, replans
    loop_wall: float
    loop_cpu: float
    ros: _Measured


def _in_process(options: RosOptions, seed: int) -> tuple[bool, float, float, tuple[int, int]]:
    """One in-process run of the seed's task: success, wall and CPU seconds, actions and
    replans."""
    from artiplan.engines.registry import create
    from artiplan.robot.loop import RobotLoop
    from artiplan.ros.settings import Settings

    settings = Settings(preset=options.preset, backend=options.backend,
                        planner=options.planner, seed=seed)
    loop = RobotLoop(settings.run_config(), create(options.planner))
    cameras = getattr(loop.backend, "cameras", None)
    if cameras is not None:
        # As the world node does while it comes up: the renderer's GL context and the
        # model's textures are made by a first frame, not by the task's first look.
        cameras.render(loop.backend.world.data, "overhead")  # type: ignore[attr-defined]
    start, cpu = time.perf_counter(), time.process_time()
    result = loop.run()
    wall, cpu = time.perf_counter() - start, time.process_time() - cpu
    close = getattr(loop.backend, "close", None)
    if close is not None:
        close()
    return result.success, wall, cpu, (result.actions, result.replans)


#: The string hash seed of both paths' processes: the loop's course depends on it (the
#: order of equally good choices follows the iteration order of sets of names), so the
#: same trial is the same seed and the same hash seed.
HASH_SEED = "0"


class _InProcess:
    """The in-process loop in a process of its own with :data:`HASH_SEED`, warmed by one
    untimed trial (the nodes load their code while they come up), asked seed by seed."""

    def __init__(self, options: RosOptions, env: dict[str, str]) -> None:
        serve = (f"from artiplan.bench.suites.ros import serve; serve({options.backend!r}, "
                 f"{options.preset!r}, {options.planner!r})")
        command = [sys.executable, "-c", serve]
        self.process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                        text=True, env=env)

    def trial(self, seed: int) -> tuple[bool, float, float, tuple[int, int]]:
        """One timed in-process run of ``seed`` (see :func:`_in_process`)."""
        assert self.process.stdin is not None and self.process.stdout is not None
        self.process.stdin.write(f"{seed}\n")
        self.process.stdin.flush()
        line = self.process.stdout.readline()
        if not line:
            raise RuntimeError(f"seed {seed}: the in-process loop's process ended")
        success, wall, cpu, actions, replans = json.loads(line)
        return bool(success), float(wall), float(cpu), (int(actions), int(replans))

    def close(self) -> None:
        """End the process (its input closed)."""
        assert self.process.stdin is not None
        self.process.stdin.close()
        self.process.wait(60)


def serve(backend: str, preset: str, planner: str) -> None:
    """The in-process loop's process: one untimed trial, then a timed one for every seed
    read, each answered as a JSON line."""
    options = RosOptions(backend=backend, preset=preset, planner=planner)
    _in_process(options, 1)
    for line in sys.stdin:
        success, wall, cpu, (actions, replans) = _in_process(options, int(line))
        sys.stdout.write(json.dumps([success, wall, cpu, actions, replans]) + "\n")
        sys.stdout.flush()


def _tree(pid: int) -> list[int]:
    """``pid`` and its descendants (Linux ``/proc``; just ``pid`` elsewhere)."""
    found, todo = [], [pid]
    while todo:
        p = todo.pop()
        found.append(p)
        try:
            children = Path(f"/proc/{p}/task/{p}/children").read_text(encoding="ascii")
        except OSError:
            continue
        todo += [int(c) for c in children.split()]
    return found


def _cpu_seconds(pids: list[int]) -> float:
    """The CPU seconds (user and system) used so far by the processes ``pids``."""
    total, tick = 0, os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
    for p in pids:
        try:
            stat = Path(f"/proc/{p}/stat").read_text(encoding="ascii")
        except OSError:
            continue
        fields = stat.rsplit(")", maxsplit=1)[1].split()
        total += int(fields[11]) + int(fields[12])  # utime, stime (fields 14 and 15)
    return total / tick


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
    """The result of ``future`` (spun by the bench's executor thread): woken by it, not
    polled, so that the waiting takes no CPU from the nodes."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    if not done.wait(seconds):
        raise TimeoutError("no answer")
    return future.result()


def _task(node: Any, pids: list[int]) -> tuple[Any, float, float]:
    """``ExecuteTask`` with the task's own goal, to its result; wall and CPU seconds."""
    from artiplan_interfaces.action import ExecuteTask

    from artiplan.ros.node import action_client
    from artiplan.ros.settings import topic

    task: Any = action_client(node, ExecuteTask, topic("execute_task"))
    if not task.wait_for_server(timeout_sec=120):
        raise TimeoutError("no executive")
    start, cpu = time.perf_counter(), _cpu_seconds(pids)
    handle = _wait(task.send_goal_async(ExecuteTask.Goal()), 60)
    answer = _wait(handle.get_result_async(), 1800)
    return answer.result, time.perf_counter() - start, _cpu_seconds(pids) - cpu


def _state_latencies(node: Any, samples: int) -> tuple[list[float], Any]:
    """Frames asked of the world, each timed until its object state is heard; the last
    state heard."""
    from artiplan_interfaces.msg import ObjectState
    from artiplan_interfaces.srv import Capture

    from artiplan.ros.remote import nanoseconds
    from artiplan.ros.settings import topic

    arrived: dict[int, float] = {}
    last: list[Any] = []
    heard = threading.Condition()

    def on_state(msg: Any) -> None:
        with heard:
            arrived.setdefault(nanoseconds(msg.header.stamp), time.perf_counter())
            last[:] = [msg]
            heard.notify_all()

    node.create_subscription(ObjectState, topic("object_state"), on_state, 10)
    capture = node.create_client(Capture, topic("world/capture"))
    capture.wait_for_service(timeout_sec=30)
    time.sleep(0.5)  # the subscription matched before the first frame is asked
    latencies: list[float] = []
    for _ in range(samples):
        asked = time.perf_counter()
        stamp = nanoseconds(_wait(capture.call_async(Capture.Request()), 30).stamp)
        with heard:
            if heard.wait_for(lambda s=stamp: s in arrived, 30):  # type: ignore[misc]
                latencies.append(arrived[stamp] - asked)
    return latencies, last[0] if last else None


def _through_ros(node: Any, samples: int, pids: list[int]) -> _Measured:
    from artiplan_interfaces.action import Manipulate

    result, wall, cpu = _task(node, pids)
    latencies, state = _state_latencies(node, samples)
    manipulate = _manipulate_round_trip(node, state, Manipulate)
    return _Measured(bool(result.success), wall, cpu,
                     (int(result.actions), int(result.replans)), result.reason,
                     tuple(latencies), manipulate)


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


def _trial(options: RosOptions, seed: int, env: dict[str, str], log: TextIO,
           loop: _InProcess) -> Trial:
    import rclpy

    loop_success, loop_wall, loop_cpu, loop_course = loop.trial(seed)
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
            got = _through_ros(node, options.latency_samples, _tree(up.process.pid))
        finally:
            executor.shutdown(timeout_sec=1.0)
            spinner.join(2.0)  # destroyed under a spinning thread, the node's handles fail
            node.destroy_node()
            rclpy.try_shutdown()
    finally:
        up.stop()
    print(f"seed {seed}: loop {loop_success} {loop_wall:.3f} s ({loop_cpu:.3f} s CPU), "
          f"ros {got.success} {got.wall:.3f} s ({got.cpu:.3f} s CPU)", file=log, flush=True)
    return Trial(seed, loop_success, loop_course, loop_wall, loop_cpu, got)


def run(options: RosOptions, log: TextIO) -> str:
    """Run the trials both ways; returns the report (also written to ``--output``)."""
    from artiplan.fileio import atomic_write_text
    from artiplan.ros.up import check_environment

    check_environment()
    # A domain of our own: other ROS graphs on this machine neither see nor disturb ours.
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
           "ROS_DOMAIN_ID": os.environ.get("ROS_DOMAIN_ID", str(1 + os.getpid() % 100)),
           "PYTHONHASHSEED": HASH_SEED}
    os.environ.update({k: v for k, v in env.items() if k != "PYTHONHASHSEED"})
    loop = _InProcess(options, env)
    try:
        trials = [_trial(options, seed, env, log, loop) for seed in range(1, options.seeds + 1)]
    finally:
        loop.close()
    report = _report(options, trials)
    if options.output is not None:
        atomic_write_text(options.output, report)
    return report


def _ratio(ros: float | None, loop: float | None) -> float:
    return ros / loop if ros is not None and loop else float("nan")


def _report(options: RosOptions, trials: list[Trial]) -> str:
    """The trials side by side, the medians and the ratios, the latencies."""
    from artiplan.bench.stats import median

    loop_wall = median([t.loop_wall for t in trials])
    ros_wall = median([t.ros.wall for t in trials])
    loop_cpu = median([t.loop_cpu for t in trials])
    ros_cpu = median([t.ros.cpu for t in trials])
    states = [x for t in trials for x in t.ros.latencies]
    manipulations = [t.ros.manipulate for t in trials if t.ros.manipulate is not None]
    agree = sum(t.loop_success == t.ros.success for t in trials)
    n = len(trials)
    lines = [
        f"# ros: {options.backend}, {options.preset}, planner {options.planner}, seeds "
        f"1..{options.seeds}; the same trials in process and through the ROS 2 nodes",
        "",
        "| seed | in-process | actions, replans | wall s | CPU s | ROS nodes | actions, replans "
        "| wall s | CPU s | wall ratio |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for t in trials:
        lines.append(f"| {t.seed} | {'success' if t.loop_success else 'failure'} | "
                     f"{t.loop_course[0]}, {t.loop_course[1]} | {t.loop_wall:.3f} | "
                     f"{t.loop_cpu:.2f} | {'success' if t.ros.success else 'failure'} | "
                     f"{t.ros.course[0]}, {t.ros.course[1]} | {t.ros.wall:.3f} | "
                     f"{t.ros.cpu:.2f} | {_ratio(t.ros.wall, t.loop_wall):.2f}x |")
    lines += [
        "",
        f"- success: in-process {sum(t.loop_success for t in trials)}/{n}, ROS nodes "
        f"{sum(t.ros.success for t in trials)}/{n}; the two agree on {agree}/{n} trials, "
        f"and take the same number of actions and replans on "
        f"{sum(t.loop_course == t.ros.course for t in trials)}/{n}",
        f"- median wall time: in-process {loop_wall or 0:.3f} s, ROS nodes {ros_wall or 0:.3f} s: "
        f"ratio {_ratio(ros_wall, loop_wall):.2f}x (goal ≤ 1.3x)",
        f"- median CPU time: in-process {loop_cpu or 0:.2f} s, ROS nodes (all processes) "
        f"{ros_cpu or 0:.2f} s: ratio {_ratio(ros_cpu, loop_cpu):.2f}x",
        f"- object_state latency (frame asked → state heard): median "
        f"{1000 * (median(states) or 0):.1f} ms over {len(states)} frames",
        f"- Manipulate round trip (goal → result, one rotation): median "
        f"{1000 * (median(manipulations) or 0):.1f} ms over {len(manipulations)}",
    ]
    return "\n".join(lines) + "\n"
