"""Round trip against the command line: the same poses through `axisym ik` /
`axisym fk` (CSV), and a G-code program through `axisym trajectory
--gcode`, and through the Python API give the same numbers bit for bit. The command line solves a file as one path, so the Python side uses
``path=True``; the chunked default equals it on the first 1024 rows."""

from __future__ import annotations

import csv
import io
import json
import subprocess

import numpy as np
import pytest

import axisym
from conftest import NAMES, REPO


def run_cli(cli, args, text):
    run = subprocess.run([str(cli), *args], input=text, capture_output=True, text=True)
    assert run.returncode in (0, 1), run.stderr
    return list(csv.DictReader(io.StringIO(run.stdout)))


def to_csv(header, rows):
    # repr() is Python's shortest round-trip float: the CLI parses it exactly.
    lines = [",".join(header)] + [",".join(repr(float(v)) for v in row) for row in rows]
    return "\n".join(lines) + "\n"


def poses():
    """The shipped radial sweep and circle, random poses in and out of reach,
    and rows the solvers must refuse."""
    sweep = np.loadtxt(REPO / "examples" / "radial-sweep.csv", delimiter=",", skiprows=1)
    circle = np.loadtxt(REPO / "examples" / "circle.csv", delimiter=",", skiprows=1)
    rng = np.random.default_rng(11)
    scattered = rng.uniform([-2.4, -2.4, -0.5], [2.4, 2.4, 0.5], size=(400, 3))
    special = np.array([[np.nan, 0.0, 0.0], [0.0, 0.0, 0.0], [1e3, 0.0, 0.0], [1.2, 0.0, 0.0]])
    return np.vstack([sweep, special, circle, scattered])


def parse(field):
    return float(field) if field != "" else np.nan


@pytest.mark.parametrize("name", NAMES)
def test_ik_equals_the_command_line_bit_for_bit(cli, name):
    m = axisym.Manipulator.preset(name)
    xyz = poses()
    # The method is pinned on both sides: what "auto" picks may grow with the library.
    rows = run_cli(
        cli, ["ik", "--robot", name, "--method", "semi-numerical"], to_csv(["x", "y", "z"], xyz)
    )
    assert len(rows) == len(xyz)
    cli_q = np.array([[parse(r[k]) for k in ("q1", "q2", "q3")] for r in rows])
    cli_phi = np.array([parse(r["phi"]) for r in rows])
    cli_status = [r["status"] for r in rows]
    cli_xyz = np.array([[parse(r[k]) for k in ("x", "y", "z")] for r in rows])
    assert np.array_equal(cli_xyz, xyz, equal_nan=True)  # the echo round-trips too

    r = m.ik(xyz, "semi-numerical", path=True)
    assert r.status_names().tolist() == cli_status
    # bit for bit: == on floats, NaN exactly where the CLI left the fields empty
    assert np.array_equal(r.q, cli_q, equal_nan=True)
    assert np.array_equal(r.phi, cli_phi, equal_nan=True)
    assert (r.q[r.ok] == cli_q[r.ok]).all() and (r.phi[r.ok] == cli_phi[r.ok]).all()
    assert "unreachable" in cli_status and "invalid" in cli_status

    # fewer than 1024 rows: the parallel default is the same single path
    chunked = m.ik(xyz, "semi-numerical")
    assert np.array_equal(chunked.q, cli_q, equal_nan=True)


@pytest.mark.parametrize("name", ["tau-triangular", "symmetric-quadrilateral", "triangular-411-a"])
def test_fk_equals_the_command_line_bit_for_bit(cli, name):
    m = axisym.Manipulator.preset(name)
    ik = m.ik(poses(), "semi-numerical", path=True)
    q = np.vstack([ik.q[ik.ok], [[np.nan, 0.0, 0.0], [3.0, -3.0, 3.0]]])
    rows = run_cli(cli, ["fk", "--robot", name], to_csv(["q1", "q2", "q3"], q))
    assert len(rows) == len(q)
    cli_xyz = np.array([[parse(r[k]) for k in ("x", "y", "z")] for r in rows])
    cli_phi = np.array([parse(r["phi"]) for r in rows])
    r = m.fk(q, path=True)
    assert r.status_names().tolist() == [row["status"] for row in rows]
    assert np.array_equal(r.xyz, cli_xyz, equal_nan=True)
    assert np.array_equal(r.phi, cli_phi, equal_nan=True)
    assert r.ok.sum() >= len(q) - 2


def test_robot_file_from_the_command_line(cli, tmp_path):
    """`axisym presets NAME` prints a robot file; Python reads it as the same robot."""
    for name in NAMES:
        text = subprocess.run(
            [str(cli), "presets", name], capture_output=True, text=True, check=True
        ).stdout
        f = tmp_path / f"{name}.toml"
        f.write_text(text)
        mine = axisym.Manipulator.from_toml(str(f))
        assert mine.to_toml() == axisym.Manipulator.preset(name).to_toml()


@pytest.mark.parametrize("name", ["tau-triangular", "tau-quadrilateral"])
def test_trajectory_gcode_equals_the_command_line_bit_for_bit(cli, name, tmp_path):
    """The README's pick-and-place program timed by `axisym trajectory
    --gcode` and by `axisym.trajectory_gcode`: one reader (the library's
    motion::gcode), the same samples to the bit, the same per-line report."""
    program = REPO / "examples" / "pick-place.ngc"
    origin = (1.2, 0.0, -0.1)
    out, report = tmp_path / "timed.csv", tmp_path / "report.json"
    run = subprocess.run(
        [str(cli), "trajectory", "--robot", name, "--gcode", str(program), "--origin", "1.2,0,-0.1",
         "--velocity", "3,3,3", "--acceleration", "30,30,30", "--jerk", "600,600,600",
         "-o", str(out), "--report", str(report)],
        capture_output=True, text=True,
    )
    assert run.returncode == 0, run.stderr
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    m = axisym.Manipulator.preset(name)
    r = axisym.trajectory_gcode(m, program.read_text(), origin=origin, velocity=(3.0, 3.0, 3.0),
                                acceleration=(30.0, 30.0, 30.0), jerk=(600.0, 600.0, 600.0))
    assert len(rows) == len(r["t"]) > 1000
    column = lambda k: np.array([float(row[k]) for row in rows])  # noqa: E731
    assert np.array_equal(column("t"), r["t"])
    for k, c in enumerate("xyz"):
        assert np.array_equal(column(c), r["tcp"][:, k])
    assert np.array_equal(column("phi"), r["phi"])
    for k in range(3):
        assert np.array_equal(column(f"q{k + 1}"), r["q"][:, k])
        assert np.array_equal(column(f"qd{k + 1}"), r["qd"][:, k])
        assert np.array_equal(column(f"qdd{k + 1}"), r["qdd"][:, k])
    lines = json.loads(report.read_text())["gcode"]
    assert lines == r["gcode"]
