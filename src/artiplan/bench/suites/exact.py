"""``artiplan bench exact``: the exact solver's speed, against same-run peers (in-process).

For each size (j* joints, δ degrees) it times in this process, as medians of repeats
(:func:`artiplan.bench.measure.median_times`) on one random task:
the numpy dynamic programme with plan reconstruction (the solver's path), the same
recursion in plain Python (the peer: ratio = Python / numpy), the basic model, and writing
the ground plan. A BFS over the whole group of a small size is the second peer, and the
full file-to-validated-plan path of the ``exact`` planner is reported for two tasks.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from artiplan import values
from artiplan.bench.options import option

if TYPE_CHECKING:
    import random

DEFAULT_SIZES = "10x90,100x30,1000x10,1000x5,5000x10"
DEFAULT_GROUND = "basic:20,basic:100,conditional:10,conditional:20"
DEFAULT_CAP = "3x30,4x30,5x45,3x10,4x20,6x60,8x10,12x10"


@dataclass(frozen=True, slots=True)
class ExactOptions:
    """The options of ``bench exact``."""

    sizes: str = option(DEFAULT_SIZES,
                        f"comma-separated JOINTSxSTEP sizes (default {DEFAULT_SIZES})")
    repeats: int = option(15, "timed repeats per size", parse=values.count)
    seed: int = option(0, "seed of the random tasks")
    output: Path | None = option(None, "also write the report to this file", short="-o",
                                 aliases=("--out",))
    no_files: bool = option(False, "skip the file-to-validated-plan runs of the exact planner")
    ground: str = option(DEFAULT_GROUND, "comma-separated MODEL:JOINTS tasks for the ground-route "
                         f"rows, at 10° (default {DEFAULT_GROUND}; 'none' skips them and the "
                         "group search)")
    cap: str = option(DEFAULT_CAP, "comma-separated LINKSxSTEP CAP-style chains: exact against "
                      f"admissible A*, each as its own process (default {DEFAULT_CAP}; 'none' "
                      "skips them)")
    timeout: float = option(60.0, "CPU and wall seconds per run of a CAP-style row",
                            parse=values.seconds)
    memory: int = option(3000, "megabytes per run of a CAP-style row", parse=values.megabytes)


def _sizes(text: str) -> list[tuple[int, int]]:
    from artiplan.errors import InputError

    try:
        return values.joint_sizes(text)
    except ValueError as exc:
        raise InputError(f"--sizes: {exc}") from None


def python_length(initial: Sequence[int], goal: Sequence[int], size: int) -> int:
    """The conditional optimum by the same recursion in plain Python (the timing peer)."""
    d = [(b - a) % size for a, b in zip(initial, goal, strict=True)]
    e = [d[0]] + [d[k] - d[k - 1] for k in range(1, len(d))]

    def cd(r: int) -> int:
        r %= size
        return min(r, size - r)

    best = [0] + [1 << 40] * (size - 1)
    for ek in e[1:]:
        f = [cd(r) + cd(ek + r) for r in range(size)]
        best = [min(best[(big - r) % size] + f[r] for r in range(size)) for big in range(size)]
    return min(best[big] + cd(e[0] - big) for big in range(size))


def _size_row(joints: int, step: int, repeats: int, rng: random.Random) -> list[str]:
    from artiplan.bench.measure import median_times
    from artiplan.exact import instance_chain
    from artiplan.exact.emit import plan_steps
    from artiplan.exact.moves import basic_shifts, conditional_length, conditional_shifts
    from artiplan.formulations import Model
    from artiplan.instances import generate_instance

    size = 360 // step
    instance = generate_instance(Model.CONDITIONAL, joints, step, rng.randrange(10**9))
    start, goal = instance.initial.orientations, instance.goal.orientations
    numpy = median_times(lambda: conditional_shifts(start, goal, size), repeats)
    peer_repeats = max(1, min(repeats, int(2e6 // (joints * size * size))))
    python = median_times(lambda: python_length(start, goal, size), peer_repeats)
    length = conditional_length(start, goal, size)
    if python_length(start, goal, size) != length:
        raise AssertionError("the plain-Python peer disagrees with the solver")
    basic = median_times(lambda: basic_shifts(start, goal, size), repeats)
    chain = instance_chain(instance)
    moves = conditional_shifts(start, goal, size)
    emit = median_times(lambda: plan_steps(chain, moves), repeats)
    return [
        f"{joints}",
        f"{step}°",
        f"{size}",
        f"{length}",
        f"{numpy.wall * 1e3:.2f}",
        f"{numpy.cpu * 1e3:.2f}",
        f"{python.cpu * 1e3:.1f}",
        f"{python.cpu / max(numpy.cpu, 1e-9):.1f}× ({python.wall / numpy.wall:.1f}× wall)",
        f"{basic.wall * 1e3:.2f}",
        f"{emit.wall * 1e3:.2f}",
        f"{(numpy.cpu + emit.cpu) * 1e3:.1f}",
    ]


def _bfs_row(rng: random.Random, repeats: int) -> list[str]:
    import itertools

    import numpy as np

    from artiplan.bench.measure import median_times
    from artiplan.exact.moves import conditional_shifts

    joints, size = 5, 12
    digits = np.array(list(itertools.product(range(size), repeat=joints)), dtype=np.int64)
    weights = size ** np.arange(joints - 1, -1, -1)
    vectors = [[int(k >= i) for k in range(joints)] for i in range(joints)]
    vectors += [[int(k < m) for k in range(joints)] for m in range(1, joints)]
    tables = [((digits + s * np.array(v)) % size) @ weights for v in vectors for s in (1, -1)]

    def bfs() -> Any:
        dist = np.full(size**joints, -1)
        dist[0], frontier, depth = 0, np.array([0]), 0
        while frontier.size:
            depth += 1
            reached = np.unique(np.concatenate([t[frontier] for t in tables]))
            reached = reached[dist[reached] < 0]
            dist[reached], frontier = depth, reached
        return dist

    bfs_s = median_times(bfs, max(1, repeats // 5)).wall
    start = [rng.randrange(size) for _ in range(joints)]
    goal = [rng.randrange(size) for _ in range(joints)]
    dp_s = median_times(lambda: conditional_shifts(start, goal, size), repeats).wall
    return [
        f"{joints}",
        f"{size}",
        f"{bfs_s * 1e3:.1f}",
        f"{dp_s * 1e3:.3f}",
        f"{bfs_s / dp_s:.0f}×",
    ]


def _file_rows(rng: random.Random) -> list[list[str]]:
    import tempfile

    from artiplan.engines.exact import ExactPlanner
    from artiplan.engines.protocol import Limits
    from artiplan.formulations import Model
    from artiplan.instances import generate_instance, write_instance_files

    rows = []
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-exact-") as tmp:
        for model, joints, step in [(Model.BASIC, 1000, 10), (Model.CONDITIONAL, 100, 10)]:
            instance = generate_instance(model, joints, step, rng.randrange(10**9))
            folder = write_instance_files(instance, Path(tmp) / model.value)
            result = ExactPlanner().solve(folder / "domain.pddl", folder / "problem.pddl", Limits())
            stats = result.stats
            rows.append(
                [
                    model.value,
                    f"{joints}",
                    f"{step}°",
                    result.status.value,
                    f"{stats.get('plan_length', '-')}",
                    f"{float(stats.get('parse_seconds', 0)):.2f}",
                    f"{float(stats.get('solve_seconds', 0)) * 1e3:.1f}",
                    f"{float(stats.get('validate_seconds', 0)):.2f}",
                ]
            )
    return rows


def _ground_tasks(text: str) -> list[tuple[str, int]]:
    from artiplan.errors import InputError
    from artiplan.formulations import Model

    if text == "none":
        return []
    tasks = []
    for item in text.split(","):
        model, _, joints = item.strip().partition(":")
        planar = {m.value for m in Model.planar()}
        if model not in planar or not joints.isdigit() or int(joints) < 1:
            raise InputError(f"--ground: {item!r} is not MODEL:JOINTS, e.g. conditional:20")
        tasks.append((model, int(joints)))
    return tasks


def _ground_rows(tasks: list[tuple[str, int]], rng: random.Random) -> list[list[str]]:
    """The chain route (median of 3) against one run of each ground-route stage (CPU)."""
    import time

    from artiplan.bench.measure import median_times
    from artiplan.exact.abelian import Generator, solve_group
    from artiplan.exact.commutative import recognise_commutative
    from artiplan.exact.emit import commutative_plan
    from artiplan.exact.solve import solve_task
    from artiplan.exact.transitions import Refusal
    from artiplan.formulations import Model, domain_pddl, problem_pddl
    from artiplan.grounding.ground import ground
    from artiplan.instances import generate_instance
    from artiplan.pddl.parser import parse_domain, parse_problem

    rows = []
    for name, joints in tasks:
        model = Model(name)
        instance = generate_instance(model, joints, 10, rng.randrange(10**9))
        domain = parse_domain(domain_pddl(model, instance.variant), "<domain>")
        problem = parse_problem(problem_pddl(instance), "<problem>", domain)
        chain = median_times(functools.partial(solve_task, domain, problem), 3)
        marks = [time.process_time()]
        task = ground(domain, problem)
        marks.append(time.process_time())
        found = recognise_commutative(task)
        marks.append(time.process_time())
        if isinstance(found, Refusal):
            raise AssertionError(f"the ground route refuses a paper task: {found.why}")
        gens = [Generator(t.shift, t.cost) for t in found.transformations]
        solution = solve_group(found.sizes, found.initial, found.goal, gens)
        marks.append(time.process_time())
        commutative_plan(found, solution.counts)
        marks.append(time.process_time())
        if solution.cost != solve_task(domain, problem).cost:
            raise AssertionError("the two routes disagree")
        ground_s, recognise_s, solve_s, plan_s = (b - a for a, b in itertools.pairwise(marks))
        rows.append([
            model.value, f"{joints}", f"{solution.cost}", f"{chain.cpu * 1e3:.1f}",
            f"{ground_s:.2f}", f"{recognise_s:.2f}", f"{solve_s * 1e3:.1f}", f"{plan_s * 1e3:.1f}",
            f"{(marks[-1] - marks[0]) / max(chain.cpu, 1e-9):.0f}×",
        ])
    return rows


def _group_rows(rng: random.Random, repeats: int) -> list[list[str]]:
    """The uniform-cost group search on rings ``±(v_i + v_{i+1})`` (no interval order)."""
    from artiplan.bench.measure import median_times
    from artiplan.exact.abelian import Generator, solve_group

    rows = []
    for n, g in [(4, 12), (5, 12), (4, 36)]:
        gens = [Generator(tuple(sorted(((v, s % g), ((v + 1) % n, s % g)))), 1)
                for v in range(n) for s in (1, -1)]
        goal = [0] * n  # a random reachable goal: the ring keeps the parity of the sum
        for gen in gens:
            count = rng.randrange(g)
            for v, k in gen.shift:
                goal[v] = (goal[v] + count * k) % g
        cost = solve_group([g] * n, [0] * n, goal, gens).cost
        call = functools.partial(solve_group, [g] * n, [0] * n, goal, gens)
        timed = median_times(call, max(1, repeats // 5))
        rows.append([f"{n}", f"{g}", f"{g**n}", f"{cost}", f"{timed.cpu * 1e3:.0f}"])
    return rows


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    return lines + ["| " + " | ".join(row) + " |" for row in rows]


def run(options: ExactOptions, log: TextIO) -> str:
    """Time the exact solver at each size; returns the Markdown report (also to ``--out``)."""
    import random

    from artiplan.bench.cap_style import cap_rows, cap_sizes
    from artiplan.engines.protocol import Limits
    from artiplan.fileio import atomic_write_text

    sizes = _sizes(options.sizes)
    _ground_tasks(options.ground)  # bad input stops before any timing
    cap = cap_sizes(options.cap)
    rng = random.Random(options.seed)
    out = [
        "# Exact solver benchmark (in-process)",
        "",
        f"Medians of {options.repeats} repeats (the plain-Python peer: fewer on large sizes), "
        "one random conditional task per size, milliseconds.",
        "",
    ]
    out += _table(
        [
            "j*",
            "δ",
            "g",
            "optimum",
            "DP wall",
            "DP CPU",
            "plain-Python CPU",
            "peer ratio (CPU)",
            "basic wall",
            "emit plan wall",
            "DP + plan CPU",
        ],
        [_size_row(j, s, options.repeats, rng) for j, s in sizes],
    )
    out += ["", "Peer: BFS over the whole group (all 12^5 goals at once) vs one DP call.", ""]
    out += _table(["j*", "g", "BFS ms", "DP ms", "ratio"], [_bfs_row(rng, options.repeats)])
    if not options.no_files:
        out += ["", "The `exact` planner from files, in-process (parse s, solve ms, "
                "validate s):", ""]
        out += _table(
            ["model", "j*", "δ", "status", "length", "parse", "solve", "validate"], _file_rows(rng)
        )
    ground = _ground_tasks(options.ground)
    if ground:
        out += ["", "Ground route (ground s, recognise s, solve ms, plan ms; CPU) against the "
                "chain route (CPU ms, median of 3) on one task each, δ = 10°:", ""]
        out += _table(["model", "j*", "optimum", "chain", "ground", "recognise", "solve", "plan",
                       "ground / chain"], _ground_rows(ground, rng))
        out += ["", "Group search (uniform-cost, whole group) on rings of generators, CPU ms:", ""]
        out += _table(["variables", "g", "states", "optimum", "search"],
                      _group_rows(rng, options.repeats))
    if cap:
        out += ["", f"CAP-style chains (`{options.cap}`): `exact` against the built-in "
                "`--search astar` (admissible), each run as `artiplan solve` in its own process "
                f"(limits {options.timeout:g} s, {options.memory} MB); medians of "
                f"{min(options.repeats, 3)} wall s, A* / exact in the same run:", ""]
        limits = Limits(cpu_seconds=options.timeout, wall_seconds=options.timeout,
                        memory_mb=options.memory)
        out += _table(["links", "δ", "states", "optimum", "exact", "A*", "A* / exact"],
                      cap_rows(cap, min(options.repeats, 3), limits, rng))
    text = "\n".join(out) + "\n"
    if options.output is not None:
        atomic_write_text(options.output, text)
    return text
