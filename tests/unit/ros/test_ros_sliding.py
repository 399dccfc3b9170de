"""A ``Slide`` result read back into the loop's slide, on the generated classes (no graph),
and an image's pixels given to rclpy in one copy."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("artiplan_interfaces", reason="the ROS 2 interfaces are not built "
                                                  "(make setup)")
pytest.importorskip("artiplan_interfaces.action._slide",
                    reason="the ROS 2 interfaces predate the Slide action (make setup)")

from artiplan_interfaces.action import Slide as SlideAction

from artiplan.robot.reposition import Slide
from artiplan.ros import convert
from artiplan.ros.depth import image_data
from artiplan.ros.sliding import check_result


def result(**fields: object) -> SlideAction.Result:
    return SlideAction.Result(**fields)


def test_a_slide_made_comes_back_as_the_loops_slide() -> None:
    made = result(slid=True, links=[2, 6], arms=["left", "right"], shift_m=[0.1, -0.05])
    assert check_result(made, 7) == Slide((2, 6), ("left", "right"), (0.1, -0.05))


def test_no_slide_is_none() -> None:
    assert check_result(result(slid=False, message="no slide helps"), 7) is None


@pytest.mark.parametrize(("fields", "why"), [
    ({"links": [2], "arms": ["left", "right"], "shift_m": [0.1, 0.0]}, "two links"),
    ({"links": [2, 9], "arms": ["left", "right"], "shift_m": [0.1, 0.0]}, "not among l1..l7"),
    ({"links": [2, 6], "arms": ["left", "right"], "shift_m": [0.1]}, "two links"),
])
def test_a_malformed_slide_is_rejected(fields: dict[str, object], why: str) -> None:
    with pytest.raises(convert.Rejected, match=why):
        check_result(result(slid=True, **fields), 7)


def test_image_data_keeps_every_pixel_in_row_order() -> None:
    pixels = np.arange(2 * 3 * 3, dtype=np.uint8).reshape(2, 3, 3)[:, ::-1]  # not contiguous
    data = image_data(pixels)
    assert data.typecode == "B"
    assert np.array_equal(np.frombuffer(data, dtype=np.uint8).reshape(2, 3, 3), pixels)
    depth = np.array([[1.5, np.nan]], dtype="<f4")
    back = np.frombuffer(image_data(depth), dtype="<f4")
    assert back[0] == pytest.approx(1.5) and np.isnan(back[1])
