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
use crate::formulas::yaw_roots;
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
                // a root that completes in another assembly: another valid
                // root may complete in home's (the fallback tries them all)
                match complete_at(m, tcp, phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q) {
                    Err(IkError::OtherAssembly) => {}
                    result => return result,
                }
            }
        }
    }
    nearest_valid_root(m, &coupled, tcp, phi0)
}

/// A cheap proof that a TCP is out of reach: `true` only where [`solve`]
/// returns [`IkError::OutOfReach`] or [`IkError::NoYaw`] (status
/// `unreachable`) from every seed. It costs nine evaluations of the coupled
/// arm's eliminated equation E, against the sixteen Newton steps and the
/// root isolation of a failing [`solve`]; `false` decides nothing.
///
/// `true` when the TCP is beyond the crude reach of a link (as [`solve`]'s
/// first check), or when E's Fourier coefficients show that it keeps one
/// sign: `|a_0| > Σ_{k≥1} |(a_k, b_k)|` with a margin of 1e-6 of the size
/// of E's terms, far above rounding. Then no yaw closes the coupled arm:
/// Newton cannot settle and the fallback finds no root.
///
/// ```
/// use axisym::ik::{semi_numerical, YawSeed};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// // far outside, and just beyond the crude reach of a link
/// assert!(semi_numerical::provably_unreachable(&m, [3.0, 0.0, 0.0]));
/// // reachable: never claimed
/// let home = m.home().tcp;
/// assert!(!semi_numerical::provably_unreachable(&m, home));
/// // near the axis, within every link's crude reach, no yaw closes the
/// // coupled arm: proven from E's coefficients, and the solver agrees
/// let tcp = [0.05, 0.0, 0.2];
/// assert!(semi_numerical::provably_unreachable(&m, tcp));
/// let e = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap_err();
/// assert_eq!(e.status(), "unreachable");
/// // unreachable but not provable this cheaply: `false` decides nothing
/// assert!(!semi_numerical::provably_unreachable(&m, [0.3, 0.0, 1.5]));
/// ```
pub fn provably_unreachable(m: &Manipulator, tcp: [f64; 3]) -> bool {
    match check_tcp(m, tcp) {
        Err(e) => matches!(e, IkError::OutOfReach { .. }),
        Ok(()) => yaw_roots::rootless(&Coupled::new(&m.constraints, tcp)),
    }
}
