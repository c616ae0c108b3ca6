//! What the analytical methods (tcp-at-joint, parallel, triangular) share:
//! a [`Candidate`] of the coupled arm in closed form, and [`select`], which
//! keeps the valid one and completes the other arms. Below the methods and
//! the dispatcher.

use super::root_selection::{candidate_at, complete_nearest, ValidRoot};
use crate::formulas::coupled::{classify_abc, newton_at, Coupled};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::branch::{judge, Verdict};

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

/// The most candidates a closed form gives (the triangular method's four).
const MAX_CANDIDATES: usize = 4;

/// The end of every analytical method: of the candidates, the ones in the
/// arm's working mode on home's branch (`ik::judge`), the nearest to the
/// seed first, with the other arms ([`complete_nearest`]: a candidate that
/// completes in another assembly gives way to the next).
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
    let mut valid = [ValidRoot::default(); MAX_CANDIDATES];
    let mut count = 0;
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
            Verdict::Valid if count < MAX_CANDIDATES => {
                valid[count] = ValidRoot {
                    distance: 0.0,
                    phi: cand.sin_phi.atan2(cand.cos_phi),
                    cos_phi: cand.cos_phi,
                    sin_phi: cand.sin_phi,
                    cos_q: cand.cos_q,
                    sin_q: cand.sin_q,
                };
                count += 1;
            }
            Verdict::Valid => {}
            Verdict::Singular(s) => singular = singular.or(Some(s)),
            Verdict::Other => {}
        }
    }
    if count > 1 {
        // the nearer to the seed has the larger cos(φ − φ0) (the seed is
        // needed only when two candidates are valid)
        let (s0, c0) = m.seed_yaw(seed, tcp).sin_cos();
        for r in &mut valid[..count] {
            r.distance = -(r.cos_phi * c0 + r.sin_phi * s0);
        }
    }
    match (complete_nearest(m, tcp, &mut valid[..count]), singular) {
        (Some(result), _) => result,
        (None, Some(s)) => Err(IkError::Singular(s)),
        (None, None) => Err(IkError::NoYaw {
            arm: m.constraints[0].arm + 1,
        }),
    }
}
