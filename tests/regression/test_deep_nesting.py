"""Issue 11, defect 1: deeply nested formulas crashed with RecursionError (exit 70).

Now lists nest at most ``MAX_DEPTH`` deep in the ``artiplan`` command (less for a library
caller at Python's default recursion limit) (README, *Validating plans*): beyond that both
``validate`` and ``solve`` give one ``file:line`` line and exit 2; at the bound every pass
(reading, normalization, grounding, the validator, the search) still works.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.errors import PDDLSyntaxError
from artiplan.pddl.parser import parse_problem
from artiplan.pddl.sexpr import MAX_DEPTH, depth_limit

#: Wrappers of a formula, each one or more list levels deeper; ``{}`` is the inner formula.
#: Conjunctions and double negations make the depth; one of each other connective sits on
#: top (each disjunction or quantifier multiplies the work of grounding, not its depth).
_CONDITION_CYCLE = ("(and (p) {})", "(not (not {}))")
_CONDITION_TOP = ("(or {} (r))", "(imply (p) {})", "(exists (?x - thing) {})",
                  "(forall (?y - thing) {})")
_EFFECT_CYCLE = ("(and (p) {})",)
_EFFECT_TOP = ("(forall (?z - thing) {})",)


def _levels(wrapper: str) -> int:
    """How many list levels a wrapper adds above its ``{}``."""
    before = wrapper[: wrapper.index("{}")]
    return before.count("(") - before.count(")")


def _nest(inner: str, cycle: tuple[str, ...], top: tuple[str, ...], levels: int) -> str:
    """``inner`` wrapped in ``cycle`` then ``top`` to exactly ``levels`` more list levels."""
    budget = levels - _depth(inner) - sum(_levels(w) for w in top)
    text, index = inner, 0
    while budget > 0:
        wrapper = cycle[index % len(cycle)] if budget >= 2 else "(and {})"
        if _levels(wrapper) > budget:
            wrapper = "(and {})"
        text, budget, index = wrapper.format(text), budget - _levels(wrapper), index + 1
    for wrapper in top:
        text = wrapper.format(text)
    return text


def _depth(text: str) -> int:
    deepest = depth = 0
    for char in text:
        depth += {"(": 1, ")": -1}.get(char, 0)
        deepest = max(deepest, depth)
    return deepest


def _task(tmp_path: Path, precondition: str, effect: str, goal: str) -> tuple[str, str, str]:
    domain = tmp_path / "domain.pddl"
    domain.write_text(
        "(define (domain deep)\n  (:requirements :adl)\n  (:types thing)\n"
        "  (:predicates (p) (q) (r))\n"
        f"  (:action go\n    :parameters ()\n    :precondition {precondition}\n"
        f"    :effect {effect}))\n"
    )
    problem = tmp_path / "problem.pddl"
    problem.write_text(
        "(define (problem deep-1) (:domain deep)\n  (:objects t1 - thing)\n"
        f"  (:init (p))\n  (:goal {goal}))\n"
    )
    plan = tmp_path / "plan.ipc"
    plan.write_text("(go)\n")
    return str(domain), str(problem), str(plan)


def _at_bound(tmp_path: Path) -> tuple[str, str, str]:
    """Every formula as deep as the bound allows: define → action/goal → formula."""
    # `(define` and `(:action` or `(:goal` are the first two levels.
    condition = _nest("(p)", _CONDITION_CYCLE, _CONDITION_TOP, MAX_DEPTH - 2)
    effect = _nest("(when (p) (q))", _EFFECT_CYCLE, _EFFECT_TOP, MAX_DEPTH - 2)
    goal = _nest("(q)", _CONDITION_CYCLE, _CONDITION_TOP, MAX_DEPTH - 2)
    files = _task(tmp_path, condition, effect, goal)
    assert [_depth(condition), _depth(effect), _depth(goal)] == [MAX_DEPTH - 2] * 3
    return files


def test_formulas_at_the_bound_validate_and_solve(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    domain, problem, plan = _at_bound(tmp_path)
    assert main(["validate", domain, problem, plan]) == 0
    assert "valid" in capsys.readouterr().out
    assert main(["solve", domain, problem, "--quiet"]) == 0
    assert "(go)" in capsys.readouterr().out


@pytest.mark.parametrize("where", ["precondition", "effect", "goal"])
@pytest.mark.parametrize("command", ["validate", "solve"])
def test_ten_thousand_nested_ands_are_one_line_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], where: str, command: str
) -> None:
    deep = "(and " * 10_000 + "(q)" + ")" * 10_000
    parts = {"precondition": "(p)", "effect": "(q)", "goal": "(q)", where: deep}
    domain, problem, plan = _task(tmp_path, parts["precondition"], parts["effect"], parts["goal"])
    argv = [command, domain, problem] + ([plan] if command == "validate" else ["--quiet"])
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1
    expected_file = problem if where == "goal" else domain
    line = 4 if where == "goal" else {"precondition": 7, "effect": 8}[where]
    assert f"{expected_file}:{line}: parentheses nest deeper than {MAX_DEPTH}" in lines[0]


def test_one_level_past_the_bound_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    goal = _nest("(q)", _CONDITION_CYCLE, _CONDITION_TOP, MAX_DEPTH - 1)
    domain, problem, _ = _task(tmp_path, "(p)", "(q)", goal)
    assert main(["solve", domain, problem, "--quiet"]) == 2
    assert f"{problem}:4: parentheses nest deeper" in capsys.readouterr().err


def test_the_writer_prints_formulas_at_the_bound(tmp_path: Path) -> None:
    from artiplan.pddl.parser import load_domain, load_problem
    from artiplan.pddl.writer import format_domain, format_problem

    domain, problem, _ = _at_bound(tmp_path)
    parsed = load_domain(domain)
    assert _depth(format_domain(parsed)) == MAX_DEPTH
    assert _depth(format_problem(load_problem(problem, parsed))) == MAX_DEPTH


def test_a_deeply_nested_instance_file_is_malformed_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "instance.json"
    path.write_text("[" * 100_000 + "]" * 100_000)
    assert main(["solve", str(path)]) == 2
    assert f"{path}: malformed JSON: nested too deeply" in capsys.readouterr().err


def test_a_library_caller_at_pythons_default_limit_gets_the_syntax_error(
    tmp_path: Path,
) -> None:
    """Outside the ``artiplan`` command the recursion limit is Python's default: the reader
    then bounds nesting lower, so a deep goal is still one ``file:line`` error."""
    goal = _nest("(q)", _CONDITION_CYCLE, _CONDITION_TOP, 500)
    text = f"(define (problem deep-1) (:domain deep)\n  (:init (p))\n  (:goal {goal}))\n"
    previous = sys.getrecursionlimit()
    sys.setrecursionlimit(1000)
    try:
        assert depth_limit() < 500
        with pytest.raises(PDDLSyntaxError, match=r"problem\.pddl:\d+: parentheses nest"):
            parse_problem(text, "problem.pddl")
    finally:
        sys.setrecursionlimit(previous)
