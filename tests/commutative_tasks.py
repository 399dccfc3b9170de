"""PDDL texts of CAP-style chains for the exact solver's tests (renamed, reordered,
with action costs, with arbitrary ``Affected`` facts, or joint-limited), and optimal costs
through the validator's simulator.

The domain is ``tests/fixtures/pddl/cap-simplified/domain.pddl`` (the text of
:data:`artiplan.bench.cap_style.CAP_DOMAIN`); problems come from
:func:`artiplan.bench.cap_style.cap_problem`, for any number of moving links, any step and
any start and goal (in steps; None leaves a link free).
"""

from __future__ import annotations

import random
import re
from collections import deque
from collections.abc import Sequence
from pathlib import Path

from artiplan.bench.cap_style import BASE, cap_problem
from artiplan.pddl.parser import parse_domain, parse_problem
from artiplan.pddl.syntax import Domain, Problem
from artiplan.validate.semantics import Simulator

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "pddl"
CAP_DOMAIN = (FIXTURES / "cap-simplified" / "domain.pddl").read_text()


def link_names(links: int) -> list[str]:
    """``base`` and the moving links ``m1 … mN`` (as :func:`cap_problem` names them)."""
    return [BASE] + [f"m{i}" for i in range(1, links + 1)]


def with_costs(domain: str, increase: int, decrease: int) -> str:
    """The CAP domain where an increase costs ``increase`` and a decrease ``decrease``."""
    text = domain.replace(":existential-preconditions)", ":existential-preconditions\n"
                          "                 :action-costs)")
    text = text.replace("  (:action increase_angle",
                        "  (:functions (total-cost) - number)\n  (:action increase_angle", 1)
    parts = text.split("(:action decrease_angle")
    head = parts[0].replace(":effect (and ", f":effect (and (increase (total-cost) {increase}) ")
    tail = parts[1].replace(":effect (and ", f":effect (and (increase (total-cost) {decrease}) ")
    return head + "(:action decrease_angle" + tail


def rename(text: str, mapping: dict[str, str]) -> str:
    """Replace whole PDDL names (not parts of longer names)."""
    pattern = re.compile(r"(?<![\w?-])(" + "|".join(map(re.escape, mapping)) + r")(?![\w-])",
                         re.IGNORECASE)
    return pattern.sub(lambda m: mapping[m.group(1).lower()], text)


def disguised(domain: str, problem: str, rng: random.Random) -> tuple[str, str]:
    """Every name changed, parameters reordered, init facts shuffled: the same task."""
    mapping = {
        "issuchildof": "is-child-of", "affected": "carries", "angleof": "heading",
        "nextangle": "succ", "increase_angle": "ccw", "decrease_angle": "cw",
        "cap-simplified": "robot-arm", BASE: "table",
    }
    mapping = {k.lower(): v for k, v in mapping.items()} | {"ischildof": "hangs-from"}
    names = sorted(set(re.findall(r"\b(m\d+|a\d+)\b", problem)))
    fresh = rng.sample(range(10**6), len(names))
    mapping |= {name: f"obj-{k}" for name, k in zip(names, fresh, strict=True)}
    domain = rename(domain, mapping).replace(
        "(?child_link - link ?a1 ?a2 - angle)", "(?a2 - angle ?child_link - link ?a1 - angle)"
    )
    lines = problem.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("  (:init"))
    end = next(i for i, line in enumerate(lines) if line.startswith("  (:goal"))
    facts = re.findall(r"\([^()]*\)|\(= \(total-cost\) 0\)", " ".join(lines[start:end])[9:])
    rng.shuffle(facts)
    lines[start:end] = ["  (:init " + " ".join(facts) + ")"]
    return domain, rename("\n".join(lines), mapping)


def limited(domain: str) -> str:
    """Joint limits: a link may turn only while its bend to the parent stays allowed.

    ``(BendOk ?link ?new ?parent-angle)`` is static; the problem lists the allowed pairs.
    """
    text = domain.replace("(NextAngle ?a1 ?a2 - angle))",
                          "(NextAngle ?a1 ?a2 - angle)\n"
                          "               (BendOk ?l - link ?a ?b - angle))")
    for sign in ("?a1 ?a2)", "?a2 ?a1)"):
        text = text.replace(
            f"(AngleOf ?child_link ?a1) (NextAngle {sign}",
            f"(AngleOf ?child_link ?a1) (NextAngle {sign}\n"
            "                       (exists (?p - link ?ap - angle) (and (IsChildOf "
            "?child_link ?p) (AngleOf ?p ?ap) (BendOk ?child_link ?a2 ?ap)))",
        )
    return text


def limited_problem(links: int, step: int, initial: Sequence[int], goal: Sequence[int],
                    limit: int) -> str:
    """A problem for :func:`limited`: bends of at most ``limit`` steps except at the base."""
    text = cap_problem(links, step, initial, goal)
    size = 360 // step
    names = link_names(links)
    facts = [f"(AngleOf {BASE} a0)"]
    for i in range(1, links + 1):
        for a in range(size):
            for b in range(size):
                bend = min((a - b) % size, (b - a) % size)
                if i == 1 or bend <= limit:
                    facts.append(f"(BendOk {names[i]} a{a * step} a{b * step})")
    return text.replace("  (:init ", "  (:init " + " ".join(facts) + "\n    ", 1)


def parse(domain_text: str, problem_text: str) -> tuple[Domain, Problem]:
    """Parsed domain and problem."""
    domain = parse_domain(domain_text, "domain.pddl")
    return domain, parse_problem(problem_text, "problem.pddl", domain)


def simulator_distances(domain: Domain, problem: Problem) -> dict[frozenset[tuple[str, ...]], int]:
    """Cheapest cost from the initial state to every reachable state, through the validator's
    simulator over the real PDDL states (breadth-first with unit costs)."""
    import heapq

    sim = Simulator(domain, problem)
    start = sim.initial_state()
    dist = {start: 0}
    if problem.metric is None:
        queue = deque([start])
        while queue:
            state = queue.popleft()
            for step in sim.applicable(state):
                if (following := sim.successor(state, step)) not in dist:
                    dist[following] = dist[state] + 1
                    queue.append(following)
        return dist
    heap = [(0, 0, start)]
    counter = 0
    while heap:
        cost, _, state = heapq.heappop(heap)
        if cost > dist[state]:
            continue
        for step in sim.applicable(state):
            following = sim.successor(state, step)
            total = cost + sim.step_cost(step)
            if total < dist.get(following, 1 << 60):
                dist[following] = total
                counter += 1
                heapq.heappush(heap, (total, counter, following))
    return dist
