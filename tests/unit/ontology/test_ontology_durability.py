"""Durability: every acknowledged perception is on disk (``kill -9`` at random moments
loses none), a torn last update is ignored, a corrupted file is refused and left alone."""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from artiplan.cli.main import main
from artiplan.formulations import Model
from artiplan.instances import Instance
from artiplan.model import ArticulatedObject, Configuration, Grid
from artiplan.ontology import SceneKB, Source
from artiplan.ontology.journal import CorruptKnowledgeBase

GRID = Grid(30)

WRITER = textwrap.dedent("""
    import random, sys
    from artiplan.ontology import LinkReading, PerceptionInput, SceneKB, Source
    kb = SceneKB.open(sys.argv[1])
    rng = random.Random(int(sys.argv[2]))
    print("open", flush=True)
    while True:
        degrees = [round(rng.uniform(0, 359), 3) for _ in range(5)]
        result = kb.perceive(PerceptionInput(
            Source.TAGS, tuple(LinkReading(f"l{i}", d) for i, d in enumerate(degrees, 1))))
        print("ack", result.sequence, *degrees, flush=True)
""")


def _make(path: Path) -> None:
    task = Instance("five", ArticulatedObject.uniform(5), GRID, Configuration((0,) * 5, GRID),
                    Configuration((3,) * 5, GRID), Model.BASIC)
    SceneKB.create(task, path).close()


def _stored(kb: SceneKB, sequence: int) -> list[float]:
    rows = kb.query(f"SELECT ?v WHERE {{ scene:perception-{sequence} ap:orientation ?o . "
                    "?o ap:ofLink/ap:index ?i ; ap:valueDeg ?v } ORDER BY ?i").rows
    return [float(v) for (v,) in rows]  # type: ignore[arg-type]


@pytest.mark.slow
def test_kill_9_at_random_moments_loses_no_acknowledged_perception(tmp_path: Path) -> None:
    path = tmp_path / "scene.kb"
    _make(path)
    rng = random.Random(19)
    acknowledged: dict[int, list[float]] = {}
    for round_ in range(4):
        process = subprocess.Popen([sys.executable, "-c", WRITER, str(path), str(round_)],
                                   stdout=subprocess.PIPE, text=True)
        assert process.stdout is not None
        assert process.stdout.readline().strip() == "open"
        deadline = time.monotonic() + rng.uniform(0.05, 0.6)
        lines = []
        while time.monotonic() < deadline:
            lines.append(process.stdout.readline())
        os.kill(process.pid, signal.SIGKILL)
        rest, _ = process.communicate()
        for line in [*lines, *rest.splitlines()]:
            fields = line.split()
            if fields and fields[0] == "ack":
                acknowledged[int(fields[1])] = [float(d) for d in fields[2:]]
        kb = SceneKB.open(path, writable=False)  # loads after every kill
        history = {e.sequence: e for e in kb.history()}
        for sequence, degrees in acknowledged.items():
            assert history[sequence].accepted
            assert _stored(kb, sequence) == pytest.approx(degrees)
    assert len(acknowledged) >= 4


def test_a_torn_last_update_is_ignored_then_overwritten(tmp_path: Path) -> None:
    path = tmp_path / "scene.kb"
    _make(path)
    with open(path, "ab") as handle:  # a writer killed in the middle of an update
        handle.write(b'<http://artiplan.org/scene#perception-1> <http://artiplan.org/onto')
    kb = SceneKB.open(path)
    assert [e.sequence for e in kb.history()] == [0]
    assert kb.observe(Configuration((1,) * 5, GRID), Source.TAGS).accepted
    kb.close()
    again = SceneKB.open(path, writable=False)
    assert [e.sequence for e in again.history()] == [0, 1]
    assert again.belief() == Configuration((1,) * 5, GRID)


@pytest.mark.parametrize(
    ("damage", "why"),
    [
        (lambda data: data.replace(b"scene#l3", b"scene#l4", 1), "checksum"),
        (lambda data: b"# something else\n" + data, "no header"),
        (lambda data: data.replace(b"# commit 0", b"# commit 7"), "update 7"),
        (lambda data: data.replace(b"format 2", b"format 1", 1), "format 1"),
    ],
)
def test_a_corrupted_file_is_refused_with_one_line_and_left_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], damage: object, why: str
) -> None:
    path = tmp_path / "scene.kb"
    _make(path)
    data = damage(path.read_bytes())  # type: ignore[operator]
    path.write_bytes(data)
    with pytest.raises(CorruptKnowledgeBase, match=why):
        SceneKB.open(path)
    perception = tmp_path / "p.json"
    perception.write_text('{"format": "artiplan-perception", "version": 1, "source": "tags",'
                          ' "links": [{"link": "l1", "orientation_deg": 3}]}')
    assert main(["kb", "add", str(path), str(perception)]) == 2
    message = capsys.readouterr().err
    assert message.count("\n") == 1 and "corrupted knowledge base" in message
    assert str(path) in message
    assert path.read_bytes() == data  # never replaced


def test_a_reopened_file_goes_on_numbering_expectations(tmp_path: Path) -> None:
    from artiplan.plan import PlanStep

    path = tmp_path / "scene.kb"
    _make(path)
    step = PlanStep("increase-angle", ("l1", "l0", "j1", "d0", "d30"))
    kb = SceneKB.open(path)
    first = kb.expect(step, Configuration((1, 1, 1, 1, 1), GRID))
    kb.close()
    kb = SceneKB.open(path)
    second = kb.expect(step, Configuration((1, 0, 0, 0, 0), GRID))
    assert first != second
    assert [d.link for d in kb.deviations(second)] == ["l1"]
    assert len(kb.deviations(first)) == 5
    # Each perception is its own named graph in the file (N-Quads), its derived facts too.
    assert b"<http://artiplan.org/scene#perception-0> .\n" in path.read_bytes()
