"""The Python API: presets, robot files, properties, shapes, errors, pickling."""

from __future__ import annotations

import pathlib
import pickle

import numpy as np
import pytest

import axisym
from conftest import EXPECTED, NAMES


def test_presets_are_listed_valid_and_of_their_clustering():
    assert axisym.Manipulator.presets() == NAMES
    for name, clustering in EXPECTED:
        m = axisym.Manipulator.preset(name)
        assert m.name == name
        assert m.clustering == clustering
        assert "axisym's own" in m.description
        assert len(m.arms) == 3
        assert sum(len(arm.links) for arm in m.arms) == 6
        assert all(arm.mode in ("right", "left") for arm in m.arms)
        assert 0 <= m.coupled_arm < 3
        assert len(m.parallelograms) >= 2
        h = m.home
        assert m.max_closure_error(h.q, h.tcp, h.phi) < 1e-12
        sol = m.ik(h.tcp)
        assert sol.ok and sol.status == "ok" and sol.message == ""
        assert np.allclose(sol.q, h.q, atol=1e-12, rtol=0)
        assert abs(sol.phi - h.phi) < 1e-12


def test_unknown_preset_and_method_raise_value_error():
    with pytest.raises(ValueError, match="unknown preset `nope`; the presets are: tau-triangular"):
        axisym.Manipulator.preset("nope")
    m = axisym.Manipulator.preset("tau-triangular")
    with pytest.raises(ValueError, match="unknown method `newton`; the methods are: auto"):
        m.ik((1.2, 0.0, 0.0), method="newton")
    assert axisym.METHODS[:2] == ("auto", "semi-numerical") and "polynomial" in axisym.METHODS
    for method in axisym.METHODS:
        one = m.ik((1.2, 0.0, 0.0), method=method)
        assert one.ok or (one.status == "invalid" and "does not apply" in one.message), (method, one)
    with pytest.raises(ValueError, match="exclude each other"):
        m.ik([[1.2, 0.0, 0.0]], path=True, independent=True)


def test_toml_round_trip_text_path_and_pathlike(tmp_path):
    m = axisym.Manipulator.preset("symmetric-quadrilateral")
    text = m.to_toml()
    from_text = axisym.Manipulator.from_toml(text)
    assert from_text.to_toml() == text
    f = tmp_path / "robot.toml"
    f.write_text(text)
    for source in (str(f), f):
        mine = axisym.Manipulator.from_toml(source)
        assert mine.to_toml() == text
        assert mine.home == m.home
        assert mine.arms == m.arms


def test_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError):
        axisym.Manipulator.from_toml(str(tmp_path / "missing.toml"))
    with pytest.raises(FileNotFoundError):
        axisym.Manipulator.from_toml(tmp_path / "missing.toml")


def bad_robot_text() -> str:
    text = axisym.Manipulator.preset("tau-triangular").to_toml()
    return text.replace("l = ", "l = -", 1)


def test_robot_file_error_for_text():
    with pytest.raises(axisym.RobotFileError) as info:
        axisym.Manipulator.from_toml(bad_robot_text())
    e = info.value
    assert isinstance(e, ValueError)
    assert e.path is None
    assert e.field == "arm[1].link[1].l"
    assert e.line > 1 and e.column >= 1
    assert str(e).startswith(f"line {e.line}, column {e.column}: arm[1].link[1].l: ")
    assert "must be positive" in str(e)


def test_robot_file_error_for_syntax():
    with pytest.raises(axisym.RobotFileError) as info:
        axisym.Manipulator.from_toml('name = "x"\n[home\n')
    assert info.value.line == 2
    assert info.value.field == ""


def test_robot_file_error_message_equals_the_command_line(tmp_path, cli):
    import subprocess

    f = tmp_path / "bad.toml"
    f.write_text(bad_robot_text())
    with pytest.raises(axisym.RobotFileError) as info:
        axisym.Manipulator.from_toml(str(f))
    run = subprocess.run(
        [str(cli), "ik", "--robot", str(f)], input="x,y,z\n", capture_output=True, text=True
    )
    assert run.returncode == 2
    assert run.stderr.strip() == f"error: {info.value}"
    assert str(info.value).startswith(f"robot file `{f}`, line ")
    assert info.value.path == str(f)


def test_pickle_manipulator_and_results():
    m = axisym.Manipulator.preset("triangular-411-b")
    m2 = pickle.loads(pickle.dumps(m))
    assert m2.to_toml() == m.to_toml() and m2.home == m.home
    xyz = np.array([[1.2, 0.1, 0.0], [5.0, 0.0, 0.0]])
    r = m.ik(xyz)
    r2 = pickle.loads(pickle.dumps(r))
    assert np.array_equal(r2.q, r.q, equal_nan=True)
    assert np.array_equal(r2.status, r.status)
    assert np.array_equal(m2.ik(xyz).q, r.q, equal_nan=True)
    e = pickle.loads(pickle.dumps(axisym.RobotFileError("msg", "p", 1, 2, "f")))
    assert (str(e), e.path, e.line, e.column, e.field) == ("msg", "p", 1, 2, "f")


def test_shapes_and_input_conversion():
    m = axisym.Manipulator.preset("tau-triangular")
    one = m.ik((1.2, 0.0, 0.0))
    assert isinstance(one, axisym.IkPose) and isinstance(one.q, tuple)
    assert m.ik([1.2, 0, 0]) == one  # lists and ints convert
    assert m.ik(np.array([1.2, 0.0, 0.0])) == one
    batch = m.ik([[1.2, 0, 0]])
    assert isinstance(batch, axisym.IkResult) and batch.q.shape == (1, 3)
    assert tuple(batch.q[0]) == one.q and batch.phi[0] == one.phi
    # non-contiguous and float32 inputs
    xyz = np.zeros((10, 6))
    xyz[:, 0] = np.linspace(0.6, 1.8, 10)
    r = m.ik(xyz[:, ::2])
    assert r.ok.all()
    assert np.array_equal(m.ik(xyz[:, ::2].astype(np.float32)).ok, r.ok)
    empty = m.ik(np.empty((0, 3)))
    assert len(empty) == 0 and empty.q.shape == (0, 3) and empty.counts() == {}
    for bad in (np.zeros((4, 2)), np.zeros(4), np.zeros((2, 3, 3)), 1.0):
        with pytest.raises(ValueError, match="one triple"):
            m.ik(bad)
    assert r.q.dtype == np.float64 and r.phi.dtype == np.float64 and r.status.dtype == np.uint8
    assert r.values().shape == (10, 4) and r.masked().shape == (10, 4)


def test_pathlib_is_not_text():
    with pytest.raises(FileNotFoundError):
        axisym.Manipulator.from_toml(pathlib.Path('name = "x"'))


def test_docstrings_are_useful_on_their_own():
    doc = axisym.Manipulator.ik.__doc__
    for word in ("xyz", "method", "path", "IkResult", "status", "NaN", "1024", "GIL"):
        assert word in doc, word
    assert axisym.Manipulator.ik.__text_signature__ == (
        '($self, xyz, method="auto", *, path=False, independent=False)'
    )
    for name in ("preset", "presets", "from_toml", "to_toml", "fk", "max_closure_error"):
        assert len(getattr(axisym.Manipulator, name).__doc__) > 80, name
    for cls in (axisym.IkResult, axisym.FkResult, axisym.IkPose, axisym.RobotFileError):
        assert cls.__doc__ and len(cls.__doc__) > 80


def test_docstring_examples_run():
    """The >>> examples in the docstrings (the native ones included) are right."""
    import doctest

    globs = {"axisym": axisym, "np": np}
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS)
    tests = finder.find(axisym.Manipulator, "Manipulator", globs=globs)
    tests += finder.find(axisym, "axisym", globs=globs)
    assert sum(len(t.examples) for t in tests) >= 15
    for t in tests:
        runner.run(t)
    assert runner.summarize(verbose=False).failed == 0
