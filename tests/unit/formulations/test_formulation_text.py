"""The generated PDDL text: requirements, the figures' operators, and the problem's facts."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from artiplan.formulations import (
    Model,
    Variant,
    affected_atoms,
    domain_pddl,
    initial_atoms,
    problem_pddl,
)
from artiplan.instances import generate_instance


def test_requirements_line_per_model() -> None:
    basic = "(:requirements :strips :typing :equality :negative-preconditions)"
    for variant in Variant:
        assert basic in domain_pddl(Model.BASIC, variant)
        assert (
            "(:requirements :strips :typing :equality :negative-preconditions "
            ":conditional-effects)" in domain_pddl(Model.CONDITIONAL, variant)
        )


@pytest.mark.parametrize("model", list(Model.planar()))
@pytest.mark.parametrize("variant", list(Variant))
def test_header_names_model_and_variant(model: Model, variant: Variant) -> None:
    text = domain_pddl(model, variant)
    assert text.startswith(f"; artiplan domain: model={model.value} variant={variant.value}\n")
    assert "(:action increase-angle" in text and "(:action decrease-angle" in text
    assert text.count("(angle-before ?a2 ?a1)") == 1  # decrease mirrors increase
    assert text.count("(") == text.count(")")


def test_paper_conditional_keeps_figure_5_lines() -> None:
    text = domain_pddl(Model.CONDITIONAL, Variant.PAPER)
    assert text.count("(not (= ?js ?joint))") == 2
    assert text.count("(angle-joint ?a2 ?joint)") == 2
    assert "(:constants" not in text


def test_exact_conditional_is_the_smallest_change() -> None:
    paper = domain_pddl(Model.CONDITIONAL, Variant.PAPER).splitlines()[6:]
    exact = domain_pddl(Model.CONDITIONAL, Variant.EXACT).splitlines()[6:]
    removed = sorted({line.strip() for line in paper} - {line.strip() for line in exact})
    added = sorted({line.strip() for line in exact} - {line.strip() for line in paper})
    assert removed == [
        "(angle-joint ?a2 ?joint)",
        "(define (domain articulated-conditional-paper)",
        "(not (= ?js ?joint))",
        "(not (angle-joint ?a1 ?joint))",
    ]
    assert added == [
        "(:constants l0 - link)",
        "(define (domain articulated-conditional-exact)",
        "(not (= ?link1 l0))",
    ]


def test_problem_objects_and_circular_angles() -> None:
    inst = generate_instance(Model.CONDITIONAL, 3, 120, seed=4, variant=Variant.PAPER)
    text = problem_pddl(inst)
    assert "    l0 l1 l2 l3 - link\n" in text
    assert "    j1 j2 j3 - joint\n" in text
    assert "    d0 d120 d240 - angle)" in text
    assert "(angle-before d240 d0)" in text
    exact = generate_instance(Model.CONDITIONAL, 3, 120, seed=4, variant=Variant.EXACT)
    assert "    l1 l2 l3 - link\n" in problem_pddl(exact)  # l0 is a domain constant


def test_affected_facts_follow_the_authors_generator() -> None:
    paper = generate_instance(Model.CONDITIONAL, 3, 90, seed=1, variant=Variant.PAPER)
    assert affected_atoms(paper) == [
        ("affected", "j2", "l1", "j1"),
        ("affected", "j3", "l1", "j1"),
        ("affected", "j3", "l2", "j2"),
        ("affected", "j1", "l1", "j2"),
        ("affected", "j1", "l2", "j3"),
        ("affected", "j2", "l2", "j3"),
    ]
    exact = generate_instance(Model.CONDITIONAL, 3, 90, seed=1, variant=Variant.EXACT)
    assert set(affected_atoms(exact)) - set(affected_atoms(paper)) == {
        ("affected", f"j{i}", f"l{i}", f"j{i}") for i in (1, 2, 3)
    }
    basic = generate_instance(Model.BASIC, 3, 90, seed=1)
    assert affected_atoms(basic) == []


def test_initial_angles_relative_for_basic_absolute_for_conditional() -> None:
    basic = generate_instance(Model.BASIC, 4, 90, seed=2)
    cond = generate_instance(Model.CONDITIONAL, 4, 90, seed=2)
    assert basic.initial == cond.initial  # same physical task for a seed
    rel = {a for a in initial_atoms(basic) if a[0] == "angle-joint"}
    absolute = {a for a in initial_atoms(cond) if a[0] == "angle-joint"}
    grid = basic.grid
    assert rel == {
        ("angle-joint", grid.angle_name(v), f"j{i}")
        for i, v in enumerate(basic.initial.relative, 1)
    }
    assert absolute == {
        ("angle-joint", grid.angle_name(v), f"j{i}")
        for i, v in enumerate(cond.initial.orientations, 1)
    }
    connected = {a for a in initial_atoms(basic) if a[0] == "connected"}
    assert connected == {("connected", f"j{i}", f"l{k}") for i in range(1, 5) for k in (i - 1, i)}


def test_same_input_same_bytes() -> None:
    a = generate_instance(Model.CONDITIONAL, 6, 30, seed=9)
    b = generate_instance(Model.CONDITIONAL, 6, 30, seed=9)
    assert problem_pddl(a) == problem_pddl(b)
    assert problem_pddl(a) != problem_pddl(generate_instance(Model.CONDITIONAL, 6, 30, seed=10))


def test_paper_affected_facts_match_the_authors_data_set(teriyaki: Path) -> None:
    # The authors' problems name links link1…link4 and joints joint1…joint3, joint_k joining
    # link_k and link_{k+1}: their link_k is our l_{k-1} (link1 = the reference link l0).
    text = (teriyaki / "problems" / "p00001.pddl").read_text().lower()
    theirs = {
        ("affected", f"j{js}", f"l{int(link) - 1}", f"j{joint}")
        for js, link, joint in re.findall(r"\(affected joint(\d+) link(\d+) joint(\d+)\)", text)
    }
    assert len(theirs) == 6
    ours = generate_instance(Model.CONDITIONAL, 3, 15, seed=1, variant=Variant.PAPER)
    assert set(affected_atoms(ours)) == theirs
