"""The value types of axisym's Python API: results, geometry, errors.

Plain Python classes (picklable, so Dask and Ray workers can send them back);
the native module ``axisym._axisym`` builds them.
"""

from __future__ import annotations

from typing import Dict, NamedTuple, Optional, Tuple

import numpy as np

#: Status names indexed by the codes of ``IkResult.status``/``FkResult.status``.
#: They are the command line's status keywords.
STATUS: Tuple[str, ...] = ("ok", "unreachable", "singular", "no-convergence", "invalid", "other-assembly")
#: Status codes by name: ``STATUS_CODES["unreachable"] == 1``.
STATUS_CODES: Dict[str, int] = {name: code for code, name in enumerate(STATUS)}

Triple = Tuple[float, float, float]


class RobotFileError(ValueError):
    """A robot file (TOML) that does not parse or describes no valid manipulator.

    ``str(e)`` is the command line's message: "robot file `PATH`, line L,
    column C: field: message" for a file, "line L, column C: field: message"
    for text. The parts are attributes: ``path`` (None for text), ``line`` and
    ``column`` (from 1), ``field`` (a TOML path such as ``arm[1].link[2].l``,
    or '' when the error is not about one field).
    """

    def __init__(
        self,
        message: str,
        path: Optional[str] = None,
        line: int = 0,
        column: int = 0,
        field: str = "",
    ) -> None:
        super().__init__(message)
        self.message = message
        self.path = path
        self.line = line
        self.column = column
        self.field = field

    def __reduce__(self):
        return (type(self), (self.message, self.path, self.line, self.column, self.field))


class Link(NamedTuple):
    """One lower-arm link (paper §III): metres and radians."""

    #: Radial distance of the upper-arm joint U_ij from the axis.
    a: float
    #: Height of U_ij.
    h: float
    #: Link length |P_ij - U_ij|.
    l: float  # noqa: E741 (the paper's name)
    #: The platform joint P_ij in the tool frame M.
    p: Triple
    #: Angular offset of U_ij around the axis (0 in the paper).
    theta: float


class Arm(NamedTuple):
    """One actuated upper arm and the links it carries."""

    #: Working mode: 'right' or 'left'.
    mode: str
    #: The links, in robot-file order.
    links: Tuple[Link, ...]


class Home(NamedTuple):
    """The home configuration, solved to machine precision."""

    #: TCP position (m).
    tcp: Triple
    #: Platform yaw (rad).
    phi: float
    #: Arm angles q1, q2, q3 (rad).
    q: Triple


class IkPose(NamedTuple):
    """The inverse kinematics of one pose.

    ``q`` and ``phi`` are None when the pose failed; ``status`` then names
    why ('unreachable', 'singular', 'invalid') and ``message`` says it in
    words (which arm and link, by how much).
    """

    #: Arm angles q1, q2, q3 (rad), or None.
    q: Optional[Triple]
    #: Platform yaw (rad), or None.
    phi: Optional[float]
    #: 'ok' or the failure's status keyword.
    status: str
    #: Why it failed ('' when ok).
    message: str

    @property
    def ok(self) -> bool:
        """Whether the pose was solved."""
        return self.status == "ok"


class FkPose(NamedTuple):
    """The forward kinematics of one set of arm angles.

    ``xyz`` and ``phi`` are None when it failed; ``status`` then names why
    ('unreachable', 'other-assembly', 'singular', 'invalid') and ``message``
    says it in words.
    """

    #: TCP position (m), or None.
    xyz: Optional[Triple]
    #: Platform yaw (rad), or None.
    phi: Optional[float]
    #: 'ok' or the failure's status keyword.
    status: str
    #: Why it failed ('' when ok).
    message: str

    @property
    def ok(self) -> bool:
        """Whether the configuration was solved."""
        return self.status == "ok"


class _Batch:
    """Shared by IkResult and FkResult: a status per row and values that are
    NaN exactly where the status is not ok."""

    _values_name = ""

    def __init__(self, values: np.ndarray, phi: np.ndarray, status: np.ndarray) -> None:
        setattr(self, self._values_name, values)
        self.phi: np.ndarray = phi
        self.status: np.ndarray = status
        self.ok: np.ndarray = status == 0

    def _values(self) -> np.ndarray:
        return getattr(self, self._values_name)

    def __len__(self) -> int:
        return int(self.status.shape[0])

    def __reduce__(self):
        return (type(self), (self._values(), self.phi, self.status))

    def status_names(self) -> np.ndarray:
        """The status of every row as a name (``axisym.STATUS[code]``), an (N,) str array."""
        return np.asarray(STATUS)[self.status]

    def counts(self) -> Dict[str, int]:
        """How many rows have each status, e.g. ``{'ok': 98, 'unreachable': 2}``
        (statuses that do not occur are left out)."""
        found = np.bincount(self.status, minlength=len(STATUS))
        return {STATUS[code]: int(n) for code, n in enumerate(found) if n}

    def values(self) -> np.ndarray:
        """An (N, 4) float64 array: the three result columns, then phi (NaN in failed rows)."""
        return np.column_stack([self._values(), self.phi])

    def masked(self) -> np.ma.MaskedArray:
        """``values()`` as a masked array, failed rows masked."""
        mask = np.repeat(~self.ok[:, None], 4, axis=1)
        return np.ma.MaskedArray(self.values(), mask=mask)

    def __repr__(self) -> str:
        counts = ", ".join(f"{n} {name}" for name, n in self.counts().items())
        return f"<axisym.{type(self).__name__}: {len(self)} rows ({counts or 'empty'})>"


class IkResult(_Batch):
    """The inverse kinematics of a batch of N poses (``Manipulator.ik``).

    Attributes
    ----------
    q : (N, 3) float64 array
        Arm angles q1, q2, q3 (rad, wrapped to (-pi, pi]); NaN in failed rows.
    phi : (N,) float64 array
        Platform yaw (rad); NaN in failed rows.
    status : (N,) uint8 array
        Status codes: ``axisym.STATUS[code]`` is the name (0 'ok',
        1 'unreachable', 2 'singular', 3 'no-convergence', 4 'invalid',
        5 'other-assembly').
    ok : (N,) bool array
        ``status == 0``. A NaN in ``q`` or ``phi`` occurs exactly in the rows
        where ``ok`` is False.
    """

    _values_name = "q"
    q: np.ndarray

    def values(self) -> np.ndarray:
        """An (N, 4) float64 array of q1, q2, q3, phi (NaN in failed rows)."""
        return super().values()


class FkResult(_Batch):
    """The forward kinematics of a batch of N configurations (``Manipulator.fk``).

    Attributes
    ----------
    xyz : (N, 3) float64 array
        TCP positions (m); NaN in failed rows.
    phi : (N,) float64 array
        Platform yaw (rad); NaN in failed rows.
    status : (N,) uint8 array
        Status codes, as for ``IkResult``.
    ok : (N,) bool array
        ``status == 0``.
    """

    _values_name = "xyz"
    xyz: np.ndarray

    def values(self) -> np.ndarray:
        """An (N, 4) float64 array of x, y, z, phi (NaN in failed rows)."""
        return super().values()


class IkAllSolution(NamedTuple):
    """One solution of ``Manipulator.ik_all``."""

    #: Arm angles q1, q2, q3 (rad).
    q: Triple
    #: Platform yaw (rad).
    phi: float
    #: The arms' working modes as letters, e.g. 'RLL' ('M': mixed).
    modes: str
    #: Whether the solution is on home's branch.
    home_branch: bool


class IkAllResult:
    """Every solution of N poses (``Manipulator.ik_all``), as flat arrays over M solutions.

    Attributes
    ----------
    pose : (M,) int64 array
        The input row each solution belongs to (non-decreasing).
    q : (M, 3) float64 array
        Arm angles (rad, wrapped to (-pi, pi]).
    phi : (M,) float64 array
        Platform yaw (rad).
    modes : (M,) str array
        The arms' working modes as letters in arm order: 'R', 'L', or 'M' for
        a coupled arm whose two links are in different modes.
    home_branch : (M,) bool array
        Whether a solution is on home's branch.
    count : (N,) int64 array
        Solutions per pose.
    status : (N,) uint8 array
        Per pose: 0 'ok', 1 'unreachable' (no solution in any mode),
        4 'invalid' (a NaN or infinite TCP).
    ok : (N,) bool array
        ``status == 0``.
    """

    def __init__(self, pose, q, phi, modes, home_branch, status, count) -> None:
        self.pose: np.ndarray = pose
        self.q: np.ndarray = q
        self.phi: np.ndarray = phi
        self.modes: np.ndarray = np.asarray(modes, dtype="<U3").reshape(len(phi))
        self.home_branch: np.ndarray = home_branch
        self.status: np.ndarray = status
        self.count: np.ndarray = count
        self.ok: np.ndarray = status == 0

    def __len__(self) -> int:
        return int(self.status.shape[0])

    def __reduce__(self):
        return (
            type(self),
            (self.pose, self.q, self.phi, self.modes.tolist(), self.home_branch, self.status, self.count),
        )

    def status_names(self) -> np.ndarray:
        """The status of every pose as a name, an (N,) str array."""
        return np.asarray(STATUS)[self.status]

    def solutions(self, i: int) -> Tuple[IkAllSolution, ...]:
        """The solutions of pose ``i`` (home's branch first)."""
        lo, hi = np.searchsorted(self.pose, [i, i + 1])
        return tuple(
            IkAllSolution(tuple(map(float, self.q[k])), float(self.phi[k]), str(self.modes[k]), bool(self.home_branch[k]))
            for k in range(lo, hi)
        )

    def __repr__(self) -> str:
        return f"<axisym.IkAllResult: {len(self)} poses, {len(self.phi)} solutions>"


class FkAllSolution(NamedTuple):
    """One assembly of ``Manipulator.fk_all``."""

    #: TCP position (m).
    xyz: Triple
    #: Platform yaw (rad).
    phi: float
    #: 'home', 'other' (assembled across a singularity from home) or 'singular'.
    assembly: str
    #: The forward Jacobian's signed determinant (home's assembly has home's sign).
    det: float


class FkAllResult:
    """Every assembly of N rows of arm angles (``Manipulator.fk_all``), as flat arrays over M solutions.

    Attributes
    ----------
    pose : (M,) int64 array
        The input row each solution belongs to (non-decreasing).
    xyz : (M, 3) float64 array
        TCP positions (m).
    phi : (M,) float64 array
        Platform yaw (rad).
    assembly : (M,) str array
        'home', 'other' or 'singular'; home's assembly first in each row.
    home : (M,) bool array
        ``assembly == 'home'``.
    det : (M,) float64 array
        The forward Jacobian's signed determinant.
    count : (N,) int64 array
        Assemblies per row.
    status : (N,) uint8 array
        Per row: 0 'ok', 1 'unreachable' (no assembly exists), 2 'singular'
        (the platform moves with the arms locked), 4 'invalid' (a NaN or
        infinite angle).
    ok : (N,) bool array
        ``status == 0``.
    """

    def __init__(self, pose, xyz, phi, assembly, det, status, count) -> None:
        self.pose: np.ndarray = pose
        self.xyz: np.ndarray = xyz
        self.phi: np.ndarray = phi
        self.assembly: np.ndarray = np.asarray(assembly, dtype="<U8").reshape(len(phi))
        self.home: np.ndarray = self.assembly == "home"
        self.det: np.ndarray = det
        self.status: np.ndarray = status
        self.count: np.ndarray = count
        self.ok: np.ndarray = status == 0

    def __len__(self) -> int:
        return int(self.status.shape[0])

    def __reduce__(self):
        return (
            type(self),
            (self.pose, self.xyz, self.phi, self.assembly.tolist(), self.det, self.status, self.count),
        )

    def status_names(self) -> np.ndarray:
        """The status of every row as a name, an (N,) str array."""
        return np.asarray(STATUS)[self.status]

    def solutions(self, i: int) -> Tuple[FkAllSolution, ...]:
        """The assemblies of row ``i`` (home's first)."""
        lo, hi = np.searchsorted(self.pose, [i, i + 1])
        return tuple(
            FkAllSolution(tuple(map(float, self.xyz[k])), float(self.phi[k]), str(self.assembly[k]), float(self.det[k]))
            for k in range(lo, hi)
        )

    def __repr__(self) -> str:
        return f"<axisym.FkAllResult: {len(self)} rows, {len(self.phi)} solutions>"


class JacobianResult:
    """Inverse-kinematics Jacobians of N poses (``Manipulator.jacobian``).

    Attributes
    ----------
    q : (N, 3) float64 array
        The IK solutions' arm angles (rad); NaN where the IK failed.
    phi : (N,) float64 array
        Their yaw (rad).
    dq_dx : (N, 3, 3) float64 array
        ``dq_dx[n, i, k]`` = dq_i/dx_k (rad/m): arm i by rows, x, y, z by columns.
    dphi_dx : (N, 3) float64 array
        The yaw's gradient dphi/d(x, y, z) (rad/m).
    status : (N,) uint8 array
        As ``IkResult.status``; 'singular' where the Jacobian does not exist.
    ok : (N,) bool array
        ``status == 0``; the Jacobian is NaN exactly where it is False.
    """

    def __init__(self, q: np.ndarray, phi: np.ndarray, jacobian: np.ndarray, status: np.ndarray) -> None:
        self.q: np.ndarray = q
        self.phi: np.ndarray = phi
        self._jacobian = jacobian
        self.dq_dx: np.ndarray = jacobian[:, :3, :]
        self.dphi_dx: np.ndarray = jacobian[:, 3, :]
        self.status: np.ndarray = status
        self.ok: np.ndarray = status == 0

    def __len__(self) -> int:
        return int(self.status.shape[0])

    def __reduce__(self):
        return (type(self), (self.q, self.phi, self._jacobian, self.status))

    def status_names(self) -> np.ndarray:
        """The status of every row as a name, an (N,) str array."""
        return np.asarray(STATUS)[self.status]

    def __repr__(self) -> str:
        return f"<axisym.JacobianResult: {len(self)} rows ({int(self.ok.sum())} ok)>"


def _manipulator_from_toml(text: str):
    """Unpickles a Manipulator from its robot file's text."""
    from ._axisym import Manipulator

    return Manipulator.from_toml(text)


class DynamicsResult:
    """The drive torques along a trajectory (``axisym.inverse_dynamics``).

    Attributes
    ----------
    tau : (N, 3) float64 array
        Drive torques (N·m, on each arm about +z, readings' sense); NaN in
        failed rows.
    xyz : (N, 3) float64 array
        The TCP of each row (m, from the forward kinematics); NaN in failed rows.
    phi : (N,) float64 array
        Platform yaw (rad); NaN in failed rows.
    status : (N,) uint8 array
        Status codes, as for ``IkResult``.
    ok : (N,) bool array
        ``status == 0``.
    """

    def __init__(self, tau: np.ndarray, xyz: np.ndarray, phi: np.ndarray, status: np.ndarray) -> None:
        self.tau: np.ndarray = tau
        self.xyz: np.ndarray = xyz
        self.phi: np.ndarray = phi
        self.status: np.ndarray = status
        self.ok: np.ndarray = status == 0

    def __len__(self) -> int:
        return int(self.status.shape[0])

    def __reduce__(self):
        return (type(self), (self.tau, self.xyz, self.phi, self.status))

    def counts(self) -> Dict[str, int]:
        """How many rows have each status (statuses that do not occur are left out)."""
        found = np.bincount(self.status, minlength=len(STATUS))
        return {STATUS[code]: int(n) for code, n in enumerate(found) if n}

    def __repr__(self) -> str:
        return f"DynamicsResult({len(self)} rows, {self.counts()})"
