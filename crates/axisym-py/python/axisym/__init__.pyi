"""Type stubs of the axisym package."""

from ._axisym import CHUNK as CHUNK
from ._axisym import METHODS as METHODS
from ._axisym import Manipulator as Manipulator
from ._axisym import calibrate as calibrate
from ._axisym import plan_measurements as plan_measurements
from ._axisym import design as design
from ._axisym import export_mjcf as export_mjcf
from ._axisym import inverse_dynamics as inverse_dynamics
from ._axisym import trajectory as trajectory
from ._axisym import trajectory_gcode as trajectory_gcode
from ._types import STATUS as STATUS
from ._types import STATUS_CODES as STATUS_CODES
from ._types import Arm as Arm
from ._types import DynamicsResult as DynamicsResult
from ._types import FkPose as FkPose
from ._types import FkAllResult as FkAllResult
from ._types import FkAllSolution as FkAllSolution
from ._types import FkResult as FkResult
from ._types import Home as Home
from ._types import IkAllResult as IkAllResult
from ._types import IkAllSolution as IkAllSolution
from ._types import IkPose as IkPose
from ._types import IkResult as IkResult
from ._types import JacobianResult as JacobianResult
from ._types import Link as Link
from ._types import RobotFileError as RobotFileError

__all__ = [
    "CHUNK",
    "METHODS",
    "design",
    "STATUS",
    "STATUS_CODES",
    "Arm",
    "DynamicsResult",
    "FkPose",
    "FkAllResult",
    "FkAllSolution",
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
    "export_mjcf",
    "inverse_dynamics",
    "plan_measurements",
]
