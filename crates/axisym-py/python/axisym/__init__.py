"""axisym: kinematics of 3-DOF axis-symmetric parallel manipulators with
parasitic yaw (SCARA-Tau 3/2/1, Symmetric SCARA 2/2/2, 4/1/1), after
Isaksson, Eriksson & Nahavandi, ICRA 2014, for NumPy users.

>>> import numpy as np, axisym
>>> m = axisym.Manipulator.preset("tau-triangular")
>>> xyz = np.column_stack([np.linspace(0.5, 2.0, 151), np.zeros(151), np.zeros(151)])
>>> r = m.ik(xyz)               # batch: all cores, GIL released
>>> bool(r.ok.all())
True
>>> back = m.fk(r.q)            # and back again
>>> bool(np.abs(back.xyz - xyz).max() < 1e-9)
True

Everything is metres and radians. Batches never raise for a row that fails:
each row has a status (``r.status``, codes into ``axisym.STATUS``, and the
``r.ok`` mask) and failed rows hold NaN only together with a non-ok status.
See ``help(axisym.Manipulator.ik)``.
"""

from ._axisym import (
    CHUNK,
    METHODS,
    Manipulator,
    calibrate,
    design,
    export_mjcf,
    inverse_dynamics,
    plan_measurements,
    trajectory,
    trajectory_gcode,
)
from ._types import (
    STATUS,
    STATUS_CODES,
    Arm,
    DynamicsResult,
    FkAllResult,
    FkAllSolution,
    FkPose,
    FkResult,
    Home,
    IkAllResult,
    IkAllSolution,
    IkPose,
    IkResult,
    JacobianResult,
    Link,
    RobotFileError,
)

__all__ = [
    "CHUNK",
    "METHODS",
    "design",
    "STATUS",
    "STATUS_CODES",
    "Arm",
    "DynamicsResult",
    "FkAllResult",
    "FkAllSolution",
    "FkPose",
    "FkResult",
    "Home",
    "IkAllResult",
    "IkAllSolution",
    "IkPose",
    "IkResult",
    "JacobianResult",
    "Link",
    "Manipulator",
    "RobotFileError",
    "calibrate",
    "trajectory",
    "trajectory_gcode",
    "export_mjcf",
    "inverse_dynamics",
    "plan_measurements",
]
