"""Self-intersection: segments, folds, and swept motions."""

from __future__ import annotations

from artiplan.model import ArticulatedObject, Configuration, Grid, Side
from artiplan.robot.geometry import segment_distance, self_contact, sweep_contact
from artiplan.robot.scene import Pose


def test_crossing_segments_have_distance_zero() -> None:
    assert segment_distance((0, 0), (1, 1), (0, 1), (1, 0)) == 0.0
    assert segment_distance((0, 0), (1, 0), (0, 0.5), (1, 0.5)) == 0.5


def test_straight_and_square_chains() -> None:
    obj = ArticulatedObject.uniform(4, 0.2)
    grid = Grid(90)
    straight = Pose.of(obj, Configuration((0, 0, 0, 0), grid))
    assert self_contact(obj, straight) is None
    # A closed square: l4 ends where l1 starts, touching l1 (non-adjacent).
    square = Pose.of(obj, Configuration.from_degrees((0, 90, 180, 270), grid))
    contact = self_contact(obj, square)
    assert contact is not None and {contact.first, contact.second} == {1, 4}


def test_folded_joint_is_a_contact_between_adjacent_links() -> None:
    obj = ArticulatedObject.uniform(3, 0.2)
    folded = Pose(obj.base, (0.0, 180.0, 180.0))
    contact = self_contact(obj, folded)
    assert contact is not None and (contact.first, contact.second) == (1, 2)


def test_sweep_finds_the_contact_inside_a_motion_whose_end_is_free() -> None:
    obj = ArticulatedObject.uniform(4, 0.2)
    # l1 east, l2 north, l3 west, l4 south would touch l1. Start with l4 north and turn
    # the downstream side of j4 by +180°: the end pose (l4 south... ) passes through l1.
    start = Pose(obj.base, (0.0, 90.0, 180.0, 90.0))
    assert self_contact(obj, start) is None

    def motion(f: float) -> Pose:
        return start.turned(obj, 4, Side.DOWNSTREAM, 180.0 * f)

    contact = sweep_contact(obj, motion, 180.0)
    assert contact is not None and 0 < contact.fraction < 1
    assert sweep_contact(obj, lambda f: start.turned(obj, 4, Side.DOWNSTREAM, -45 * f), 45) is None


def test_upstream_turn_swings_the_base_about_the_joint() -> None:
    obj = ArticulatedObject.uniform(2, 1.0)
    pose = Pose((0.0, 0.0), (0.0, 0.0))  # j1 at the origin, j2 at (1, 0)
    turned = pose.turned(obj, 2, Side.UPSTREAM, 90.0)
    assert turned.orientations == (90.0, 0.0)
    assert abs(turned.base[0] - 1.0) < 1e-9 and abs(turned.base[1] + 1.0) < 1e-9
    joint2_before, joint2_after = pose.points(obj)[1], turned.points(obj)[1]
    assert all(abs(a - b) < 1e-9 for a, b in zip(joint2_before, joint2_after, strict=True))
