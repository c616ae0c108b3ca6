"""The same timing problem by toppra (TOPP-RA, Pham & Pham 2018), for the
tests and the benchmark of ``axisym.trajectory``.

toppra takes a joint path, so its part of the problem is: the joint path as
a spline through axisym's IK solutions of the same TCP path (the natural
cubic spline through the waypoints, chord-length parameter, as axisym's),
TOPP-RA on 1,000 gridpoints with the same joint velocity and acceleration
limits, and sampling at the period. Its IK is not counted.
"""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline


def tcp_path(waypoints: np.ndarray) -> CubicSpline:
    """The natural cubic spline through the waypoints, chord-length knots."""
    chords = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    knots = np.concatenate([[0.0], np.cumsum(chords)])
    return CubicSpline(knots, waypoints, bc_type="natural")


def joint_samples(m, waypoints: np.ndarray, count: int = 1000):
    """The IK of the TCP path at ``count`` values of s (axisym's path IK)."""
    spline = tcp_path(waypoints)
    ss = np.linspace(0.0, spline.x[-1], count)
    result = m.ik(spline(ss))
    assert result.ok.all(), "the reference path must be reachable"
    return ss, np.unwrap(result.q, axis=0)


def toppra_part(ss, qs, velocity, acceleration, period=1e-3, gridpoints=1000):
    """toppra's part: spline of the joint path, TOPP-RA on the grid,
    sampling at the period. Returns (duration, t, q, qd, qdd)."""
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    path = ta.SplineInterpolator(ss, qs)
    v = np.asarray(velocity, dtype=float)
    a = np.asarray(acceleration, dtype=float)
    pc_vel = constraint.JointVelocityConstraint(np.column_stack([-v, v]))
    pc_acc = constraint.JointAccelerationConstraint(np.column_stack([-a, a]))
    grid = np.linspace(0.0, ss[-1], gridpoints)
    instance = algo.TOPPRA([pc_vel, pc_acc], path, gridpoints=grid, parametrizer="ParametrizeConstAccel")
    trajectory = instance.compute_trajectory()
    t = np.arange(0.0, trajectory.duration, period)
    return trajectory.duration, t, trajectory(t), trajectory(t, 1), trajectory(t, 2)
