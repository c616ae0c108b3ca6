//! The triangular link configuration (paper §V-D, Fig. 4b): the Triangular
//! SCARA-Tau, the Triangular Symmetric SCARA and the triangular 4/1/1
//! variants, for any TCP.
//!
//! The coupled arm's two independent links `L_j`, `L_k` have their upper-arm
//! joints at one horizontal position `U` (equal `a` and `θ`, different
//! heights). In the horizontal projection `U`, `P_j`, `P_k` form a triangle
//! of known sides: `l_j,proj` and `l_k,proj` (eq. 10, from z) and
//! `c_b = |Mp_k − Mp_j|_xy`. So, in two circle intersections:
//!
//! 1. in the platform frame M, `U` is at `Mu`, at distance `l_j,proj` from
//!    `Mp_j` and `l_k,proj` from `Mp_k` (two mirror images);
//! 2. in F, `U` is at distance `a` from the axis and `|Mu|` from the TCP
//!    (the paper's circles of radii `a11` and `c_a,proj + c_b`; two points).
//!
//! Then `φ = ∠(U − t) − ∠Mu` (`t` the TCP) and `q = ∠U − θ`. Of the (at most)
//! four candidates the paper keeps the one with `(u × [x, y, 0])_z > 0` and
//! whose joints keep their distances; the distances hold by construction
//! here, and the sign condition is the arm's working mode (eq. 11) with the
//! TCP standing in for the platform joint. axisym checks the exact form, the
//! invariants of home's branch ([`crate::ik`]): both links in the arm's
//! working mode and the sign of `df/dφ`. φ and q are computed as cosines and
//! sines (from the dot and cross products of `Mu` and `U − t`); cost: a few
//! square roots, no `atan2` but for the chosen candidate, no iteration.
//!
//! The triangular 4/1/1 variants are solved by the same formulas: their
//! coupled arm carries two parallelograms whose upper-arm joints share the
//! horizontal position (paper §II: their IK is that of the 3/2/1 variants).

use super::analytical::{select, Candidate};
use crate::formulas::arm::ACOS_ROUNDING;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::{Singularity, ARM_LINK_SINGULAR};
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::completion::check_tcp;

/// Solves one pose. The seed only chooses between two valid candidates.
///
/// ```
/// use axisym::ik::{triangular, semi_numerical, YawSeed};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcp = [0.7, 0.6, -0.2];
/// let exact = triangular::solve(&m, tcp, YawSeed::Reference).unwrap();
/// let semi = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// assert!((exact.phi - semi.phi).abs() < 1e-13);
/// assert!(m.max_closure_error(exact.q, tcp, exact.phi) < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError::NotApplicable`] when the coupled arm's upper-arm joints are
/// not at one horizontal position; [`IkError::OutOfReach`],
/// [`IkError::NoYaw`], [`IkError::OtherAssembly`] or [`IkError::Singular`]
/// as the semi-numerical method; [`IkError::NonFinite`] for a non-finite TCP.
pub fn solve(m: &Manipulator, tcp: [f64; 3], seed: YawSeed) -> Result<IkSolution, IkError> {
    let tri = m
        .applicability()
        .triangular
        .map_err(|why| IkError::NotApplicable {
            method: "triangular",
            why,
        })?;
    check_tcp(m, tcp)?;
    let (cj, ck) = (&m.constraints[0], &m.constraints[1]);
    let rounding = ACOS_ROUNDING * m.scale * m.scale;
    // eq. (10) for both links
    let mut rho2 = [0.0; 2];
    for (n, c) in [cj, ck].into_iter().enumerate() {
        let vz = tcp[2] + c.dz;
        rho2[n] = c.l * c.l - vz * vz;
        if rho2[n] < -rounding {
            return Err(IkError::OutOfReach {
                arm: c.arm + 1,
                link: c.link + 1,
                shortfall: (vz.abs() - c.l).max(f64::MIN_POSITIVE),
            });
        }
    }
    let rho = rho2.map(|v| v.max(0.0).sqrt());
    let c_b = tri.c_b;
    let e = tri.e;
    let n = [-e[1], e[0]];
    // 1. Mu: distance ρ_j from Mp_j, ρ_k from Mp_k.
    let s = (rho2[0] - rho2[1] + c_b * c_b) / (2.0 * c_b);
    let h2 = rho2[0] - s * s;
    if h2 < -rounding {
        // The triangle U P_j P_k cannot close.
        let too_short = rho[0] + rho[1] < c_b;
        let (c, gap) = if too_short {
            let c = if rho[0] <= rho[1] { cj } else { ck };
            (c, c_b - rho[0] - rho[1])
        } else {
            let c = if rho[0] >= rho[1] { cj } else { ck };
            (c, (rho[0] - rho[1]).abs() - c_b)
        };
        return Err(IkError::OutOfReach {
            arm: c.arm + 1,
            link: c.link + 1,
            shortfall: gap.max(f64::MIN_POSITIVE),
        });
    }
    let h = h2.max(0.0).sqrt();
    let [mjx, mjy, _] = cj.m;
    let mu = [-1.0, 1.0].map(|sign| {
        [
            mjx + s * e[0] + sign * h * n[0],
            mjy + s * e[1] + sign * h * n[1],
        ]
    });
    // 2. U: distance a from the axis, |Mu| from the TCP.
    let a = cj.a;
    let r = (tcp[0] * tcp[0] + tcp[1] * tcp[1]).sqrt();
    let on_axis = !(r > f64::EPSILON * m.scale);
    let t = if on_axis {
        [1.0, 0.0]
    } else {
        [tcp[0] / r, tcp[1] / r]
    };
    let tn = [-t[1], t[0]];
    let mut candidates = [Candidate {
        cos_phi: 1.0,
        sin_phi: 0.0,
        cos_q: 1.0,
        sin_q: 0.0,
    }; 4];
    let mut count = 0;
    let mut gap = f64::INFINITY;
    let mut singular = false;
    let mut other_mode = false;
    for mu in mu {
        let c2 = mu[0] * mu[0] + mu[1] * mu[1];
        if on_axis {
            // U anywhere on the circle of radius a if |Mu| = a, else nowhere.
            singular |= (c2 - a * a).abs() <= rounding;
            gap = gap.min((c2.sqrt() - a).abs());
            continue;
        }
        let sp = (a * a - c2 + r * r) / (2.0 * r);
        let hp2 = a * a - sp * sp;
        if hp2 < -rounding {
            let c = c2.sqrt();
            gap = gap.min((r - a - c).max((a - c).abs() - r));
            continue;
        }
        let hp = hp2.max(0.0).sqrt();
        for sign in [-1.0, 1.0] {
            let u = [sp * t[0] + sign * hp * tn[0], sp * t[1] + sign * hp * tn[1]];
            // R(φ)·Mu = U − t, U = a·(cos(q + θ), sin(q + θ))
            let d = [u[0] - tcp[0], u[1] - tcp[1]];
            // |U − t| = |Mu| and |U| = a by construction
            let (norm, u_norm) = (c2, a);
            if !(norm > 0.0) {
                singular = true;
                continue;
            }
            let (cos_psi, sin_psi) = (u[0] / u_norm, u[1] / u_norm);
            let (cos_phi, sin_phi) = (
                (mu[0] * d[0] + mu[1] * d[1]) / norm,
                (mu[0] * d[1] - mu[1] * d[0]) / norm,
            );
            // The paper's sign condition, exactly: link j's working mode
            // (eq. 11), right ⇔ (U × P_j)_z > 0. Near an arm–link
            // singularity the candidate is left to `select`, which reports it.
            let pj = [
                tcp[0] + cos_phi * mjx - sin_phi * mjy,
                tcp[1] + sin_phi * mjx + cos_phi * mjy,
            ];
            let cross =
                (cos_psi * pj[1] - sin_psi * pj[0]) / (pj[0] * pj[0] + pj[1] * pj[1]).sqrt();
            if cross.abs() >= ARM_LINK_SINGULAR && (cross > 0.0) != (cj.mode == WorkingMode::Right)
            {
                other_mode = true;
                continue;
            }
            candidates[count] = Candidate {
                cos_phi,
                sin_phi,
                cos_q: cos_psi * cj.cos_theta + sin_psi * cj.sin_theta,
                sin_q: sin_psi * cj.cos_theta - cos_psi * cj.sin_theta,
            };
            count += 1;
        }
    }
    if count == 0 && singular {
        return Err(IkError::Singular(Singularity::YawRootsMerge { slope: 0.0 }));
    }
    if count == 0 && other_mode {
        return Err(IkError::NoYaw { arm: cj.arm + 1 });
    }
    if count == 0 {
        return Err(IkError::OutOfReach {
            arm: cj.arm + 1,
            link: cj.link + 1,
            shortfall: gap.max(f64::MIN_POSITIVE),
        });
    }
    select(m, tcp, &candidates[..count], seed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_semi_numerical_on_the_triangular_presets() {
        crate::ik::test_support::agrees_with_semi_numerical(
            &[
                "tau-triangular",
                "symmetric-triangular",
                "triangular-411-a",
                "triangular-411-b",
            ],
            [0.6, 0.2, -0.05],
            0.05,
            30,
            solve,
        );
    }

    #[test]
    fn the_tcp_on_the_axis_is_singular() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let err = solve(&m, [0.0, 0.0, 0.0], YawSeed::Reference).unwrap_err();
        assert!(matches!(
            err,
            IkError::Singular(_) | IkError::OutOfReach { .. }
        ));
    }
}
