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

use super::{check_tcp, complete_at, judge, Coupled, IkSolution, Verdict, YawSeed};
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
    check_tcp(m, tcp)?;
    let coupled = Coupled::new(&m.constraints, tcp);
    let phi0 = seed.value(m, tcp);
    if let Some((phi, cos_phi, sin_phi)) = newton_at(&coupled, phi0) {
        if let Some(c) = candidate_at(m, &coupled, phi, cos_phi, sin_phi) {
            if let Verdict::Valid = c.verdict {
                return complete_at(m, tcp, phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q);
            }
        }
    }
    nearest_valid_root(m, &coupled, tcp, phi0)
}

/// Newton on E from `phi0`; `None` if it does not settle.
///
/// (cos φ, sin φ) are carried along and rotated by each small step with a
/// Taylor series instead of calling `sin_cos` again. It stops when a step is
/// at rounding level, or below 1e-8 rad and a thousandth of the step before
/// (the quadratic regime: the next step would be below rounding).
pub(crate) fn newton(coupled: &Coupled, phi0: f64) -> Option<f64> {
    newton_at(coupled, phi0).map(|(phi, _, _)| phi)
}

/// [`newton`], also returning (cos φ, sin φ) at the root (rotated along
/// with the steps, so no further `sin_cos` is needed).
pub(crate) fn newton_at(coupled: &Coupled, phi0: f64) -> Option<(f64, f64, f64)> {
    let mut phi = phi0;
    let mut previous = f64::INFINITY;
    let (mut s, mut c) = phi.sin_cos();
    for _ in 0..NEWTON_ITERATIONS {
        let v = coupled.value(c, s);
        if v.e == 0.0 {
            return Some((phi, c, s));
        }
        if v.de == 0.0 || !v.de.is_finite() {
            return None;
        }
        let step = (-v.e / v.de).clamp(-MAX_STEP, MAX_STEP);
        phi += step;
        if step.abs() < 1e-2 {
            // cos δ, sin δ to 1e-17 for |δ| < 0.01
            let d2 = step * step;
            let cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 / 720.0));
            let sd = step * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 / 5040.0)));
            let (c1, s1) = (c * cd - s * sd, s * cd + c * sd);
            c = c1;
            s = s1;
        } else {
            (s, c) = phi.sin_cos();
        }
        // Stop once the step is at rounding level, or below 1e-8 rad while
        // converging quadratically (a thousandfold drop from the previous
        // step): the next step would be below rounding. Near a double root
        // convergence is only linear, and the iteration goes on.
        if step.abs() <= 1e-14 * (1.0 + phi.abs())
            || (step.abs() <= 1e-8 && step.abs() <= 1e-3 * previous)
        {
            return Some((phi, c, s));
        }
        previous = step.abs();
    }
    // The budget is spent: still a root if the steps had become small (a
    // near-double root, where convergence is linear); the verdict checks it.
    (previous <= 1e-8).then_some((phi, c, s))
}

/// A root φ of E with the coupled arm's angle and its verdict.
pub(crate) struct Candidate {
    pub verdict: Verdict,
    pub phi: f64,
    pub cos_phi: f64,
    pub sin_phi: f64,
    pub cos_q: f64,
    pub sin_q: f64,
}

/// Tests a root φ of E: its arm angle, closure and verdict.
pub(crate) fn candidate(m: &Manipulator, coupled: &Coupled, phi: f64) -> Option<Candidate> {
    let (sin_phi, cos_phi) = phi.sin_cos();
    candidate_at(m, coupled, phi, cos_phi, sin_phi)
}

/// [`candidate`] with (cos φ, sin φ) known.
pub(crate) fn candidate_at(
    m: &Manipulator,
    coupled: &Coupled,
    phi: f64,
    cos_phi: f64,
    sin_phi: f64,
) -> Option<Candidate> {
    let v = coupled.value(cos_phi, sin_phi);
    let (sin_q, cos_q) = coupled.arm_angle(&v)?;
    // Both links must close: |g| = |d² − l²| ≈ 2 l |d − l|.
    let tol = 1e-9 * m.scale;
    let ej = v.j.g(sin_q, cos_q).abs() / (2.0 * m.constraints[0].l);
    let ek = v.k.g(sin_q, cos_q).abs() / (2.0 * m.constraints[1].l);
    if !(ej <= tol && ek <= tol) {
        return None;
    }
    let root = super::classify_abc(v.j, v.k, v.dj, v.dk, sin_q, cos_q);
    Some(Candidate {
        verdict: judge(m, &root),
        phi,
        cos_phi,
        sin_phi,
        cos_q,
        sin_q,
    })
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
    let mut best: Option<(f64, Candidate)> = None;
    let mut singular: Option<Singularity> = None;
    for &phi in roots.as_slice() {
        let Some(c) = candidate(m, coupled, phi) else {
            continue;
        };
        match c.verdict {
            Verdict::Valid => {
                let distance = wrap(phi - phi0).abs();
                if best.as_ref().is_none_or(|(d, _)| distance < *d) {
                    best = Some((distance, c));
                }
            }
            Verdict::Singular(s) => singular = singular.or(Some(s)),
            Verdict::Other => {}
        }
    }
    match (best, singular) {
        (Some((_, c)), _) => complete_at(m, tcp, c.phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q),
        (None, Some(s)) => Err(IkError::Singular(s)),
        (None, None) => Err(IkError::NoYaw {
            arm: m.constraints[0].arm + 1,
        }),
    }
}
