"""The nodes' log of refused messages: a flood is announced once a second per kind, and
the next announcement counts what was suppressed meanwhile."""

from __future__ import annotations

from artiplan.ros.node import rejection


class Logger:
    def __init__(self) -> None:
        self.lines: list[str] = []

    def warning(self, text: str) -> None:
        self.lines.append(text)


class Node:
    def __init__(self) -> None:
        self.logger = Logger()

    def get_logger(self) -> Logger:
        return self.logger


def test_a_flood_is_announced_once_then_counted_on_the_next_announcement() -> None:
    node, now = Node(), [100.0]
    log = rejection(node, "object_state", clock=lambda: now[0])
    log("links: expected 7 links, got 6")
    for _ in range(49):
        now[0] += 0.01
        log("links: expected 7 links, got 6")
    assert node.logger.lines == ["rejected on object_state: links: expected 7 links, got 6"]
    now[0] += 1.0
    log("links: expected 7 links, got 5")
    assert len(node.logger.lines) == 2
    assert node.logger.lines[1].endswith("got 5 (49 more like it suppressed)")
    # The count starts again after an announcement.
    now[0] += 1.5
    log("links: expected 7 links, got 4")
    assert "suppressed" not in node.logger.lines[2]


def test_each_kind_of_reason_has_its_own_allowance() -> None:
    node, now = Node(), [0.0]
    log = rejection(node, "the world's inputs", clock=lambda: now[0])
    log("reach: unknown arm")
    log("manipulate: joint 99")
    log("reach: unknown arm")
    assert [line.split(": ")[1] for line in node.logger.lines] == ["reach", "manipulate"]
