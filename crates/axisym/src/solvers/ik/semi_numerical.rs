//! The semi-numerical method (paper §V-B, eq. 14/15): find the yaw φ that
//! makes the coupled arm's two links agree on the arm angle, then solve the
//! other arms.
//!
//! The iteration runs on the eliminated form of eq. (14)/(15),
//! `E(φ) = N_s² + N_c² − D² = 0` (see [`crate::ik`]): it has the same roots
//! for every combination of working modes and needs no `atan2`/`acos` per
//! step. At the root the arm's working modes and home's yaw branch (the sign
//! of `df/dφ`, `f = q_j(φ) − q_k(φ)`, DESIGN §2) are checked; a root on
//! another branch sends the search to the bracketing fallback.
//!
//! # Bounded cost
//!
//! * Newton from the seed: at most [`NEWTON_ITERATIONS`] steps, each limited
//!   to [`MAX_STEP`] rad.
//! * Fallback, when Newton does not settle on a valid root: every real root
//!   of `E` from its degree-8 polynomial form (the `yaw_roots` module: nine
//!   samples, then root isolation with at most 100 safeguarded steps per
//!   monotone interval), and the valid root nearest the seed.
//!
//! Typical cost: 3–6 evaluations of `E`.

pub use crate::formulas::coupled::{MAX_STEP, NEWTON_ITERATIONS};

use super::root_selection::{candidate_at, nearest_valid_root};
use crate::formulas::coupled::{newton_at, Coupled};
use crate::manipulator::Manipulator;
use crate::model::error::IkError;
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::branch::Verdict;
use crate::solvers::completion::{check_tcp, complete_at};

/// Solves one pose.
///
/// ```
/// use axisym::ik::{semi_numerical, YawSeed};
/// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
/// let tcp = [1.4, -0.3, 0.2];
/// let cold = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// let warm = semi_numerical::solve(&m, tcp, YawSeed::Near(cold.phi + 0.01)).unwrap();
/// assert!((cold.phi - warm.phi).abs() < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError::NonFinite`] for a non-finite TCP, [`IkError::NoYaw`] or
/// [`IkError::OutOfReach`] when the pose cannot be reached in the
/// manipulator's working modes on home's branch, [`IkError::Singular`] at a
/// singularity.
pub fn solve(m: &Manipulator, tcp: [f64; 3], seed: YawSeed) -> Result<IkSolution, IkError> {
    check_tcp(m, tcp)?;
    let coupled = Coupled::new(&m.constraints, tcp);
    let phi0 = m.seed_yaw(seed, tcp);
    if let Some((phi, cos_phi, sin_phi)) = newton_at(&coupled, phi0) {
        if let Some(c) = candidate_at(m, &coupled, phi, cos_phi, sin_phi) {
            if let Verdict::Valid = c.verdict {
                return complete_at(m, tcp, phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q);
            }
        }
    }
    nearest_valid_root(m, &coupled, tcp, phi0)
}
