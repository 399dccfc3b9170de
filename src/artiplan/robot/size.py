"""The robot loop's size guard: a run is refused, with an estimate, before it starts when
the object is far beyond what the simulated table holds (docs/explanation/limits.md).

Each 5° motion sub-step checks every pair of non-adjacent links for contact, every planning
call regenerates the task's PDDL, and every sub-step is a GIF frame; measured here, a
30-link run takes about a minute and 1.3 GB. ``run --joints 100000`` would never finish.
"""

from __future__ import annotations

from artiplan.errors import TooLargeError

#: The most links a run takes without ``--force`` (the paper's objects have 3 and 7).
MAX_RUN_LINKS = 30
#: The width of the simulated table, metres (:class:`artiplan.robot.scene.Workspace`).
TABLE_WIDTH_M = 2.0


def check_run_size(links: int, link_length_m: float, *, force: bool = False) -> None:
    """Raise TooLargeError, with the estimate, for a run beyond the limit (unless forced)."""
    if links <= MAX_RUN_LINKS or force:
        return
    pairs = links * (links - 1) // 2
    length = links * link_length_m
    raise TooLargeError(
        f"refused: a robot run with {links} links checks about {pairs:,} link pairs for "
        f"contact in every 5° motion sub-step, and its chain is {length:,.1f} m long on a "
        f"{TABLE_WIDTH_M:g} m table; the limit is {MAX_RUN_LINKS} links (--force to go ahead)"
    )
