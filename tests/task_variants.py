"""Commutative tasks written many ways, and random small tasks in and out of the class, for
the exact solver's recognition tests.

:func:`cap_variant` writes the CAP-style chain (turning a link turns the links it carries)
with random names, typed, untyped or with a deeper type hierarchy, angles as constants or
objects, one operator per direction, one operator with a direction parameter or the
one-operator (increase only) model, arguments in either order and the chain and the angle
cycle in an order unrelated to the declarations. :func:`scramble` renames every name of any
PDDL task and shuffles its declarations and facts. :func:`random_ground_task` writes a
task of parameterless operators on a few cyclic variables: shifts, shifts split over
complementary preconditions, resets, shifts guarded by another variable, random costs.
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass

#: Words of PDDL itself, never renamed by :func:`scramble`.
KEYWORDS = frozenset((
    "define", "domain", "problem", "and", "or", "not", "when", "forall", "exists", "imply",
    "either", "object", "number", "increase", "total-cost", "minimize",
))


def fresh_names(rng: random.Random, count: int) -> list[str]:
    """``count`` distinct names with no meaning (nothing to key on)."""
    return [f"n{k}" for k in rng.sample(range(10**6), count)]


@dataclass(frozen=True, slots=True)
class Shape:
    """How a CAP-style chain is written (every choice leaves the task the same)."""

    typing: str = "typed"  # "typed", "untyped" (type predicates) or "deep" (a hierarchy)
    constants: bool = False  # angles as domain constants, not problem objects
    operators: str = "pair"  # "pair", "direction" (a parameter) or "increase" (only)
    angle_first: bool = False  # (orientation ?a ?l), not (orientation ?l ?a)
    parent_first: bool = False  # (child-of ?p ?c), not (child-of ?c ?p)


def _domain(shape: Shape, p: dict[str, str], angles: list[str]) -> str:
    t = {"typed": (" - " + p["L"], " - " + p["A"], " - " + p["D"]),
         "deep": (" - " + p["L1"], " - " + p["A"], " - " + p["D"]),
         "untyped": ("", "", "")}[shape.typing]
    lt, at, dt = t

    def ang(link: str, angle: str) -> str:
        return f"({p['ang']} {angle} {link})" if shape.angle_first else \
            f"({p['ang']} {link} {angle})"

    def child(c: str, parent: str) -> str:
        return f"({p['child']} {parent} {c})" if shape.parent_first else \
            f"({p['child']} {c} {parent})"

    def typed(var: str, kind: str) -> str:
        return f"({p[kind]} {var})" if shape.typing == "untyped" else ""

    def action(name: str, step: str, params: list[str]) -> str:
        cascade_step = step.replace("?a1", "?b1").replace("?a2", "?b2")
        return f"""  (:action {name}
    :parameters ({' '.join(params)})
    :precondition (and {typed('?l', 'isL')} (exists (?p{lt}) {child('?l', '?p')})
                       {ang('?l', '?a1')} {step})
    :effect (and (not {ang('?l', '?a1')}) {ang('?l', '?a2')}
                 (forall (?m{lt} ?b1 ?b2{at})
                   (when (and ({p['carry']} ?m ?l) {ang('?m', '?b1')} {cascade_step})
                         (and (not {ang('?m', '?b1')}) {ang('?m', '?b2')})))))"""

    link, a1, a2, d = f"?l{lt}", "?a1" + at, "?a2" + at, "?d" + dt
    actions = []
    if shape.operators == "direction":
        actions.append(action(p["turn"], f"({p['step']} ?d ?a1 ?a2)", [a2, d, link, a1]))
    else:
        actions.append(action(p["up"], f"({p['next']} ?a1 ?a2)", [a1, link, a2]))
        if shape.operators == "pair":
            actions.append(action(p["down"], f"({p['next']} ?a2 ?a1)", [link, a2, a1]))
    types = {"typed": f"  (:types {p['L']} {p['A']} {p['D']})",
             "deep": f"  (:types {p['L2']} - {p['L1']} {p['L1']} {p['A']} {p['D']} - {p['T']})",
             "untyped": ""}[shape.typing]
    pair = "?x ?y" + at
    predicates = [f"({p['child']} ?x ?y{lt})", f"({p['carry']} ?x ?y{lt})",
                  f"({p['ang']} ?y{at} ?x{lt})" if shape.angle_first else
                  f"({p['ang']} ?x{lt} ?y{at})", f"({p['next']} {pair})",
                  f"({p['step']} ?z{dt} {pair})", f"({p['isL']} ?x)"]
    constants = f"  (:constants {' '.join(angles)}{at})" if shape.constants else ""
    return "\n".join([
        f"(define (domain {p['domain']})",
        "  (:requirements :strips :typing :conditional-effects :existential-preconditions"
        " :universal-preconditions)",
        types, constants, "  (:predicates " + " ".join(predicates) + ")",
        *actions, ")",
    ]) + "\n"


def cap_variant(
    shape: Shape, size: int, initial: list[int], goal: list[int | None], *,
    rng: random.Random,
) -> tuple[str, str]:
    """Domain and problem text: moving link ``i`` (chain order) starts at step
    ``initial[i]`` of ``size`` and should reach ``goal[i]`` (None: free)."""
    links = len(initial)
    keys = ("L", "L1", "L2", "A", "D", "T", "ang", "child", "carry", "next", "step", "isL",
            "up", "down", "turn", "domain")
    p = dict(zip(keys, fresh_names(rng, len(keys)), strict=True))
    names = fresh_names(rng, links + 1 + size + 2)
    base, moving = names[0], names[1:links + 1]
    angles, (cw, ccw) = names[links + 1:links + 1 + size], names[-2:]
    untyped = shape.typing == "untyped"
    facts = [f"({p['child']} {parent} {c})" if shape.parent_first else
             f"({p['child']} {c} {parent})" for parent, c in zip([base, *moving], moving,
                                                                  strict=False)]
    facts += [f"({p['carry']} {moving[m]} {moving[b]})"
              for b in range(links) for m in range(b + 1, links)]
    facts += [f"({p['next']} {angles[k]} {angles[(k + 1) % size]})" for k in range(size)]
    if shape.operators == "direction":
        facts += [f"({p['step']} {ccw} {angles[k]} {angles[(k + 1) % size]})" for k in range(size)]
        facts += [f"({p['step']} {cw} {angles[(k + 1) % size]} {angles[k]})" for k in range(size)]
    if untyped:
        facts += [f"({p['isL']} {x})" for x in [base, *moving]]

    def ang(link: str, k: int) -> str:
        return f"({p['ang']} {angles[k % size]} {link})" if shape.angle_first else \
            f"({p['ang']} {link} {angles[k % size]})"

    facts += [ang(link, k) for link, k in zip(moving, initial, strict=True)]
    rng.shuffle(facts)
    goals = [ang(link, k) for link, k in zip(moving, goal, strict=True) if k is not None]
    link_type = {"typed": " - " + p["L"], "deep": " - " + p["L2"], "untyped": ""}[shape.typing]
    angle_type = "" if untyped else " - " + p["A"]
    linked = [base, *moving]
    rng.shuffle(linked)
    direction_type = "" if untyped else f" - {p['D']}"
    declared = [f"{' '.join(linked)}{link_type}", f"{cw} {ccw}{direction_type}"]
    if not shape.constants:
        shuffled = rng.sample(angles, size)
        declared.append(f"{' '.join(shuffled)}{angle_type}")
    problem = "\n".join([
        f"(define (problem {p['domain']}-p)", f"  (:domain {p['domain']})",
        f"  (:objects {' '.join(declared)})", "  (:init " + " ".join(facts) + ")",
        "  (:goal (and " + " ".join(goals) + ")))",
    ]) + "\n"
    return _domain(shape, p, rng.sample(angles, size)), problem


def scramble(domain: str, problem: str, rng: random.Random) -> tuple[str, str]:
    """Every name of the task changed (types, predicates, actions, objects), init shuffled."""
    token = re.compile(r"(?<![\w?:-])([A-Za-z][\w-]*)")
    words = sorted({w.lower() for w in token.findall(domain + problem)} - KEYWORDS)
    mapping = dict(zip(words, fresh_names(rng, len(words)), strict=True))

    def rename(text: str) -> str:
        text = re.sub(r";[^\n]*", "", text)
        return token.sub(lambda m: mapping.get(m[1].lower(), str(m[1])), text)

    problem = rename(problem)
    start = problem.index("(:init") + len("(:init")
    end = problem.index("(:goal")
    facts = re.findall(r"\((?:[^()]|\([^()]*\))*\)", problem[start:end].rstrip()[:-1])
    rng.shuffle(facts)
    problem = problem[:start] + " " + " ".join(facts) + ")\n  " + problem[end:]
    return rename(domain), problem


def random_ground_task(rng: random.Random, metric: bool) -> tuple[str, str, bool]:
    """A task of parameterless operators on 2–3 variables of 3–5 values (domain constants),
    and whether it is in the class by construction.

    Each operator is a shift of some variables (sometimes split over complementary
    preconditions, sometimes with one half missing: state-dependent), a reset to the first
    value, or a shift guarded by another variable's value. The task is in the class by
    construction when every operator is a shift or a complete split.
    """
    sizes = [rng.randint(3, 5) for _ in range(rng.randint(2, 3))]

    def val(v: int, x: int) -> str:
        return f"(val v{v} x{x % sizes[v]})"

    def moves(shift: dict[int, int], guard: str = "") -> str:
        parts = []
        for v, k in shift.items():
            for x in range(sizes[v]):
                condition = f"(and {val(v, x)} {guard})" if guard else val(v, x)
                parts.append(f"(when {condition} (and (not {val(v, x)}) {val(v, x + k)}))")
        return " ".join(parts)

    actions: list[tuple[str, str, int]] = []  # (precondition, effect, cost)

    def cost() -> int:
        return rng.randint(0, 3) if metric else 1

    in_class = True
    for v in range(len(sizes)):  # a ±1 on every variable, so that its cycle is there
        actions.append(("", moves({v: rng.choice((1, -1))}), cost()))
    for _ in range(rng.randint(1, 4)):
        kind = rng.choice(("shift", "shift", "split", "split", "half", "reset", "guarded"))
        in_class &= kind in ("shift", "split")
        chosen = rng.sample(range(len(sizes)), rng.randint(1, len(sizes)))
        shift = {v: rng.randrange(1, sizes[v]) for v in chosen}
        w = rng.randrange(len(sizes))
        fact = val(w, rng.randrange(sizes[w]))
        price = cost()  # the halves of a split cost the same: else the cost is the state's
        if kind == "shift":
            actions.append(("", moves(shift), price))
        elif kind in ("split", "half"):
            actions.append((fact, moves(shift), price))
            if kind == "split":
                actions.append((f"(not {fact})", moves(shift), price))
        elif kind == "reset":
            actions.append(("", " ".join(
                f"(when {val(chosen[0], x)} (and (not {val(chosen[0], x)}) {val(chosen[0], 0)}))"
                for x in range(1, sizes[chosen[0]])), price))
        else:
            actions.append(("", moves(shift, guard=fact), price))
    constants = [f"v{v}" for v in range(len(sizes))] + [f"x{x}" for x in range(max(sizes))]
    texts = []
    for k, (pre, effect, price) in enumerate(actions):
        increase = f" (increase (total-cost) {price})" if metric else ""
        texts.append(f"  (:action op{k} :parameters () :precondition (and {pre})\n"
                     f"    :effect (and {effect}{increase}))")
    domain = "\n".join([
        "(define (domain random-cyclic)",
        "  (:requirements :strips :negative-preconditions :conditional-effects"
        + (" :action-costs" if metric else "") + ")",
        f"  (:constants {' '.join(constants)})", "  (:predicates (val ?v ?x))",
        "  (:functions (total-cost) - number)" if metric else "", *texts, ")",
    ]) + "\n"
    init = [val(v, rng.randrange(size)) for v, size in enumerate(sizes)]
    goal = [val(v, rng.randrange(sizes[v])) for v in rng.sample(range(len(sizes)), 2)]
    problem = "\n".join([
        "(define (problem random-cyclic-p) (:domain random-cyclic)",
        "  (:init " + " ".join(init) + (" (= (total-cost) 0)" if metric else "") + ")",
        "  (:goal (and " + " ".join(goal) + "))",
        "  (:metric minimize (total-cost)))" if metric else ")",
    ]) + "\n"
    return domain, problem, in_class
