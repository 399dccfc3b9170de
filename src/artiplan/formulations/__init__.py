"""The paper's two PDDL formulations (basic, conditional) in two variants (paper, exact).

Domain and problem text come from :func:`domain_pddl` and :func:`problem_pddl`; states
decode to configurations with :func:`decode_state`; :func:`physical_rotation` says what a
plan step makes the robot do.
"""

from artiplan.formulations.domains import domain_pddl
from artiplan.formulations.kinds import (
    Encoding,
    Model,
    ProblemSpec,
    TaskSpec,
    Variant,
    domain_name,
)
from artiplan.formulations.problems import (
    GroundAtom,
    affected_atoms,
    angle_atoms,
    goal_atoms,
    initial_atoms,
    problem_pddl,
    static_atoms,
)
from artiplan.formulations.semantics import (
    Rotation,
    decode_state,
    encode_step,
    physical_rotation,
    successor_configuration,
)

__all__ = [
    "Encoding",
    "GroundAtom",
    "Model",
    "ProblemSpec",
    "Rotation",
    "TaskSpec",
    "Variant",
    "affected_atoms",
    "angle_atoms",
    "decode_state",
    "domain_name",
    "domain_pddl",
    "encode_step",
    "goal_atoms",
    "initial_atoms",
    "physical_rotation",
    "problem_pddl",
    "static_atoms",
    "successor_configuration",
]
