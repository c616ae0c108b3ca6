//! From a root φ of the coupled arm's eliminated equation to a solution:
//! the arm angle, the closure of both links and the verdict of home's branch
//! ([`candidate`]); the completion of the valid roots nearest the seed first
//! ([`complete_nearest`]); and the fallback of the iterative methods, every
//! real root and the valid one nearest the seed ([`nearest_valid_root`]).

use crate::formulas::arm::wrap;
use crate::formulas::coupled::{classify_abc, Coupled, CRAMER_CONDITIONED};
use crate::formulas::yaw_roots::{self, MAX_ROOTS};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::singularity::Singularity;
use crate::model::solution::IkSolution;
use crate::solvers::branch::{judge, Verdict};
use crate::solvers::completion::{complete_at, robustly_other_assembly};

/// A root φ of E with the coupled arm's angle and its verdict.
pub(crate) struct Candidate {
    pub verdict: Verdict,
    pub phi: f64,
    pub cos_phi: f64,
    pub sin_phi: f64,
    pub cos_q: f64,
    pub sin_q: f64,
}

impl Candidate {
    /// The candidate as a valid root at `distance` from the seed.
    pub(crate) fn valid_root(&self, distance: f64) -> ValidRoot {
        ValidRoot {
            distance,
            phi: self.phi,
            cos_phi: self.cos_phi,
            sin_phi: self.sin_phi,
            cos_q: self.cos_q,
            sin_q: self.sin_q,
        }
    }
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
    let (mut sin_q, mut cos_q) = coupled.arm_angle(&v)?;
    // Where Cramer's rule is ill-conditioned (the two links' circles nearly
    // tangent: its numerators are small against their terms), the angle
    // carries a rounding error of about ε / that ratio; two Gauss–Newton
    // steps on both links' equations, in q alone, bring the closure back to
    // rounding. (The SIMD lanes leave such poses to this path, so they
    // agree with it where they answer.)
    let n = (v.ns * v.ns + v.nc * v.nc).sqrt();
    let magnitude = (v.k.a * v.j.c).abs()
        + (v.j.a * v.k.c).abs()
        + (v.j.a * v.k.b).abs()
        + (v.k.a * v.j.b).abs();
    if n < CRAMER_CONDITIONED * magnitude {
        for _ in 0..2 {
            let (gj, gk) = (v.j.g(sin_q, cos_q), v.k.g(sin_q, cos_q));
            let (dj, dk) = (v.j.g_q(sin_q, cos_q), v.k.g_q(sin_q, cos_q));
            let norm = dj * dj + dk * dk;
            if !(norm > 0.0) {
                break;
            }
            let delta = -(gj * dj + gk * dk) / norm;
            if !delta.is_finite() || delta.abs() > 1e-3 {
                break;
            }
            let (sd, cd) = delta.sin_cos();
            (sin_q, cos_q) = (sin_q * cd + cos_q * sd, cos_q * cd - sin_q * sd);
        }
    }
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

/// A valid root of the coupled arm, ready for [`complete_at`], with its
/// distance from the seed.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ValidRoot {
    pub distance: f64,
    pub phi: f64,
    pub cos_phi: f64,
    pub sin_phi: f64,
    pub cos_q: f64,
    pub sin_q: f64,
}

/// Completes the valid roots nearest the seed first and returns the first
/// on home's assembly. Two valid roots (in the working modes, on home's yaw
/// branch) can complete on opposite sides of a direct singularity; the
/// nearer one completing in another assembly
/// ([`IkError::OtherAssembly`]) gives way to the next ones, and that error
/// means that no valid root completes on home's assembly. Any other error
/// of the nearest completion (out of reach, singular) is the answer, as
/// with one root. `None` for no valid root.
pub(crate) fn complete_nearest(
    m: &Manipulator,
    tcp: [f64; 3],
    roots: &mut [ValidRoot],
) -> Option<Result<IkSolution, IkError>> {
    roots.sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance));
    let mut other_assembly = false;
    for r in roots.iter() {
        match complete_at(m, tcp, r.phi, r.cos_phi, r.sin_phi, r.cos_q, r.sin_q) {
            Ok(solution) => return Some(Ok(solution)),
            Err(IkError::OtherAssembly) => other_assembly = true,
            Err(e) if !other_assembly => return Some(Err(e)),
            Err(_) => {}
        }
    }
    other_assembly.then_some(Err(IkError::OtherAssembly))
}

/// Below this |sin q_d| or |df/dφ| at a root, [`no_valid_root`] does not
/// trust its verdict (1000 times the singularity thresholds): a root of
/// [`yaw_roots::find`] a rounding error away must get the same one.
const ROBUST: f64 = 1e-4;

/// Whether E provably has no root that [`nearest_valid_root`] would accept
/// or report as singular: [`yaw_roots::isolate`] settles every root, each
/// closes, and each is robustly in another working mode or on another yaw
/// branch (modes from `|sin q_d| ≥` [`ROBUST`], the branch from `|df/dφ| ≥`
/// [`ROBUST`]). `false` decides nothing. Costs a fraction of the root
/// isolation of `find`.
pub(crate) fn no_valid_root(m: &Manipulator, coupled: &Coupled) -> bool {
    let Some(roots) = yaw_roots::isolate(coupled) else {
        return false;
    };
    roots
        .as_slice()
        .iter()
        .all(|&phi| robust_verdict(m, coupled, phi) == Some(false))
}

/// Two roots of E closer than this (rad) are the same root: [`yaw_roots::isolate`]
/// refines to about 1e-12 rad, Newton to rounding, and distinct roots that
/// the grid settles are far further apart.
const SAME_ROOT: f64 = 1e-8;

/// After a valid root (Newton's, `c`) completed in another assembly
/// ([`IkError::OtherAssembly`]): whether [`nearest_valid_root`] would
/// return that error too, proven without its polynomial search.
///
/// * The completion is robust ([`robustly_other_assembly`] with margin
///   [`ROBUST`]: the other arms' `|sin q_d|` and the forward Jacobian's
///   determinant far from their thresholds), so the fallback's copy of the
///   root, a rounding error away, completes in the other assembly too.
/// * [`yaw_roots::isolate`] settles every root of E; `c.phi` is one of
///   them, robustly valid (so the fallback's copy is valid too), and every
///   other root is robustly invalid, as in [`no_valid_root`].
///
/// Then the fallback's only valid root completes in the other assembly,
/// which is its answer. `false` decides nothing. The cheap test (the
/// completion) comes first.
///
/// This is what keeps a workspace map's cells beyond a direct singularity
/// (about a third of tau-quadrilateral's half-plane) off the degree-8
/// search, as they were before valid roots gave way to the next one.
pub(crate) fn only_valid_root_in_other_assembly(
    m: &Manipulator,
    coupled: &Coupled,
    tcp: [f64; 3],
    c: &Candidate,
) -> bool {
    robustly_other_assembly(m, tcp, [c.cos_phi, c.sin_phi], [c.cos_q, c.sin_q], ROBUST)
        && no_other_valid_root(m, coupled, c.phi)
}

/// Whether every root of E is settled by [`yaw_roots::isolate`], exactly
/// one of them (within [`SAME_ROOT`]) is `phi` and robustly valid, and
/// every other one is robustly invalid ([`robust_verdict`]).
fn no_other_valid_root(m: &Manipulator, coupled: &Coupled, phi: f64) -> bool {
    let Some(roots) = yaw_roots::isolate(coupled) else {
        return false;
    };
    let mut own = 0;
    for &root in roots.as_slice() {
        let verdict = robust_verdict(m, coupled, root);
        if wrap(root - phi).abs() < SAME_ROOT {
            if verdict != Some(true) {
                return false;
            }
            own += 1;
        } else if verdict != Some(false) {
            return false;
        }
    }
    own == 1
}

/// The verdict of a root of E where a rounding error cannot change it:
/// `Some(true)` valid (in the working modes, on home's branch), `Some(false)`
/// in another working mode or on another branch, both with `|sin q_d|` and
/// (for the branch) `|df/dφ|` at least [`ROBUST`]; `None` otherwise, or
/// when the links do not close.
fn robust_verdict(m: &Manipulator, coupled: &Coupled, phi: f64) -> Option<bool> {
    let (sin_phi, cos_phi) = phi.sin_cos();
    let v = coupled.value(cos_phi, sin_phi);
    let (sin_q, cos_q) = coupled.arm_angle(&v)?;
    let tol = 1e-9 * m.scale;
    let ej = v.j.g(sin_q, cos_q).abs() / (2.0 * m.constraints[0].l);
    let ek = v.k.g(sin_q, cos_q).abs() / (2.0 * m.constraints[1].l);
    if !(ej <= tol && ek <= tol) {
        return None;
    }
    let root = classify_abc(v.j, v.k, v.dj, v.dk, sin_q, cos_q);
    if !root.sin_qd.iter().all(|&s| s >= ROBUST) {
        return None;
    }
    let mode = m.constraints[0].mode;
    if root.modes != [mode, mode] {
        return Some(false);
    }
    if !(root.slope.abs() >= ROBUST) {
        return None;
    }
    Some((root.slope > 0.0) == m.branch)
}

/// The fallback: every real root of E (no initial guess, see
/// [`crate::formulas::yaw_roots`]), the valid one nearest the seed.
pub(crate) fn nearest_valid_root(
    m: &Manipulator,
    coupled: &Coupled,
    tcp: [f64; 3],
    phi0: f64,
) -> Result<IkSolution, IkError> {
    nearest_valid_root_with(m, coupled, tcp, phi0, true)
}

/// [`nearest_valid_root`] without first trying [`no_valid_root`]: for a
/// caller whose TCP usually has a valid root (the polynomial method as a
/// single-solution IK), where the shortcut would only add its isolation.
pub(crate) fn nearest_valid_root_direct(
    m: &Manipulator,
    coupled: &Coupled,
    tcp: [f64; 3],
    phi0: f64,
) -> Result<IkSolution, IkError> {
    nearest_valid_root_with(m, coupled, tcp, phi0, false)
}

/// [`nearest_valid_root`]; `shortcut`: conclude at once where
/// [`no_valid_root`] holds (`false` for the tests that check it changes
/// nothing).
fn nearest_valid_root_with(
    m: &Manipulator,
    coupled: &Coupled,
    tcp: [f64; 3],
    phi0: f64,
    shortcut: bool,
) -> Result<IkSolution, IkError> {
    if shortcut && no_valid_root(m, coupled) {
        return Err(IkError::NoYaw {
            arm: m.constraints[0].arm + 1,
        });
    }
    let roots = yaw_roots::find(coupled);
    let mut valid = [ValidRoot::default(); MAX_ROOTS];
    let mut count = 0;
    let mut singular: Option<Singularity> = None;
    for &phi in roots.as_slice() {
        let Some(c) = candidate(m, coupled, phi) else {
            continue;
        };
        match c.verdict {
            Verdict::Valid => {
                valid[count] = c.valid_root(wrap(phi - phi0).abs());
                count += 1;
            }
            Verdict::Singular(s) => singular = singular.or(Some(s)),
            Verdict::Other => {}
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

#[cfg(test)]
mod tests {
    use super::*;

    /// Random TCPs over every preset's box, all azimuths: wherever
    /// [`no_valid_root`] holds, the full fallback (every root of
    /// `yaw_roots::find`, judged) ends in `NoYaw` too, and with the shortcut
    /// the result is the same from random seeds. The shortcut must fire
    /// often, or the test proves nothing.
    #[test]
    fn no_valid_root_agrees_with_the_full_fallback() {
        let mut uniform = crate::test_support::Uniform::new(0x853c_49e6_748f_ea9b);
        let mut unit = || uniform.next();
        let (mut fired, mut with_roots) = (0, 0);
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let b = crate::analysis::workspace::Bounds::of(&m);
            for _ in 0..20_000 {
                let r = b.r[0] + unit() * (b.r[1] - b.r[0]);
                let z = b.z[0] + unit() * (b.z[1] - b.z[0]);
                let a = core::f64::consts::TAU * unit();
                let tcp = [r * a.cos(), r * a.sin(), z];
                let coupled = Coupled::new(&m.constraints, tcp);
                let phi0 = core::f64::consts::TAU * unit() - core::f64::consts::PI;
                let full = nearest_valid_root_with(&m, &coupled, tcp, phi0, false);
                let fast = nearest_valid_root_with(&m, &coupled, tcp, phi0, true);
                assert_eq!(full, fast, "{name} {tcp:?}");
                if no_valid_root(&m, &coupled) {
                    fired += 1;
                    assert!(matches!(full, Err(IkError::NoYaw { .. })), "{name} {tcp:?}");
                    if yaw_roots::find(&coupled).len > 0 {
                        with_roots += 1;
                    }
                }
            }
        }
        assert!(fired > 5000 && with_roots > 1000, "{fired} {with_roots}");
    }
}
