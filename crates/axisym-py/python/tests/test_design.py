"""axisym.design: one call, NumPy in and out; checked with the IK."""

from __future__ import annotations

import numpy as np
import pytest

import axisym


def span(m: axisym.Manipulator, r0: float, r1: float, n: int = 151) -> float:
    xyz = np.column_stack([np.linspace(r0, r1, n), np.zeros(n), np.zeros(n)])
    sol = m.ik(xyz, path=True)
    assert sol.ok.all()
    phi = np.unwrap(sol.phi)
    return float(phi.max() - phi.min())


def test_design_reduces_the_yaw_span_and_returns_a_robot() -> None:
    start = axisym.Manipulator.preset("symmetric-parallel")
    out = axisym.design(start, np.array([0.6, 1.9]), evaluations=60, samples=41)
    assert out["feasible"] and out["after"]["feasible"]
    robot = out["robot"]
    assert isinstance(robot, axisym.Manipulator)
    assert robot.name == "symmetric-parallel-designed"
    assert axisym.Manipulator.from_toml(out["toml"]).to_toml() == robot.to_toml()
    assert span(robot, 0.6, 1.9) < 0.5 * span(start, 0.6, 1.9)
    assert out["after"]["yaw_span"] < out["before"]["yaw_span"]
    assert out["after"]["worst_condition"] <= 100.0
    assert isinstance(out["values"], np.ndarray) and out["values"].shape == out["start"].shape
    assert len(out["parameters"]) == len(out["values"]) and "a31" in out["parameters"]
    assert 0 < out["evaluations"] <= 60


def test_design_is_deterministic_and_keeps_properties() -> None:
    start = axisym.Manipulator.preset("tau-triangular")
    a = axisym.design(start, (0.6, 1.9), keep=["triangular"], evaluations=40, samples=21, seed=4)
    b = axisym.design(start, [0.6, 1.9], keep=["triangular"], evaluations=40, samples=21, seed=4)
    assert a["toml"] == b["toml"]
    assert np.array_equal(a["values"], b["values"])
    xyz = np.array([[1.0, 0.2, 0.0]])
    assert a["robot"].ik(xyz, method="triangular").ok.all()


@pytest.mark.parametrize(
    ("region", "kwargs", "message"),
    [
        ((0.6, 9.0), {}, "outside the reach"),
        ((1.9, 0.6), {}, "is empty"),
        ((0.6, 1.9), {"free": ["a33"]}, "no parameter `a33`"),
        ((0.6, 1.9), {"evaluations": 0}, "at least 1"),
        ((0.6, 1.9), {"objective": "speed"}, "not an objective"),
        ((0.6, 1.9, 0.0), {}, "region is"),
    ],
)
def test_bad_problems_raise_value_error(region, kwargs, message) -> None:
    start = axisym.Manipulator.preset("symmetric-parallel")
    with pytest.raises(ValueError, match=message):
        axisym.design(start, region, **kwargs)
