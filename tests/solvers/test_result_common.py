"""The vectorised collapsed arcs of a run's every step equal the single-step arcs, row by row."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from ringtire.model.harmonics import grid
from ringtire.solvers.result_common import collapsed_arcs, collapsed_arcs_per_row, collapsed_arcs_stack


@settings(max_examples=200, deadline=None)
@given(st.integers(3, 40).flatmap(lambda m: arrays(np.bool_, st.tuples(st.integers(1, 6), st.just(m)))))
def test_every_row_equals_its_single_step_arcs(masks):
    theta = grid(masks.shape[1])
    rows = collapsed_arcs_per_row(masks, theta)
    assert len(rows) == masks.shape[0]
    for mask, arcs in zip(masks, rows, strict=True):
        expected = collapsed_arcs(mask, np.where(mask, -1.0, 1.0), theta)
        assert len(arcs) == len(expected)
        np.testing.assert_allclose(np.reshape(arcs, (-1, 2)), np.reshape(expected, (-1, 2)), rtol=0, atol=1e-15)


def test_arcs_over_the_top_and_everywhere():
    theta = grid(8)
    masks = np.zeros((3, 8), dtype=bool)
    masks[0, [0, 7]] = True  # grid(8) starts at −π: points 7 and 0 are neighbours across θ = ±π
    masks[1] = True
    rows = collapsed_arcs_per_row(masks, theta)
    assert rows[1] == [[-np.pi, np.pi]] and rows[2] == []
    (arc,) = rows[0]
    assert arc[1] > arc[0] and np.isclose(arc[1] - arc[0], 2 * (2 * np.pi / 8))


@settings(max_examples=200, deadline=None)
@given(
    st.integers(3, 40).flatmap(
        lambda m: arrays(
            np.float64, st.tuples(st.integers(1, 6), st.just(m)), elements=st.sampled_from([-1.5, -0.5, 0.0, 0.25, 2.0])
        )
    )
)
def test_the_stacked_arcs_of_every_row_are_its_own(d):
    """Rows of several designs at once (ends padded per row): each row's arcs are those of the row alone, to the
    bit, with edges interpolated in d (zeros and flat steps included)."""
    theta = grid(d.shape[1])
    masks = d < 0
    rows, starts, ends = collapsed_arcs_stack(masks, d, theta)
    assert np.all(np.diff(rows) >= 0)
    for r in range(d.shape[0]):
        alone = collapsed_arcs(masks[r], d[r], theta)
        assert [[a, b] for a, b in zip(starts[rows == r].tolist(), ends[rows == r].tolist(), strict=True)] == alone
