"""``artiplan kb``: init, add, query, history, export, problem; exit codes and one-line
errors; the problem identical to what ``artiplan generate`` wrote."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from artiplan.cli.main import main


def _task(tmp_path: Path, model: str = "conditional") -> Path:
    out = tmp_path / f"task-{model}"
    assert main(["generate", model, "--joints", "4", "--step", "60", "--seed", "3",
                 "-o", str(out)]) == 0
    return out


def _perception(tmp_path: Path, name: str, links: list[dict[str, object]]) -> Path:
    path = tmp_path / name
    path.write_text(json.dumps({"format": "artiplan-perception", "version": 1,
                                "source": "tags", "links": links}))
    return path


@pytest.mark.parametrize("model", ["basic", "conditional"])
def test_kb_problem_is_what_generate_wrote(tmp_path: Path, model: str) -> None:
    task = _task(tmp_path, model)
    kb = tmp_path / "scene.kb"
    assert main(["kb", "init", str(task), "-o", str(kb)]) == 0
    assert main(["kb", "problem", str(kb), "-o", str(tmp_path / "p.pddl")]) == 0
    assert (tmp_path / "p.pddl").read_bytes() == (task / "problem.pddl").read_bytes()


def test_kb_add_query_history_export(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                     ) -> None:
    kb = tmp_path / "scene.kb"
    assert main(["kb", "init", str(_task(tmp_path) / "instance.json"), "-o", str(kb)]) == 0
    good = _perception(tmp_path, "good.json", [
        {"link": "l1", "orientation_deg": 61, "confidence": 0.8}, {"link": "l2", "seen": False},
        {"link": "l3", "orientation_deg": 0}, {"link": "l4", "orientation_deg": 359}])
    bad = _perception(tmp_path, "bad.json", [{"link": "l1", "orientation_deg": 1}])
    capsys.readouterr()
    assert main(["kb", "add", str(kb), str(good)]) == 0
    assert main(["kb", "add", str(kb), str(bad)]) == 1
    out = capsys.readouterr().out
    assert "perception 1: accepted" in out and "perception 2: refused" in out
    assert "l2: neither seen nor declared unseen" in out
    assert main(["kb", "query", str(kb), "SELECT ?link ?deg WHERE { ?l ap:believedBin ?b ; "
                 "ap:pddlName ?link . ?b ap:degrees ?deg } ORDER BY ?link", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)["rows"]
    believed = {r["link"]: r["deg"] for r in rows}
    assert believed["l1"] == 60 and believed["l3"] == 0 and believed["l4"] == 0
    assert main(["kb", "history", str(kb)]) == 0
    table = capsys.readouterr().out
    assert "refused" in table and "(3 rows)" in table
    for kind, parse in (("turtle", "turtle"), ("xml", "xml")):
        out = tmp_path / f"scene.{kind}"
        assert main(["kb", "export", str(kb), "--format", kind, "-o", str(out)]) == 0
        rdflib = pytest.importorskip("rdflib")
        assert len(rdflib.Graph().parse(out, format=parse)) > 100


def test_kb_errors_are_one_line_with_exit_2(tmp_path: Path,
                                            capsys: pytest.CaptureFixture[str]) -> None:
    kb = tmp_path / "scene.kb"
    assert main(["kb", "init", str(_task(tmp_path)), "-o", str(kb)]) == 0
    before = kb.read_bytes()
    malformed = tmp_path / "m.json"
    malformed.write_text("{\n  oops")
    capsys.readouterr()
    cases = [
        ["kb", "init", str(tmp_path), "-o", str(kb)],  # exists, and no instance.json
        ["kb", "init", str(_task(tmp_path)), "-o", str(kb)],  # never overwritten
        ["kb", "add", str(kb), str(malformed)],
        ["kb", "query", str(kb), "SELECT ?x WHERE {"],
        ["kb", "problem", str(kb), "--model", "nope", "-o", str(tmp_path / "x.pddl")],
        ["kb", "history", str(tmp_path / "missing.kb")],
    ]
    for argv in cases:
        assert main(argv) == 2, argv
        err = capsys.readouterr().err
        assert err.startswith("artiplan: error: ") and err.count("\n") == 1, err
    main(["kb", "add", str(kb), str(malformed)])
    assert f"{malformed}:2:" in capsys.readouterr().err  # the file and the line
    assert kb.read_bytes() == before
    assert not (tmp_path / "x.pddl").exists()

