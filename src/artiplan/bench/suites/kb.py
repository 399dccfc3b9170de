"""``artiplan bench kb``: the ontology knowledge base's latency (docs/ontology.md).

For chains of ``--links`` links (default 7, 50, 200) at 90°, conditional model, a
knowledge base on disk (its journal ``fsync``-ed) with ``--histories`` perceptions already
accepted (default 0 and 1,000): the median and 95th percentile of accepting one more
perception of every link (validate by the shapes + reason by the rules + store on disk +
the belief update) over ``--repeats`` perceptions, and of generating the problem by SPARQL
(the first problem alone, and the next ones; both in-process, wall and CPU time,
:func:`time.perf_counter` / ``process_time`` per
call). The peer in the same run: the formulation writing the same problem from Python
objects (``Formulation.problem_text``). Target: ≤ 100 ms per accepted perception at 50
links with 1,000 stored (a 10 Hz perception stream).
"""

from __future__ import annotations

import functools
import random
import statistics
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, TextIO

from artiplan import values
from artiplan.bench.options import int_list, option

if TYPE_CHECKING:
    from artiplan.instances import Instance
    from artiplan.ontology import SceneKB

TARGET_MS = 100.0


@dataclass(frozen=True, slots=True)
class KbOptions:
    """The options of ``bench kb``."""

    links: tuple[int, ...] = option((7, 50, 200), "chain lengths, comma-separated",
                                    parse=int_list)
    histories: tuple[int, ...] = option((0, 1000), "perceptions stored before timing",
                                        parse=int_list)
    repeats: int = option(30, "timed perceptions per cell (problems: a third)",
                          parse=values.count)
    seed: int = option(0, "seed of the tasks and perceptions")
    output: Path | None = option(None, "also write the report to this file", short="-o")


@dataclass(frozen=True, slots=True)
class Latency:
    """Median and 95th percentile of one operation, wall and CPU, in milliseconds."""

    median_ms: float
    p95_ms: float
    cpu_median_ms: float


def _latencies(functions: list[Callable[[], object]], repeats: int) -> list[Latency]:
    """Each function's latency, timed in turn (one call of each per round): the cells of
    one chain length are measured under the same load, so their ratio is the history's."""
    walls: list[list[float]] = [[] for _ in functions]
    cpus: list[list[float]] = [[] for _ in functions]
    for _ in range(max(1, repeats)):
        for k, function in enumerate(functions):
            wall, cpu = time.perf_counter(), time.process_time()
            function()
            cpus[k].append(1000 * (time.process_time() - cpu))
            walls[k].append(1000 * (time.perf_counter() - wall))
    out = []
    for wall_ms, cpu_ms in zip(walls, cpus, strict=True):
        ordered = sorted(wall_ms)
        p95 = ordered[min(len(ordered) - 1, round(0.95 * (len(ordered) - 1)))]
        out.append(Latency(statistics.median(wall_ms), p95, statistics.median(cpu_ms)))
    return out


@dataclass(frozen=True, slots=True)
class Cell:
    """One (links, history) cell of the table."""

    links: int
    history: int
    accept: Latency
    first: Latency  # the first problem: the default graph's facts queried (then kept)
    problem: Latency
    formulation: Latency  # the peer: the same problem written from Python objects
    growth: float  # accept CPU / that of the chain's first history, timed in turn


@dataclass(frozen=True, slots=True)
class _Subject:
    """A filled knowledge base of one cell, and how to feed it a perception."""

    kb: SceneKB
    perceive: Callable[[], None]
    current: Callable[[], Instance]


def _subject(links: int, history: int, *, rng: random.Random, folder: Path, log: TextIO
             ) -> _Subject:
    from artiplan.formulations import Model
    from artiplan.instances import Instance
    from artiplan.model import ArticulatedObject, Configuration, Grid
    from artiplan.ontology import LinkReading, PerceptionInput, SceneKB, Source

    grid = Grid(90)

    def configuration() -> Configuration:
        return Configuration(tuple(rng.randrange(grid.size) for _ in range(links)), grid)

    task = Instance(f"bench-{links}", ArticulatedObject.uniform(links), grid,
                    configuration(), configuration(), Model.CONDITIONAL)
    kb = SceneKB.create(task, folder / f"kb-{links}-{history}.kb")

    def perceive() -> None:
        readings = tuple(LinkReading(f"l{i}", round(rng.uniform(0, 359.9), 2), 0.9)
                         for i in range(1, links + 1))
        if not kb.perceive(PerceptionInput(Source.TAGS, readings)).accepted:
            raise RuntimeError("a well-formed perception was refused")

    log.write(f"bench kb: {links} links, filling {history} perceptions\n")
    for _ in range(history):
        perceive()
    return _Subject(kb, perceive, lambda: Instance(task.name, task.obj, grid, kb.belief(),
                                                   task.goal, Model.CONDITIONAL))


def _cells(links: int, histories: tuple[int, ...], repeats: int, *, rng: random.Random,
           folder: Path, log: TextIO) -> list[Cell]:
    from artiplan.formulations import Model, formulation

    subjects = [_subject(links, h, rng=rng, folder=folder, log=log) for h in histories]
    accept = _latencies([s.perceive for s in subjects], repeats)
    first = _latencies([s.kb.problem_text for s in subjects], 1)
    problem = _latencies([s.kb.problem_text for s in subjects], max(3, repeats // 3))
    made = formulation(Model.CONDITIONAL)
    currents = [s.current() for s in subjects]
    for subject, current in zip(subjects, currents, strict=True):
        if subject.kb.problem_text() != made.problem_text(current):
            raise RuntimeError("the problem by SPARQL differs from the formulation's")
        subject.kb.close()
    peer = _latencies([functools.partial(made.problem_text, c) for c in currents],
                      max(3, repeats // 3))
    base = max(accept[0].cpu_median_ms, 1e-6)
    return [Cell(links, h, a, f, p, q, a.cpu_median_ms / base)
            for h, a, f, p, q in zip(histories, accept, first, problem, peer, strict=True)]


def _row(c: Cell) -> str:
    return (
        f"{c.links:>5} {c.history:>7}  "
        f"{c.accept.median_ms:7.1f} / {c.accept.p95_ms:6.1f} ({c.accept.cpu_median_ms:5.1f})"
        f"  {c.first.median_ms:7.1f} ({c.first.cpu_median_ms:6.1f})"
        f"  {c.problem.median_ms:7.1f} / {c.problem.p95_ms:6.1f} "
        f"({c.problem.cpu_median_ms:5.1f})  {c.formulation.median_ms:8.2f} "
        f"({c.formulation.cpu_median_ms:6.2f})  "
        f"{c.problem.cpu_median_ms / max(c.formulation.cpu_median_ms, 1e-6):6.1f}x"
        f"  {c.growth:6.2f}x"
    )


def report(cells: list[Cell]) -> str:
    """The table, and whether the 10 Hz target holds."""
    lines = [
        "artiplan bench kb: the ontology knowledge base (conditional model, 90°, on disk)",
        "accept = validate (shapes) + reason (rules) + store (fsync) + belief update;",
        "problem = the PDDL problem by SPARQL (first: the first one, which also queries the",
        "default graph's facts, kept for the next); peer = Formulation.problem_text (Python).",
        "Wall ms median / p95 (CPU ms median), in-process; ratio = problem / peer, CPU;",
        "growth = accept CPU / that of the same chain's first history (the cells of one",
        "chain length are timed in turn, one call of each per round).",
        "",
        f"{'links':>5} {'history':>7}  {'accept':>22}  {'first':>16}  {'problem':>22}  "
        f"{'peer':>18}  ratio  growth",
    ]
    lines += [_row(c) for c in cells]
    target = [c for c in cells if c.links == 50 and c.history == 1000]
    if target:
        cell = target[0].accept
        lines += ["", f"10 Hz target (accept <= {TARGET_MS:.0f} ms at 50 links, 1,000 stored): "
                      f"wall {'holds' if cell.median_ms <= TARGET_MS else 'does NOT hold'} "
                      f"(median {cell.median_ms:.1f} ms, p95 {cell.p95_ms:.1f} ms); "
                      f"CPU {'holds' if cell.cpu_median_ms <= TARGET_MS else 'does NOT hold'} "
                      f"(median {cell.cpu_median_ms:.1f} ms). Wall includes the fsync and "
                      "the waiting of a busy machine."]
    return "\n".join(lines) + "\n"


def run(options: KbOptions, log: TextIO) -> str:
    """Time every cell; the report (also to ``options.output``)."""
    from artiplan.fileio import write_output

    rng = random.Random(options.seed)
    cells: list[Cell] = []
    with tempfile.TemporaryDirectory(prefix="artiplan-bench-kb-") as tmp:
        for links in options.links:
            cells += _cells(links, options.histories, options.repeats, rng=rng,
                            folder=Path(tmp), log=log)
            for cell in cells[-len(options.histories):]:
                log.write(f"bench kb: {_row(cell)}\n")  # a long run's rows as they come
    text = report(cells)
    if options.output is not None:
        write_output(options.output, text)
    return text
