"""``artiplan ros up``: every node in its own process, brought up in dependency order.

The launcher is also the lifecycle manager (as PlanSys2's): it configures and activates
each node through its ``change_state`` service once its process answers, in the order of
:data:`artiplan.ros.settings.NODES`, and says so in one line when all are active. A node
whose process ends is started again and brought back to active (and that is said too).
On Ctrl-C or SIGTERM every node is sent SIGTERM (SIGKILL after a grace time), and each
child also dies with the launcher (``PR_SET_PDEATHSIG``), so no process is left behind.
"""

from __future__ import annotations

import ctypes
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

from artiplan.errors import ArtiplanError, InputError
from artiplan.ros.node import NodeLost
from artiplan.ros.settings import NODES, Settings, topic

#: Seconds a node may take to stop after SIGTERM before it is killed.
GRACE_SECONDS = 5.0
#: Restarts of one node before the launcher gives up on it.
MAX_RESTARTS = 10
_PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:
    """In the child, before exec: receive SIGTERM when the launcher dies."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM)


@dataclass(frozen=True, slots=True)
class UpConfig:
    """What to bring up: the settings, and where to record a bag (``None``: no bag)."""

    settings: Settings
    bag: Path | None = None
    nodes: tuple[str, ...] = NODES


def node_command(name: str, settings: Settings, bag: Path | None = None) -> list[str]:
    """The command line of one node's process."""
    command = [sys.executable, "-m", "artiplan.cli.main", "ros", "node"]
    if bag is not None:
        command += ["--bag", str(bag)]
    command.append(name)
    command += settings.arguments()
    # Every node but the world follows the world's simulated clock.
    command += ["-p", f"use_sim_time:={'false' if name == 'world' else 'true'}"]
    return command


@dataclass
class Child:
    """One node's process."""

    name: str
    command: list[str]
    process: subprocess.Popen[bytes] | None = None
    restarts: int = 0
    lifecycle: bool = True

    def start(self) -> None:
        """Start (or start again) the node's process."""
        # The child runs only prctl before exec: no lock another thread may hold is taken.
        self.process = subprocess.Popen(self.command, preexec_fn=_die_with_parent)  # noqa: PLW1509

    def stop(self) -> None:
        """SIGTERM, then SIGKILL after the grace time."""
        p = self.process
        if p is None or p.poll() is not None:
            return
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(GRACE_SECONDS)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


@dataclass
class Launcher:
    """The node processes and the lifecycle manager's node (module docstring)."""

    config: UpConfig
    out: IO[str] = field(default_factory=lambda: sys.stdout)
    stopping: threading.Event = field(default_factory=threading.Event)
    children: list[Child] = field(default_factory=list)
    manager: Any = None
    executor: Any = None

    def say(self, text: str) -> None:
        """One line of what the launcher does."""
        print(f"artiplan ros up: {text}", file=self.out, flush=True)

    def _call(self, client: Any, request: Any, child: Child, seconds: float) -> Any:
        """One call, spun here (the launcher has no other work); ``None`` when no answer
        came within ``seconds`` (a request sent before a restarted node's service matched
        is lost: the caller asks again)."""
        if not client.wait_for_service(timeout_sec=1.0):
            return None
        future = client.call_async(request)
        self.executor.spin_until_future_complete(future, timeout_sec=seconds)
        if not future.done():
            future.cancel()
            return None
        return future.result()

    def _bring_up(self, child: Child, deadline: float) -> None:
        """Configure and activate ``child`` (its process started), by its lifecycle state:
        a transition is asked for only from the state it starts in, so a slow configure
        (the world compiles its scene) or a lost answer is never asked twice."""
        from lifecycle_msgs.msg import State, Transition
        from lifecycle_msgs.srv import ChangeState, GetState

        steps = {State.PRIMARY_STATE_UNCONFIGURED: Transition.TRANSITION_CONFIGURE,
                 State.PRIMARY_STATE_INACTIVE: Transition.TRANSITION_ACTIVATE}
        getter = self.manager.create_client(GetState, topic(f"{child.name}/get_state"))
        changer = self.manager.create_client(ChangeState, topic(f"{child.name}/change_state"))
        try:
            while not self.stopping.is_set():
                if child.process is not None and child.process.poll() is not None:
                    raise NodeLost(f"node {child.name} exited (code "
                                   f"{child.process.returncode}) while starting")
                if time.monotonic() > deadline:
                    raise NodeLost(f"node {child.name} did not become active")
                answer = self._call(getter, GetState.Request(), child, 5.0)
                if answer is None:
                    continue
                state = answer.current_state.id
                if state == State.PRIMARY_STATE_ACTIVE:
                    return
                if state not in steps:  # in a transition, or failed: look again
                    time.sleep(0.5)
                    continue
                request = ChangeState.Request()
                request.transition.id = steps[state]
                done = self._call(changer, request, child, 10.0)
                if done is not None and not done.success:
                    raise NodeLost(f"node {child.name} refused transition {steps[state]}")
        finally:
            self.manager.destroy_client(getter)
            self.manager.destroy_client(changer)

    def run(self, ready: Callable[[], None] | None = None) -> int:
        """Bring everything up, watch it until stopped; the exit code."""
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
        self.manager = rclpy.create_node("lifecycle_manager", namespace="/artiplan")
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.manager)
        try:
            return self._watch(ready)
        finally:
            for child in reversed(self.children):
                child.stop()
            self.executor.shutdown(timeout_sec=1.0)
            self.manager.destroy_node()
            rclpy.try_shutdown()

    def _watch(self, ready: Callable[[], None] | None) -> int:
        s, bag = self.config.settings, self.config.bag
        # The processes start together (importing is most of their start-up); they are
        # configured and activated one after the other, in dependency order.
        for name in self.config.nodes:
            child = Child(name, node_command(name, s))
            self.children.append(child)
            child.start()
        for child in self.children:
            self._bring_up(child, time.monotonic() + s.timeout + 60.0)
        if bag is not None:
            recorder = Child("recorder", node_command("recorder", s, bag), lifecycle=False)
            self.children.append(recorder)
            recorder.start()
        names = ", ".join(self.config.nodes)
        self.say(f"ready: {len(self.config.nodes)} nodes active ({names}); "
                 f"backend {s.backend}, preset {s.preset}, planner {s.planner}"
                 + (f"; recording to {bag}" if bag else ""))
        if ready is not None:
            ready()
        while not self.stopping.wait(0.2):
            for child in self.children:
                assert child.process is not None
                code = child.process.poll()
                if code is None or self.stopping.is_set():
                    continue
                if child.restarts >= MAX_RESTARTS:
                    self.say(f"node {child.name} died {child.restarts + 1} times: giving up")
                    return 1
                child.restarts += 1
                self.say(f"node {child.name} died (exit code {code}); restarting it "
                         f"(restart {child.restarts})")
                if not child.lifecycle and bag is not None:
                    # A bag is never appended to: the recorder starts a new one.
                    again = Path(f"{bag}-{child.restarts}")
                    child.command = node_command(child.name, s, again)
                    self.say(f"recording to {again} from now on")
                child.start()
                if child.lifecycle:
                    self._bring_up(child, time.monotonic() + s.timeout + 60.0)
                self.say(f"node {child.name} is active again")
        self.say("stopping every node")
        return 0


def bring_up(config: UpConfig) -> int:
    """Run the launcher in the foreground until SIGINT or SIGTERM."""
    launcher = Launcher(config)

    def stop(signum: int, frame: object) -> None:
        del signum, frame
        launcher.stopping.set()

    previous = {sig: signal.signal(sig, stop) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        return launcher.run()
    except NodeLost as exc:
        raise ArtiplanError(f"bring-up failed: {exc}") from None
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def check_environment() -> None:
    """One line if ROS 2 or the interfaces are missing (the 'ros' extra, make setup)."""
    try:
        import artiplan_interfaces.action  # noqa: F401
        import rclpy  # noqa: F401
    except ImportError as exc:
        raise InputError(f"ROS 2 is not available ({exc}); install the 'ros' extra and "
                         "build the interfaces (make setup)") from None
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
