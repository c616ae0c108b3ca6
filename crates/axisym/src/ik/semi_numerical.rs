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

use super::{check_tcp, complete, judge, Coupled, IkSolution, Verdict, YawSeed};
use crate::arm::wrap;
use crate::error::IkError;
use crate::model::Manipulator;
use crate::singularity::Singularity;
use crate::yaw_roots;

/// Newton steps from the seed before the fallback.
pub const NEWTON_ITERATIONS: usize = 16;
/// Largest Newton step (rad).
pub const MAX_STEP: f64 = 0.5;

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
    check_tcp(tcp)?;
    let coupled = Coupled::new(&m.constraints, tcp);
    let phi0 = seed.value(m, tcp);
    if let Some(phi) = newton(&coupled, phi0) {
        if let Some((Verdict::Valid, q)) = candidate(m, &coupled, tcp, phi) {
            return complete(m, tcp, phi, q);
        }
    }
    nearest_valid_root(m, &coupled, tcp, phi0)
}

/// Newton on E from `phi0`; `None` if it does not settle.
pub(crate) fn newton(coupled: &Coupled, phi0: f64) -> Option<f64> {
    let mut phi = phi0;
    for _ in 0..NEWTON_ITERATIONS {
        let (s, c) = phi.sin_cos();
        let v = coupled.value(c, s);
        if v.e == 0.0 {
            return Some(phi);
        }
        if v.de == 0.0 || !v.de.is_finite() {
            return None;
        }
        let step = (-v.e / v.de).clamp(-MAX_STEP, MAX_STEP);
        phi += step;
        if step.abs() <= 1e-14 * (1.0 + phi.abs()) {
            return Some(phi);
        }
    }
    None
}

/// Tests a root φ of E: its arm angle, closure and verdict.
fn candidate(
    m: &Manipulator,
    coupled: &Coupled,
    _tcp: [f64; 3],
    phi: f64,
) -> Option<(Verdict, f64)> {
    let (s, c) = phi.sin_cos();
    let v = coupled.value(c, s);
    let (sq, cq) = coupled.arm_angle(&v)?;
    // Both links must close: |g| = |d² − l²| ≈ 2 l |d − l|.
    let j = coupled.j.at(c, s);
    let k = coupled.k.at(c, s);
    let tol = 1e-9 * m.scale;
    let ej = j.g(sq, cq).abs() / (2.0 * m.constraints[0].l);
    let ek = k.g(sq, cq).abs() / (2.0 * m.constraints[1].l);
    if !(ej <= tol && ek <= tol) {
        return None;
    }
    let root = coupled.classify(c, s, sq, cq);
    Some((judge(m, &root), sq.atan2(cq)))
}

/// The fallback: every real root of E (no initial guess, see
/// [`crate::yaw_roots`]), the valid one nearest the seed.
pub(crate) fn nearest_valid_root(
    m: &Manipulator,
    coupled: &Coupled,
    tcp: [f64; 3],
    phi0: f64,
) -> Result<IkSolution, IkError> {
    let roots = yaw_roots::find(coupled);
    let mut best: Option<(f64, f64, f64)> = None; // (distance, phi, q)
    let mut singular: Option<Singularity> = None;
    for &phi in roots.as_slice() {
        match candidate(m, coupled, tcp, phi) {
            Some((Verdict::Valid, q)) => {
                let distance = wrap(phi - phi0).abs();
                if best.is_none_or(|(d, _, _)| distance < d) {
                    best = Some((distance, phi, q));
                }
            }
            Some((Verdict::Singular(s), _)) => singular = singular.or(Some(s)),
            _ => {}
        }
    }
    match (best, singular) {
        (Some((_, phi, q)), _) => complete(m, tcp, phi, q),
        (None, Some(s)) => Err(IkError::Singular(s)),
        (None, None) => Err(IkError::NoYaw {
            arm: m.constraints[0].arm + 1,
        }),
    }
}
