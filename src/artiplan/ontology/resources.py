"""The ontology's data files, shipped in the package: the TBox, the shapes, the rules and
the queries (read once per process; they never change while it runs)."""

from __future__ import annotations

import functools
from importlib import resources

#: The rule run first on a state given as joint angles (a perception of ``joints``): the
#: orientations, by forward kinematics. A state given as orientations has nothing for it.
JOINT_ANGLE_RULE = "rules/state/00-orientations-from-joint-angles.rq"
#: The rules run on every new state (a perception, the goal, an expected effect), in order:
#: each may use what the ones before derived.
STATE_RULES = (
    "rules/state/01-bins.rq",
    "rules/state/02-joint-angles.rq",
    "rules/state/03-first-joint-angle.rq",
)
#: The rules run once on the object: the facts of its structure the PDDL needs.
STRUCTURE_RULES = (
    "rules/structure/01-connected.rq",
    "rules/structure/02-angle-before.rq",
    "rules/structure/03-affected.rq",
    "rules/structure/04-allowed-bends.rq",
)
#: The update run on every accepted perception: the belief follows it.
BELIEF_RULE = "rules/belief.ru"
#: The same belief computed from the whole history (when a knowledge base is opened).
HISTORY_BELIEF_RULE = "rules/belief-from-history.ru"


@functools.cache
def text(name: str) -> str:
    """The text of ``data/<name>`` (e.g. ``tbox.ttl``, ``queries/belief.rq``)."""
    return resources.files("artiplan.ontology").joinpath("data", name).read_text("utf-8")
