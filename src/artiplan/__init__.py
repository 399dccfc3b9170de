"""artiplan: automated planning for robot manipulation of articulated objects.

The package is layered so that data flows one way::

    model (object, kinematics) -> formulations (PDDL) -> pddl (parse) -> grounding/search
    -> engines (Planner protocol) -> validate -> robot (execution)

Nothing below :mod:`artiplan.cli` imports it.
"""

__version__ = "0.1.0"
