"""Type stubs of the native module axisym._axisym."""

from __future__ import annotations

import os
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from ._types import Arm, DynamicsResult, FkAllResult, FkPose, FkResult, Home, IkAllResult, IkPose, IkResult, JacobianResult

#: Status names indexed by code.
STATUS: Tuple[str, ...]
#: The IK method names: ('auto', 'semi-numerical', 'tcp-at-joint', 'parallel', 'triangular', 'polynomial', 'numerical').
METHODS: Tuple[str, ...]
#: Rows per chunk of a parallel batch.
CHUNK: int

Triple = Union[Tuple[float, float, float], Sequence[float]]
Method = Literal["auto", "semi-numerical", "tcp-at-joint", "parallel", "triangular", "polynomial", "numerical"]

class Manipulator:
    """A validated, immutable 3-DOF axis-symmetric parallel manipulator."""

    @staticmethod
    def preset(name: str) -> Manipulator:
        """A built-in manipulator by name; ValueError for an unknown one."""
    @staticmethod
    def presets() -> List[str]:
        """The names of the built-in manipulators."""
    @staticmethod
    def from_toml(source: Union[str, os.PathLike[str]]) -> Manipulator:
        """A manipulator from a robot file's path or text; RobotFileError when invalid."""
    def to_toml(self) -> str:
        """The robot file (TOML text)."""
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def clustering(self) -> str:
        """'3/2/1', '2/2/2' or '4/1/1'."""
    @property
    def coupled_arm(self) -> int:
        """The arm (from 0) with two independent constraints."""
    @property
    def parallelograms(self) -> List[Tuple[int, List[int]]]: ...
    @property
    def scale(self) -> float: ...
    @property
    def arms(self) -> List[Arm]: ...
    @property
    def home(self) -> Home: ...
    @overload
    def ik(self, xyz: Tuple[float, float, float], method: Method = "auto", *, path: bool = False, independent: bool = False) -> IkPose:
        """One pose: an IkPose (q and phi None when it fails)."""
    @overload
    def ik(self, xyz: npt.ArrayLike, method: Method = "auto", *, path: bool = False, independent: bool = False) -> Union[IkResult, IkPose]:
        """An (N, 3) batch: an IkResult (a 1-D input of 3 numbers is one pose)."""
    def jacobian(
        self, xyz: npt.ArrayLike, method: Method = "auto", *, path: bool = False, independent: bool = False
    ) -> JacobianResult:
        """The IK Jacobians d(q, phi)/d(x, y, z) at every pose."""
    def ik_all(self, xyz: npt.ArrayLike) -> IkAllResult:
        """Every solution of every pose (the polynomial method)."""
    def fk_all(self, q: npt.ArrayLike) -> FkAllResult:
        """Every assembly of the platform for each row of arm angles (elimination, no seed)."""
    def workspace(
        self, resolution: int = 200, *, column_radius: Optional[float] = None, joint_cone: Optional[float] = None
    ) -> Dict[str, Any]:
        """The reachable workspace over the radial half-plane (r, z): status, phi_p, condition grids."""
    @overload
    def fk(self, q: Tuple[float, float, float], *, path: bool = False, independent: bool = False) -> FkPose:
        """One configuration: an FkPose."""
    @overload
    def fk(self, q: npt.ArrayLike, *, path: bool = False, independent: bool = False) -> Union[FkResult, FkPose]:
        """An (N, 3) batch: an FkResult."""
    @overload
    def max_closure_error(
        self, q: Tuple[float, float, float], xyz: Tuple[float, float, float], phi: float
    ) -> float: ...
    @overload
    def max_closure_error(
        self, q: npt.ArrayLike, xyz: npt.ArrayLike, phi: npt.ArrayLike
    ) -> Union[npt.NDArray[np.float64], float]: ...

def calibrate(
    robot: Manipulator,
    q: npt.ArrayLike,
    tcp: npt.ArrayLike,
    fix: Optional[Sequence[str]] = None,
    outliers: Optional[float] = None,
    skip_bad_rows: bool = False,
    noise: float = 50e-6,
    tolerance: float = 0.5e-3,
    tolerance_angle: float = 0.1,
) -> Dict[str, Any]:
    """Identify the geometry and encoder offsets from (N, 3) joint readings and measured TCPs.

    Returns a dict with ``manipulator`` (calibrated), ``toml``, ``rows``,
    ``before``/``after`` (``rms``, ``max``, ``max_row``, ``errors``),
    ``parameters``, ``gauges``, ``observability``, ``sigma``, ``dropped``,
    ``skipped``, ``predicted`` (``rms``, ``max``, ``max_at``, ``poses`` or
    None), ``failed``, ``failures``. ValueError naming the row for bad input.
    """

def plan_measurements(
    robot: Manipulator,
    n: int,
    candidates: int = 10000,
    region: Optional[Dict[str, Tuple[float, float]]] = None,
    fix: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """Choose n joint configurations to measure: ``q``, ``tcp`` (n, 3), ``phi``, ``observability``, ``candidates``."""

def trajectory(
    robot: Manipulator,
    waypoints: npt.ArrayLike,
    *,
    velocity: Optional[Sequence[float]] = None,
    acceleration: Optional[Sequence[float]] = None,
    jerk: Optional[Sequence[float]] = None,
    torque: Optional[Sequence[float]] = None,
    feed: Optional[float] = None,
    tcp_acceleration: Optional[float] = None,
    period: float = 1e-3,
    blend: Optional[float] = None,
    grid: Optional[int] = None,
    max_condition: float = 1e3,
) -> Dict[str, Any]:
    """Times a TCP path (waypoints (n, 3), m) under the drives' limits (rad/s, rad/s², rad/s³,
    N·m per arm; feed m/s, tcp_acceleration m/s²; missing ones from the robot file's [drives])
    and samples it at the period. Returns a dict of arrays: t, s, tcp, phi, q, qd, qdd (tau with
    a mass model) and summary (duration, optimal_duration, second_order_optimum, jerk_cost,
    third_order_lower_bound, dwell_time, peaks, binding, ...). ValueError for
    bad input and for a path the robot cannot follow."""

def trajectory_gcode(
    robot: Manipulator,
    program: str,
    *,
    start: Optional[Sequence[float]] = None,
    origin: Optional[Sequence[float]] = None,
    velocity: Optional[Sequence[float]] = None,
    acceleration: Optional[Sequence[float]] = None,
    jerk: Optional[Sequence[float]] = None,
    torque: Optional[Sequence[float]] = None,
    feed: Optional[float] = None,
    tcp_acceleration: Optional[float] = None,
    period: float = 1e-3,
    blend: Optional[float] = None,
    grid: Optional[int] = None,
    max_condition: float = 1e3,
) -> Dict[str, Any]:
    """Times a G-code program (LinuxCNC's dialect, the library's motion::gcode reader, as
    `axisym trajectory --gcode`; start and origin in m, default home and the robot's origin)
    under the limits of trajectory(). Returns trajectory()'s dict (the command line's samples
    bit for bit) with gcode: per line a dict line, code, programmed_feed, allowed_feed (m/s),
    limited_by_arm, from, to. ValueError naming the line for a program it cannot read or time."""

def design(
    robot: Manipulator,
    region: Union[Sequence[float], npt.ArrayLike],
    *,
    objective: Literal["yaw-span", "yaw-rms", "condition", "gci", "reachable"] = "yaw-span",
    max_condition: float = 100.0,
    keep: Sequence[Literal["tcp-at-joint", "parallel", "triangular"]] = (),
    free: Optional[Sequence[str]] = None,
    evaluations: int = 2000,
    seed: int = 1,
    starts: Optional[int] = None,
    samples: int = 151,
    rows: int = 5,
) -> Dict[str, Any]:
    """Chooses the joint layout for least parasitic yaw over a region (``region``: (r0, r1) or
    (r0, r1, z0, z1), metres). Returns a dict: robot, toml, feasible, parameters, start and values
    (NumPy arrays), before and after (figures, violations), evaluations. ValueError for a problem
    that cannot be run."""

def inverse_dynamics(
    robot: Manipulator,
    q: npt.ArrayLike,
    qd: npt.ArrayLike,
    qdd: npt.ArrayLike,
) -> DynamicsResult:
    """Drive torques (N·m) along a timed trajectory: (N, 3) q, qd, qdd with the robot's [mass] model."""

def export_mjcf(robot: Manipulator) -> str:
    """The MuJoCo model (MJCF XML) of the robot with its [mass] model, assembled at home."""
