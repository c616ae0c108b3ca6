"""axisym.trajectory: limits held on the samples, rest at both ends, every
sample a closed pose, bad input named, and the time-optimal duration against
toppra's on the same path and limits."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import axisym

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from motion_reference import joint_samples, toppra_part, tcp_path  # noqa: E402

VELOCITY = (2.5, 3.0, 3.5)
ACCELERATION = (25.0, 30.0, 35.0)


def waypoints(n: int = 14) -> np.ndarray:
    u = np.linspace(0.0, 1.0, n)
    return np.column_stack([0.6 + 1.3 * u, 0.2 * np.sin(3 * u), 0.05 * np.cos(2 * u)])


@pytest.mark.parametrize("name", ["tau-triangular", "symmetric-parallel"])
def test_the_samples_hold_the_limits_and_close(name: str) -> None:
    m = axisym.Manipulator.preset(name)
    r = axisym.trajectory(m, waypoints(), velocity=VELOCITY, acceleration=ACCELERATION)
    t, q, qd, qdd = r["t"], r["q"], r["qd"], r["qdd"]
    period = 1e-3
    assert t[0] == 0.0 and np.allclose(np.diff(t), period, rtol=0, atol=1e-9)
    assert np.all(qd[0] == 0) and np.all(qd[-1] == 0) and np.all(qdd[0] == 0)
    assert np.allclose(r["tcp"][0], waypoints()[0]) and np.allclose(r["tcp"][-1], waypoints()[-1])
    # on the spline through the waypoints (an independent one, scipy's)
    spline = tcp_path(waypoints())
    assert np.abs(spline(r["s"]) - r["tcp"]).max() < 1e-9
    # every pose closes
    assert m.max_closure_error(q, r["tcp"], r["phi"]).max() < 1e-10
    v, a = np.array(VELOCITY), np.array(ACCELERATION)
    assert (np.abs(qd) / v).max() <= 1.001
    assert (np.abs(qdd) / a).max() <= 1.001
    fd_v = (q[2:] - q[:-2]) / (2 * period)
    fd_a = (q[2:] - 2 * q[1:-1] + q[:-2]) / period**2
    assert (np.abs(fd_v) / v).max() <= 1.001
    assert (np.abs(fd_a) / a).max() <= 1.001
    assert r["summary"]["duration"] == pytest.approx(t[-1])


def test_jerk_limits_hold_on_the_samples() -> None:
    m = axisym.Manipulator.preset("tau-quadrilateral")
    j = np.array([400.0, 500.0, 600.0])
    r = axisym.trajectory(m, waypoints(), velocity=VELOCITY, acceleration=ACCELERATION, jerk=j)
    jerk = np.diff(r["qdd"], axis=0) / 1e-3
    assert (np.abs(jerk) / j).max() <= 1.02
    assert r["summary"]["duration"] > r["summary"]["optimal_duration"]
    # the cost against the optimum of the limits as given
    s = r["summary"]
    second = axisym.trajectory(m, waypoints(), velocity=VELOCITY, acceleration=ACCELERATION)
    assert s["second_order_optimum"] == pytest.approx(second["summary"]["second_order_optimum"])
    assert s["jerk_cost"] == pytest.approx(s["duration"] / s["second_order_optimum"] - 1.0)
    assert s["second_order_optimum"] <= s["third_order_lower_bound"] <= s["duration"]
    assert second["summary"]["jerk_cost"] is None


def test_gcode_dwells_and_exact_stops_are_honoured_and_reported() -> None:
    m = axisym.Manipulator.preset("tau-quadrilateral")
    text = "G21 G90\nG1 X1300 F60000\nG4 P0.25\nG61 G1 Y100\nG64 G1 X1200\nM2\n"
    r = axisym.trajectory_gcode(m, text, start=(1.2, 0.0, 0.0), velocity=(3, 3, 3),
                                acceleration=(30, 30, 30))
    lines = r["gcode"]
    assert [line["dwell"] for line in lines] == [0.25, None, None]
    assert [line["exact_stop"] for line in lines] == [False, True, False]
    assert r["summary"]["dwell_time"] == 0.25
    # at rest at the dwell's point for its seconds, within a period
    at = np.all(np.abs(r["tcp"] - [1.3, 0.0, 0.0]) < 1e-9, axis=1) & np.all(r["qd"] == 0, axis=1)
    assert abs(at.sum() * 1e-3 - 0.25) <= 2e-3


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"velocity": (1.0, -1.0, 1.0)}, "velocity of arm 2"),
        ({"velocity": (1.0, float("nan"), 1.0)}, "velocity of arm 2"),
        ({"period": 0.0}, "period"),
        ({"acceleration": None}, "acceleration limit"),
    ],
)
def test_bad_input_is_named(kwargs, message) -> None:
    m = axisym.Manipulator.preset("tau-triangular")
    args = {"velocity": VELOCITY, "acceleration": ACCELERATION, **kwargs}
    with pytest.raises(ValueError, match=message):
        axisym.trajectory(m, waypoints(), **args)
    with pytest.raises(ValueError, match="waypoint 2 repeats"):
        axisym.trajectory(m, [[1.0, 0, 0], [1.0, 0, 0]], velocity=VELOCITY, acceleration=ACCELERATION)
    with pytest.raises(ValueError, match="leaves the workspace|singularity"):
        axisym.trajectory(m, [[1.0, 0, 0], [5.0, 0, 0]], velocity=VELOCITY, acceleration=ACCELERATION)


@pytest.mark.parametrize("name", ["tau-triangular", "symmetric-parallel", "triangular-411-a"])
def test_time_optimal_against_toppra(name: str) -> None:
    pytest.importorskip("toppra")
    m = axisym.Manipulator.preset(name)
    w = waypoints()
    ours = axisym.trajectory(m, w, velocity=VELOCITY, acceleration=ACCELERATION)["summary"]["duration"]
    ss, qs = joint_samples(m, w)
    theirs = toppra_part(ss, qs, VELOCITY, ACCELERATION)[0]
    # at most 0.5 % longer than TOPP-RA's (the must-hold); and not shorter
    # than it by more than its own grid error
    assert ours <= 1.005 * theirs, (ours, theirs)
    assert ours >= 0.99 * theirs, (ours, theirs)


def robot_with_mass() -> axisym.Manipulator:
    text = axisym.Manipulator.preset("tau-triangular").to_toml()
    text += "\n[mass]\narm_inertia = [1.0, 1.0, 1.0]\nlink_mass = 0.05\nplatform_mass = 0.3\npayload = 0.2\n"
    return axisym.Manipulator.from_toml(text)


def test_torque_limits_hold_and_match_toppra() -> None:
    pytest.importorskip("toppra")
    import toppra.constraint as constraint

    m = robot_with_mass()
    w = waypoints()
    fast_limits = dict(velocity=VELOCITY, acceleration=(80.0, 80.0, 80.0))
    free = axisym.trajectory(m, w, **fast_limits)
    tau = free["tau"]
    peak = np.abs(tau).max()
    hold = max(np.abs(tau[0]).max(), np.abs(tau[-1]).max())
    limit = max(0.6 * peak, 1.1 * hold)
    assert limit < 0.9 * peak, "the torque limit must bind"
    ours = axisym.trajectory(m, w, torque=(limit, limit, limit), **fast_limits)
    assert (np.abs(ours["tau"]) / limit).max() <= 1.005
    assert ours["summary"]["duration"] > free["summary"]["duration"]
    # the torques are those of the mass model at the samples
    again = axisym.inverse_dynamics(m, ours["q"], ours["qd"], ours["qdd"])
    assert np.abs(again.tau[1:-1] - ours["tau"][1:-1]).max() < 1e-9 * peak

    # toppra with its joint-torque constraint on axisym's inverse dynamics
    import toppra as ta
    import toppra.algorithm as algo

    ss, qs = joint_samples(m, w)
    path = ta.SplineInterpolator(ss, qs)

    def inv_dyn(q, qd, qdd):
        return axisym.inverse_dynamics(m, q[None, :], qd[None, :], qdd[None, :]).tau[0]

    v = np.array(VELOCITY)
    a = np.array(fast_limits["acceleration"])
    lim = np.array([limit] * 3)
    constraints = [
        constraint.JointVelocityConstraint(np.column_stack([-v, v])),
        constraint.JointAccelerationConstraint(np.column_stack([-a, a])),
        constraint.JointTorqueConstraint(inv_dyn, np.column_stack([-lim, lim]), np.zeros(3)),
    ]
    instance = algo.TOPPRA(constraints, path, gridpoints=np.linspace(0.0, ss[-1], 1000), parametrizer="ParametrizeConstAccel")
    theirs = instance.compute_trajectory().duration
    assert ours["summary"]["duration"] <= 1.005 * theirs, (ours["summary"]["duration"], theirs)
    assert ours["summary"]["duration"] >= 0.99 * theirs


@pytest.mark.parametrize("jerk", [1.0, 10.0, 50.0, 1000.0])
@pytest.mark.parametrize("name", ["tau-quadrilateral", "tau-triangular", "symmetric-parallel"])
def test_a_low_jerk_limit_costs_what_the_move_needs_against_ruckig(name: str, jerk: float) -> None:
    """A short line from rest to rest: no path-following timing is shorter
    than the slowest joint's own jerk-limited rest-to-rest move, which
    Ruckig computes exactly. The jerk-limited timing stays within 5 % of
    that bound (the smoothing window is scaled to the move, not to a/j),
    and the limits hold on the samples."""
    import ruckig  # the reference (installed by .ci/python)
    m = axisym.Manipulator.preset(name)
    line = np.array([[1.2, 0.0, 0.0], [1.3, 0.0, 0.0]])
    v, a, j = 2.0, 20.0, jerk
    r = axisym.trajectory(m, line, velocity=(v,) * 3, acceleration=(a,) * 3, jerk=(j,) * 3)
    q = r["q"]
    bound = 0.0
    for k in range(3):
        inp = ruckig.InputParameter(1)
        inp.current_position = [float(q[0, k])]
        inp.target_position = [float(q[-1, k])]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [v], [a], [j]
        out = ruckig.Trajectory(1)
        assert ruckig.Ruckig(1).calculate(inp, out) == ruckig.Result.Working
        bound = max(bound, out.duration)
    s = r["summary"]
    assert s["third_order_lower_bound"] == pytest.approx(bound, rel=1e-6)
    assert s["duration"] <= 1.05 * bound, (s["duration"], bound)
    period = 1e-3
    assert (np.abs(r["qd"]) / v).max() <= 1.001 and (np.abs(r["qdd"]) / a).max() <= 1.001
    assert (np.abs(np.diff(r["qdd"], axis=0) / period) / j).max() <= 1.02
