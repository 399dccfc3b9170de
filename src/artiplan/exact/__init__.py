"""The exact optimal solver for commutative tasks (the paper's and the CAP models, any names).

:mod:`~artiplan.exact.solve` holds the entry points and the two routes;
:mod:`~artiplan.exact.commutative` recognises the class on the ground task and
:mod:`~artiplan.exact.abelian` solves it (proof sketch there), with the min-plus DP of
:mod:`~artiplan.exact.moves` (its own proof) and the group search of
:mod:`~artiplan.exact.quotient`; :mod:`~artiplan.exact.chain` recognises the paper's chain
on the lifted PDDL (the fast path), and :mod:`~artiplan.exact.emit` writes ground plans.
"""

from artiplan.exact.chain import Chain, recognise
from artiplan.exact.moves import Shift
from artiplan.exact.solve import (
    chain_plan,
    instance_chain,
    optimal_cost,
    optimal_length,
    optimal_moves,
    solve_exact,
    solve_instance,
    solve_task,
)

__all__ = [
    "Chain",
    "Shift",
    "chain_plan",
    "instance_chain",
    "optimal_cost",
    "optimal_length",
    "optimal_moves",
    "recognise",
    "solve_exact",
    "solve_instance",
    "solve_task",
]
