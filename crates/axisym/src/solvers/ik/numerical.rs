//! The fully numerical baseline the paper's conclusion asks for (§VII):
//! Newton (Levenberg–Marquardt) on all four unknowns `(q1, q2, q3, φ)` and
//! the four independent length equations at once, with no use of the
//! problem's structure beyond the equations themselves.
//!
//! The unknowns are the three arm angles and the yaw; the equations are the
//! rows of the manipulator's four independent constraints (the coupled arm's
//! two links and one link of each other arm), each written as
//! `g/(2l) = (|P − U|² − l²)/(2l)` (m, about the length error). The
//! Jacobian is 4 × 4 and sparse (each row depends on its arm's angle and on
//! φ); each step is an LU solve on the stack.
//!
//! Seeded like the semi-numerical method: φ from the [`YawSeed`], every arm
//! angle from its sub-problem (eq. 11) at that φ in its working mode. The
//! converged point must pass the same checks as every other method: every
//! link in its arm's working mode, home's yaw branch (the sign of `df/dφ`,
//! see [`crate::ik`]) and home's assembly mode (the sign of the forward
//! Jacobian's determinant). When it does not, Newton restarts from the seed
//! turned by multiples of π/4.
//!
//! # Bounded cost
//!
//! At most [`STARTS`] starts of at most [`ITERATIONS`] steps, each with at
//! most [`BACKTRACKS`] retries with a larger damping.

use crate::formulas::arm::{self, wrap};
use crate::formulas::coupled::Coupled;
use crate::formulas::length_equation::LinkEquation;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::IkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::{Singularity, ARM_LINK_SINGULAR, DIRECT_SINGULAR};
use crate::model::solution::{IkSolution, YawSeed};
use crate::solvers::branch::{judge, Verdict};
use crate::solvers::completion::check_tcp;
use crate::solvers::residuals;
use nalgebra::{Matrix4, Vector4};

/// Steps per start.
pub const ITERATIONS: usize = 40;
/// Starts: the seed, then the seed ± π/4, ± π/2, ± 3π/4 and + π.
pub const STARTS: usize = 8;
/// Retries with a larger damping when a step does not decrease the residual.
pub const BACKTRACKS: usize = 12;
/// Largest change of any unknown in one step (rad).
pub const MAX_STEP: f64 = 0.5;

/// Solves one pose.
///
/// ```
/// use axisym::ik::{numerical, semi_numerical, YawSeed};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let tcp = [1.2, 0.5, 0.1];
/// let newton = numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// let semi = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
/// assert!((newton.phi - semi.phi).abs() < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError::NonFinite`] for a non-finite TCP; [`IkError::Singular`] when
/// a converged point is singular; [`IkError::OtherAssembly`] when every
/// converged point on home's yaw branch is in another assembly;
/// [`IkError::NoYaw`] when no start converges to a valid solution.
pub fn solve(m: &Manipulator, tcp: [f64; 3], seed: YawSeed) -> Result<IkSolution, IkError> {
    check_tcp(m, tcp)?;
    let equations = m.constraints.map(|c| c.equation(tcp));
    let phi0 = m.seed_yaw(seed, tcp);
    let quarter = core::f64::consts::FRAC_PI_4;
    let mut failure: Option<IkError> = None;
    for n in 0..STARTS {
        // 0, +1, −1, +2, −2, +3, −3, +4 quarter turns
        let k = n.div_ceil(2) as f64;
        let offset = if n % 2 == 1 { k } else { -k } * quarter;
        let start = start(m, tcp, phi0 + offset);
        let Some(v) = newton(m, &equations, start) else {
            continue;
        };
        match check(m, tcp, &equations, v) {
            Ok(sol) => return Ok(sol),
            Err(Some(e)) => {
                // keep the most informative failure: a singularity over another assembly
                if !matches!(failure, Some(IkError::Singular(_))) {
                    failure = Some(e);
                }
            }
            Err(None) => {}
        }
    }
    Err(failure.unwrap_or(IkError::NoYaw {
        arm: m.constraints[0].arm + 1,
    }))
}

/// The start `(q1, q2, q3, φ)`: every arm from its sub-problem at `phi` in
/// its working mode (or at right angles to its platform joint's direction
/// where that is out of reach).
fn start(m: &Manipulator, tcp: [f64; 3], phi: f64) -> Vector4<f64> {
    let (s, c) = phi.sin_cos();
    let mut v = Vector4::new(0.0, 0.0, 0.0, phi);
    for constraint in [&m.constraints[0], &m.constraints[2], &m.constraints[3]] {
        let link = &m.arms()[constraint.arm].links[constraint.link];
        let p = constraint.platform_joint(tcp, c, s);
        // out of reach: the arm at right angles to the joint's direction, on
        // its mode's side (pointing at the joint would be singular)
        let side = match constraint.mode {
            WorkingMode::Right => -core::f64::consts::FRAC_PI_2,
            WorkingMode::Left => core::f64::consts::FRAC_PI_2,
        };
        v[constraint.arm] = arm::geometric(link, p)
            .angle(constraint.mode)
            .unwrap_or(p[1].atan2(p[0]) + side - constraint.theta);
    }
    v
}

/// The residuals `g/(2l)` (m) of the four constraints and their Jacobian in
/// `(q1, q2, q3, φ)`.
fn residuals(
    m: &Manipulator,
    equations: &[LinkEquation; 4],
    v: &Vector4<f64>,
) -> (Vector4<f64>, Matrix4<f64>) {
    let (s, c) = v[3].sin_cos();
    let mut r = Vector4::zeros();
    let mut jac = Matrix4::zeros();
    for (row, (constraint, eq)) in m.constraints.iter().zip(equations).enumerate() {
        let (sq, cq) = v[constraint.arm].sin_cos();
        let k = 0.5 / constraint.l;
        let abc = eq.at(c, s);
        r[row] = k * abc.g(sq, cq);
        jac[(row, constraint.arm)] = k * abc.g_q(sq, cq);
        jac[(row, 3)] = k * eq.derivative_at(c, s).g(sq, cq);
    }
    (r, jac)
}

/// Levenberg–Marquardt from `v`: the step solves `(JᵀJ + λ·μ·I)·δ = −Jᵀr`
/// with μ the mean of `diag(JᵀJ)`; λ shrinks after a step that lowers
/// `|r|²` and grows (the step is retried) after one that does not, so the
/// iteration is Newton's near a solution and a gradient descent far from
/// it. `None` if it does not converge.
fn newton(
    m: &Manipulator,
    equations: &[LinkEquation; 4],
    mut v: Vector4<f64>,
) -> Option<Vector4<f64>> {
    let (mut r, mut jac) = residuals(m, equations, &v);
    let mut merit = r.norm_squared();
    let mut lambda = 1e-3;
    let mut last = false;
    for _ in 0..ITERATIONS {
        if !merit.is_finite() {
            return None;
        }
        if merit == 0.0 {
            return Some(v);
        }
        let jt = jac.transpose();
        let jtj = jt * jac;
        let g = jt * r;
        let mu = jtj.trace() / 4.0;
        let mut accepted = false;
        for _ in 0..BACKTRACKS {
            let mut a = jtj;
            for d in 0..4 {
                a[(d, d)] += lambda * mu;
            }
            let Some(delta) = a.lu().solve(&(-g)) else {
                lambda *= 4.0;
                continue;
            };
            let largest = delta.amax();
            if !largest.is_finite() {
                return None;
            }
            let step = if largest > MAX_STEP {
                delta * (MAX_STEP / largest)
            } else {
                delta
            };
            let next = v + step;
            let (r_next, jac_next) = residuals(m, equations, &next);
            let merit_next = r_next.norm_squared();
            if merit_next < merit || last {
                v = next;
                (r, jac, merit) = (r_next, jac_next, merit_next);
                lambda = (lambda / 3.0).max(1e-12);
                accepted = true;
                // Quadratic convergence: once the step is this small, one
                // more step reaches rounding level.
                if last {
                    return (r.amax() <= 1e-12 * m.scale).then_some(v);
                }
                last = step.amax() <= 1e-9;
                break;
            }
            lambda *= 4.0;
        }
        if !accepted {
            // no step lowers the residual: a minimum, converged or not
            break;
        }
    }
    (r.amax() <= 1e-12 * m.scale).then_some(v)
}

/// Checks a converged point against the arms' working modes, home's yaw
/// branch and home's assembly. `Err(None)`: another branch or mode, try the
/// next start.
fn check(
    m: &Manipulator,
    tcp: [f64; 3],
    equations: &[LinkEquation; 4],
    v: Vector4<f64>,
) -> Result<IkSolution, Option<IkError>> {
    let q = [v[0], v[1], v[2]];
    let phi = v[3];
    let (s, c) = phi.sin_cos();
    for (constraint, eq) in m.constraints[2..].iter().zip(&equations[2..]) {
        let (sq, cq) = q[constraint.arm].sin_cos();
        let abc = eq.at(c, s);
        let g_q = abc.g_q(sq, cq);
        let two_a_r = abc.two_a_r();
        let sin_qd = if two_a_r > 0.0 {
            (g_q / two_a_r).abs()
        } else {
            0.0
        };
        if sin_qd < ARM_LINK_SINGULAR {
            return Err(Some(IkError::Singular(Singularity::ArmLinkCollinear {
                arm: constraint.arm + 1,
                link: constraint.link + 1,
                sin_qd,
            })));
        }
        let mode = if g_q < 0.0 {
            WorkingMode::Right
        } else {
            WorkingMode::Left
        };
        if mode != constraint.mode {
            return Err(None);
        }
    }
    let coupled = Coupled::new(&m.constraints, tcp);
    let (sq, cq) = q[m.constraints[0].arm].sin_cos();
    match judge(m, &coupled.classify(c, s, sq, cq)) {
        Verdict::Valid => {}
        Verdict::Singular(s) => return Err(Some(IkError::Singular(s))),
        Verdict::Other => return Err(None),
    }
    let (_, jac) = residuals::residuals(m, q, tcp, phi);
    let det = jac.determinant();
    if !(det.abs() >= DIRECT_SINGULAR) {
        return Err(Some(IkError::Singular(Singularity::Direct {
            det: det.abs(),
        })));
    }
    if (det > 0.0) != m.assembly {
        return Err(Some(IkError::OtherAssembly));
    }
    Ok(IkSolution {
        q: q.map(wrap),
        phi: wrap(phi),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn agrees_with_semi_numerical_on_every_preset() {
        let names: Vec<&str> = crate::presets::names().collect();
        crate::ik::test_support::agrees_with_semi_numerical(
            &names,
            [0.6, -0.15, 0.1],
            0.1,
            15,
            solve,
        );
    }

    #[test]
    fn unreachable_poses_fail_cleanly() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let err = solve(&m, [9.0, 0.0, 0.0], YawSeed::Reference).unwrap_err();
        assert_eq!(err.status(), "unreachable");
        let err = solve(&m, [f64::NAN, 0.0, 0.0], YawSeed::Reference).unwrap_err();
        assert_eq!(err.status(), "invalid");
    }
}
