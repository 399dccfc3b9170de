"""The paper's PDDL formulations as objects (docs/explanation/models.md).

:data:`FORMULATIONS` maps each :class:`Model` to its :class:`Formulation` (basic, conditional),
made in a :class:`Variant` (paper, exact); :data:`SPATIAL_FORMULATIONS` maps each
:class:`Model` to its :class:`SpatialFormulation` (basic3d, conditional3d: chains in
space, docs/explanation/spatial.md). A formulation builds the domain and problem
trees, and says what states and steps mean: :meth:`~Formulation.decode_state`,
:meth:`~Formulation.physical_rotation`, :meth:`~Formulation.encode_step`, and the
:class:`AngleFrame` of its values (the robot's reading frame). The functions below ask the
formulation of a task: :func:`domain_pddl`, :func:`problem_pddl`, :func:`decode_state`, ….
"""

from artiplan.formulations.api import (
    affected_atoms,
    angle_atoms,
    decode_state,
    domain_pddl,
    encode_step,
    goal_atoms,
    initial_atoms,
    physical_rotation,
    problem_pddl,
    static_atoms,
    successor_configuration,
)
from artiplan.formulations.formulation import ACTIONS, Formulation
from artiplan.formulations.frames import AngleFrame
from artiplan.formulations.kinds import (
    Encoding,
    Model,
    ProblemSpec,
    TaskSpec,
    Variant,
    domain_name,
)
from artiplan.formulations.registry import (
    FORMULATIONS,
    SPATIAL_FORMULATIONS,
    formulation,
    formulation_of,
    spatial_formulation,
)
from artiplan.formulations.spatial import SpatialFormulation, SpatialProblemSpec
from artiplan.formulations.terms import GroundAtom, Move, Rotation

__all__ = [
    "ACTIONS",
    "FORMULATIONS",
    "SPATIAL_FORMULATIONS",
    "AngleFrame",
    "Encoding",
    "Formulation",
    "GroundAtom",
    "Model",
    "Move",
    "ProblemSpec",
    "Rotation",
    "SpatialFormulation",
    "SpatialProblemSpec",
    "TaskSpec",
    "Variant",
    "affected_atoms",
    "angle_atoms",
    "decode_state",
    "domain_name",
    "domain_pddl",
    "encode_step",
    "formulation",
    "formulation_of",
    "goal_atoms",
    "initial_atoms",
    "physical_rotation",
    "problem_pddl",
    "spatial_formulation",
    "static_atoms",
    "successor_configuration",
]
