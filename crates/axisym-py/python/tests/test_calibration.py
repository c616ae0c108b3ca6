"""Calibration from Python: plan, measure a robot that differs from the nominal one, calibrate."""

from __future__ import annotations

import numpy as np
import pytest

import axisym


def _real_robot(nominal: axisym.Manipulator) -> axisym.Manipulator:
    """The nominal robot with encoder offsets (written into its robot file)."""
    text = nominal.to_toml()
    parts = text.split('[[arm]]\nmode = "')
    # arm 1 and arm 3 get an offset after their mode line
    out = parts[0]
    for i, part in enumerate(parts[1:]):
        mode, rest = part.split("\n", 1)
        offset = {0: 0.0015, 2: -0.001}.get(i)
        extra = f"offset = {offset}\n" if offset is not None else ""
        out += '[[arm]]\nmode = "' + mode + "\n" + extra + rest
    return axisym.Manipulator.from_toml(out)


def test_plan_measure_calibrate_recovers_the_offsets():
    nominal = axisym.Manipulator.preset("tau-quadrilateral")
    real = _real_robot(nominal)
    plan = axisym.plan_measurements(nominal, 30, candidates=300)
    q = plan["q"]
    assert q.shape == (30, 3) and plan["tcp"].shape == (30, 3)
    assert plan["observability"]["smallest"] > 0.0
    measured = real.fk(q)
    assert measured.ok.all()
    result = axisym.calibrate(nominal, q, measured.xyz)
    assert result["before"]["rms"] > 1e-4
    assert result["after"]["rms"] < 1e-9
    assert result["after"]["errors"].shape == (30, 3)
    names = [g["name"] for g in result["gauges"]]
    assert "platform rotation" in names
    calibrated = result["manipulator"]
    again = calibrated.fk(q)
    assert np.allclose(again.xyz, measured.xyz, atol=1e-9, rtol=0)
    # the calibrated robot file reads back
    assert axisym.Manipulator.from_toml(result["toml"]).name == "tau-quadrilateral"
    params = {p["name"]: p for p in result["parameters"]}
    assert params["arm1.offset"]["free"]
    # the offset carries the offset/theta gauge: theta stays nominal
    assert params["arm1.offset"]["value"] == pytest.approx(0.0015, abs=1e-9)
    held = [p for n, p in params.items() if n.startswith("arm1.") and n.endswith(".theta") and not p["free"]]
    assert len(held) == 1 and held[0]["value"] == held[0]["nominal"]
    # the accuracy to expect, and no failure
    predicted = result["predicted"]
    assert 0.0 <= predicted["rms"] <= predicted["max"]
    # the median of the RMS over the region, inside its 10-90 % range
    low, high = predicted["range"]
    assert 0.0 <= low <= predicted["rms"] <= high
    assert predicted["mean_square_root"] > 0.0
    assert result["failed"] is False and result["failures"] == []


def test_fixed_and_bad_input():
    nominal = axisym.Manipulator.preset("tau-quadrilateral")
    plan = axisym.plan_measurements(nominal, 20, candidates=300)
    q, tcp = plan["q"], plan["tcp"].copy()
    result = axisym.calibrate(nominal, q, tcp, fix=["arm2.*"])
    for p in result["parameters"]:
        if p["name"].startswith("arm2."):
            assert p["value"] == p["nominal"] and not p["free"]
    tcp[4, 1] = np.nan
    with pytest.raises(ValueError, match=r"row 5: `y` is not a finite number"):
        axisym.calibrate(nominal, q, tcp)
    skipped = axisym.calibrate(nominal, q, tcp, skip_bad_rows=True)
    assert skipped["skipped"][0][0] == 5
    with pytest.raises(ValueError, match="at least 8 measurements"):
        axisym.calibrate(nominal, q[:5], plan["tcp"][:5])
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        axisym.calibrate(nominal, q[:, :2], tcp)
    with pytest.raises(ValueError, match="not a parameter"):
        axisym.calibrate(nominal, q, plan["tcp"], fix=["arm7.a"])


def test_predictions_and_figures_match_the_command_line(cli, tmp_path):
    """`predict_tcp` gives per pose what `axisym calibrate --predict` writes,
    and the dict's `predicted` and `covariance` what its report keeps."""
    import json
    import subprocess

    nominal = axisym.Manipulator.preset("tau-quadrilateral")
    real = _real_robot(nominal)
    plan = axisym.plan_measurements(nominal, 30, candidates=300)
    q = plan["q"]
    rng = np.random.default_rng(5)
    tcp = real.fk(q).xyz + rng.normal(0.0, 20e-6, size=(30, 3))
    work = np.array([[1.2, 0.0, 0.0], [1.1, 0.15, 0.05], [9.0, 0.0, 0.0]])
    result = axisym.calibrate(nominal, q, tcp, noise=20e-6, predict_tcp=work)
    pred = result["predictions"]
    assert pred["status"] == ["ok", "ok", "unreachable"]
    assert np.isnan(pred["sigma"][2]) and np.isnan(pred["bound90"][2])

    meas = tmp_path / "meas.csv"
    rows = ["q1,q2,q3,x,y,z"] + [",".join(repr(float(v)) for v in (*a, *b)) for a, b in zip(q, tcp)]
    meas.write_text("\n".join(rows) + "\n")
    poses = tmp_path / "poses.csv"
    poses.write_text("x,y,z\n" + "\n".join(",".join(repr(float(v)) for v in p) for p in work) + "\n")
    out, report = tmp_path / "pred.csv", tmp_path / "report.json"
    run = subprocess.run(
        [str(cli), "calibrate", "--robot", "tau-quadrilateral", str(meas), "-o", str(tmp_path / "cal.toml"),
         "--noise", "20e-6", "--report", str(report), "--predict", str(poses), "--predict-out", str(out)],
        capture_output=True, text=True,
    )
    assert run.returncode == 1, run.stderr  # one pose out of reach
    lines = out.read_text().splitlines()
    assert lines[0] == "x,y,z,sigma,bound90,status"
    for k in range(2):
        cells = lines[k + 1].split(",")
        assert float(cells[3]) == pytest.approx(pred["sigma"][k], rel=1e-12)
        assert float(cells[4]) == pytest.approx(pred["bound90"][k], rel=1e-12)
    doc = json.loads(report.read_text())
    for key in ["rms", "clear_rms", "near_singular_rms", "model_error", "near_singular", "poses"]:
        assert doc["predicted"][key] == pytest.approx(result["predicted"][key], rel=1e-12), key
    assert doc["covariance"]["parameters"] == result["covariance"]["parameters"]
    assert np.allclose(doc["covariance"]["matrix"], result["covariance"]["matrix"], rtol=1e-12, atol=0)
    for key in ["sigma", "noise", "model_error"]:
        assert doc["covariance"][key] == pytest.approx(result["covariance"][key], rel=1e-12), key
