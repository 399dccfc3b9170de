"""Large PDDL texts in the shape of the basic model (Fig. 3), written from scratch.

Used to measure the parser against AI-Planning's ``pddl`` library and in tests; they do not
depend on :mod:`artiplan.formulations`, whose text they only resemble.
"""

from __future__ import annotations

BASIC_DOMAIN = """(define (domain articulated-basic)
  (:requirements :strips :typing)
  (:types link joint angle)
  (:predicates (connected ?j - joint ?l - link)
               (angle-joint ?a - angle ?j - joint)
               (angle-before ?a1 ?a2 - angle))
  (:action increase-angle
    :parameters (?link1 ?link2 - link ?joint - joint ?a1 ?a2 - angle)
    :precondition (and (connected ?joint ?link1) (connected ?joint ?link2)
                       (angle-joint ?a1 ?joint) (angle-before ?a1 ?a2))
    :effect (and (not (angle-joint ?a1 ?joint)) (angle-joint ?a2 ?joint)))
  (:action decrease-angle
    :parameters (?link1 ?link2 - link ?joint - joint ?a1 ?a2 - angle)
    :precondition (and (connected ?joint ?link1) (connected ?joint ?link2)
                       (angle-joint ?a1 ?joint) (angle-before ?a2 ?a1))
    :effect (and (not (angle-joint ?a1 ?joint)) (angle-joint ?a2 ?joint))))
"""


def basic_problem(joints: int, step: int = 90) -> str:
    """A basic-model problem with ``joints`` joints, every joint from d0 to d90's neighbour."""
    angles = [f"d{a}" for a in range(0, 360, step)]
    lines = ["(define (problem basic-big)", "  (:domain articulated-basic)", "  (:objects"]
    lines.append("    " + " ".join(f"l{i}" for i in range(joints + 1)) + " - link")
    lines.append("    " + " ".join(f"j{i}" for i in range(1, joints + 1)) + " - joint")
    lines.append("    " + " ".join(angles) + " - angle)")
    lines.append("  (:init")
    for k, angle in enumerate(angles):
        lines.append(f"    (angle-before {angle} {angles[(k + 1) % len(angles)]})")
    for i in range(1, joints + 1):
        lines.append(f"    (connected j{i} l{i - 1}) (connected j{i} l{i})")
        lines.append(f"    (angle-joint {angles[i % len(angles)]} j{i})")
    lines.append("  )")
    lines.append("  (:goal (and")
    for i in range(1, joints + 1):
        lines.append(f"    (angle-joint {angles[(i + 1) % len(angles)]} j{i})")
    lines.append("  )))")
    return "\n".join(lines) + "\n"
