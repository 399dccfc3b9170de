"""``report.md``: one table per experiment, each beside the paper's reported findings."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from dataclasses import dataclass

from artiplan.bench.records import RunRecord
from artiplan.bench.stats import (
    Cell,
    cells,
    charged_cpu,
    quality,
    supported_planners,
    wilcoxon,
)
from artiplan.engines.protocol import Status

PAPER_E1 = ("“When using the *basic* model, j* has no significant impact on a planner running "
            "time. In all cases, valid plans have been found in less than 1 CPU-time second.” "
            "Plans of Mp, Probe and SIW are “of similar length (approx. 10 actions)”.")
PAPER_E2 = ("“SIW is the most negatively affected, while Mp and Probe share a similar trend. "
            "According to the Wilcoxon test, the performance of SIW is statistically "
            "significantly worse than those of Mp and Probe. Furthermore, Probe has "
            "statistically better performance than Mp. None of the planner solved, within the "
            "300 CPU-time seconds cutoff, any instance with j* greater than 15.”")
PAPER_E3_BASIC = ("“As expected, also in this case, the *basic* model allows all the planners "
                  "to generate solution plans. As in the previous case, all instances are "
                  "solved in less than 1 CPU-time second.”")
PAPER_E3 = ("“When considering the *conditional* model, the observed results show that Probe "
            "has the best scalability. SIW and Mp run out of time "
            "also for small values of j*, when g* = 30 deg. … on instances with the same number "
            "of joints, the runtime can increase up to two orders of magnitude for different "
            "granularities in link orientations.”")
PAPER_E4 = ("Basic model: “on average, LPG (Yahsp3) finds plans that are 85% (25%) longer than "
            "those found by Mp, Probe and SIW.” Conditional model: “SIW typically provides the "
            "shortest plans on average, followed by Probe (17% longer) and Mp (50% longer).”")
STAND_INS = ("The paper's planners were Madagascar (Mp), Probe, SIW, Yahsp3 and LPG. Here `siw` "
             "and `bfws` are LAPKT's, `lpg` is LPG-td, `fd-lama-first` is Fast Downward's "
             "LAMA (first plan), `builtin` is artiplan's own search and `exact` its optimal "
             "solver; Mp, Probe and Yahsp3 are not available, so compare trends, not names.")


#: Statuses that are not a planner giving up: the others (error, unsolvable, memout, …) are.
_NOT_GIVING_UP = (Status.SOLVED, Status.TIMEOUT, Status.UNSUPPORTED)


@dataclass(frozen=True, slots=True)
class Settings:
    """How the run was made, for the report's header."""

    cutoff: float
    variant: str
    seeds: int
    jobs: str
    planners: Sequence[str]


def _fmt_cell(cell: Cell | None) -> str:
    if cell is None:
        return "–"
    text = f"{cell.mean_cpu:.2f}"
    if cell.unsolved:
        text += f" †{cell.unsolved}/{cell.runs}"
    if cell.mean_length is not None:
        text += f" · {cell.mean_length:.1f}"
    return text


def _table(header: Sequence[str], body: Sequence[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in body]
    return lines


def _unsupported(runs: Sequence[RunRecord], model: str) -> list[str]:
    ran = dict.fromkeys(r.key.planner for r in runs if r.key.model == model)
    ok = set(supported_planners(runs, model))
    return [p for p in ran if p not in ok]


def _runtime_table(runs: Sequence[RunRecord], model: str, cutoff: float, by_step: bool
                   ) -> list[str]:
    mine = [r for r in runs if r.key.model == model]
    planners = supported_planners(mine, model)
    table = cells(mine, cutoff)
    keys = sorted({(j, s) for (_, _, j, s) in table}, key=lambda k: (-k[1], k[0]))
    header = (["g*", "j*"] if by_step else ["j*"]) + ["optimum"] + planners
    body = []
    for joints, step in keys:
        optimum = next((c.mean_optimum for (_, _, j, s), c in table.items()
                        if (j, s) == (joints, step) and c.mean_optimum is not None), None)
        first = [f"{step}°", str(joints)] if by_step else [str(joints)]
        body.append(first + ["–" if optimum is None else f"{optimum:.1f}"]
                    + [_fmt_cell(table.get((p, model, joints, step))) for p in planners])
    lines = _table(header, body)
    skipped = _unsupported(runs, model)
    if skipped:
        lines += ["", f"Left out (answered *unsupported*): {', '.join(skipped)}."]
    return lines


def _wilcoxon_table(runs: Sequence[RunRecord], model: str, cutoff: float) -> list[str]:
    mine = [r for r in runs if r.key.model == model]
    planners = supported_planners(mine, model)
    body = []
    for i, first in enumerate(planners):
        for second in planners[i + 1:]:
            c = wilcoxon(mine, first, second, cutoff)
            verdict = "–"
            if c.p_value is not None:
                verdict = (f"**{c.faster} faster**" if c.significant
                           else f"no significant difference ({c.faster} lower median)")
            body.append([first, second, str(c.pairs), str(c.nonzero),
                         "–" if c.p_value is None else f"{c.p_value:.3g}", verdict,
                         c.note or ""])
    if not body:
        return ["(fewer than two planners: no test)"]
    return _table(["A", "B", "pairs", "non-tied", "p (two-sided)", "verdict", "note"], body)


def _observed_runtime(runs: Sequence[RunRecord], model: str, cutoff: float) -> list[str]:
    mine = [r for r in runs if r.key.model == model]
    notes = []
    for planner in supported_planners(mine, model):
        own = [r for r in mine if r.key.planner == planner]
        solved = [r for r in own if r.solved]
        largest = max((r.key.joints for r in solved), default=None)
        slowest = max((r.cpu for r in solved), default=0.0)
        guarded = sum(1 for r in own if r.status is Status.TIMEOUT and r.cpu < 0.95 * cutoff)
        failed = sum(1 for r in own if r.status not in _NOT_GIVING_UP)
        notes.append(f"- `{planner}`: {len(solved)}/{len(own)} solved, largest j* solved "
                     f"{largest if largest is not None else '–'}, slowest solved run "
                     f"{slowest:.2f} s, mean charged CPU "
                     f"{statistics.fmean(charged_cpu(r, cutoff) for r in own):.2f} s"
                     + (f"; {failed} gave up (error/memout)" if failed else "")
                     + (f"; {guarded} timeouts by the wall guard before the CPU cutoff "
                        "(loaded machine)" if guarded else "") + ".")
    return notes


def _granularity_effect(runs: Sequence[RunRecord], cutoff: float) -> list[str]:
    mine = [r for r in runs if r.key.model == "conditional"]
    table = cells(mine, cutoff)
    notes = []
    for planner in supported_planners(mine, "conditional"):
        ratios = []
        for joints in sorted({j for (p, _, j, _) in table if p == planner}):
            # Only fully solved cells: a ratio against the cutoff measures nothing.
            times = [c.mean_cpu for (p, _, j, _), c in table.items()
                     if p == planner and j == joints and c.unsolved == 0]
            if len(times) > 1 and min(times) > 0:
                ratios.append((max(times) / min(times), joints))
        if ratios:
            ratio, joints = max(ratios)
            notes.append(f"- `{planner}`: at equal j*, granularity changes the mean CPU time "
                         f"by up to ×{ratio:.1f} (j* = {joints}).")
    return notes


def _quality_table(runs: Sequence[RunRecord], model: str) -> list[str]:
    q = quality(runs, model)
    body = [[planner, str(v.plans),
             "–" if v.mean_length is None else f"{v.mean_length:.1f}",
             "–" if v.over_optimum is None else f"{100 * v.over_optimum:+.0f} %",
             "–" if v.over_best is None else f"{100 * v.over_best:+.0f} %"]
            for planner, v in q.items()]
    if not body:
        return ["(no valid plans)"]
    return _table(["planner", "valid plans", "mean length", "vs optimum",
                   "vs shortest heuristic plan"], body)


def _invalid(runs: Sequence[RunRecord]) -> list[str]:
    bad = [r for r in runs if r.valid is False]
    return [f"- INVALID plan: {r.key.planner} on {r.key.model} j*={r.key.joints} "
            f"g*={r.key.step} seed {r.key.seed} ({r.key.experiment})" for r in bad]


def render(runs: Sequence[RunRecord], settings: Settings) -> str:
    """The whole report as Markdown."""
    cutoff = settings.cutoff
    e = {name: [r for r in runs if r.key.experiment == name] for name in ("E1", "E2", "E3")}
    out = [
        "# artiplan: the paper's experiments, reproduced",
        "",
        f"Cutoff {cutoff:g} CPU s (unsolved runs count as the cutoff and are marked †k/n), "
        f"{settings.seeds} instance(s) per cell, formulation variant `{settings.variant}`, "
        f"workers: {settings.jobs}. Planners: {', '.join(settings.planners)}. Every run is "
        "timed as a whole process (interpreter start, parse, ground, search, validate); "
        "`builtin` and `exact` run as `artiplan solve`.",
        "",
        STAND_INS,
        "",
        "Cells: mean CPU s over the seeds, then † unsolved/runs, then · mean plan length of "
        "the solved runs. Unsolved means timeout, memout, error (e.g. SIW's incomplete search "
        "giving up) or a plan the validator rejects. `optimum` is the exact solver's plan "
        "length; *vs shortest heuristic plan* compares with the shortest plan any other "
        "non-optimal planner found on the same instance, as the paper does.",
        "",
    ]
    sections = [
        ("E1 — basic model, j* sweep at g* = 90°", "E1", "basic", False, PAPER_E1),
        ("E2 — conditional model, j* sweep at g* = 90° (Fig. 6, `fig6.png`)", "E2",
         "conditional", False, PAPER_E2),
        ("E3 — conditional model, j* × g* (Fig. 7, `fig7.png`)", "E3", "conditional", True,
         PAPER_E3),
        ("E3 — basic model, j* × g*", "E3", "basic", True, PAPER_E3_BASIC),
    ]
    for title, name, model, by_step, paper in sections:
        if not [r for r in e[name] if r.key.model == model]:
            continue
        out += [f"## {title}", "", f"**Paper:** {paper}", ""]
        out += [*_runtime_table(e[name], model, cutoff, by_step), ""]
        out += ["**Here:**", "", *_observed_runtime(e[name], model, cutoff), ""]
        if name == "E3" and model == "conditional":
            out += [*_granularity_effect(e[name], cutoff), ""]
        out += ["Wilcoxon signed-rank tests on charged CPU time, paired by instance "
                "(tied pairs dropped):", ""]
        out += [*_wilcoxon_table(e[name], model, cutoff), ""]
    out += ["## E4 — plan quality against the exact optimum (`quality.png`)", "",
            f"**Paper:** {PAPER_E4}", ""]
    for model in ("basic", "conditional"):
        out += [f"### {model} model (all experiments)", "", *_quality_table(runs, model), ""]
    invalid = _invalid(runs)
    out += ["## Validity", "",
            "Every returned plan was re-checked with artiplan's validator."]
    out += invalid or ["All returned plans are valid."]
    return "\n".join(out) + "\n"
