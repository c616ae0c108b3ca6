//! What the analytical methods (tcp-at-joint, parallel, triangular) share:
//! a [`Candidate`] of the coupled arm in closed form, and [`select`], which
//! keeps the valid one and completes the other arms. Below the methods and
//! the dispatcher.

use super::root_selection::candidate_at;
use crate::formulas::coupled::{classify_abc, newton_at, Coupled};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::branch::{judge, Verdict};
use crate::solvers::completion::complete_at;

/// A candidate solution of the coupled arm: `(cos φ, sin φ)` and
/// `(cos q, sin q)`, closing both of its links. The analytical methods
/// build them without `atan2` or `acos`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Candidate {
    pub cos_phi: f64,
    pub sin_phi: f64,
    pub cos_q: f64,
    pub sin_q: f64,
}

/// The end of every analytical method: of the candidates, the ones in the
/// arm's working mode on home's branch (`ik::judge`), the nearest to the
/// seed; then the other arms ([`complete_at`]).
///
/// A closed form is exact in exact arithmetic, but near a tangency (a circle
/// intersection or a triangle at its limit) rounding in the square root
/// grows to ~√ε. So every candidate's closure of the coupled arm's two links
/// is checked; one that misses by more than 1e-12 of the scale is polished
/// by Newton on the eliminated equation (as the semi-numerical method
/// iterates) and kept only if it then closes.
pub(crate) fn select(
    m: &Manipulator,
    tcp: [f64; 3],
    candidates: &[Candidate],
    seed: YawSeed,
) -> Result<IkSolution, IkError> {
    let coupled = Coupled::new(&m.constraints, tcp);
    // the seed's (sin, cos), computed only when two candidates are valid
    let mut seed_dir: Option<(f64, f64)> = None;
    let mut best: Option<Candidate> = None;
    let mut singular = None;
    for &cand in candidates {
        let j = coupled.j.at(cand.cos_phi, cand.sin_phi);
        let k = coupled.k.at(cand.cos_phi, cand.sin_phi);
        let miss = (j.g(cand.sin_q, cand.cos_q) / m.constraints[0].l)
            .abs()
            .max((k.g(cand.sin_q, cand.cos_q) / m.constraints[1].l).abs());
        let (cand, root) = if miss <= 2e-12 * m.scale {
            // the link equations are at hand: classify from them
            let root = classify_abc(
                j,
                k,
                coupled.j.derivative_at(cand.cos_phi, cand.sin_phi),
                coupled.k.derivative_at(cand.cos_phi, cand.sin_phi),
                cand.sin_q,
                cand.cos_q,
            );
            (cand, root)
        } else {
            let phi = cand.sin_phi.atan2(cand.cos_phi);
            let polished =
                newton_at(&coupled, phi).and_then(|(p, c, s)| candidate_at(m, &coupled, p, c, s));
            let Some(p) = polished else { continue };
            let cand = Candidate {
                cos_phi: p.cos_phi,
                sin_phi: p.sin_phi,
                cos_q: p.cos_q,
                sin_q: p.sin_q,
            };
            (
                cand,
                coupled.classify(cand.cos_phi, cand.sin_phi, cand.sin_q, cand.cos_q),
            )
        };
        match judge(m, &root) {
            Verdict::Valid => match best {
                None => best = Some(cand),
                Some(b) => {
                    // the nearer to the seed has the larger cos(φ − φ0)
                    let (s0, c0) = *seed_dir.get_or_insert_with(|| m.seed_yaw(seed, tcp).sin_cos());
                    if cand.cos_phi * c0 + cand.sin_phi * s0 > b.cos_phi * c0 + b.sin_phi * s0 {
                        best = Some(cand);
                    }
                }
            },
            Verdict::Singular(s) => singular = singular.or(Some(s)),
            Verdict::Other => {}
        }
    }
    match (best, singular) {
        (Some(c), _) => {
            let phi = c.sin_phi.atan2(c.cos_phi);
            complete_at(m, tcp, phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q)
        }
        (None, Some(s)) => Err(IkError::Singular(s)),
        (None, None) => Err(IkError::NoYaw {
            arm: m.constraints[0].arm + 1,
        }),
    }
}
