"""The chain fit on synthetic points: links as sampled rectangles, some hidden."""

from __future__ import annotations

import math

import numpy as np
import pytest

from artiplan.errors import InputError
from artiplan.perception.chain import (
    ChainPrior,
    ChainStructure,
    EndChoice,
    LinkStatus,
    fit_chain,
)


def _rectangles(
    base: tuple[float, float], orientations: list[float], lengths: list[float],
    rng: np.random.Generator, *, width: float = 0.05, spacing: float = 0.0035,
) -> list[np.ndarray]:
    """Points of each link's top on a ~3.5 mm grid with 1.5 mm jitter, per link."""
    joint = np.array(base)
    links = []
    for theta, length in zip(orientations, lengths, strict=True):
        u = np.array([math.cos(math.radians(theta)), math.sin(math.radians(theta))])
        n = np.array([-u[1], u[0]])
        a, c = np.meshgrid(
            np.linspace(0, length, round(length / spacing) + 1),
            np.linspace(-width / 2, width / 2, round(width / spacing) + 1),
        )
        pts = joint + a.reshape(-1, 1) * u + c.reshape(-1, 1) * n
        links.append(pts + rng.normal(0, 0.0015, pts.shape))
        joint = joint + length * u
    return links


def _errors(found: tuple[float | None, ...], truth: list[float]) -> list[float]:
    pairs = zip(found, truth, strict=True)
    return [abs((f - t + 180) % 360 - 180) for f, t in pairs if f is not None]


def test_a_bent_chain_is_recovered_to_a_fraction_of_a_degree() -> None:
    truth = [10.0, 95.0, 80.0, -10.0, -95.0]
    lengths = [0.2, 0.25, 0.2, 0.3, 0.15]  # not symmetric: only one way round fits
    pts = np.vstack(_rectangles((-0.3, -0.2), truth, lengths, np.random.default_rng(1)))
    fit = fit_chain(pts, ChainStructure(tuple(lengths)))
    assert fit.end is EndChoice.SHAPE
    assert max(_errors(fit.orientations, truth)) < 0.5
    assert math.dist(fit.base, (-0.3, -0.2)) < 0.005
    assert all(link.status is LinkStatus.SEEN for link in fit.links)


def test_a_hidden_link_is_reported_unseen_not_guessed() -> None:
    truth = [0.0, 90.0, 0.0]
    lengths = [0.4, 0.4, 0.4]
    links = _rectangles((-0.6, -0.2), truth, lengths, np.random.default_rng(2))
    # An arm over the middle of l2 hides 30 of its 40 cm.
    middle = links[1]
    kept = middle[(middle[:, 1] < -0.2 + 0.03) | (middle[:, 1] > 0.2 - 0.03)]
    fit = fit_chain(np.vstack([links[0], kept, links[2]]), ChainStructure(tuple(lengths)),
                    ChainPrior((-0.6, -0.2), (0.0, 90.0, 0.0)))
    assert [link.status for link in fit.links] == [
        LinkStatus.SEEN, LinkStatus.UNSEEN, LinkStatus.SEEN
    ]
    assert fit.orientations[1] is None
    assert fit.links[1].confidence < 0.6 <= fit.links[0].confidence
    assert max(_errors(fit.orientations, truth)) < 1.0


def test_which_end_is_l1_of_a_symmetric_chain_comes_from_the_prior() -> None:
    truth = [30.0, 120.0, 30.0]
    lengths = [0.4, 0.4, 0.4]
    pts = np.vstack(_rectangles((-0.4, -0.3), truth, lengths, np.random.default_rng(3)))
    structure = ChainStructure(tuple(lengths))
    assert fit_chain(pts, structure).end is EndChoice.AMBIGUOUS
    for belief in ((30.0, 120.0, 30.0), (210.0, 300.0, 210.0)):
        fit = fit_chain(pts, structure, ChainPrior(None, belief))
        assert fit.end is EndChoice.PRIOR
        assert max(_errors(fit.orientations, list(belief))) < 0.5


def test_links_lying_close_together_are_told_apart() -> None:
    # A hairpin: l1 and l3 side by side with a 2 cm gap between them.
    truth = [0.0, 90.0, 180.0]
    lengths = [0.3, 0.07, 0.3]
    pts = np.vstack(_rectangles((-0.2, 0.0), truth, lengths, np.random.default_rng(4)))
    fit = fit_chain(pts, ChainStructure(tuple(lengths)), ChainPrior((-0.2, 0.0), tuple(truth)))
    errors = _errors(fit.orientations, truth)
    assert len(errors) == 3 and errors[0] < 1.0 and errors[2] < 1.0


def test_no_points_means_every_link_unseen_and_bad_structures_are_refused() -> None:
    fit = fit_chain(np.zeros((0, 2)), ChainStructure((0.2, 0.2)))
    assert fit.orientations == (None, None)
    with pytest.raises(InputError, match="chain structure"):
        ChainStructure(())


def test_the_last_look_is_a_start_of_the_fit_when_a_step_may_not_have_happened() -> None:
    # Seven-stiff folded (seed 1018 of the hidden trials): a turn of l3..l7 about j3 was
    # blocked, so the chain lay where the last look saw it; the step's expected pose as
    # the only start led the fit of the folded chain astray.
    truth = [179.39, 282.73, 12.58, 18.16, 107.57, 195.75, 105.55]
    lengths = [0.2] * 7
    base = (-0.0311, 0.0019)
    pts = np.vstack(_rectangles(base, truth, lengths, np.random.default_rng(4)))
    expected = tuple(t - 90.0 if i >= 2 else t for i, t in enumerate(truth))
    seen = tuple(t + 0.3 for t in truth)
    structure = ChainStructure(tuple(lengths))
    fit = fit_chain(pts, structure, ChainPrior(base, expected, ((base, seen),)))
    assert max(_errors(fit.orientations, truth)) < 3.0  # (the expected pose alone: ~90°)
    assert math.dist(fit.base, base) < 0.01
