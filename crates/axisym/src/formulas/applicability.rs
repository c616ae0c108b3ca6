//! Which inverse-kinematics methods apply to a manipulator (DESIGN §2),
//! found from its geometry once, when it is built.
//!
//! The semi-numerical, polynomial and numerical methods apply to every
//! valid manipulator. The three analytical ones of the paper need a special
//! geometry of the *coupled arm* (the arm with two independent link
//! constraints, `j` and `k` below):
//!
//! | method | condition on the coupled arm's links `j`, `k` | paper |
//! |---|---|---|
//! | tcp-at-joint | one of them has `Mp_xy = 0`: the TCP has the horizontal position of its platform joint | §V-C |
//! | parallel | they are parallel: equal `l`, equal `Mp_z − h`, `\|Mp_k − Mp_j\|_xy = \|U_k − U_j\|_xy`, and parallel at home | §V-D, Fig. 4a |
//! | triangular | their upper-arm joints share the horizontal position (equal `a` and `θ`) | §V-D, Fig. 4b |
//!
//! Nothing depends on a preset's name. The analytical formulas are exact
//! only for the exact geometry: a deviation δ (m) from it makes their angles
//! wrong by about δ / scale (rad). So the tolerance is at rounding level,
//! [`EXACT_GEOMETRY`] times the manipulator's [scale](crate::Manipulator::scale).

use crate::formulas::arm::wrap;
use crate::formulas::length_equation::LinkConstants;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::method::{Method, ParallelMismatch, WhyNot};
use crate::model::spec::HomeConfiguration;

/// Relative tolerance (times the manipulator's scale) within which a
/// geometric condition of an analytical method counts as met: 1e-12, so a
/// method that applies is exact to about 1e-12 rad (6e-11 degrees).
pub const EXACT_GEOMETRY: f64 = 1e-12;

/// Within this angle (rad) the coupled arm's links count as parallel at home
/// (the other assembly of equal-length links, the anti-parallelogram, is far
/// from it).
const PARALLEL_AT_HOME: f64 = 1e-6;

/// tcp-at-joint's constants: which of the coupled constraints has its
/// platform joint at the TCP's horizontal position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TcpAtJoint {
    /// Index (0 or 1) into `Manipulator::constraints` of the joint at the TCP.
    pub joint: usize,
}

/// parallel's constants (see [`crate::ik::parallel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Parallel {
    /// `(cos φ0, sin φ0)`, `φ0 = φ − q` of the coupled arm, constant while
    /// the links are parallel.
    pub phi0_dir: [f64; 2],
    /// `|w|`, `w = R(φ0)·Mp_j,xy − u_j` in the arm's frame (m).
    pub w_norm: f64,
    /// `w / |w|`.
    pub w_dir: [f64; 2],
}

/// triangular's constants (see [`crate::ik::triangular`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Triangular {
    /// `c_b = |Mp_k − Mp_j|_xy` (m), > 0.
    pub c_b: f64,
    /// The unit vector from `Mp_j` to `Mp_k` (in M).
    pub e: [f64; 2],
}

/// The IK methods a manipulator admits, with the constants the analytical
/// ones need. Built with the [`Manipulator`](crate::Manipulator); read it
/// with [`Manipulator::applicability`](crate::Manipulator::applicability).
///
/// ```
/// use axisym::ik::Method;
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let a = m.applicability();
/// assert!(a.applies(Method::Parallel).is_ok());
/// assert!(a.applies(Method::Triangular).is_err());
/// assert_eq!(a.auto(), Method::Parallel);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Applicability {
    pub(crate) tcp_at_joint: Result<TcpAtJoint, WhyNot>,
    pub(crate) parallel: Result<Parallel, WhyNot>,
    pub(crate) triangular: Result<Triangular, WhyNot>,
}

/// `a·(cos θ, sin θ)`: the upper-arm joint's horizontal position at q = 0.
fn upper(c: &LinkConstants) -> [f64; 2] {
    [c.a * c.cos_theta, c.a * c.sin_theta]
}

impl Applicability {
    /// Checks the coupled arm's two constraints (`constraints[0]` and `[1]`).
    pub(crate) fn new(
        constraints: &[LinkConstants; 4],
        home: &HomeConfiguration,
        scale: f64,
    ) -> Self {
        let tol = EXACT_GEOMETRY * scale;
        let (j, k) = (&constraints[0], &constraints[1]);
        let arm = j.arm + 1;
        let links = [j.link + 1, k.link + 1];

        let offsets = [j.m[0].hypot(j.m[1]), k.m[0].hypot(k.m[1])];
        let joint = if offsets[0] <= offsets[1] { 0 } else { 1 };
        let tcp_at_joint = if offsets[joint] <= tol {
            Ok(TcpAtJoint { joint })
        } else {
            Err(WhyNot::NoJointAtTcp {
                arm,
                links,
                offsets,
            })
        };

        let (uj, uk) = (upper(j), upper(k));
        let du = [uk[0] - uj[0], uk[1] - uj[1]];
        let dm = [k.m[0] - j.m[0], k.m[1] - j.m[1]];
        let (du_norm, dm_norm) = (du[0].hypot(du[1]), dm[0].hypot(dm[1]));

        let not_parallel = |mismatch| WhyNot::NotParallel {
            arm,
            links,
            mismatch,
        };
        let parallel = if (j.l - k.l).abs() > tol {
            Err(not_parallel(ParallelMismatch::Length([j.l, k.l])))
        } else if (j.dz - k.dz).abs() > tol {
            Err(not_parallel(ParallelMismatch::Drop([j.dz, k.dz])))
        } else if (du_norm - dm_norm).abs() > tol || du_norm <= tol {
            Err(not_parallel(ParallelMismatch::Spacing {
                platform: dm_norm,
                upper: du_norm,
            }))
        } else {
            // R(φ − q)·(Mp_k − Mp_j) = u_k − u_j while the links are parallel.
            let phi0 = du[1].atan2(du[0]) - dm[1].atan2(dm[0]);
            let off = wrap(home.phi - home.q[j.arm] - phi0);
            if off.abs() > PARALLEL_AT_HOME {
                Err(not_parallel(ParallelMismatch::NotAtHome(off)))
            } else {
                let (s, c) = phi0.sin_cos();
                let w = [
                    c * j.m[0] - s * j.m[1] - uj[0],
                    s * j.m[0] + c * j.m[1] - uj[1],
                ];
                let w_norm = w[0].hypot(w[1]);
                Ok(Parallel {
                    phi0_dir: [c, s],
                    w_norm,
                    w_dir: if w_norm > 0.0 {
                        [w[0] / w_norm, w[1] / w_norm]
                    } else {
                        [1.0, 0.0]
                    },
                })
            }
        };

        let triangular = if du_norm <= tol && dm_norm > tol {
            Ok(Triangular {
                c_b: dm_norm,
                e: [dm[0] / dm_norm, dm[1] / dm_norm],
            })
        } else {
            Err(WhyNot::UpperJointsApart {
                arm,
                links,
                distance: du_norm,
            })
        };

        Applicability {
            tcp_at_joint,
            parallel,
            triangular,
        }
    }

    /// Whether a method applies; `Err` says why not. [`Method::Auto`],
    /// semi-numerical, polynomial and numerical always apply.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let why = m.applicability().applies(Method::Parallel).unwrap_err();
    /// assert!(why.to_string().contains("not parallel"));
    /// ```
    ///
    /// # Errors
    ///
    /// [`WhyNot`] for an analytical method whose geometric condition fails.
    pub fn applies(&self, method: Method) -> Result<(), WhyNot> {
        match method {
            Method::TcpAtJoint => self.tcp_at_joint.map(|_| ()),
            Method::Parallel => self.parallel.map(|_| ()),
            Method::Triangular => self.triangular.map(|_| ()),
            Method::Auto | Method::SemiNumerical | Method::Polynomial | Method::Numerical => Ok(()),
        }
    }

    /// The concrete methods that apply, in [`auto`](Self::auto)'s order of
    /// preference: the analytical ones first (fastest first), then
    /// semi-numerical, polynomial and numerical.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// let methods: Vec<Method> = m.applicability().methods().collect();
    /// assert_eq!(methods[0], Method::TcpAtJoint);
    /// assert!(methods.contains(&Method::Numerical));
    /// ```
    pub fn methods(&self) -> impl Iterator<Item = Method> + '_ {
        Method::PREFERENCE
            .into_iter()
            .filter(move |&method| self.applies(method).is_ok())
    }

    /// The fastest exact method that applies: an analytical one if any
    /// applies, else semi-numerical.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("triangular-411-a").unwrap();
    /// assert_eq!(m.applicability().auto(), Method::Triangular);
    /// let m = axisym::presets::get("tau-quadrilateral").unwrap();
    /// assert_eq!(m.applicability().auto(), Method::SemiNumerical);
    /// ```
    pub fn auto(&self) -> Method {
        self.methods().next().unwrap_or(Method::SemiNumerical)
    }
}
