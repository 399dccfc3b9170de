"""Joint limits in PDDL without numbers: the encodings by name (docs/explanation/joint-limits.md).

A formulation made with limits holds one :class:`LimitEncoding` of its angle frame; the base
class adds what it asks for. An encoding is one module plus one line in
:data:`LIMIT_ENCODINGS`; :data:`DEFAULT_ENCODINGS` says which a frame uses unless a task
names another.
"""

from __future__ import annotations

from artiplan.errors import InputError
from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.limit_encoding import LimitEncoding
from artiplan.formulations.limits_bends import BendFluents
from artiplan.formulations.limits_derived import DerivedAngles, DerivedAnglesBendGoal
from artiplan.formulations.limits_neighbour import NeighbourAngle
from artiplan.formulations.limits_relative import WithinLimit

#: Encoding name -> the encoding. Add one line per encoding.
LIMIT_ENCODINGS: dict[str, LimitEncoding] = {
    "within-limit": WithinLimit(),
    "bends": BendFluents(),
    "neighbour": NeighbourAngle(),
    "derived": DerivedAngles(),
    "derived-bends": DerivedAnglesBendGoal(),
}

#: The encoding of each frame when a task does not name one.
DEFAULT_ENCODINGS: dict[AngleFrame, str] = {
    AngleFrame.RELATIVE: "within-limit",
    AngleFrame.ABSOLUTE: "bends",
}

#: The predicates that state limits, in any encoding.
LIMIT_PREDICATES = frozenset({"within-limit", "bend-ok", "bend-step"})

#: Why the exact solver refuses limited tasks.
EXACT_REFUSAL = (
    "joint limits forbid some states, and the min-plus DP assumes every state is allowed "
    "and every move always applies; for an optimal plan use --search astar"
)


def limit_encoding(frame: AngleFrame, name: str | None = None) -> LimitEncoding:
    """The encoding ``name`` (None: the frame's default); it must be one of ``frame``."""
    chosen = DEFAULT_ENCODINGS[frame] if name is None else name
    encoding = LIMIT_ENCODINGS.get(chosen)
    if encoding is None or encoding.frame is not frame:
        known = ", ".join(n for n, e in LIMIT_ENCODINGS.items() if e.frame is frame)
        raise InputError(f"no joint-limit encoding {chosen!r} for the {frame.value} frame "
                         f"(known: {known})")
    return encoding
