"""The node graph: every topic, service and action of the nodes, who offers it and who
uses it — the table of docs/ros.md and its picture (``artiplan ros graph``)."""

from __future__ import annotations

import enum
from dataclasses import dataclass
from pathlib import Path


class Kind(enum.Enum):
    """What an interface is."""

    TOPIC = "topic"
    SERVICE = "service"
    ACTION = "action"


@dataclass(frozen=True, slots=True)
class Interface:
    """One name: its kind and type, the node that publishes or serves it, the users."""

    name: str
    kind: Kind
    type: str
    by: str
    users: tuple[str, ...]
    what: str


_A = "artiplan_interfaces"
#: Every name the nodes use (``/artiplan/`` omitted where it starts with no slash).
INTERFACES: tuple[Interface, ...] = (
    Interface("overhead/color", Kind.TOPIC, "sensor_msgs/Image", "world", ("perception",),
              "rgb8 frames of the overhead camera (physics)"),
    Interface("overhead/camera_info", Kind.TOPIC, "sensor_msgs/CameraInfo", "world",
              ("perception",), "K and P from the field of view (physics)"),
    Interface("overhead/pose", Kind.TOPIC, "geometry_msgs/PoseStamped", "world",
              ("perception",), "the optical frame's pose on the table, latched (physics)"),
    Interface("depth/depth", Kind.TOPIC, "sensor_msgs/Image", "world", ("perception",),
              "32FC1 frames of the depth camera with its noise model, metres along the "
              "optical axis, NaN: no return (physics)"),
    Interface("depth/camera_info", Kind.TOPIC, "sensor_msgs/CameraInfo", "world",
              ("perception",), "the depth sensor's pinhole, 848 × 480 (physics)"),
    Interface("depth/pose", Kind.TOPIC, "geometry_msgs/PoseStamped", "world",
              ("perception",), "the depth optical frame's pose on the table, latched "
              "(physics)"),
    Interface("expected_state", Kind.TOPIC, f"{_A}/ObjectState", "executive",
              ("perception",), "where the step just made should have left the object, "
              "latched: the depth perception's next prior (SOURCE_EXPECTED)"),
    Interface("world/tags", Kind.TOPIC, f"{_A}/ObjectState", "world", ("perception",),
              "the kinematic world's simulated tag sensor"),
    Interface("world/truth", Kind.TOPIC, f"{_A}/ObjectState", "world", ("executive",),
              "the true state when it changes, latched; for judging and recording only"),
    Interface("joint_states", Kind.TOPIC, "sensor_msgs/JointState", "world", (),
              "both arms, both hands, the object's hinges"),
    Interface("/clock", Kind.TOPIC, "rosgraph_msgs/Clock", "world",
              ("perception", "knowledge", "planner", "executive"), "simulated time"),
    Interface("object_state", Kind.TOPIC, f"{_A}/ObjectState", "perception",
              ("knowledge", "executive"), "the perceived state of every frame"),
    Interface("world/capture", Kind.SERVICE, f"{_A}/Capture", "world", ("executive",),
              "take a frame now (on demand)"),
    Interface("world/reach", Kind.SERVICE, f"{_A}/Reach", "world", ("executive",),
              "which arm pair reaches a step (IK, motion check)"),
    Interface("manipulate", Kind.ACTION, f"{_A}/Manipulate", "world", ("executive",),
              "one step as the primitive sequence"),
    Interface("slide", Kind.ACTION, f"{_A}/Slide", "world", ("executive",),
              "slide the object back toward the arms (repositioning)"),
    Interface("knowledge/update", Kind.SERVICE, f"{_A}/KnowledgeUpdate", "knowledge", (),
              "give the knowledge base a perception"),
    Interface("knowledge/query", Kind.SERVICE, f"{_A}/KnowledgeQuery", "knowledge", (),
              "SPARQL over the scene"),
    Interface("knowledge/problem", Kind.SERVICE, f"{_A}/GetProblem", "knowledge",
              ("planner",), "the PDDL generated from the belief"),
    Interface("knowledge/history", Kind.SERVICE, f"{_A}/GetHistory", "knowledge", (),
              "every perception received, accepted or not"),
    Interface("plan", Kind.SERVICE, f"{_A}/Plan", "planner", ("executive",),
              "any registered planner, as a service"),
    Interface("<node>/change_state", Kind.SERVICE, "lifecycle_msgs/ChangeState", "every node",
              ("ros up",), "configure and activate (rclpy.lifecycle)"),
    Interface("<node>/get_state", Kind.SERVICE, "lifecycle_msgs/GetState", "every node",
              ("ros up",), "the lifecycle state, asked before a transition"),
    Interface("execute_task", Kind.ACTION, f"{_A}/ExecuteTask", "executive", ("ros run",),
              "plan, dispatch, monitor, replan; cancel aborts"),
)

#: Where each node sits in the picture (x, y).
_PLACES = {"world": (0.0, 1.0), "perception": (1.6, 1.6), "knowledge": (3.2, 1.6),
           "planner": (3.2, 0.4), "executive": (1.6, 0.4), "ros run": (1.6, -0.7)}
_COLOURS = {Kind.TOPIC: "#1f77b4", Kind.SERVICE: "#2ca02c", Kind.ACTION: "#d62728"}


def full_name(interface: Interface) -> str:
    """The interface's full ROS name."""
    return interface.name if interface.name.startswith("/") else f"/artiplan/{interface.name}"


def table() -> str:
    """The markdown table of every interface."""
    lines = ["| name | kind | type | offered by | used by | what |",
             "| --- | --- | --- | --- | --- | --- |"]
    for i in INTERFACES:
        users = ", ".join(i.users) or "(users)"
        lines.append(f"| `{full_name(i)}` | {i.kind.value} | `{i.type}` | {i.by} | {users} "
                     f"| {i.what} |")
    return "\n".join(lines) + "\n"


def draw(path: Path) -> None:
    """The node graph as a PNG: nodes, and an arrow per interface from who offers it to
    who uses it (topics blue, services green, actions red)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from artiplan.fileio import write_output

    fig, ax = plt.subplots(figsize=(11, 6.5))
    pairs: dict[tuple[str, str], list[Interface]] = {}
    for i in INTERFACES:
        for user in i.users:
            if i.by in _PLACES and i.name != "/clock":
                pairs.setdefault((i.by, user), []).append(i)
    for (a, b), names in pairs.items():
        (x0, y0), (x1, y1) = _PLACES[a], _PLACES[b]
        # Two nodes that talk both ways: each direction bows to its own side (arc3 bends
        # to the right of travel), its label at the bow's middle.
        base = 0.5 if (b, a) in pairs else 0.0
        for k, i in enumerate(names):
            bend = base + 0.12 * (k - (len(names) - 1) / 2)
            ax.annotate("", xy=(x1, y1), xytext=(x0, y0),
                        arrowprops={"arrowstyle": "-|>", "color": _COLOURS[i.kind],
                                    "shrinkA": 38, "shrinkB": 38, "lw": 1.4,
                                    "connectionstyle": f"arc3,rad={bend}"})
        label = "\n".join(i.name for i in names)
        mx = (x0 + x1) / 2 + base / 2 * (y1 - y0)
        my = (y0 + y1) / 2 - base / 2 * (x1 - x0)
        ax.text(mx, my, label, fontsize=7, ha="center", va="center",
                bbox={"boxstyle": "round", "fc": "white", "ec": "0.8", "alpha": 0.9})
    for name, (x, y) in _PLACES.items():
        ax.text(x, y, name, fontsize=12, ha="center", va="center", weight="bold",
                bbox={"boxstyle": "round,pad=0.6", "fc": "#fff5d6", "ec": "0.3"})
    for kind, colour in _COLOURS.items():
        ax.plot([], [], color=colour, label=kind.value)
    ax.legend(loc="lower right", fontsize=9)
    ax.set_title("artiplan's ROS 2 nodes under /artiplan (the world publishes /clock to all)")
    ax.set_xlim(-0.6, 3.9)
    ax.set_ylim(-1.1, 2.0)
    ax.axis("off")
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    write_output(path, buffer.getvalue())
