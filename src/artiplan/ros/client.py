"""``artiplan ros run``: the ``ExecuteTask`` client — send the goal, show the progress,
print the result. Ctrl-C (or SIGTERM) cancels the goal: the designer's abort.

Exit codes: 0 the goal was reached; 1 the task ended without reaching it (the result
says why, aborted included); 2 bad input, or no executive answered.
"""

from __future__ import annotations

import signal
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import IO, Any

from artiplan.errors import InputError
from artiplan.ros.node import NodeLost, action_client, wait_future
from artiplan.ros.settings import topic

#: Seconds to wait for the result once the goal is cancelled (a physics step may be long).
CANCEL_SECONDS = 120.0
#: The feedback's events in words.
EVENTS = ("planned", "dispatched", "achieved", "mismatch", "replanned", "blocked",
          "perceived")
#: The result's outcomes in words.
OUTCOMES = ("goal reached", "planner failed", "replan limit", "action limit", "blocked",
            "wrong belief", "aborted", "node lost", "rejected")


@dataclass(frozen=True, slots=True)
class Task:
    """What ``ros run`` asks for: goal angles (empty: the task's own), model, planner."""

    goal_deg: tuple[float, ...] = ()
    model: str = ""
    planner: str = ""
    wait_seconds: float = 60.0  # for the executive to appear


def feedback_line(fb: Any) -> str:
    """One line per feedback message."""
    event = EVENTS[fb.event] if fb.event < len(EVENTS) else f"event {fb.event}"
    parts = [event]
    if fb.dispatch_id:
        parts.append(f"#{fb.dispatch_id}")
    if fb.event == 1:
        parts.append(f"j{fb.step.joint} {fb.step.rotation_deg:+g}°")
    if fb.belief_deg:
        parts.append("belief " + ",".join(f"{d:g}" for d in fb.belief_deg))
    if fb.message:
        parts.append(fb.message)
    return "  ".join(parts)


def result_line(result: Any) -> str:
    """The result in one line."""
    outcome = OUTCOMES[result.outcome] if result.outcome < len(OUTCOMES) else "?"
    return (f"result: {'success' if result.success else 'failure'} ({outcome}): "
            f"{result.reason}; {result.actions} actions, {result.replans} replans, final "
            f"error {result.final_error_deg:.2f}°")


def _send(client: Any, goal: Any, show: Any, wait: float, cancel: threading.Event) -> Any:
    """The accepted goal's handle. A goal is refused while the executive is not active yet
    (ros up still bringing the nodes up) or busy with another task: asked again until
    ``wait`` seconds are over."""
    end = time.monotonic() + wait
    while True:
        handle = wait_future(client.send_goal_async(goal, feedback_callback=show), 30.0,
                             "execute_task")
        if handle.accepted:
            return handle
        if time.monotonic() > end or cancel.is_set():
            raise InputError("the executive refused the goal (not active yet, or a task is "
                             "running already)")
        time.sleep(1.0)


def run_task(task: Task, out: IO[str], argv: Sequence[str] | None = None) -> int:
    """Send one ``ExecuteTask`` goal and follow it to its result; the exit code."""
    import rclpy
    from artiplan_interfaces.action import ExecuteTask
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.signals import SignalHandlerOptions

    rclpy.init(args=list(argv or []), signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node("artiplan_run")
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    cancel = threading.Event()

    def on_signal(signum: int, frame: object) -> None:
        del signum, frame
        cancel.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        client: Any = action_client(node, ExecuteTask, topic("execute_task"))
        if not client.wait_for_server(timeout_sec=task.wait_seconds):
            raise InputError(f"no executive serves {topic('execute_task')} (is `artiplan ros "
                             "up` running?)")
        goal = ExecuteTask.Goal(goal_angles_deg=list(task.goal_deg), model=task.model,
                                planner=task.planner)

        def show(message: Any) -> None:
            print(feedback_line(message.feedback), file=out, flush=True)

        handle = _send(client, goal, show, task.wait_seconds, cancel)
        future = handle.get_result_async()
        done = threading.Event()
        future.add_done_callback(lambda _: done.set())
        cancelled: float | None = None
        while not done.wait(0.1):
            if cancel.is_set() and cancelled is None:
                print("cancelling the task (the step in flight ends first)", file=out,
                      flush=True)
                handle.cancel_goal_async()
                cancelled = time.monotonic()
            if cancelled is not None and time.monotonic() - cancelled > CANCEL_SECONDS:
                print(f"no result {CANCEL_SECONDS:g} s after the cancel: the executive is "
                      "gone", file=out, flush=True)
                return 1
        result = future.result().result
        print(result_line(result), file=out, flush=True)
        return 0 if result.success else 1
    except NodeLost as exc:
        raise InputError(str(exc)) from None
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        executor.shutdown(timeout_sec=1.0)
        spinner.join(2.0)  # a spinning thread left at exit aborts the process
        node.destroy_node()
        rclpy.try_shutdown()
