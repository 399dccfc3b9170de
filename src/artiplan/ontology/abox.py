"""The scene's asserted facts (ABox) from artiplan's model objects: the object and its
structure (joint kinds and limits included), the grid, the task, the goal. Only what is
given is asserted here; what follows from it (connections, angle order, ``affected``
facts, the bends a limit allows, bins, joint angles) the rules derive (``data/rules``)."""

from __future__ import annotations

from collections.abc import Iterable

from pyoxigraph import DefaultGraph, NamedNode, Quad

from artiplan.formulations import Model, Variant
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.model.limits import BendLimits
from artiplan.ontology.vocabulary import RDF_TYPE, ap, decimal, integer, scene, string
from artiplan.plan import PlanStep

OBJECT = scene("object")
SCENE_NODE = scene("scene")
GRID = scene("grid")
GOAL = scene("goal")


def scene_quads(
    obj: ArticulatedObject,
    grid: Grid,
    model: Model,
    variant: Variant,
    *,
    name: str,
    seed: int | None,
    limits: BendLimits | None = None,
    joint_kind: str | None = None,
) -> list[Quad]:
    """The scene, its object (links, joints, lengths, base, ``limits``, and each joint's
    kind, ``"stiff"``, ``"loose"`` or ``"flexible"``, when the object's maker says; a task
    file does not) and its grid of angles."""
    quads = [
        Quad(SCENE_NODE, RDF_TYPE, ap("Scene")),
        Quad(SCENE_NODE, ap("object"), OBJECT),
        Quad(SCENE_NODE, ap("grid"), GRID),
        Quad(SCENE_NODE, ap("taskName"), string(name)),
        Quad(SCENE_NODE, ap("model"), string(model.value)),
        Quad(SCENE_NODE, ap("variant"), string(variant.value)),
        Quad(OBJECT, RDF_TYPE, ap("ArticulatedObject")),
        Quad(OBJECT, ap("pddlName"), string(obj.name)),
        Quad(OBJECT, ap("baseXM"), decimal(obj.base[0])),
        Quad(OBJECT, ap("baseYM"), decimal(obj.base[1])),
        Quad(GRID, RDF_TYPE, ap("Grid")),
        Quad(GRID, ap("stepDeg"), integer(grid.step)),
        Quad(GRID, ap("size"), integer(grid.size)),
    ]
    if seed is not None:
        quads.append(Quad(SCENE_NODE, ap("seed"), integer(seed)))
    for i, link in enumerate(obj.link_names()):
        node = scene(link)
        quads += [
            Quad(node, RDF_TYPE, ap("ReferenceLink" if i == 0 else "Link")),
            Quad(OBJECT, ap("hasLink"), node),
            Quad(node, ap("linkOf"), OBJECT),
            Quad(node, ap("index"), integer(i)),
            Quad(node, ap("pddlName"), string(link)),
        ]
        if i:
            quads.append(Quad(node, ap("lengthM"), decimal(obj.lengths[i - 1])))
    for i, joint in enumerate(obj.joint_names(), start=1):
        node = scene(joint)
        quads += [
            Quad(node, RDF_TYPE, ap("Joint")),
            Quad(OBJECT, ap("hasJoint"), node),
            Quad(node, ap("jointOf"), OBJECT),
            Quad(node, ap("index"), integer(i)),
            Quad(node, ap("pddlName"), string(joint)),
            Quad(node, ap("upstreamLink"), scene(f"l{i - 1}")),
            Quad(node, ap("downstreamLink"), scene(f"l{i}")),
        ]
        if joint_kind is not None:
            quads.append(Quad(node, ap("jointKind"), ap(joint_kind.capitalize())))
    if limits is not None:
        quads += _limit_quads(limits)
    for k in range(grid.size):
        node = scene(grid.angle_name(k))
        quads += [
            Quad(node, RDF_TYPE, ap("Angle")),
            Quad(node, ap("onGrid"), GRID),
            Quad(node, ap("index"), integer(k)),
            Quad(node, ap("degrees"), integer(grid.degrees(k))),
            Quad(node, ap("pddlName"), string(grid.angle_name(k))),
        ]
    return quads


def _limit_quads(limits: BendLimits) -> list[Quad]:
    quads = [Quad(SCENE_NODE, ap("limitPreset"), string(limits.preset))]
    if limits.encoding is not None:
        quads.append(Quad(SCENE_NODE, ap("limitEncoding"), string(limits.encoding)))
    for i, degrees in enumerate(limits.degrees(), start=1):
        if degrees is not None:
            limit = scene(f"limit-j{i}")
            quads += [
                Quad(scene(f"j{i}"), ap("limit"), limit),
                Quad(limit, RDF_TYPE, ap("JointLimit")),
                Quad(limit, ap("maxBendDeg"), integer(degrees)),
            ]
    return quads


def state_quads(node_name: str, kind: str, configuration: Configuration,
                graph: NamedNode | DefaultGraph | None = None) -> list[Quad]:
    """A state of class ``kind`` (``Goal``, ``ExpectedState``) at ``configuration``'s grid
    orientations, in ``graph`` (the default graph if None); its bins and joint angles are
    the state rules' to derive."""
    node = scene(node_name)
    g = DefaultGraph() if graph is None else graph
    quads = [
        Quad(node, RDF_TYPE, ap("State"), g),
        Quad(node, RDF_TYPE, ap(kind), g),
        Quad(node, ap("describes"), OBJECT, g),
    ]
    for i, degrees in enumerate(configuration.degrees(), start=1):
        o = scene(f"{node_name}-l{i}")
        quads += [
            Quad(node, ap("orientation"), o, g),
            Quad(o, RDF_TYPE, ap("Orientation"), g),
            Quad(o, ap("ofLink"), scene(f"l{i}"), g),
            Quad(o, ap("valueDeg"), decimal(degrees), g),
        ]
    return quads


def plan_quads(name: str, steps: Iterable[PlanStep]) -> tuple[NamedNode, list[Quad]]:
    """A plan found for the problem ``name``, in its own graph: its steps in order, each the
    manipulation it performs (the joint, the turned and the held link, the direction); the
    plan's node and quads."""
    plan = scene(f"plan-{name}")
    quads = [Quad(plan, RDF_TYPE, ap("Plan"), plan),
             Quad(plan, ap("pddlName"), string(name), plan)]
    for k, step in enumerate(steps):
        node, action = scene(f"plan-{name}-step{k}"), scene(f"plan-{name}-action{k}")
        turned, held, joint = step.args[:3]
        direction = "Increase" if step.action == "increase-angle" else "Decrease"
        quads += [Quad(s, p, o, plan) for s, p, o in (
            (plan, ap("hasStep"), node),
            (node, RDF_TYPE, ap("PlanStep")),
            (node, ap("stepIndex"), integer(k)),
            (node, ap("performs"), action),
            (action, RDF_TYPE, ap("Manipulation")),
            (action, ap("pddlAction"), string(str(step))),
            (action, ap("aboutJoint"), scene(joint)),
            (action, ap("turnedLink"), scene(turned)),
            (action, ap("heldLink"), scene(held)),
            (action, ap("direction"), ap(direction)),
        )]
    return plan, quads
