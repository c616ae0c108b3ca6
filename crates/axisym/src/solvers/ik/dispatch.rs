//! [`solve_with`]: runs the IK method a caller names, and
//! [`Method::resolve`], what a method name stands for on a manipulator. The
//! top of the IK layer: it imports every method, nothing imports it but
//! [`crate::ik`]'s re-exports.

use super::{numerical, parallel, polynomial, semi_numerical, tcp_at_joint, triangular};
use crate::manipulator::Manipulator;
use crate::model::error::IkError;
use crate::model::method::Method;
use crate::model::solution::{IkSolution, YawSeed};

impl Method {
    /// The concrete method this one stands for on `m`: [`Method::Auto`]
    /// becomes [`crate::Applicability::auto`], any other method itself if it
    /// applies.
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("tau-parallel").unwrap();
    /// assert_eq!(Method::Auto.resolve(&m), Ok(Method::Parallel));
    /// assert!(Method::Triangular.resolve(&m).is_err());
    /// ```
    ///
    /// # Errors
    ///
    /// [`IkError::NotApplicable`], with the reason, for a method that does
    /// not apply to `m`.
    pub fn resolve(self, m: &Manipulator) -> Result<Method, IkError> {
        if self == Method::Auto {
            return Ok(m.applicability().auto());
        }
        m.applicability()
            .applies(self)
            .map(|()| self)
            .map_err(|why| IkError::NotApplicable {
                method: self.name(),
                why,
            })
    }
}

/// Solves one pose with a given method. The seed starts the iterative
/// methods; the analytical ones use it only to choose between two valid
/// solutions (which the branch invariants rarely leave).
///
/// ```
/// use axisym::ik::{self, Method, YawSeed};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcp = [1.3, -0.2, 0.1];
/// let exact = ik::solve_with(&m, tcp, Method::Triangular, YawSeed::Reference).unwrap();
/// let semi = ik::solve_with(&m, tcp, Method::SemiNumerical, YawSeed::Reference).unwrap();
/// assert!((exact.phi - semi.phi).abs() < 1e-12);
/// assert!(ik::solve_with(&m, tcp, Method::Parallel, YawSeed::Reference).is_err());
/// ```
///
/// # Errors
///
/// [`IkError::NotApplicable`] when the method does not apply to `m`, else
/// the method's own errors (out of reach, singular, non-finite input).
pub fn solve_with(
    m: &Manipulator,
    tcp: [f64; 3],
    method: Method,
    seed: YawSeed,
) -> Result<IkSolution, IkError> {
    match method {
        Method::Auto => solve_with(m, tcp, m.applicability().auto(), seed),
        Method::SemiNumerical => semi_numerical::solve(m, tcp, seed),
        Method::TcpAtJoint => tcp_at_joint::solve(m, tcp, seed),
        Method::Parallel => parallel::solve(m, tcp, seed),
        Method::Triangular => triangular::solve(m, tcp, seed),
        Method::Polynomial => polynomial::solve(m, tcp, seed),
        Method::Numerical => numerical::solve(m, tcp, seed),
    }
}
