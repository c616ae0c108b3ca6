"""The checks of crates/axisym/tests/presets.rs, through the Python API:
closure, IK then FK, FK then IK, the radial sweep, axis symmetry, and the
status of rows that cannot be solved."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np

import axisym

SWEEP = np.column_stack([0.5 + 0.01 * np.arange(151), np.zeros(151), np.zeros(151)])


def angle_diff(a, b):
    """|a - b| modulo 2 pi."""
    d = np.remainder(np.asarray(a) - np.asarray(b) + np.pi, 2 * np.pi) - np.pi
    return np.abs(d)


def config_diff(q, phi, q2, phi2):
    """The largest angle difference of two configurations, per row."""
    return np.maximum(angle_diff(q, q2).max(axis=-1), angle_diff(phi, phi2))


def random_poses(seed: int, n: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    r = rng.uniform(0.3, 2.3, n)
    azimuth = rng.uniform(-np.pi, np.pi, n)
    return np.column_stack([r * np.cos(azimuth), r * np.sin(azimuth), rng.uniform(-0.4, 0.4, n)])


def test_radial_sweep_cold_and_along_the_path(preset):
    chunked = preset.ik(SWEEP)
    path = preset.ik(SWEEP, path=True)
    assert chunked.ok.all(), chunked.counts()
    # 151 rows are one chunk: the chunked batch is the path
    assert np.array_equal(chunked.q, path.q) and np.array_equal(chunked.phi, path.phi)
    for i, tcp in enumerate(SWEEP):
        cold = preset.ik(tuple(tcp))
        assert config_diff(np.array(cold.q), cold.phi, path.q[i], path.phi[i]) < 1e-12
    closure = preset.max_closure_error(path.q, SWEEP, path.phi)
    assert closure.max() < 1e-12


def test_round_trips_over_the_workspace(preset):
    xyz = random_poses(0x5EED + len(preset.name), 600)
    ik = preset.ik(xyz)
    assert ik.ok.sum() >= 200, ik.counts()
    assert set(ik.counts()) <= {"ok", "unreachable", "singular"}
    closure = preset.max_closure_error(ik.q, xyz, ik.phi)
    assert closure[ik.ok].max() <= 1e-10
    assert np.isnan(closure[~ik.ok]).all()
    # IK then FK gives back the TCP (cold FK from home, one row at a time as in Rust,
    # and as a batch)
    solved = ik.q[ik.ok]
    fk = preset.fk(solved)
    assert fk.ok.all(), fk.counts()
    assert np.abs(fk.xyz - xyz[ik.ok]).max() <= 1e-9
    for q, expected in zip(solved[::25], xyz[ik.ok][::25]):
        pose = preset.fk(tuple(q))
        assert pose.ok and np.abs(np.array(pose.xyz) - expected).max() <= 1e-9
    # FK then IK gives back q
    again = preset.ik(fk.xyz)
    assert again.ok.all()
    assert config_diff(again.q, again.phi, solved, ik.phi[ik.ok]).max() <= 1e-9


def test_axis_symmetry(preset):
    tcp = np.array([1.3, 0.1, 0.05])
    base = preset.ik(tuple(tcp))
    alphas = np.array([-2.5, -0.7, 0.3, 1.9, 3.1])
    c, s = np.cos(alphas), np.sin(alphas)
    rotated = np.column_stack([c * tcp[0] - s * tcp[1], s * tcp[0] + c * tcp[1], np.full(5, tcp[2])])
    r = preset.ik(rotated)
    assert r.ok.all()
    expected_q = np.array(base.q)[None, :] + alphas[:, None]
    assert config_diff(r.q, r.phi, expected_q, base.phi + alphas).max() < 1e-10


def test_failed_rows_have_a_status_and_nan_only_there(preset):
    xyz = np.array(
        [
            [1.2, 0.0, 0.0],
            [np.nan, 0.0, 0.0],
            [1.2, np.inf, 0.0],
            [50.0, 0.0, 0.0],  # far out of reach
            [0.0, 0.0, 0.0],  # on the axis
            [1.1, 0.2, 0.05],
        ]
    )
    r = preset.ik(xyz)
    names = r.status_names().tolist()
    assert names[0] == "ok" and names[5] == "ok"
    assert names[1] == names[2] == "invalid"
    assert names[3] == "unreachable"
    assert names[4] != "ok"
    assert np.array_equal(r.ok, r.status == 0)
    assert np.array_equal(np.isnan(r.q).any(axis=1), ~r.ok)
    assert np.array_equal(np.isnan(r.q).all(axis=1), ~r.ok)
    assert np.array_equal(np.isnan(r.phi), ~r.ok)
    masked = r.masked()
    assert masked.mask[~r.ok].all() and not masked.mask[r.ok].any()
    assert not np.isnan(masked.compressed()).any()
    assert r.counts()["invalid"] == 2
    # a failed single pose: None, a status and a message
    one = preset.ik((50.0, 0.0, 0.0))
    assert not one.ok and one.q is None and one.phi is None
    assert one.status == "unreachable" and one.message
    bad = preset.ik((np.nan, 0.0, 0.0))
    assert bad.status == "invalid" and "not a finite number" in bad.message
    # FK: NaN angles are invalid, never a NaN pose with status ok
    fk = preset.fk(np.array([preset.home.q, [np.nan, 0.0, 0.0]]))
    assert fk.status_names().tolist() == ["ok", "invalid"]
    assert np.isnan(fk.xyz[1]).all() and not np.isnan(fk.xyz[0]).any()
    assert preset.fk((np.nan, 0.0, 0.0)).status == "invalid"


def test_a_failed_row_restarts_the_path_from_the_reference_seed():
    m = axisym.Manipulator.preset("tau-triangular")
    xyz = np.array([[1.0, 0.3, 0.0], [50.0, 0.0, 0.0], [1.4, -0.2, 0.1]])
    r = m.ik(xyz, path=True)
    cold = m.ik(tuple(xyz[2]))
    assert r.status.tolist() == [0, 1, 0]
    assert tuple(r.q[2]) == cold.q and r.phi[2] == cold.phi


def test_chunks_are_paths_and_independent_of_each_other():
    m = axisym.Manipulator.preset("symmetric-parallel")
    n = 3 * axisym.CHUNK + 17
    t = np.linspace(0.0, 6.0, n)
    xyz = np.column_stack([1.2 + 0.5 * np.sin(t), 0.4 * np.cos(3 * t), 0.1 * np.sin(5 * t)])
    chunked = m.ik(xyz)
    assert chunked.ok.all()
    for start in range(0, n, axisym.CHUNK):
        part = slice(start, start + axisym.CHUNK)
        alone = m.ik(xyz[part], path=True)
        assert np.array_equal(chunked.q[part], alone.q)
        assert np.array_equal(chunked.phi[part], alone.phi)
    fk = m.fk(chunked.q)
    for start in range(0, n, axisym.CHUNK):
        part = slice(start, start + axisym.CHUNK)
        alone = m.fk(chunked.q[part], path=True)
        assert np.array_equal(fk.xyz[part], alone.xyz) and np.array_equal(fk.phi[part], alone.phi)


HASH = """
import sys, numpy as np, axisym
m = axisym.Manipulator.preset("tau-triangular")
rng = np.random.default_rng(7)
xyz = rng.uniform([-2.2, -2.2, -0.4], [2.2, 2.2, 0.4], size=(5000, 3))
r = m.ik(xyz)
f = m.fk(np.where(r.ok[:, None], r.q, 0.3))
print(
      np.bitwise_xor.reduce(r.q.view(np.uint64).ravel()),
      np.bitwise_xor.reduce(r.phi.view(np.uint64)),
      np.bitwise_xor.reduce(f.xyz.view(np.uint64).ravel()),
      r.status.tolist() == m.ik(xyz).status.tolist())
"""


def test_results_do_not_depend_on_the_number_of_threads():
    outputs = []
    for threads in ("1", "2", "3"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        run = subprocess.run(
            [sys.executable, "-c", HASH], env=env, capture_output=True, text=True, check=True
        )
        outputs.append(run.stdout)
    assert outputs[0] == outputs[1] == outputs[2], outputs
    assert outputs[0].strip().endswith("True")


def test_concurrent_batches_from_two_threads():
    """Two Python threads solving batches at once (the GIL is released while
    a batch runs, so they overlap) give the same results as one alone."""
    import threading

    m = axisym.Manipulator.preset("tau-quadrilateral")
    xyz = random_poses(3, 20000)
    expected = m.ik(xyz)
    results = [None, None]

    def work(i):
        results[i] = m.ik(xyz)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert np.array_equal(r.q, expected.q, equal_nan=True)
        assert np.array_equal(r.status, expected.status)


def test_ik_all_contains_the_ik_solution_and_every_solution_closes(preset):
    xyz = np.vstack([random_poses(21 + len(preset.name), 200), [[np.nan, 0.0, 0.0], [50.0, 0.0, 0.0]]])
    allr = preset.ik_all(xyz)
    assert len(allr) == len(xyz) and allr.count.sum() == len(allr.phi)
    assert np.all(np.diff(allr.pose) >= 0)
    assert allr.status_names()[-2:].tolist() == ["invalid", "unreachable"]
    assert allr.count[-2:].tolist() == [0, 0]
    closure = preset.max_closure_error(allr.q, xyz[allr.pose], allr.phi)
    assert closure.max() < 1e-10
    assert set("".join(allr.modes.tolist())) <= set("RLM")
    ik = preset.ik(xyz)
    for i in np.nonzero(ik.ok)[0]:
        sols = [s for s in allr.solutions(i) if s.home_branch]
        assert sols, i
        d = min(config_diff(np.array(s.q), s.phi, ik.q[i], ik.phi[i]) for s in sols)
        assert d < 1e-9, (i, d)
    # a single pose is a batch of one, and the batch is the poses one by one
    one = preset.ik_all(tuple(xyz[5]))
    assert len(one) == 1 and one.solutions(0) == allr.solutions(5)


def test_polynomial_method_agrees_with_semi_numerical(preset):
    xyz = random_poses(99, 300)
    semi = preset.ik(xyz, method="semi-numerical")
    poly = preset.ik(xyz, method="polynomial")
    both = semi.ok & poly.ok
    assert both.sum() >= 0.9 * semi.ok.sum()
    assert config_diff(semi.q[both], semi.phi[both], poly.q[both], poly.phi[both]).max() < 1e-9
    assert preset.ik(tuple(xyz[0]), method="polynomial").status == poly.status_names()[0]


def test_every_method_that_applies_agrees_with_semi_numerical(preset):
    xyz = random_poses(5, 300)
    semi = preset.ik(xyz, "semi-numerical")
    assert semi.ok.sum() >= 100
    applied = []
    for method in axisym.METHODS:
        r = preset.ik(xyz, method)
        if not r.ok.any() and (r.status == axisym.STATUS_CODES["invalid"]).all():
            assert "does not apply" in preset.ik(tuple(xyz[0]), method).message
            continue
        applied.append(method)
        both = semi.ok & r.ok
        assert both.sum() >= 0.9 * semi.ok.sum(), (method, r.counts(), semi.counts())
        d = config_diff(semi.q[both], semi.phi[both], r.q[both], r.phi[both]).max()
        assert d < 1e-8, (method, d)
        closure = preset.max_closure_error(r.q, xyz, r.phi)
        assert closure[r.ok].max() < 1e-9, method
    assert {"auto", "semi-numerical", "polynomial"} <= set(applied)


def test_independent_rows_equal_single_pose_calls():
    # semi-numerical and auto run in SIMD lanes: the single-pose statuses, the
    # angles within 1e-12 rad; a method named otherwise is bit for bit
    for name in ("tau-triangular", "symmetric-parallel"):
        m = axisym.Manipulator.preset(name)
        xyz = random_poses(17, 150)
        for method in ("semi-numerical", "auto", "polynomial"):
            r = m.ik(xyz, method, independent=True)
            for i, tcp in enumerate(xyz):
                one = m.ik(tuple(tcp), method)
                assert one.status == axisym.STATUS[r.status[i]], (name, method, tcp)
                if not one.ok:
                    continue
                if method == "polynomial":
                    assert one.q == tuple(r.q[i]) and one.phi == r.phi[i]
                else:
                    assert config_diff(np.array(one.q), one.phi, r.q[i], r.phi[i]) <= 1e-12
        f = m.fk(r.q, independent=True)
        for i in range(0, len(xyz), 10):
            one = m.fk(tuple(r.q[i]))
            assert one.status == axisym.STATUS[f.status[i]]
            if one.ok:
                assert one.xyz == tuple(f.xyz[i]) and one.phi == f.phi[i]


def test_jacobian_matches_finite_differences_of_the_ik(preset):
    xyz = np.vstack([random_poses(31, 40), [[np.nan, 0.0, 0.0], [50.0, 0.0, 0.0]]])
    j = preset.jacobian(xyz, "semi-numerical")
    ik = preset.ik(xyz, "semi-numerical")
    assert np.array_equal(j.q, ik.q, equal_nan=True)
    assert j.status_names()[-2:].tolist() == ["invalid", "unreachable"]
    assert np.array_equal(np.isnan(j.dq_dx).any(axis=(1, 2)), ~j.ok)
    assert np.array_equal(np.isnan(j.dphi_dx).any(axis=1), ~j.ok)
    h = 1e-6
    for k in range(3):
        step = np.zeros(3)
        step[k] = h
        plus = preset.ik(xyz + step, "semi-numerical", independent=True)
        minus = preset.ik(xyz - step, "semi-numerical", independent=True)
        rows = j.ok & plus.ok & minus.ok
        assert rows.sum() >= 10
        dq = (np.remainder(plus.q - minus.q + np.pi, 2 * np.pi) - np.pi) / (2 * h)
        dphi = (np.remainder(plus.phi - minus.phi + np.pi, 2 * np.pi) - np.pi) / (2 * h)
        scale = 1.0 + np.abs(j.dq_dx[rows, :, k])
        assert (np.abs(dq[rows] - j.dq_dx[rows, :, k]) / scale).max() < 1e-4
        assert (np.abs(dphi[rows] - j.dphi_dx[rows, k]) / (1.0 + np.abs(j.dphi_dx[rows, k]))).max() < 1e-4


def test_workspace_grid_agrees_with_ik():
    """The workspace scan's reachable cells are solvable by the IK, with the
    yaw the scan reports, and NaN appears only where the IK does not solve."""
    m = axisym.Manipulator.preset("tau-triangular")
    w = m.workspace(30)
    n = len(w["r"])
    assert w["status"].shape == (n, n) and w["phi_p"].shape == (n, n)
    names = w["cell_status"]
    assert w["area"] > 0 and w["reachable"].sum() > 0
    solved = np.isin(w["status"], [names.index(s) for s in ("unreachable", "singular")], invert=True)
    assert np.isfinite(w["phi"][solved]).all()
    assert np.isnan(w["phi"][~solved]).all()
    zz, rr = np.meshgrid(w["z"], w["r"], indexing="ij")
    xyz = np.column_stack([rr[w["reachable"]], np.zeros(w["reachable"].sum()), zz[w["reachable"]]])
    r = m.ik(xyz, "semi-numerical", independent=True)
    assert r.ok.all()
    assert angle_diff(r.phi, w["phi"][w["reachable"]]).max() < 1e-9
    # a column as wide as the reach leaves nothing reachable
    assert not m.workspace(10, column_radius=10.0)["reachable"].any()
