//! Forward kinematics: arm angles q1, q2, q3 give the TCP position and the
//! yaw φ.
//!
//! [`solve_all`] finds every assembly of the platform by elimination (one
//! trigonometric polynomial in φ, every real root: [`all`]), with no seed,
//! and proves that none exists when there is none. [`solve`] returns the
//! one on home's assembly (every link in its arm's working mode, home's yaw
//! branch and home's sign of the forward Jacobian's determinant, DESIGN §3):
//!
//! * with a seed near the target ([`FkSeed::Near`], e.g. the previous pose
//!   of a path, [`PathFk`]), Newton on the four independent length
//!   equations from the seed, followed along the straight joint-space line
//!   in steps of at most [`MAX_JOINT_STEP`] rad; its result is kept when it
//!   settles on home's assembly;
//! * otherwise (a cold call, [`FkSeed::Home`], or a Newton that does not
//!   settle there) [`solve_all`], and of its solutions on home's assembly
//!   the one nearest the seed pose if the seed is within one step of `q`,
//!   else the one that joint-space continuation reaches from the configuration
//!   tabulated on home's branch nearest in joint space (up to a rotation
//!   about the axis). There is usually exactly one: the invariants that define home's
//!   assembly are local, so a region separated from home by two
//!   singularities of one kind can satisfy them too.
//!
//! Statuses ([`FkError::status`]): `ok`; `unreachable` when no assembly
//! exists ([`FkError::Unreachable`], proven); `other-assembly` when
//! assemblies exist but none is home's ([`FkError::OtherAssembly`],
//! `fk --all` lists them); `singular` when the assembly in home's modes is
//! at a singularity. `no-convergence` does not occur: no iteration decides
//! existence.
//!
//! # Bounded cost
//!
//! [`solve_all`]: the eliminated equation from 9 samples (or its closed
//! form in the level case), its roots in closed form (level case) or on a
//! fixed 32-point grid with bounded halving, at most 8 roots × 2 TCPs each
//! polished by at most 8 Newton steps. The seeded Newton: ⌈π / 0.05⌉ = 63 steps × 16
//! iterations at worst; a path step takes one step of 3–5 iterations.

pub mod all;
pub(crate) mod elimination;

pub use all::{solve_all, FkSolutions};

pub use crate::model::singularity::DIRECT_SINGULAR;
pub use crate::model::solution::{FkSeed, FkSolution};

use crate::formulas::arm::wrap;
use crate::formulas::coupled::Coupled;
use crate::formulas::determinant::det4;
use crate::manipulator::seed_table::Anchor;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::FkError;
use crate::model::link::WorkingMode;
use crate::model::singularity::Singularity;
use crate::solvers::branch::{judge, Verdict};
use nalgebra::{Matrix4, Vector4};

/// Largest joint-space step (rad) of the continuation.
pub const MAX_JOINT_STEP: f64 = 0.05;

/// Newton steps per solve.
pub const NEWTON_ITERATIONS: usize = 16;

/// Solves the forward kinematics of one set of arm angles: the assembly on
/// home's branch (see the [module documentation](self)).
///
/// ```
/// use axisym::fk::{self, FkSeed};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let ik = axisym::ik::solve(&m, [1.1, 0.3, -0.1]).unwrap();
/// let back = fk::solve(&m, ik.q, FkSeed::Home).unwrap();
/// assert!((back.tcp[0] - 1.1).abs() < 1e-9 && (back.tcp[1] - 0.3).abs() < 1e-9);
/// // no platform pose closes the links at q = 0: proven unreachable
/// let e = fk::solve(&m, [0.0; 3], FkSeed::Home).unwrap_err();
/// assert_eq!(e.status(), "unreachable");
/// ```
///
/// # Errors
///
/// [`FkError::NonFinite`] for a non-finite angle, [`FkError::Unreachable`]
/// when no assembly exists, [`FkError::OtherAssembly`] when assemblies
/// exist but none on home's branch, [`FkError::Singular`] when the assembly
/// in home's working modes is at a singularity (or the platform moves with
/// the arms locked).
pub fn solve(m: &Manipulator, q: [f64; 3], seed: FkSeed) -> Result<FkSolution, FkError> {
    for (i, v) in q.iter().enumerate() {
        if !v.is_finite() {
            return Err(FkError::NonFinite { arm: i + 1 });
        }
    }
    // The seed first, when given: kept if Newton settles on home's assembly.
    let mut reference = None;
    if let FkSeed::Near { q: q0, pose } = seed {
        if pose.tcp.iter().chain(&q0).all(|v| v.is_finite()) && pose.phi.is_finite() {
            let mut worst = f64::INFINITY;
            if let Some(Ok(sol)) = follow(m, q, q0, pose, &mut worst) {
                return Ok(sol);
            }
            // A seed within one continuation step of `q` says which of
            // several solutions is meant; one further away does not (after
            // a jump, the solution nearest the previous pose can be any).
            let jump = (0..3).map(|i| wrap(q[i] - q0[i]).abs()).fold(0.0, f64::max);
            if jump <= MAX_JOINT_STEP {
                reference = Some(pose);
            }
        }
    }
    // Only the solutions that can be home's are classified; without one,
    // every assembly, for the status (other-assembly, singular, unreachable).
    let mut candidates = FkSolutions::new();
    all::solve_home_candidates(m, q, &mut candidates)?;
    if candidates.home().is_some() {
        return pick(m, q, &candidates, reference);
    }
    let all = solve_all(m, q)?;
    pick(m, q, &all, reference)
}

/// Home's assembly among all solutions: when there are several, the one
/// nearest `reference` (a seed pose within one continuation step of `q`),
/// else the one that joint-space continuation from the configuration
/// tabulated on home's branch nearest `q` reaches (or, if it reaches none,
/// the one nearest that configuration). The status when there is none.
fn pick(
    m: &Manipulator,
    q: [f64; 3],
    all: &FkSolutions,
    reference: Option<FkSolution>,
) -> Result<FkSolution, FkError> {
    let homes = all
        .iter()
        .filter(|s| s.assembly == all::Assembly::Home)
        .count();
    if homes == 1 {
        if let Some(s) = all.home() {
            return Ok(s.pose());
        }
    }
    if homes > 1 {
        // The sheet that joint-space continuation from the nearest
        // tabulated configuration of home's branch reaches, or failing that
        // the tabulated pose itself.
        let near = reference.or_else(|| {
            nearest_anchor(m, q).map(|(q0, start)| {
                let mut worst = f64::INFINITY;
                match follow(m, q, q0, start, &mut worst) {
                    Some(Ok(reached)) => reached,
                    _ => start,
                }
            })
        });
        let distance = |s: &all::Solution| match near {
            Some(r) => {
                let dt = (0..3).map(|k| (s.tcp[k] - r.tcp[k]).powi(2)).sum::<f64>();
                dt.sqrt() / m.scale + wrap(s.phi - r.phi).abs()
            }
            None => 0.0,
        };
        let best = all
            .iter()
            .filter(|s| s.assembly == all::Assembly::Home)
            .min_by(|a, b| distance(a).total_cmp(&distance(b)));
        if let Some(s) = best {
            return Ok(s.pose());
        }
    }
    // A singular assembly in home's working modes: home's assembly at (or
    // next to) a singularity.
    if let Some(s) = all
        .iter()
        .find(|s| s.assembly == all::Assembly::Singular && s.declared_modes(m))
    {
        if let Some(singularity) = s.singularity {
            return Err(FkError::Singular(singularity));
        }
    }
    if all.is_empty() {
        Err(FkError::Unreachable)
    } else {
        Err(FkError::OtherAssembly { count: all.len() })
    }
}

/// The configuration tabulated on home's branch nearest `q` in joint space,
/// up to a rotation about the axis (under which the manipulator is
/// symmetric), rotated onto `q`: its arm angles and pose.
fn nearest_anchor(m: &Manipulator, q: [f64; 3]) -> Option<([f64; 3], FkSolution)> {
    // Rotation-free form: with δ_i = wrap((q_i − q_0) − (a_i − a_0)) (δ_0 = 0)
    // and their mean offset μ = (δ_1 + δ_2)/3, the anchor rotated by
    // α = wrap(q_0 − a_0) + μ is max_i |wrap(δ_i − μ)| away from q.
    let (q1, q2) = (q[1] - q[0], q[2] - q[0]);
    let mut nearest: Option<(f64, &Anchor, f64)> = None;
    for anchor in m.table.anchors() {
        let d1 = wrap(q1 - (anchor.q[1] - anchor.q[0]));
        let d2 = wrap(q2 - (anchor.q[2] - anchor.q[0]));
        // |μ| ≤ 2π/3: no wrap needed for it
        let mean = (d1 + d2) / 3.0;
        let distance = mean
            .abs()
            .max(wrap(d1 - mean).abs())
            .max(wrap(d2 - mean).abs());
        if nearest.is_none_or(|(best, _, _)| distance < best) {
            nearest = Some((distance, anchor, mean));
        }
    }
    let (_, &anchor, mean) = nearest?;
    let alpha = wrap(q[0] - anchor.q[0]) + mean;
    let (sa, ca) = alpha.sin_cos();
    let rotated = anchor.q.map(|qi| qi + alpha);
    Some((
        rotated,
        FkSolution {
            tcp: [
                ca * anchor.tcp[0] - sa * anchor.tcp[1],
                sa * anchor.tcp[0] + ca * anchor.tcp[1],
                anchor.tcp[2],
            ],
            phi: anchor.phi + alpha,
        },
    ))
}

/// Continuation along the straight joint-space line from a start
/// configuration `(q0, start)` to `q`, in steps of at most
/// [`MAX_JOINT_STEP`], so that Newton follows the start's assembly sheet.
/// `None` if it does not get there on home's branch.
fn follow(
    m: &Manipulator,
    q: [f64; 3],
    q0: [f64; 3],
    start: FkSolution,
    worst: &mut f64,
) -> Option<Result<FkSolution, FkError>> {
    let dq = [wrap(q[0] - q0[0]), wrap(q[1] - q0[1]), wrap(q[2] - q0[2])];
    let largest = dq.iter().fold(0.0_f64, |acc, d| acc.max(d.abs()));
    let steps = ((largest / MAX_JOINT_STEP).ceil() as usize).max(1);
    let mut current = (start, [[0.0; 4]; 4]);
    for n in 1..=steps {
        let qt = if n == steps {
            q
        } else {
            let t = n as f64 / steps as f64;
            [q0[0] + t * dq[0], q0[1] + t * dq[1], q0[2] + t * dq[2]]
        };
        match newton(m, qt, current.0) {
            Ok(sol) => current = sol,
            Err(residual) => {
                *worst = worst.min(residual);
                return None;
            }
        }
    }
    match branch(m, q, &current.0, &current.1) {
        Ok(true) => Some(finish(current.0)),
        Ok(false) => None,
        Err(e) => Some(Err(e)),
    }
}

fn finish(sol: FkSolution) -> Result<FkSolution, FkError> {
    Ok(FkSolution {
        tcp: sol.tcp,
        phi: wrap(sol.phi),
    })
}

/// Whether a converged assembly is on home's branch (`rows`: the scaled
/// forward Jacobian there).
fn branch(
    m: &Manipulator,
    q: [f64; 3],
    sol: &FkSolution,
    rows: &[[f64; 4]; 4],
) -> Result<bool, FkError> {
    let (s, c) = sol.phi.sin_cos();
    for constraint in &m.constraints[2..] {
        let (sq, cq) = q[constraint.arm].sin_cos();
        let g_q = constraint.g_q_at(sol.tcp, c, s, sq, cq);
        let right = g_q < 0.0;
        if right != (constraint.mode == WorkingMode::Right) {
            return Ok(false);
        }
    }
    let coupled = Coupled::new(&m.constraints, sol.tcp);
    let (sq, cq) = q[m.constraints[0].arm].sin_cos();
    let root = coupled.classify(c, s, sq, cq);
    match judge(m, &root) {
        Verdict::Valid => {
            let det = det4(rows);
            if det.abs() < DIRECT_SINGULAR {
                return Err(FkError::Singular(Singularity::Direct { det: det.abs() }));
            }
            Ok((det > 0.0) == m.assembly)
        }
        Verdict::Singular(s) => Err(FkError::Singular(s)),
        Verdict::Other => Ok(false),
    }
}

/// Newton on the four length equations; `Err(residual)` if it does not
/// converge. Returns the solution and the scaled Jacobian rows there (as
/// [`residuals`](crate::solvers::residuals::residuals) gives them).
fn newton(
    m: &Manipulator,
    q: [f64; 3],
    start: FkSolution,
) -> Result<(FkSolution, [[f64; 4]; 4]), f64> {
    let scale = m.scale;
    // The upper-arm joints do not move during the solve; at q + θ by the
    // angle sum, as the elimination and the closure check have them
    let arms = q.map(f64::sin_cos);
    let mut upper = [[0.0; 2]; 4];
    for (row, c) in m.constraints.iter().enumerate() {
        let (sq, cq) = arms[c.arm];
        let (cp, sp) = (
            cq * c.cos_theta - sq * c.sin_theta,
            sq * c.cos_theta + cq * c.sin_theta,
        );
        upper[row] = [c.a * cp, c.a * sp];
    }
    let mut v = [start.tcp[0], start.tcp[1], start.tcp[2], start.phi];
    let mut residual = f64::INFINITY;
    for iteration in 0..=NEWTON_ITERATIONS {
        let (s, c) = v[3].sin_cos();
        let mut r = Vector4::zeros();
        let mut jac = Matrix4::zeros();
        let mut rows = [[0.0; 4]; 4];
        residual = 0.0_f64;
        for (row, constraint) in m.constraints.iter().enumerate() {
            let [mx, my, _] = constraint.m;
            let (rx, ry) = (c * mx - s * my, s * mx + c * my);
            let d = [
                v[0] + rx - upper[row][0],
                v[1] + ry - upper[row][1],
                v[2] + constraint.dz,
            ];
            let l = constraint.l;
            let inv_l = 1.0 / l;
            r[row] = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - l * l) * 0.5 * inv_l;
            residual = residual.max(r[row].abs());
            let yaw = (d[1] * rx - d[0] * ry) * inv_l;
            rows[row] = [d[0] * inv_l, d[1] * inv_l, d[2] * inv_l, yaw / scale];
            jac[(row, 0)] = rows[row][0];
            jac[(row, 1)] = rows[row][1];
            jac[(row, 2)] = rows[row][2];
            jac[(row, 3)] = yaw;
        }
        if !residual.is_finite() {
            return Err(f64::INFINITY);
        }
        let Some(delta) = jac.lu().solve(&(-r)) else {
            return Err(residual);
        };
        if residual <= 1e-14 * scale {
            // Converged: the residual is at rounding level. Apply the last
            // correction, which an ill-conditioned Jacobian makes larger
            // than the residual, without another evaluation.
            let solution = FkSolution {
                tcp: [v[0] + delta[0], v[1] + delta[1], v[2] + delta[2]],
                phi: v[3] + delta[3],
            };
            return Ok((solution, rows));
        }
        if iteration == NEWTON_ITERATIONS {
            break;
        }
        // Limit the step: a tenth of the scale in position, 0.3 rad in yaw.
        let norm = delta.fixed_rows::<3>(0).norm() / (0.1 * scale) + delta[3].abs() / 0.3;
        let delta = if norm > 1.0 { delta / norm } else { delta };
        for (vi, di) in v.iter_mut().zip(delta.iter()) {
            *vi += di;
        }
        if iteration + 1 == NEWTON_ITERATIONS && residual <= 1e-11 * scale {
            // the last step from a nearly converged iterate: accept it below
            continue;
        }
    }
    Err(residual)
}

/// Forward kinematics along a path: each set of angles is seeded with the
/// previous pose; after a failure the next one starts again from home.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let mut path = axisym::fk::PathFk::new(&m);
/// let home = m.home();
/// let sol = path.solve(home.q).unwrap();
/// assert!((sol.phi - home.phi).abs() < 1e-12);
/// ```
#[derive(Debug, Clone)]
pub struct PathFk<'m> {
    manipulator: &'m Manipulator,
    previous: Option<([f64; 3], FkSolution)>,
}

impl<'m> PathFk<'m> {
    /// A tracker that starts from home.
    pub fn new(manipulator: &'m Manipulator) -> Self {
        PathFk {
            manipulator,
            previous: None,
        }
    }

    /// Solves the next set of angles of the path.
    ///
    /// # Errors
    ///
    /// As [`solve`]; the next call then restarts from home.
    pub fn solve(&mut self, q: [f64; 3]) -> Result<FkSolution, FkError> {
        let seed = self
            .previous
            .map_or(FkSeed::Home, |(q, pose)| FkSeed::Near { q, pose });
        let result = solve(self.manipulator, q, seed);
        self.previous = result.as_ref().ok().map(|pose| (q, *pose));
        result
    }
}
