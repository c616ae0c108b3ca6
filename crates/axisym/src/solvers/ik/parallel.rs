//! Parallel links on the coupled arm (paper §V-D, eq. 18–20, Fig. 4a): the
//! original SCARA-Tau and the Parallel Symmetric SCARA, for any TCP.
//!
//! The coupled arm's two independent links `L_j`, `L_k` have equal lengths,
//! equal drops `Mp_z − h`, and their platform joints are as far apart
//! horizontally as their upper-arm joints. Then `U_j U_k P_k P_j` projects
//! to a parallelogram, so `R(φ)·(Mp_k − Mp_j) = R(q)·(u_k − u_j)` with
//! `u = a·(cos θ, sin θ)`: the difference `φ − q = φ0` is a constant of the
//! geometry (eq. 20 writes it `φ = q1 + π/2 − φ0` with the paper's own
//! reference for φ0).
//!
//! With `φ = q + φ0` the link `L_j` closes when
//!
//! ```text
//! |t + R(q)·w| = l_proj,   t = (x, y),   w = R(φ0)·Mp_j,xy − u_j,
//! l_proj² = l² − (z + Mp_z − h)²                                    (10)
//! ```
//!
//! `w` is constant: the horizontal vector from `U_j` to `P_j` less the TCP,
//! in the arm's frame. This is the triangle F, M, P_j of Fig. 4a; its law
//! of cosines,
//!
//! ```text
//! r² + |w|² + 2 r |w| cos(q + ω − α) = l_proj²,   α = atan2(y, x), ω = ∠w,
//! ```
//!
//! is eq. (18) with the right triangles C1C2C3 and FC2M written as one
//! (for the paper's layout `|w|`, `ω` are its `a12 + c1` and `c2`), and its
//! two roots `q = α − ω ± acos(…)` are eq. (19)'s `s2 > 0` and `s2 < 0`. The
//! root on home's branch is the solution ([`crate::ik`]'s invariants), so
//! nothing depends on the paper's layout (θ and the `a` of both links are
//! free). Cost: two square roots, no iteration.

use super::analytical::{select, Candidate};
use crate::formulas::trig::trig_roots;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::completion::check_tcp;

/// Solves one pose. The seed only chooses between two valid roots.
///
/// ```
/// use axisym::ik::{parallel, semi_numerical, YawSeed};
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let tcp = [0.9, -0.5, 0.2];
/// let exact = parallel::solve(&m, tcp, YawSeed::Reference).unwrap();
/// let semi = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// assert!((exact.phi - semi.phi).abs() < 1e-13);
/// assert!(m.max_closure_error(exact.q, tcp, exact.phi) < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError::NotApplicable`] when the coupled arm's links are not
/// parallel; [`IkError::OutOfReach`], [`IkError::NoYaw`],
/// [`IkError::OtherAssembly`] or [`IkError::Singular`] as the semi-numerical
/// method; [`IkError::NonFinite`] for a non-finite TCP.
pub fn solve(m: &Manipulator, tcp: [f64; 3], seed: YawSeed) -> Result<IkSolution, IkError> {
    let par = m
        .applicability()
        .parallel
        .map_err(|why| IkError::NotApplicable {
            method: "parallel",
            why,
        })?;
    check_tcp(m, tcp)?;
    let cj = &m.constraints[0];
    let l = cj.l;
    let vz = tcp[2] + cj.dz;
    let l_proj2 = l * l - vz * vz;
    let r = (tcp[0] * tcp[0] + tcp[1] * tcp[1]).sqrt();
    let w = par.w_norm;
    // cos(q + ω − α) = (l_proj² − r² − |w|²) / (2 r |w|)
    let roots = if l_proj2 >= 0.0 {
        trig_roots(r * r + w * w - l_proj2, 0.0, 2.0 * r * w)
    } else {
        None
    };
    let Some(roots) = roots else {
        // |P_j − U_j|_xy ranges over [|r − w|, r + w] as q turns.
        let near = ((r - w).powi(2) + vz * vz).sqrt();
        let far = ((r + w).powi(2) + vz * vz).sqrt();
        let shortfall = if near > l { near - l } else { l - far };
        return Err(IkError::OutOfReach {
            arm: cj.arm + 1,
            link: cj.link + 1,
            shortfall: shortfall.max(f64::MIN_POSITIVE),
        });
    };
    // q = α − ω + ψ, φ = q + φ0, by the angle-addition formulas.
    let (ca, sa) = if r > 0.0 {
        (tcp[0] / r, tcp[1] / r)
    } else {
        (1.0, 0.0)
    };
    let [cw, sw] = par.w_dir;
    let (cb, sb) = (ca * cw + sa * sw, sa * cw - ca * sw);
    let [c0, s0] = par.phi0_dir;
    let candidates = roots.map(|(cos_psi, sin_psi)| {
        let (cos_q, sin_q) = (cb * cos_psi - sb * sin_psi, sb * cos_psi + cb * sin_psi);
        Candidate {
            cos_phi: cos_q * c0 - sin_q * s0,
            sin_phi: sin_q * c0 + cos_q * s0,
            cos_q,
            sin_q,
        }
    });
    select(m, tcp, &candidates, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_semi_numerical_on_both_presets() {
        crate::ik::test_support::agrees_with_semi_numerical(
            &["symmetric-parallel", "tau-parallel"],
            [0.6, -0.1, 0.05],
            0.05,
            30,
            solve,
        );
    }

    #[test]
    fn far_poses_are_out_of_reach() {
        let m = crate::presets::get("symmetric-parallel").unwrap();
        let err = solve(&m, [5.0, 0.0, 0.0], YawSeed::Reference).unwrap_err();
        assert!(matches!(err, IkError::OutOfReach { shortfall, .. } if shortfall > 1.0));
    }
}
