"""The fuzz suite's parts: the corpus, the mutations, the seeded draw, the oracle's checks."""

from __future__ import annotations

from pathlib import Path

import pytest

from artiplan.fuzz.corpus import SeedKind, directory_seeds, generated_seeds
from artiplan.fuzz.mutations import Kind, Mutation, Special, mutate
from artiplan.fuzz.oracle import Limits, _message_failure, case_files, run
from artiplan.fuzz.strategies import Case, Command, draw_cases
from artiplan.pddl.sexpr import MAX_DEPTH

FIXTURES = Path(__file__).resolve().parents[2] / "fixtures" / "pddl"
TEXT = (b"(define (domain d)\n  (:objects o) (:predicates (p2 ?x))\n"
        b"  (:action a :parameters (?x)))\n")
PLAN = b"(a x)\n(a y)\n"


def test_the_corpus_has_every_kind_of_seed() -> None:
    seeds = [*generated_seeds(), *directory_seeds(FIXTURES)]
    assert {s.kind for s in seeds} == {SeedKind.PDDL, SeedKind.INSTANCE}
    assert any(s.name == "lights-adl/p01" and s.plan for s in seeds)
    assert all(s.domain.startswith(b"(define") or b"(define" in s.domain
               for s in seeds if s.kind is SeedKind.PDDL)


def test_the_same_seed_draws_the_same_cases() -> None:
    first = draw_cases(10, 50, seed=7)
    assert first == draw_cases(10, 50, seed=7)
    assert len(first) == 50 and first != draw_cases(10, 50, seed=8)
    assert len({m.kind for case in draw_cases(10, 300, seed=1) for m in case.mutations}) > 20


@pytest.mark.parametrize("kind", list(Kind))
def test_every_mutation_changes_something(kind: Kind) -> None:
    files = {"domain": TEXT, "problem": TEXT.replace(b"domain d", b"problem q"), "plan": PLAN}
    mutated = mutate(files, Mutation(kind, "domain", a=3, b=1, data=b"\x00z"),
                     {"domain": b"(other)", "problem": b"", "plan": b""})
    assert mutated != files, kind


@pytest.mark.parametrize("kind", [k for k in Kind if k.value.startswith("plan-")])
def test_plan_edits_take_empty_steps_and_plans(kind: Kind) -> None:
    for plan in (b"()\n", b"", b"0 : ()\n(a)\n"):
        for b in range(4):
            assert isinstance(mutate({"plan": plan}, Mutation(kind, "plan", b=b), {})["plan"],
                              bytes)


def test_deep_nesting_goes_past_the_bound() -> None:
    files = {"domain": TEXT}
    deepest = 0
    for b in range(10):
        text = mutate(files, Mutation(Kind.DEEP_NESTING, "domain", a=1, b=b), {})["domain"]
        assert isinstance(text, bytes) and text.count(b"(") == text.count(b")")
        deepest = max(deepest, text.count(b"("))
    assert deepest > MAX_DEPTH * 10


def test_files_can_stop_being_files() -> None:
    files = {"domain": TEXT, "problem": TEXT, "plan": PLAN}
    assert mutate(files, Mutation(Kind.DIRECTORY, "plan"), {})["plan"] is Special.DIRECTORY
    assert mutate(files, Mutation(Kind.MISSING, "domain"), {})["domain"] is Special.MISSING


def test_a_case_applies_its_mutations_in_order() -> None:
    seeds = generated_seeds()
    case = Case(0, (Mutation(Kind.EMPTY, "plan"),), Command.VALIDATE, "builtin")
    assert case_files(case, seeds)["plan"] == b""


@pytest.mark.parametrize(("code", "stderr", "failure"), [
    (1, "Traceback (most recent call last):\n  File …", "traceback"),
    (70, "artiplan: internal error: …", "exit 70 (internal error)"),
    (-11, "", "killed by signal 11"),
    (2, "", "exit 2 without a message"),
    (2, "a\nb\nc\nd\n", "exit 2 with a 4-line message"),
    (2, "; planner: builtin\n; status: unsupported\nartiplan: unsupported: x\n", None),
    (0, "; planner: builtin\n", None),
])
def test_the_message_checks(code: int, stderr: str, failure: str | None) -> None:
    assert _message_failure(code, stderr) == failure


def test_a_run_past_its_wall_time_is_a_hang() -> None:
    code, seconds, _, _ = run(["fuzz", "--cases", "5"], Limits(1.0, 2000), wall=0.2)
    assert code == -9 and seconds < 10
