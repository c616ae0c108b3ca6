//! Completing an IK solution: the checks every method makes on a TCP first,
//! and, once φ and the coupled arm's angle are known, the other arms
//! (geometric sub-problem, eq. 10–12) and the assembly check (DESIGN §3).

use crate::formulas::arm;
use crate::formulas::determinant::det4;
use crate::formulas::length_equation::LinkConstants;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::{Singularity, ARM_LINK_SINGULAR, DIRECT_SINGULAR};
use crate::model::solution::IkSolution;

/// Checks that a TCP is finite.
pub(crate) fn check_finite(tcp: [f64; 3]) -> Result<(), IkError> {
    for (v, coordinate) in tcp.iter().zip(["x", "y", "z"]) {
        if !v.is_finite() {
            return Err(IkError::NonFinite { coordinate });
        }
    }
    Ok(())
}

/// Checks that a TCP is finite and within the crude reach of every
/// independent link: `|P_xy| ≤ a + l` with `|P_xy − TCP_xy| = |Mp_xy|`,
/// and `|p_z − h| ≤ l`. Poses far outside (1e300, say) are out of reach at
/// once, before any formula could overflow.
pub(crate) fn check_tcp(m: &Manipulator, tcp: [f64; 3]) -> Result<(), IkError> {
    check_finite(tcp)?;
    let r = (tcp[0] * tcp[0] + tcp[1] * tcp[1]).sqrt();
    for c in &m.constraints {
        let horizontal = r - c.reach;
        let vertical = (tcp[2] + c.dz).abs() - c.l;
        let shortfall = horizontal.max(vertical);
        if shortfall > 0.0 {
            return Err(IkError::OutOfReach {
                arm: c.arm + 1,
                link: c.link + 1,
                shortfall,
            });
        }
    }
    Ok(())
}

/// The arm direction `(cos ψ, sin ψ)`, `ψ = q + θ`, of a link's working mode
/// for its platform joint `p`: eq. (10)–(12) in vector form, without
/// trigonometric calls (`q_m` and `q_d` enter only through their cosines
/// and sines).
#[inline]
pub(crate) fn arm_direction(
    constraint: &LinkConstants,
    p: [f64; 3],
    vertical: f64,
    scale: f64,
) -> Result<(f64, f64), IkError> {
    let r2 = p[0] * p[0] + p[1] * p[1];
    let r = r2.sqrt();
    let (a, l) = (constraint.a, constraint.l);
    let error = |sin_qd: f64| {
        IkError::Singular(Singularity::ArmLinkCollinear {
            arm: constraint.arm + 1,
            link: constraint.link + 1,
            sin_qd,
        })
    };
    if !(r > f64::EPSILON * scale) {
        let c_a = r2 + vertical * vertical + a * a - l * l;
        return Err(if c_a.abs() <= arm::ACOS_ROUNDING * scale * scale {
            error(0.0)
        } else {
            IkError::OutOfReach {
                arm: constraint.arm + 1,
                link: constraint.link + 1,
                shortfall: arm::shortfall_of(a, l, r, vertical).max(f64::MIN_POSITIVE),
            }
        });
    }
    // eq. (12): cos q_d = (r² + a² − l_proj²) / (2 a r), l_proj² from eq. (10)
    let cos_qd = (r2 + vertical * vertical + a * a - l * l) / (2.0 * a * r);
    let cos_qd = if cos_qd.abs() <= 1.0 {
        cos_qd
    } else if cos_qd.abs() <= 1.0 + arm::ACOS_ROUNDING {
        cos_qd.signum()
    } else {
        return Err(IkError::OutOfReach {
            arm: constraint.arm + 1,
            link: constraint.link + 1,
            shortfall: arm::shortfall_of(a, l, r, vertical).max(f64::MIN_POSITIVE),
        });
    };
    let sin_qd = (1.0 - cos_qd * cos_qd).max(0.0).sqrt();
    if sin_qd < ARM_LINK_SINGULAR {
        return Err(error(sin_qd));
    }
    let (cm, sm) = (p[0] / r, p[1] / r);
    // eq. (11): right ψ = q_m − q_d, left ψ = q_m + q_d
    Ok(match constraint.mode {
        WorkingMode::Right => (cm * cos_qd + sm * sin_qd, sm * cos_qd - cm * sin_qd),
        WorkingMode::Left => (cm * cos_qd - sm * sin_qd, sm * cos_qd + cm * sin_qd),
    })
}

/// With φ and the coupled arm's angle known (with their cosines and sines),
/// solves the two other arms (geometric sub-problem, eq. 10–12, in vector
/// form: [`arm_direction`]) in their working modes and checks the assembly
/// (the forward Jacobian's sign, DESIGN §3).
pub(crate) fn complete_at(
    m: &Manipulator,
    tcp: [f64; 3],
    phi: f64,
    cos_phi: f64,
    sin_phi: f64,
    cos_q: f64,
    sin_q: f64,
) -> Result<IkSolution, IkError> {
    // Rows of the forward Jacobian (fk::residuals), from the joints.
    let mut rows = [[0.0; 4]; 4];
    let mut q = [0.0; 3];
    for (row, constraint) in m.constraints.iter().enumerate() {
        let p = constraint.platform_joint(tcp, cos_phi, sin_phi);
        let vertical = tcp[2] + constraint.dz;
        let (cp, sp) = if row < 2 {
            let (ct, st) = (constraint.cos_theta, constraint.sin_theta);
            (cos_q * ct - sin_q * st, sin_q * ct + cos_q * st)
        } else {
            let (cp, sp) = arm_direction(constraint, p, vertical, m.scale)?;
            let (ct, st) = (constraint.cos_theta, constraint.sin_theta);
            // q = ψ − θ
            q[constraint.arm] = arm::wrap((sp * ct - cp * st).atan2(cp * ct + sp * st));
            (cp, sp)
        };
        let d = [p[0] - constraint.a * cp, p[1] - constraint.a * sp, vertical];
        let (rx, ry) = (p[0] - tcp[0], p[1] - tcp[1]);
        let inv_l = 1.0 / constraint.l;
        rows[row] = [
            d[0] * inv_l,
            d[1] * inv_l,
            d[2] * inv_l,
            (d[1] * rx - d[0] * ry) * inv_l / m.scale,
        ];
    }
    q[m.constraints[0].arm] = arm::wrap(sin_q.atan2(cos_q));
    let det = det4(&rows);
    if !(det.abs() >= DIRECT_SINGULAR) {
        return Err(IkError::Singular(Singularity::Direct { det: det.abs() }));
    }
    if (det > 0.0) != m.assembly {
        return Err(IkError::OtherAssembly);
    }
    Ok(IkSolution {
        q,
        phi: arm::wrap(phi),
    })
}

/// Whether [`complete_at`] at this root ends in [`IkError::OtherAssembly`]
/// with margins that no rounding-level change of the root can cross: each
/// other arm reaches in its working mode with `|sin q_d| ≥ margin` (so
/// neither out of reach nor at an arm–link singularity, whose threshold is
/// [`ARM_LINK_SINGULAR`]), and the forward Jacobian's determinant is at
/// least `margin` away from zero (its threshold [`DIRECT_SINGULAR`]) with
/// the sign of the other assembly. A copy of the root 1e-12 rad away moves
/// these by about 1e-12, so its completion ends in the same error.
///
/// The same formulas as [`complete_at`] (the arm directions by
/// [`arm_direction`], the rows and [`det4`]), kept apart so that the IK's
/// hot path pays nothing for them.
pub(crate) fn robustly_other_assembly(
    m: &Manipulator,
    tcp: [f64; 3],
    [cos_phi, sin_phi]: [f64; 2],
    [cos_q, sin_q]: [f64; 2],
    margin: f64,
) -> bool {
    let mut rows = [[0.0; 4]; 4];
    for (row, constraint) in m.constraints.iter().enumerate() {
        let p = constraint.platform_joint(tcp, cos_phi, sin_phi);
        let vertical = tcp[2] + constraint.dz;
        let (cp, sp) = if row < 2 {
            let (ct, st) = (constraint.cos_theta, constraint.sin_theta);
            (cos_q * ct - sin_q * st, sin_q * ct + cos_q * st)
        } else {
            let (a, l) = (constraint.a, constraint.l);
            let r2 = p[0] * p[0] + p[1] * p[1];
            let cos_qd = (r2 + vertical * vertical + a * a - l * l) / (2.0 * a * r2.sqrt());
            // NaN (r = 0) fails too
            if !(1.0 - cos_qd * cos_qd >= margin * margin) {
                return false;
            }
            match arm_direction(constraint, p, vertical, m.scale) {
                Ok(direction) => direction,
                Err(_) => return false,
            }
        };
        let d = [p[0] - constraint.a * cp, p[1] - constraint.a * sp, vertical];
        let (rx, ry) = (p[0] - tcp[0], p[1] - tcp[1]);
        let inv_l = 1.0 / constraint.l;
        rows[row] = [
            d[0] * inv_l,
            d[1] * inv_l,
            d[2] * inv_l,
            (d[1] * rx - d[0] * ry) * inv_l / m.scale,
        ];
    }
    let det = det4(&rows);
    det.abs() >= margin.max(DIRECT_SINGULAR) && (det > 0.0) != m.assembly
}
