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

use super::root_selection::{candidate_at, nearest_valid_root, only_valid_root_in_other_assembly};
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
    solve_with(m, tcp, seed, true)
}

/// [`solve`]; `shortcut`: where Newton's root completes in another assembly,
/// conclude so at once where [`only_valid_root_in_other_assembly`] proves
/// the fallback would (`false` for the test that checks it changes
/// nothing).
fn solve_with(
    m: &Manipulator,
    tcp: [f64; 3],
    seed: YawSeed,
    shortcut: bool,
) -> Result<IkSolution, IkError> {
    check_tcp(m, tcp)?;
    let coupled = Coupled::new(&m.constraints, tcp);
    let phi0 = m.seed_yaw(seed, tcp);
    if let Some((phi, cos_phi, sin_phi)) = newton_at(&coupled, phi0) {
        if let Some(c) = candidate_at(m, &coupled, phi, cos_phi, sin_phi) {
            if let Verdict::Valid = c.verdict {
                // a root that completes in another assembly: another valid
                // root may complete in home's (the fallback tries them all)
                match complete_at(m, tcp, phi, c.cos_phi, c.sin_phi, c.cos_q, c.sin_q) {
                    Err(IkError::OtherAssembly)
                        if shortcut && only_valid_root_in_other_assembly(m, &coupled, tcp, &c) =>
                    {
                        return Err(IkError::OtherAssembly)
                    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The other-assembly shortcut changes no result: random TCPs over every
    /// preset's box, all azimuths, random seeds, the same answer (to the
    /// bit) with and without it; and it fires often (else the test proves
    /// nothing).
    #[test]
    fn other_assembly_shortcut_changes_nothing() {
        let mut uniform = crate::test_support::Uniform::new(0x9e37_79b9_7f4a_7c15);
        let mut unit = || uniform.next();
        let mut fired = 0;
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let b = crate::analysis::workspace::Bounds::of(&m);
            for k in 0..8_000 {
                let r = b.r[0] + unit() * (b.r[1] - b.r[0]);
                let z = b.z[0] + unit() * (b.z[1] - b.z[0]);
                let a = core::f64::consts::TAU * unit();
                let tcp = [r * a.cos(), r * a.sin(), z];
                let seed = if k % 2 == 0 {
                    YawSeed::Reference
                } else {
                    YawSeed::Near(core::f64::consts::TAU * unit() - core::f64::consts::PI)
                };
                let full = solve_with(&m, tcp, seed, false);
                let fast = solve_with(&m, tcp, seed, true);
                assert_eq!(full, fast, "{name} {tcp:?} {seed:?}");
                // did the shortcut decide? (Newton's root, as in `solve`)
                if matches!(fast, Err(IkError::OtherAssembly)) {
                    let coupled = Coupled::new(&m.constraints, tcp);
                    if let Some((phi, c, s)) = newton_at(&coupled, m.seed_yaw(seed, tcp)) {
                        if let Some(c) = candidate_at(&m, &coupled, phi, c, s) {
                            fired += usize::from(only_valid_root_in_other_assembly(
                                &m, &coupled, tcp, &c,
                            ));
                        }
                    }
                }
            }
        }
        assert!(fired > 1000, "{fired}");
    }

    /// The same on the workspace map's own cells: every cell centre of each
    /// preset's half-plane at 64 × 64 and of tau-quadrilateral's at
    /// 200 × 200 (the default map), cold from the reference seed as the map
    /// solves them; the shortcut fires on a good part of tau-quadrilateral's.
    #[test]
    fn other_assembly_shortcut_changes_no_map_cell() {
        let grids = crate::presets::names()
            .map(|name| (name, 64))
            .chain([("tau-quadrilateral", 200)]);
        for (name, n) in grids {
            let m = crate::presets::get(name).unwrap();
            let b = crate::analysis::workspace::Bounds::of(&m);
            let (dr, dz) = ((b.r[1] - b.r[0]) / n as f64, (b.z[1] - b.z[0]) / n as f64);
            let mut other = 0;
            for j in 0..n {
                for i in 0..n {
                    let r = b.r[0] + (i as f64 + 0.5) * dr;
                    let z = b.z[0] + (j as f64 + 0.5) * dz;
                    let tcp = [r, 0.0, z];
                    let full = solve_with(&m, tcp, YawSeed::Reference, false);
                    let fast = solve_with(&m, tcp, YawSeed::Reference, true);
                    assert_eq!(full, fast, "{name} {tcp:?}");
                    other += usize::from(matches!(fast, Err(IkError::OtherAssembly)));
                }
            }
            if n == 200 {
                assert!(other > n * n / 5, "{other}");
            }
        }
    }
}
