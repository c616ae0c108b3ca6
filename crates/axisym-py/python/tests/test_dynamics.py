"""Inverse dynamics from Python (``axisym.inverse_dynamics``) and the MuJoCo
export (``axisym.export_mjcf``), checked against MuJoCo's own dynamics of
the exported model.

The MuJoCo check: hold the exported model's arm hinges at q, close the
chains by Newton on the other joints (the ``connect`` constraints' residual
to 1e-14 m), and compare the platform body with axisym's FK. Then give the
arms q̇ and q̈, and the other joints the velocities and accelerations that
keep the constraints (``J v = 0``, ``J a + J̇ v = 0``; ``J̇ v`` from MuJoCo's
``mj_jacDot``; the links' spin about their own axis, which moves nothing,
set to zero). With MuJoCo's joint-space inertia ``M`` (``mj_fullM``) and
bias forces (``qfrc_bias``: Coriolis, centrifugal, gravity), the drive
torques and the constraint forces are the exact solution of
``M a + bias = S τ + Jᵀ λ`` (27 equations, 3 + 18 unknowns). This is the
rigid-constraint inverse dynamics: MuJoCo's ``mj_inverse`` uses its soft
constraint model, whose forces depend on ``solref``/``solimp`` rather than
only on the mechanics, so it is not the reference here. What is left
between the two is rounding, and the minimum masses and inertias MuJoCo
insists on for moving bodies (``MJCF_EPSILON`` = 1e-9 kg, kg·m², e.g. a
rod's inertia about its own axis): we require 1e-6 relative and see
2e-10 (the platform's pose: 4e-14 m).
"""

from __future__ import annotations

import numpy as np
import pytest

import axisym

from conftest import NAMES

MASS = """
[mass]
arm_inertia = [0.08, 0.05, 0.06]
link_mass = [{links}]
platform_mass = 1.7
platform_com = [0.03, -0.02, 0.05]
platform_inertia_z = 0.02
payload = 0.8
"""


def with_mass(name: str, rng: np.random.Generator | None = None, offsets=None) -> axisym.Manipulator:
    """A preset with a mass model (random masses with ``rng``) and optional encoder offsets."""
    text = axisym.Manipulator.preset(name).to_toml()
    if offsets is not None:
        parts = text.split('[[arm]]\nmode = "')
        out = parts[0]
        for i, part in enumerate(parts[1:]):
            mode, rest = part.split("\n", 1)
            out += '[[arm]]\nmode = "' + mode + f"\noffset = {float(offsets[i])!r}\n" + rest
        text = out
    links = sum(len(arm.links) for arm in axisym.Manipulator.preset(name).arms)
    if rng is None:
        mass = MASS.format(links="0.4")
    else:
        mass = f"""
[mass]
gravity = {float(rng.uniform(5, 12))!r}
arm_inertia = [{", ".join(repr(float(v)) for v in rng.uniform(0.01, 0.2, 3))}]
link_mass = [{", ".join(repr(float(v)) for v in rng.uniform(0.05, 1.0, links))}]
platform_mass = {float(rng.uniform(0.1, 3.0))!r}
platform_com = [{", ".join(repr(float(v)) for v in rng.uniform(-0.1, 0.1, 3))}]
platform_inertia_z = {float(rng.uniform(0.001, 0.05))!r}
payload = {float(rng.uniform(0.0, 2.0))!r}
"""
    return axisym.Manipulator.from_toml(text + mass)


def test_inverse_dynamics_rows_and_statuses():
    m = with_mass("tau-triangular")
    home = np.asarray(m.home.q)
    q = home + np.outer(np.linspace(0, 1, 5), [0.01, -0.01, 0.005])
    zero = np.zeros_like(q)
    r = axisym.inverse_dynamics(m, q, zero, zero)
    assert r.tau.shape == (5, 3) and r.xyz.shape == (5, 3) and r.ok.all()
    assert np.allclose(r.xyz[0], m.home.tcp, atol=1e-12)
    # the FK of each row is the platform's pose
    fk = m.fk(q, path=True)
    assert np.allclose(r.xyz, fk.xyz, atol=1e-12) and np.allclose(r.phi, fk.phi, atol=1e-12)
    # torques are linear in q̈ at rest: τ(q̈) − τ(0) doubles with q̈
    qdd = np.tile([1.0, -2.0, 0.5], (5, 1))
    t1 = axisym.inverse_dynamics(m, q, zero, qdd).tau - r.tau
    t2 = axisym.inverse_dynamics(m, q, zero, 2 * qdd).tau - r.tau
    assert np.allclose(t2, 2 * t1, rtol=1e-9, atol=1e-12)
    # a row out of reach: its status, NaN torques, the others still solved
    bad = q.copy()
    bad[2] = [3.0, 3.0, 3.0]
    r = axisym.inverse_dynamics(m, bad, zero, zero)
    assert list(r.ok) == [True, True, False, True, True]
    assert np.isnan(r.tau[2]).all() and axisym.STATUS[r.status[2]] != "ok"
    assert "DynamicsResult(5 rows" in repr(r)


def test_inverse_dynamics_bad_input():
    with pytest.raises(ValueError, match=r"\[mass\]"):
        axisym.inverse_dynamics(axisym.Manipulator.preset("tau-triangular"), [0, 0, 0], [0, 0, 0], [0, 0, 0])
    m = with_mass("tau-triangular")
    with pytest.raises(ValueError, match="same number of rows"):
        axisym.inverse_dynamics(m, np.zeros((2, 3)), np.zeros((3, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="triple"):
        axisym.inverse_dynamics(m, np.zeros((2, 4)), np.zeros((2, 4)), np.zeros((2, 4)))
    with pytest.raises(ValueError, match="payload"):
        axisym.Manipulator.from_toml(axisym.Manipulator.preset("tau-triangular").to_toml() + "\n[mass]\npayload = -1\n")


class MujocoRobot:
    """The exported model held at arm angles q, its chains closed."""

    def __init__(self, mujoco, xml: str) -> None:
        self.mj = mujoco
        self.m = mujoco.MjModel.from_xml_string(xml)
        self.d = mujoco.MjData(self.m)
        joint = lambda name: mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, name)  # noqa: E731
        self.arm_dof = [int(self.m.jnt_dofadr[joint(f"q{k}")]) for k in (1, 2, 3)]
        self.arm_qpos = [int(self.m.jnt_qposadr[joint(f"q{k}")]) for k in (1, 2, 3)]
        self.other = [i for i in range(self.m.nv) if i not in self.arm_dof]
        self.platform = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, "platform")

    def _points(self):
        d = self.d
        for e in range(self.m.neq):
            b1, b2 = int(self.m.eq_obj1id[e]), int(self.m.eq_obj2id[e])
            p1 = d.xpos[b1] + d.xmat[b1].reshape(3, 3) @ self.m.eq_data[e, 0:3]
            p2 = d.xpos[b2] + d.xmat[b2].reshape(3, 3) @ self.m.eq_data[e, 3:6]
            yield b1, b2, p1, p2

    def _jacobian(self, fn):
        rows = []
        for b1, b2, p1, p2 in self._points():
            j1, j2 = np.zeros((3, self.m.nv)), np.zeros((3, self.m.nv))
            fn(self.m, self.d, j1, None, p1, b1)
            fn(self.m, self.d, j2, None, p2, b2)
            rows.append(j1 - j2)
        return np.vstack(rows)

    def residual(self):
        self.mj.mj_kinematics(self.m, self.d)
        self.mj.mj_comPos(self.m, self.d)
        r = np.concatenate([p1 - p2 for _, _, p1, p2 in self._points()])
        return r, self._jacobian(self.mj.mj_jac)

    def hold(self, q) -> float:
        """Arms at q, the other joints by Newton until the chains close."""
        d = self.d
        d.qpos[:] = self.m.qpos0
        d.qpos[self.arm_qpos] = q
        for _ in range(40):
            r, J = self.residual()
            if np.abs(r).max() < 1e-14:
                break
            step = np.zeros(self.m.nv)
            step[self.other] = -np.linalg.lstsq(J[:, self.other], r, rcond=None)[0]
            self.mj.mj_integratePos(self.m, d.qpos, step, 1.0)
        return float(np.abs(r).max())

    def pose(self):
        d = self.d
        xmat = d.xmat[self.platform]
        return d.xpos[self.platform].copy(), float(np.arctan2(xmat[3], xmat[0])), xmat.reshape(3, 3)

    def torques(self, qd, qdd):
        """The drive torques of the rigid-constraint inverse dynamics, and
        the residual of M a + bias = S τ + Jᵀ λ."""
        m, d, mj = self.m, self.d, self.mj
        _, J = self.residual()
        v = np.zeros(m.nv)
        v[self.arm_dof] = qd
        v[self.other] = -np.linalg.lstsq(J[:, self.other], J[:, self.arm_dof] @ qd, rcond=None)[0]
        d.qvel[:] = v
        mj.mj_forward(m, d)
        jdot_v = self._jacobian(mj.mj_jacDot) @ v
        a = np.zeros(m.nv)
        a[self.arm_dof] = qdd
        rhs = J[:, self.arm_dof] @ qdd + jdot_v
        a[self.other] = -np.linalg.lstsq(J[:, self.other], rhs, rcond=None)[0]
        M = np.zeros((m.nv, m.nv))
        try:
            mj.mj_fullM(m, d, M)
        except TypeError:  # MuJoCo before 3.4: mj_fullM(m, dst, qM)
            mj.mj_fullM(m, M, d.qM)
        force = M @ a + d.qfrc_bias
        S = np.zeros((m.nv, 3))
        S[self.arm_dof, [0, 1, 2]] = 1.0
        A = np.hstack([S, J.T])
        x = np.linalg.lstsq(A, force, rcond=None)[0]
        return x[:3], float(np.abs(A @ x - force).max() / np.abs(force).max())


@pytest.mark.parametrize("name", NAMES)
def test_mujoco_export_agrees_with_axisym(name):
    mujoco = pytest.importorskip("mujoco")
    rng = np.random.default_rng(NAMES.index(name))
    offsets = rng.uniform(-0.02, 0.02, 3) if NAMES.index(name) % 2 else None
    for robot in [with_mass(name, offsets=offsets), with_mass(name, rng, offsets)]:
        sim = MujocoRobot(mujoco, axisym.export_mjcf(robot))
        # at home the exported model is assembled
        r, _ = sim.residual()
        assert np.abs(r).max() < 1e-12
        for _ in range(3):
            # a pose a few centimetres from home, where the robot assembles
            pose = robot.ik(np.asarray(robot.home.tcp) + rng.uniform(-0.05, 0.05, 3))
            assert pose.status == "ok"
            q = np.asarray(pose.q)
            assert sim.hold(q) < 1e-13
            fk = robot.fk(q)
            xyz, phi, rot = sim.pose()
            assert np.allclose(xyz, fk.xyz, atol=1e-10), (xyz, fk.xyz)
            assert abs(phi - fk.phi) < 1e-10
            assert abs(rot[2, 2] - 1.0) < 1e-12  # the platform stays level
            qd = rng.uniform(-1.0, 1.0, 3)
            qdd = rng.uniform(-5.0, 5.0, 3)
            tau_mj, residual = sim.torques(qd, qdd)
            assert residual < 1e-9
            tau = axisym.inverse_dynamics(robot, [q], [qd], [qdd]).tau[0]
            scale = np.abs(tau).max()
            assert np.abs(tau_mj - tau).max() < 1e-6 * scale, (name, tau_mj, tau)
