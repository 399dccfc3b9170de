"""unified-planning integration: the ``artiplan`` engine, and UP problems into artiplan.

Importing this package registers the engine in UP's global environment (that is what the
package is for), so ``OneshotPlanner(name="artiplan")`` works afterwards; call
:func:`register` for another environment. :func:`solve_up_problem` goes the other way: a
UP problem through any artiplan planner.
"""

from __future__ import annotations

from typing import Any

from artiplan.up.bridge import UPSolution, solve_up_problem, solve_up_problem_mapped

ENGINE_NAME = "artiplan"


def register(environment: Any = None) -> None:
    """Add the ``artiplan`` engine to ``environment``'s factory (default: UP's global one)."""
    import unified_planning.environment

    env = environment or unified_planning.environment.get_environment()
    if ENGINE_NAME not in env.factory.engines:
        env.factory.add_engine(ENGINE_NAME, "artiplan.up.engine", "ArtiplanEngine")


register()

__all__ = ["ENGINE_NAME", "UPSolution", "register", "solve_up_problem", "solve_up_problem_mapped"]
