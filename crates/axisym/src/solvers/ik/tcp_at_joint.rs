//! The TCP at a platform joint of the coupled arm (paper §V-C, eq. 16–17).
//!
//! When the TCP (the origin of M) has the horizontal position of the
//! platform joint `P_ij` of one of the coupled arm's links (`Mp_ij,xy = 0`),
//! that joint is at `(x, y, z + Mp_ij,z)` whatever the yaw, so the arm's
//! angle `q_i` follows at once from the arm sub-problem (eq. 9/11) in the
//! arm's working mode. The length equation of the arm's other link `L_ik`
//! is then eq. (16),
//!
//! ```text
//! d_a(q_i) + d_b(q_i)·sin φ + d_c(q_i)·cos φ = 0
//! ```
//!
//! with the coefficients of eq. (17) (for θ ≠ 0 rotated into the arm's
//! frame). It is of the type of eq. (7) and has the two closed-form roots
//! `φ = atan2(d_b, d_c) ± acos(−d_a / hypot(d_b, d_c))` (evaluated as
//! cosines and sines, without `atan2`/`acos`). The one on home's
//! branch (the arm's working mode for both links and the sign of
//! `df/dφ`, see [`crate::ik`]) is the solution; the two other arms follow
//! from their sub-problems.
//!
//! Applies when [`crate::Applicability`] finds such a joint (the Quadrilateral
//! Symmetric SCARA preset, paper Fig. 5b). Cost: a few square roots, no
//! `acos`, no `atan2` but for the result, no iteration.

use super::analytical::{select, Candidate};
use crate::formulas::arm::{self, ACOS_ROUNDING};
use crate::formulas::trig::trig_roots;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::Singularity;
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::completion::check_tcp;

/// Solves one pose. The seed only chooses between two valid roots.
///
/// ```
/// use axisym::ik::{tcp_at_joint, semi_numerical, YawSeed};
/// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
/// let tcp = [1.5, 0.4, -0.1];
/// let exact = tcp_at_joint::solve(&m, tcp, YawSeed::Reference).unwrap();
/// let semi = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// assert!((exact.phi - semi.phi).abs() < 1e-13);
/// assert!(m.max_closure_error(exact.q, tcp, exact.phi) < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError::NotApplicable`] when no coupled-arm platform joint is at the
/// TCP's horizontal position; [`IkError::OutOfReach`], [`IkError::NoYaw`],
/// [`IkError::OtherAssembly`] or [`IkError::Singular`] as the semi-numerical
/// method; [`IkError::NonFinite`] for a non-finite TCP.
pub fn solve(m: &Manipulator, tcp: [f64; 3], seed: YawSeed) -> Result<IkSolution, IkError> {
    let at = m
        .applicability()
        .tcp_at_joint
        .map_err(|why| IkError::NotApplicable {
            method: "tcp-at-joint",
            why,
        })?;
    check_tcp(m, tcp)?;
    let (cj, ck) = (&m.constraints[at.joint], &m.constraints[1 - at.joint]);
    // P_ij = (x, y, z + Mp_ij,z) whatever φ: the link's equation
    // A + B sin q + C cos q = 0 has φ-free coefficients (eq. 7/9), and of its
    // two roots the one with ∂g/∂q = B cos q − C sin q < 0 is the right mode.
    let ej = cj.equation(tcp);
    let (a, b, c) = (ej.a[0], ej.b[0], ej.c[0]);
    let Some(roots) = trig_roots(a, b, c) else {
        let r = (tcp[0] * tcp[0] + tcp[1] * tcp[1]).sqrt();
        let vz = tcp[2] + cj.dz;
        if !(r > f64::EPSILON * m.scale) && a.abs() <= ACOS_ROUNDING * m.scale * m.scale {
            // on the axis, every arm angle closes the link
            return Err(IkError::Singular(Singularity::ArmLinkCollinear {
                arm: cj.arm + 1,
                link: cj.link + 1,
                sin_qd: 0.0,
            }));
        }
        return Err(IkError::OutOfReach {
            arm: cj.arm + 1,
            link: cj.link + 1,
            shortfall: arm::shortfall_of(cj.a, cj.l, r, vz).max(f64::MIN_POSITIVE),
        });
    };
    let right = |(cq, sq): (f64, f64)| b * cq - c * sq < 0.0;
    let (cq, sq) = match (cj.mode, right(roots[0])) {
        (WorkingMode::Right, true) | (WorkingMode::Left, false) => roots[0],
        _ => roots[1],
    };
    // Eq. (16)/(17): the other link's g = A + B sin q + C cos q with
    // X = X0 + X1 cos φ + X2 sin φ, collected in φ.
    let e = ck.equation(tcp);
    let d_a = e.a[0] + e.b[0] * sq + e.c[0] * cq;
    let d_c = e.a[1] + e.b[1] * sq + e.c[1] * cq;
    let d_b = e.a[2] + e.b[2] * sq + e.c[2] * cq;
    let Some(roots) = trig_roots(d_a, d_b, d_c) else {
        // g = |P − U|² − l² ranges over [d_a − ρ, d_a + ρ] as φ turns.
        let rho = d_b.hypot(d_c);
        let l = ck.l;
        let shortfall = if d_a > 0.0 {
            (l * l + d_a - rho).max(0.0).sqrt() - l
        } else {
            l - (l * l + d_a + rho).max(0.0).sqrt()
        };
        return Err(IkError::OutOfReach {
            arm: ck.arm + 1,
            link: ck.link + 1,
            shortfall: shortfall.max(f64::MIN_POSITIVE),
        });
    };
    let candidates = roots.map(|(cos_phi, sin_phi)| Candidate {
        cos_phi,
        sin_phi,
        cos_q: cq,
        sin_q: sq,
    });
    select(m, tcp, &candidates, seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_semi_numerical_on_the_preset() {
        crate::ik::test_support::agrees_with_semi_numerical(
            &["symmetric-quadrilateral"],
            [0.6, 0.1, 0.05],
            0.05,
            30,
            solve,
        );
    }

    #[test]
    fn does_not_apply_elsewhere() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let err = solve(&m, [1.0, 0.0, 0.0], YawSeed::Reference).unwrap_err();
        assert!(matches!(
            err,
            IkError::NotApplicable {
                method: "tcp-at-joint",
                ..
            }
        ));
    }
}
