//! From a root φ of the coupled arm's eliminated equation to a solution:
//! the arm angle, the closure of both links and the verdict of home's branch
//! ([`candidate`]); and the fallback of the iterative methods, every real
//! root and the valid one nearest the seed ([`nearest_valid_root`]).

use crate::formulas::arm::wrap;
use crate::formulas::coupled::{classify_abc, Coupled};
use crate::formulas::yaw_roots;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::singularity::Singularity;
use crate::model::solution::IkSolution;
use crate::solvers::branch::{judge, Verdict};
use crate::solvers::completion::complete_at;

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
    let root = classify_abc(v.j, v.k, v.dj, v.dk, sin_q, cos_q);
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
