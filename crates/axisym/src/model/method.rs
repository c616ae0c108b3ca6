//! The inverse-kinematics methods by name (plain data). Which of them applies
//! to a manipulator is [`crate::Applicability`]; running one is
//! [`crate::ik::solve_with`].
//!
//! | method | applies | paper |
//! |---|---|---|
//! | [`Method::SemiNumerical`] | always | §V-B, eq. 14/15 |
//! | [`Method::TcpAtJoint`] | the TCP has the horizontal position of a coupled-arm platform joint | §V-C, eq. 16/17 |
//! | [`Method::Parallel`] | the coupled arm's two links are parallel | §V-D, eq. 18–20 |
//! | [`Method::Triangular`] | the coupled arm's two upper-arm joints coincide horizontally | §V-D, Fig. 4b |
//! | [`Method::Polynomial`] | always | beyond the paper |
//! | [`Method::Numerical`] | always | §VII's baseline |
//! | [`Method::Auto`] | always: the first that applies of tcp-at-joint, parallel, triangular, semi-numerical | |

use alloc::string::{String, ToString};

/// An inverse-kinematics method.
///
/// ```
/// use axisym::ik::Method;
/// let m: Method = "tcp-at-joint".parse().unwrap();
/// assert_eq!(m, Method::TcpAtJoint);
/// assert_eq!(m.name(), "tcp-at-joint");
/// assert!("newton".parse::<Method>().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Method {
    /// The fastest exact method that applies ([`crate::Applicability::auto`]).
    #[default]
    Auto,
    /// Semi-numerical: the yaw from the coupled arm's eq. (14)/(15), then the
    /// other arms (paper §V-B). Always applies.
    SemiNumerical,
    /// The TCP has the horizontal position of a platform joint of the
    /// coupled arm: that arm's angle at once, the yaw from eq. (16) in closed
    /// form (paper §V-C).
    TcpAtJoint,
    /// The coupled arm's two links are parallel: `φ − q` is constant, one
    /// triangle gives q (paper §V-D, eq. 18–20, Fig. 4a).
    Parallel,
    /// The coupled arm's two upper-arm joints share their horizontal
    /// position: two circle intersections (paper §V-D, Fig. 4b).
    Triangular,
    /// Every root of the eliminated degree-8 yaw polynomial, the valid one
    /// nearest the seed (beyond the paper). Always applies.
    Polynomial,
    /// Levenberg–Marquardt on all four unknowns and the four independent length
    /// equations at once (the baseline the paper's §VII asks for). Always
    /// applies.
    Numerical,
}

impl Method {
    /// Every method, in the order of the command line's help.
    pub const ALL: [Method; 7] = [
        Method::Auto,
        Method::SemiNumerical,
        Method::TcpAtJoint,
        Method::Parallel,
        Method::Triangular,
        Method::Polynomial,
        Method::Numerical,
    ];

    /// The concrete methods in `auto`'s order of preference: analytical ones
    /// first (fastest first, as measured on the presets), then the general
    /// ones.
    pub const PREFERENCE: [Method; 6] = [
        Method::TcpAtJoint,
        Method::Parallel,
        Method::Triangular,
        Method::SemiNumerical,
        Method::Polynomial,
        Method::Numerical,
    ];

    /// The method's name on the command line.
    ///
    /// ```
    /// assert_eq!(axisym::ik::Method::SemiNumerical.name(), "semi-numerical");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::SemiNumerical => "semi-numerical",
            Method::TcpAtJoint => "tcp-at-joint",
            Method::Parallel => "parallel",
            Method::Triangular => "triangular",
            Method::Polynomial => "polynomial",
            Method::Numerical => "numerical",
        }
    }

    /// One line about the method, for help texts.
    ///
    /// ```
    /// assert!(axisym::ik::Method::Parallel.summary().contains("parallel"));
    /// ```
    pub fn summary(self) -> &'static str {
        match self {
            Method::Auto => "the fastest exact method that applies to the robot",
            Method::SemiNumerical => "yaw from the coupled arm's equation, then the arms (§V-B)",
            Method::TcpAtJoint => "TCP above a coupled-arm platform joint (§V-C)",
            Method::Parallel => "the coupled arm's links are parallel (§V-D, Fig. 4a)",
            Method::Triangular => "the coupled arm's upper-arm joints coincide (§V-D, Fig. 4b)",
            Method::Polynomial => "every root of the degree-8 yaw polynomial, no initial guess",
            Method::Numerical => "Levenberg–Marquardt on all four unknowns at once (baseline)",
        }
    }

    /// Whether the method is one of the paper's closed-form solutions.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// assert!(Method::Triangular.is_analytical() && !Method::Numerical.is_analytical());
    /// ```
    pub fn is_analytical(self) -> bool {
        matches!(
            self,
            Method::TcpAtJoint | Method::Parallel | Method::Triangular
        )
    }
}

impl core::fmt::Display for Method {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// A method name that is not one of [`Method::ALL`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown method `{name}`; the methods are: auto, semi-numerical, tcp-at-joint, parallel, triangular, polynomial, numerical")]
pub struct UnknownMethod {
    /// The name given.
    pub name: String,
}

impl core::str::FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| UnknownMethod {
                name: s.to_string(),
            })
    }
}

/// Why an analytical method does not apply to a manipulator. Arms and links
/// count from 1, as in the robot file.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum WhyNot {
    /// tcp-at-joint: neither of the coupled arm's two independent links has
    /// its platform joint at the TCP's horizontal position.
    NoJointAtTcp {
        /// The coupled arm.
        arm: usize,
        /// Its two independent links.
        links: [usize; 2],
        /// `|Mp_xy|` of each (m).
        offsets: [f64; 2],
    },
    /// parallel: the coupled arm's two independent links are not parallel.
    NotParallel {
        /// The coupled arm.
        arm: usize,
        /// Its two independent links.
        links: [usize; 2],
        /// What differs.
        mismatch: ParallelMismatch,
    },
    /// triangular: the upper-arm joints of the coupled arm's two independent
    /// links are not at one horizontal position.
    UpperJointsApart {
        /// The coupled arm.
        arm: usize,
        /// Its two independent links.
        links: [usize; 2],
        /// Their horizontal distance (m).
        distance: f64,
    },
}

/// What keeps two links from being parallel, with the numbers of both links.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum ParallelMismatch {
    /// Their lengths `l` (m).
    Length([f64; 2]),
    /// Their drops `Mp_z − h` (m).
    Drop([f64; 2]),
    /// The horizontal distance of their platform joints and of their
    /// upper-arm joints (m).
    Spacing {
        /// `|Mp_k − Mp_j|_xy`.
        platform: f64,
        /// `|U_k − U_j|_xy`.
        upper: f64,
    },
    /// The geometry allows them to be parallel, but at home they are not
    /// (they form the crossed quadrilateral): the angle (rad) between
    /// `P_k − P_j` and `U_k − U_j` at home.
    NotAtHome(f64),
}

impl core::fmt::Display for WhyNot {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match *self {
            WhyNot::NoJointAtTcp {
                arm,
                links: [j, k],
                offsets: [oj, ok],
            } => write!(
                f,
                "no platform joint of the coupled arm {arm} has the TCP's horizontal position \
                 (link {j}'s is {oj:.3e} m from it, link {k}'s {ok:.3e} m)"
            ),
            WhyNot::NotParallel {
                arm,
                links: [j, k],
                mismatch,
            } => {
                write!(
                    f,
                    "links {j} and {k} of the coupled arm {arm} are not parallel: "
                )?;
                match mismatch {
                    ParallelMismatch::Length([a, b]) => {
                        write!(f, "their lengths differ ({a} m and {b} m)")
                    }
                    ParallelMismatch::Drop([a, b]) => write!(
                        f,
                        "their platform joints are at different heights below their upper-arm \
                         joints ({a} m and {b} m)"
                    ),
                    ParallelMismatch::Spacing { platform, upper } => write!(
                        f,
                        "their platform joints are {platform} m apart horizontally, their \
                         upper-arm joints {upper} m"
                    ),
                    ParallelMismatch::NotAtHome(angle) => write!(
                        f,
                        "at home they cross (the platform joints' offset is {:.3} degrees from \
                         the upper-arm joints')",
                        angle.to_degrees()
                    ),
                }
            }
            WhyNot::UpperJointsApart {
                arm,
                links: [j, k],
                distance,
            } => write!(
                f,
                "the upper-arm joints of links {j} and {k} of the coupled arm {arm} are \
                 {distance:.3e} m apart horizontally (the triangular configuration has them at \
                 one point)"
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn every_name_parses_back() {
        for method in Method::ALL {
            assert_eq!(method.name().parse::<Method>(), Ok(method));
            assert_eq!(method.to_string(), method.name());
        }
        let err = "fast".parse::<Method>().unwrap_err();
        assert!(err.to_string().contains("unknown method `fast`"));
    }
}
