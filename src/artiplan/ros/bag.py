"""Recording every topic to a rosbag2 file with the ``rosbags`` library (no system ROS).

The recorder node subscribes to each topic as it appears, in serialised form (the CDR
bytes go to the bag unchanged), and writes them with the types of the interface package
registered in the bag's type store, so standard ROS 2 tools and ``rosbags`` can read it.
Actions' hidden topics (feedback, status) are not recorded.
"""

from __future__ import annotations

import importlib
import sys
import threading
from pathlib import Path
from typing import Any

from artiplan.errors import InputError
from artiplan.ros.node import spin
from artiplan.ros.settings import NAMESPACE

#: The interface package's name, as in its package.xml.
PACKAGE = "artiplan_interfaces"


def interface_types() -> dict[str, Any]:
    """The interface package's message definitions, for a ``rosbags`` type store."""
    from rosbags.typesys import get_types_from_msg

    share = Path(sys.prefix) / "share" / PACKAGE / "msg"
    if not share.is_dir():
        raise InputError(f"no {PACKAGE} messages under {share}: build the interfaces "
                         "(make setup)")
    types: dict[str, Any] = {}
    for path in sorted(share.glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(encoding="utf-8"),
                                        f"{PACKAGE}/msg/{path.stem}"))
    return types


def typestore() -> Any:
    """A ROS 2 type store with the interface package's types registered."""
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_KILTED)
    store.register(interface_types())
    return store


def message_class(type_name: str) -> Any:
    """The generated Python class of ``pkg/msg/Name``."""
    package, kind, name = type_name.split("/")
    return getattr(importlib.import_module(f"{package}.{kind}"), name)


def make_recorder(directory: Path) -> Any:
    """The recorder node writing to ``directory`` (which must not exist yet)."""
    from rclpy.node import Node
    from rosbags.rosbag2 import Writer

    if directory.exists():
        raise InputError(f"{directory}: the bag directory exists already")
    store = typestore()
    writer = Writer(directory, version=9)
    writer.open()
    lock = threading.Lock()
    connections: dict[str, Any] = {}

    class Recorder(Node):
        """Subscribes to every topic under the namespace (and ``/clock``) as it appears."""

        def __init__(self) -> None:
            super().__init__("recorder", namespace=NAMESPACE)
            self.create_timer(0.5, self.discover)

        def discover(self) -> None:
            for name, types in self.get_topic_names_and_types():
                wanted = name.startswith(f"{NAMESPACE}/") or name == "/clock"
                if name in connections or not wanted or "/_" in name:
                    continue
                if name.endswith("/transition_event") or name == "/rosout":
                    continue
                try:
                    cls = message_class(types[0])
                    with lock:
                        connections[name] = writer.add_connection(name, types[0],
                                                                  typestore=store)
                except (ImportError, AttributeError, KeyError, ValueError) as exc:
                    self.get_logger().warning(f"not recording {name}: {exc}")
                    connections[name] = None
                    continue
                self.create_subscription(cls, name, self.writer_of(name), 10, raw=True)

        def writer_of(self, name: str) -> Any:
            def write(data: bytes) -> None:
                stamp = self.get_clock().now().nanoseconds
                with lock:
                    writer.write(connections[name], stamp, data)

            return write

        def destroy_node(self) -> None:
            with lock:
                writer.close()
            super().destroy_node()

    return Recorder()


def main(directory: Path, args: list[str] | None = None) -> int:
    """Record until SIGINT or SIGTERM."""
    return spin(lambda: make_recorder(directory), args, single=True)
