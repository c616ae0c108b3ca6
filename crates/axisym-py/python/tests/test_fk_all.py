"""Manipulator.fk_all: every assembly of the platform, and fk's statuses."""

import numpy as np
import pytest

import axisym


@pytest.fixture(params=["tau-triangular", "symmetric-parallel", "triangular-411-a"])
def preset(request):
    return axisym.Manipulator.preset(request.param)


def test_other_assembly_status_keeps_the_existing_codes():
    assert axisym.STATUS[:5] == ("ok", "unreachable", "singular", "no-convergence", "invalid")
    assert axisym.STATUS[5] == "other-assembly"
    assert axisym.STATUS_CODES["other-assembly"] == 5


def test_fk_all_contains_fk_and_every_assembly_closes(preset):
    rng = np.random.default_rng(12)
    h = preset.home
    xyz = np.column_stack(
        [h.tcp[0] + rng.uniform(-0.3, 0.3, 100), h.tcp[1] + rng.uniform(-0.3, 0.3, 100), rng.uniform(-0.2, 0.2, 100)]
    )
    ik = preset.ik(xyz)
    q = np.vstack([ik.q[ik.ok], [[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]]])
    allr = preset.fk_all(q)
    assert len(allr) == len(q) and allr.count.sum() == len(allr.phi)
    assert np.all(np.diff(allr.pose) >= 0)
    assert allr.status_names()[-1] == "invalid" and allr.count[-1] == 0
    closure = preset.max_closure_error(q[allr.pose], allr.xyz, allr.phi)
    assert closure.max() < 1e-9
    assert set(allr.assembly.tolist()) <= {"home", "other", "singular"}
    assert np.array_equal(allr.home, allr.assembly == "home")
    fk = preset.fk(q)
    for i in np.nonzero(fk.ok)[0]:
        sols = allr.solutions(i)
        assert sols[0].assembly == "home"
        assert any(
            s.assembly == "home" and np.abs(np.array(s.xyz) - fk.xyz[i]).max() < 1e-9 for s in sols
        ), i
    # every fk that is not ok says why, consistently with fk_all
    for i in np.nonzero(~fk.ok)[0]:
        name = fk.status_names()[i]
        if allr.count[i] == 0 and allr.status_names()[i] == "unreachable":
            assert name == "unreachable"
        elif name == "other-assembly":
            assert allr.count[i] > 0 and not allr.home[allr.pose == i].any()
    # a single row is a batch of one
    one = preset.fk_all(tuple(q[3]))
    assert len(one) == 1 and one.solutions(0) == allr.solutions(3)


def test_q_zero_on_tau_quadrilateral_is_unreachable():
    m = axisym.Manipulator.preset("tau-quadrilateral")
    r = m.fk_all((0.0, 0.0, 0.0))
    assert r.status_names().tolist() == ["unreachable"] and len(r.phi) == 0
    one = m.fk((0.0, 0.0, 0.0))
    assert one.status == "unreachable" and not one.ok
