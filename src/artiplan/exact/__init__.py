"""The exact optimal solver for articulated-object chains (both models, both variants).

:mod:`~artiplan.exact.moves` holds the mathematics and its optimality proof,
:mod:`~artiplan.exact.chain` recognises a chain in PDDL written by anyone, and
:mod:`~artiplan.exact.emit` writes the ground plan.
"""

from artiplan.exact.chain import Chain, recognise
from artiplan.exact.moves import Shift
from artiplan.exact.solve import (
    chain_plan,
    instance_chain,
    optimal_length,
    optimal_moves,
    solve_exact,
    solve_instance,
)

__all__ = [
    "Chain",
    "Shift",
    "chain_plan",
    "instance_chain",
    "optimal_length",
    "optimal_moves",
    "recognise",
    "solve_exact",
    "solve_instance",
]
