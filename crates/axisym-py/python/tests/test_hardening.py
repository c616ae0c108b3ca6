"""Issue 22 ("Hardening") from Python: sizes bounded, design never pointless."""

from __future__ import annotations

import numpy as np
import pytest

import axisym


@pytest.mark.parametrize("resolution", [0, 1, 2001, 100000])
def test_workspace_resolution_out_of_range_raises(resolution: int) -> None:
    m = axisym.Manipulator.preset("tau-triangular")
    with pytest.raises(ValueError, match="resolution must be 2 to 2000"):
        m.workspace(resolution)


def test_design_with_nothing_to_optimise_keeps_the_start() -> None:
    start = axisym.Manipulator.preset("tau-triangular")
    out = axisym.design(start, (0.6, 1.9), keep=["triangular"], evaluations=40, samples=21)
    assert out["outcome"] == "insensitive"
    assert out["evaluations"] == 0
    assert np.array_equal(out["values"], out["start"])
    assert out["after"]["yaw_span"] == out["before"]["yaw_span"]
