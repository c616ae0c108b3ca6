//! What a robot file says: arms, home, limits, drives, mass, stiffness. Plain data, not yet checked;
//! [`crate::Manipulator::new`] validates it.

use super::drives::Drives;
use super::link::{Link, WorkingMode};
use super::mass::MassModel;
use super::stiffness::StiffnessModel;
use alloc::string::String;
use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// One actuated upper arm `A_i` and the links it carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    /// The arm's working mode; every link of the arm is in it at home.
    pub mode: WorkingMode,
    /// The links, in any order.
    #[serde(rename = "link")]
    pub links: Vec<Link>,
    /// Encoder offset (rad): the model's arm angle is the reading plus this,
    /// `q_model = q + offset`. Every solver speaks in readings `q`; the
    /// offset is folded into each link's `θ` when the
    /// [`Manipulator`](crate::Manipulator) is built (see
    /// [`Manipulator::arms`](crate::Manipulator::arms)). Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub offset: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// One assembled configuration, in the intended assembly mode.
///
/// Given as a pose (`tcp`, `yaw`), or by the arms' readings `q` at home:
/// then [`crate::Manipulator::new`] finds the assembly by the forward
/// kinematics (every assembly of `q` with each arm in its declared working
/// mode, [`crate::rehome::assemblies`]) and takes the one nearest to `tcp`
/// and `yaw`, which only choose among them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Home {
    /// TCP position in F (m); with `q`, the hint that chooses the assembly.
    pub tcp: [f64; 3],
    /// Platform yaw φ there (rad); with `q`, a hint too.
    pub yaw: f64,
    /// The arm readings at home (rad), when home is given by them.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub q: Option<[f64; 3]>,
}

/// Optional physical limits of the workspace, the robot file's `[limits]`
/// table. They do not change the kinematics (IK and FK ignore them); the
/// workspace analysis ([`crate::analysis::workspace`]) counts a pose that
/// violates one as not reachable. `None` is no limit.
///
/// ```
/// let limits = axisym::Limits { column_radius: Some(0.2), joint_cone: None };
/// assert!(!limits.is_unlimited());
/// assert!(axisym::Limits::default().is_unlimited());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Radius (m, ≥ 0) of the base column: a vertical cylinder of unbounded
    /// height around the common axis. A link collides with it when the
    /// segment `U_ij–P_ij` comes closer to the axis than this (paper §VI: the
    /// smallest radius is limited by the links meeting the base column).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column_radius: Option<f64>,
    /// Half-angle (rad, in (0, π]) of the cone the spherical and universal
    /// joints allow (paper §III-A: ±90°). Both joints of a link have a
    /// vertical neutral axis (the one direction fixed in the upper arm,
    /// which turns about z, and in the platform, which never tilts): at
    /// `U_ij` it points down, at `P_ij` up. A link violates the limit when
    /// the angle between its direction `P_ij − U_ij` and the downward
    /// vertical exceeds this, i.e. when `−(P_z − U_z)/l < cos(joint_cone)`.
    /// With π/2 no platform joint may be above its upper-arm joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_cone: Option<f64>,
}

impl Limits {
    /// Whether no limit is set.
    pub fn is_unlimited(&self) -> bool {
        self.column_radius.is_none() && self.joint_cone.is_none()
    }
}

/// A manipulator as described by a robot file: plain data, not yet checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManipulatorSpec {
    /// Name.
    pub name: String,
    /// Free-text description.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The home configuration.
    pub home: Home,
    /// Exactly three arms; `q1` is the first one's angle.
    #[serde(rename = "arm")]
    pub arms: Vec<Arm>,
    /// Workspace limits (optional `[limits]` table; default: none).
    #[serde(default, skip_serializing_if = "Limits::is_unlimited")]
    pub limits: Limits,
    /// The drives' limits (optional `[drives]` table; default: none). The
    /// kinematics ignore them; `axisym::motion` times paths under them.
    #[serde(default, skip_serializing_if = "Drives::is_empty")]
    pub drives: Drives,
    /// The mass model (optional `[mass]` table): what `axisym::dynamics`
    /// needs. `None`: no torques are computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass: Option<MassModel>,
    /// The stiffness model (optional `[stiffness]` table): what
    /// `axisym::stiffness` needs. `None`: no stiffness is computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stiffness: Option<StiffnessModel>,
}

/// The home configuration, solved to machine precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HomeConfiguration {
    /// TCP position (m).
    pub tcp: [f64; 3],
    /// Yaw φ (rad).
    pub phi: f64,
    /// Arm angles q1, q2, q3 (rad).
    pub q: [f64; 3],
}

/// Relative tolerance (times the manipulator's scale) for equal geometric
/// parameters when detecting parallelograms.
pub const STRUCTURE_TOLERANCE: f64 = 1e-12;
/// Relative tolerance (times the manipulator's scale) for home's closure.
pub const HOME_TOLERANCE: f64 = 1e-6;
