"""What every artiplan node shares: a lifecycle node with the bring-up's settings, its
process (spin until SIGINT/SIGTERM), waiting on another node with a timeout, and the
log line of a rejected message.

Nodes are configured and activated by :mod:`artiplan.ros.up` in dependency order, as
PlanSys2's lifecycle manager does; while not active a node answers nothing (its services
say so) and publishes nothing.
"""

from __future__ import annotations

import functools
import threading
import time
from collections.abc import Callable
from typing import Any

from artiplan.errors import ArtiplanError
from artiplan.ros.settings import Settings, declare


class NodeLost(ArtiplanError):
    """Another node did not answer in time (it died, or is restarting)."""


@functools.cache
def make_base() -> type:
    """The nodes' base: rclpy's ``LifecycleNode`` (imported only when a node is made) that
    knows whether it is active; a node answers and publishes only while it is."""
    from rclpy.lifecycle import LifecycleNode

    class ArtiplanNode(LifecycleNode):
        active = False

        def on_activate(self, state: Any) -> Any:
            self.active = True
            return super().on_activate(state)

        def on_deactivate(self, state: Any) -> Any:
            self.active = False
            return super().on_deactivate(state)

    return ArtiplanNode


def callback_group() -> Any:
    """A reentrant group: an action callback may wait on a service answer meanwhile."""
    from rclpy.callback_groups import ReentrantCallbackGroup

    return ReentrantCallbackGroup()


def action_client(node: Any, action_type: Any, name: str, **options: Any) -> Any:
    """An rclpy ``ActionClient`` safe to create while the node's executor spins.

    rclpy adds the client to the node's wait set before it makes the lock that
    ``take_data`` uses, so an executor thread woken in between fails with "no attribute
    '_lock'" (ros2/rclpy#1589, in the published wheels); the lock made first closes that
    window, and the constructor's own, made at its end, replaces it before any goal exists.
    """
    return _safe_action_client()(node, action_type, name, **options)


@functools.cache
def _safe_action_client() -> type:
    from rclpy.action.client import ActionClient

    class SafeActionClient(ActionClient):  # type: ignore[type-arg]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            self._lock = threading.Lock()
            super().__init__(*args, **kwargs)

    return SafeActionClient


def settings_of(node: Any) -> Settings:
    """Declare the settings on ``node`` and read them (``use_sim_time`` is rclpy's own)."""
    return declare(node)


def done_within(future: Any, seconds: float) -> bool:
    """Whether ``future`` (spun by the node's executor) is done within ``seconds``."""
    done = threading.Event()
    future.add_done_callback(lambda _: done.set())
    return done.wait(seconds)


def wait_future(future: Any, seconds: float, what: str) -> Any:
    """The result of ``future`` (spun by the node's executor), or :class:`NodeLost`."""
    if not done_within(future, seconds):
        future.cancel()
        raise NodeLost(f"{what}: no answer within {seconds:g} s")
    result = future.result()
    if result is None:
        raise NodeLost(f"{what}: no answer")
    return result


def call(client: Any, request: Any, seconds: float, what: str) -> Any:
    """Call a service, waiting for it to appear; :class:`NodeLost` when it does not answer."""
    if not client.wait_for_service(timeout_sec=seconds):
        raise NodeLost(f"{what}: the service is not available")
    return wait_future(client.call_async(request), seconds, what)


def rejection(node: Any, where: str,
              clock: Callable[[], float] = time.monotonic) -> Callable[[str], None]:
    """A logger of messages refused on ``where``: a reason announced once a second at most
    per kind (the text before its first colon), the next announcement saying how many
    like it were suppressed meanwhile, so a flood stays readable."""
    last: dict[str, float] = {}
    suppressed: dict[str, int] = {}

    def log(reason: str) -> None:
        kind, now = reason.split(":", maxsplit=1)[0][:40], clock()
        if now - last.get(kind, -1e9) < 1.0:
            suppressed[kind] = suppressed.get(kind, 0) + 1
            return
        last[kind] = now
        more = suppressed.pop(kind, 0)
        extra = f" ({more} more like it suppressed)" if more else ""
        node.get_logger().warning(f"rejected on {where}: {reason}{extra}")

    return log


def spin(factory: Callable[[], Any], args: list[str] | None = None, *,
         single: bool = False) -> int:
    """Run one node in this process until SIGINT or SIGTERM; 0 on a clean stop. A
    ``single``-threaded node runs its callbacks on this thread (a SQLite bag's writer
    may be used only on the thread that opened it)."""
    import rclpy
    from rclpy.executors import (
        ExternalShutdownException,
        MultiThreadedExecutor,
        SingleThreadedExecutor,
    )

    rclpy.init(args=args)
    node = factory()
    executor = SingleThreadedExecutor() if single else MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.shutdown(timeout_sec=1.0)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0
