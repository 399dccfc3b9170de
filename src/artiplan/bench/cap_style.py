"""CAP-style chains for ``bench exact``: the exact solver against admissible A* on the CAP
group's kind of model (docs/explanation/exactness.md).

The domain is the one of ``tests/fixtures/pddl/cap-simplified`` (a test checks they are
the same text): ``increase_angle`` / ``decrease_angle ?child_link ?a1 ?a2`` turn a link one
step about the joint to its parent, and every link it ``Affected``-carries turns with it.
Each row runs, as a user runs them (``artiplan solve``, own process, same limits), the
``exact`` planner and the built-in ``--search astar`` (admissible, so optimal when it ends),
on one random task per size, and reports medians and the same-run ratio.
"""

from __future__ import annotations

import itertools
import statistics
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from artiplan import values
from artiplan.errors import InputError, InternalError

if TYPE_CHECKING:
    import random

    from artiplan.engines.protocol import Limits, PlanResult

CAP_DOMAIN = """\
; A CAP-style simplified chain (after the CAP group's one-operator model, here with both
; directions): increase_angle / decrease_angle turn ?child_link one step about the joint to
; its parent, and every link it Affects turns with it. A link without a parent (the base)
; cannot turn. AngleOf is the link's absolute orientation; NextAngle orders the cycle.
(define (domain cap-simplified)
  (:requirements :strips :typing :conditional-effects :existential-preconditions)
  (:types link angle)
  (:predicates (IsChildOf ?child ?parent - link)
               (Affected ?moved ?by - link)
               (AngleOf ?l - link ?a - angle)
               (NextAngle ?a1 ?a2 - angle))
  (:action increase_angle
    :parameters (?child_link - link ?a1 ?a2 - angle)
    :precondition (and (exists (?parent - link) (IsChildOf ?child_link ?parent))
                       (AngleOf ?child_link ?a1) (NextAngle ?a1 ?a2))
    :effect (and (not (AngleOf ?child_link ?a1)) (AngleOf ?child_link ?a2)
                 (forall (?l - link ?b1 ?b2 - angle)
                   (when (and (Affected ?l ?child_link) (AngleOf ?l ?b1) (NextAngle ?b1 ?b2))
                         (and (not (AngleOf ?l ?b1)) (AngleOf ?l ?b2))))))
  (:action decrease_angle
    :parameters (?child_link - link ?a1 ?a2 - angle)
    :precondition (and (exists (?parent - link) (IsChildOf ?child_link ?parent))
                       (AngleOf ?child_link ?a1) (NextAngle ?a2 ?a1))
    :effect (and (not (AngleOf ?child_link ?a1)) (AngleOf ?child_link ?a2)
                 (forall (?l - link ?b1 ?b2 - angle)
                   (when (and (Affected ?l ?child_link) (AngleOf ?l ?b1) (NextAngle ?b2 ?b1))
                         (and (not (AngleOf ?l ?b1)) (AngleOf ?l ?b2)))))))
"""

BASE = "base"


def cap_problem(
    links: int,
    step: int,
    initial: Sequence[int],
    goal: Sequence[int | None],
    *,
    affected: Sequence[tuple[int, int]] | None = None,
    metric: bool = False,
) -> str:
    """A problem: moving link ``m{i}`` (1-based) starts at ``initial[i-1]·step`` degrees.

    ``goal`` entries are in steps too (None leaves the link free); ``affected`` lists
    ``(moved, by)`` link numbers (default: every link after ``by``).
    """
    names = [BASE] + [f"m{i}" for i in range(1, links + 1)]
    angles = [f"a{d}" for d in range(0, 360, step)]
    size = len(angles)
    if affected is None:
        affected = [(m, b) for b in range(1, links + 1) for m in range(b + 1, links + 1)]
    init = [f"(IsChildOf {c} {p})" for p, c in itertools.pairwise(names)]
    init += [f"(Affected {names[m]} {names[b]})" for m, b in affected]
    init += [f"(NextAngle {angles[k]} {angles[(k + 1) % size]})" for k in range(size)]
    init += [f"(AngleOf {names[i]} {angles[v % size]})" for i, v in enumerate(initial, 1)]
    goals = [f"(AngleOf {names[i]} {angles[v % size]})" for i, v in enumerate(goal, 1)
             if v is not None]
    if metric:
        init.append("(= (total-cost) 0)")
    return "\n".join([
        "(define (problem cap-style)",
        "  (:domain cap-simplified)",
        f"  (:objects {' '.join(names)} - link {' '.join(angles)} - angle)",
        "  (:init " + "\n    ".join(init) + ")",
        "  (:goal (and " + " ".join(goals) + "))",
        "  (:metric minimize (total-cost)))" if metric else ")",
    ]) + "\n"


def cap_sizes(text: str) -> list[tuple[int, int]]:
    """``LINKSxSTEP,…`` (``none``: no rows)."""
    if text == "none":
        return []
    try:
        return values.joint_sizes(text)
    except ValueError as exc:
        raise InputError(f"--cap: {exc}") from None


def _runs(planner: str, options: dict[str, str], files: tuple[Path, Path], repeats: int,
          limits: Limits) -> list[PlanResult]:
    """Up to ``repeats`` runs as a user runs them; the first unsolved run ends the series."""
    from artiplan.bench.measure import solve_whole_process
    from artiplan.engines.protocol import Status

    runs = []
    for _ in range(repeats):
        runs.append(solve_whole_process(planner, *files, limits, options))
        if runs[-1].status is not Status.SOLVED:
            break
    return runs


def _wall(runs: list[PlanResult]) -> float:
    return statistics.median(r.wall_seconds for r in runs)


def cap_rows(sizes: list[tuple[int, int]], repeats: int, limits: Limits,
             rng: random.Random) -> list[list[str]]:
    """One row per size: exact and A* medians (wall s), plan lengths and A* / exact."""
    from artiplan.engines.protocol import Status

    rows = []
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-cap-") as tmp:
        for links, step in sizes:
            size = 360 // step
            start = [rng.randrange(size) for _ in range(links)]
            goal = [rng.randrange(size) for _ in range(links)]
            files = Path(tmp) / f"d{links}x{step}.pddl", Path(tmp) / f"p{links}x{step}.pddl"
            files[0].write_text(CAP_DOMAIN, encoding="utf-8")
            files[1].write_text(cap_problem(links, step, start, goal), encoding="utf-8")
            exact = _runs("exact", {}, files, repeats, limits)
            astar = _runs("builtin", {"search": "astar"}, files, repeats, limits)
            if exact[-1].status is not Status.SOLVED or exact[-1].plan is None:
                raise InternalError(f"exact did not solve a CAP-style task: {exact[-1].message}")
            optimum = len(exact[-1].plan)
            solved = astar[-1].status is Status.SOLVED and astar[-1].plan is not None
            if solved and len(astar[-1].plan or ()) != optimum:
                raise InternalError("admissible A* and exact disagree on a CAP-style optimum")
            ratio = _wall(astar) / max(_wall(exact), 1e-9)
            rows.append([
                f"{links}", f"{step}°", f"{size ** links:.3g}", f"{optimum}",
                f"{_wall(exact):.2f}",
                f"{_wall(astar):.2f}" if solved else f"{astar[-1].status.value}",
                f"{ratio:.2f}×" if solved else f"> {ratio:.0f}×",
            ])
    return rows
