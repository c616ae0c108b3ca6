//! The names of the free parameters: which field of which link.

use crate::Link;
use std::fmt;

/// One field of a link that a design can move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Field {
    /// `a_ij`, the distance of `U_ij` from the axis (m).
    A,
    /// `θ_ij`, the angular offset of `U_ij` (rad).
    Theta,
    /// `h_ij`, the height of `U_ij` (m).
    H,
    /// `Mp_ij` x in the tool frame (m).
    Px,
    /// `Mp_ij` y in the tool frame (m).
    Py,
    /// `Mp_ij` z in the tool frame (m).
    Pz,
    /// `l_ij`, the link length (m); the drop `Mp_z` then follows from home.
    L,
}

impl Field {
    /// The name used in parameter names: `a`, `theta`, `h`, `px`, `py`, `pz`, `l`.
    ///
    /// ```
    /// assert_eq!(axisym::design::Field::Theta.name(), "theta");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Field::A => "a",
            Field::Theta => "theta",
            Field::H => "h",
            Field::Px => "px",
            Field::Py => "py",
            Field::Pz => "pz",
            Field::L => "l",
        }
    }

    pub(crate) const ALL: [Field; 7] = [
        Field::Theta,
        Field::Px,
        Field::Py,
        Field::Pz,
        Field::A,
        Field::H,
        Field::L,
    ];

    pub(crate) fn get(self, link: &Link) -> f64 {
        match self {
            Field::A => link.a,
            Field::Theta => link.theta,
            Field::H => link.h,
            Field::Px => link.p[0],
            Field::Py => link.p[1],
            Field::Pz => link.p[2],
            Field::L => link.l,
        }
    }
}

/// A parameter's name: a field of link `link` of arm `arm` (both from 1,
/// as in the robot file), written like the paper's symbols: `a32`,
/// `theta32`, `h32`, `px32`, `py32`, `pz32`, `l32` (arm 3, link 2).
///
/// ```
/// use axisym::design::{Field, ParameterId};
/// let id: ParameterId = "px31".parse().unwrap();
/// assert_eq!((id.arm, id.link, id.field), (3, 1, Field::Px));
/// assert_eq!(id.to_string(), "px31");
/// assert!("q31".parse::<ParameterId>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ParameterId {
    /// The arm, from 1.
    pub arm: usize,
    /// The link, from 1, in the robot file's order.
    pub link: usize,
    /// The field.
    pub field: Field,
}

impl fmt::Display for ParameterId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}{}{}", self.field.name(), self.arm, self.link)
    }
}

/// A property of the coupled arm that a design keeps (the analytical IK
/// method it enables keeps applying, see [`crate::Applicability`]).
///
/// ```
/// use axisym::design::Keep;
/// assert_eq!("tcp-at-joint".parse::<Keep>().unwrap(), Keep::TcpAtJoint);
/// assert_eq!(Keep::Parallel.to_string(), "parallel");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Keep {
    /// The TCP stays above a platform joint of the coupled arm (`Mp_xy = 0`):
    /// the tcp-at-joint method (paper §V-C).
    TcpAtJoint,
    /// The coupled arm's two links stay parallel: the parallel method
    /// (§V-D). The second link's platform joint follows the first.
    Parallel,
    /// The coupled arm's two upper-arm joints keep one horizontal position:
    /// the triangular method (§V-D). The second follows the first.
    Triangular,
}

impl Keep {
    /// The name: `tcp-at-joint`, `parallel`, `triangular`.
    pub fn name(self) -> &'static str {
        match self {
            Keep::TcpAtJoint => "tcp-at-joint",
            Keep::Parallel => "parallel",
            Keep::Triangular => "triangular",
        }
    }

    /// The IK method the property enables.
    pub fn method(self) -> crate::ik::Method {
        match self {
            Keep::TcpAtJoint => crate::ik::Method::TcpAtJoint,
            Keep::Parallel => crate::ik::Method::Parallel,
            Keep::Triangular => crate::ik::Method::Triangular,
        }
    }
}

impl fmt::Display for Keep {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}
