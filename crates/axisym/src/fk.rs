//! Forward kinematics: arm angles q1, q2, q3 give the TCP position and the
//! yaw φ.
//!
//! Newton on the four independent length equations in (x, y, z, φ), seeded
//! from home or from the previous pose. The result must lie on home's
//! assembly branch (every link in its arm's working mode, home's yaw branch,
//! DESIGN §3); when plain Newton lands elsewhere, continuation from home in
//! joint space takes over.
//!
//! # Bounded cost
//!
//! Newton follows the assembly sheet of a start configuration along the
//! straight joint-space line to the target, in steps of at most
//! [`MAX_JOINT_STEP`] rad, each of at most [`NEWTON_ITERATIONS`] iterations.
//! The starts are the seed (when one is given) and the three assembled
//! configurations nearest in joint space up to a rotation about the axis,
//! under which the manipulator is symmetric (a few hundred are computed on
//! home's branch when the manipulator is built). Worst case 4 starts ×
//! ⌈π / 0.05⌉ = 63 steps × 16 iterations; a path step or a pose near an
//! anchor takes one step of 3–5 iterations.

use crate::arm::wrap;
use crate::error::FkError;
use crate::ik::{judge, Coupled, Verdict};
use crate::model::Manipulator;
use nalgebra::{Matrix4, Vector4};

/// Below this |det| of the scaled forward Jacobian (rows: unit link
/// directions, yaw column divided by the scale) a configuration is reported
/// as a direct singularity.
pub const DIRECT_SINGULAR: f64 = 1e-9;

/// Largest joint-space step (rad) of the continuation.
pub const MAX_JOINT_STEP: f64 = 0.05;

/// Newton steps per solve.
pub const NEWTON_ITERATIONS: usize = 16;

/// One solution of the forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FkSolution {
    /// TCP position in F (m).
    pub tcp: [f64; 3],
    /// Platform yaw φ (rad, wrapped to (−π, π]).
    pub phi: f64,
}

/// Where the forward-kinematics search starts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum FkSeed {
    /// The home configuration.
    #[default]
    Home,
    /// A nearby known configuration, e.g. the previous one on a path: its
    /// arm angles and pose.
    Near {
        /// The arm angles of the known configuration.
        q: [f64; 3],
        /// Its pose.
        pose: FkSolution,
    },
}

/// Solves the forward kinematics of one set of arm angles.
///
/// ```
/// use axisym::fk::{self, FkSeed};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// let ik = axisym::ik::solve(&m, [1.1, 0.3, -0.1]).unwrap();
/// let back = fk::solve(&m, ik.q, FkSeed::Home).unwrap();
/// assert!((back.tcp[0] - 1.1).abs() < 1e-9 && (back.tcp[1] - 0.3).abs() < 1e-9);
/// ```
///
/// # Errors
///
/// [`FkError::NonFinite`] for a non-finite angle, [`FkError::NoAssembly`]
/// when no assembly on home's branch is found, [`FkError::Singular`] at a
/// singularity.
pub fn solve(m: &Manipulator, q: [f64; 3], seed: FkSeed) -> Result<FkSolution, FkError> {
    for (i, v) in q.iter().enumerate() {
        if !v.is_finite() {
            return Err(FkError::NonFinite { arm: i + 1 });
        }
    }
    // Starting configurations: the seed (when given), then the three
    // assembled anchors nearest in joint space up to a rotation about the
    // axis, under which the manipulator is symmetric.
    let mut starts = [(
        f64::INFINITY,
        [0.0; 3],
        FkSolution {
            tcp: [0.0; 3],
            phi: 0.0,
        },
    ); 4];
    if let FkSeed::Near { q: q0, pose } = seed {
        if pose.tcp.iter().chain(&q0).all(|v| v.is_finite()) && pose.phi.is_finite() {
            starts[0] = (0.0, q0, pose);
        }
    }
    let mut nearest = [(f64::INFINITY, 0usize, 0.0f64); 3];
    for (i, anchor) in m.anchors.iter().enumerate() {
        let d = [
            wrap(q[0] - anchor.q[0]),
            wrap(q[1] - anchor.q[1]),
            wrap(q[2] - anchor.q[2]),
        ];
        // the rotation that best aligns the anchor: the mean offset
        let alpha = d[0] + (wrap(d[1] - d[0]) + wrap(d[2] - d[0])) / 3.0;
        let distance = d
            .iter()
            .map(|di| wrap(di - alpha).abs())
            .fold(0.0, f64::max);
        if distance < nearest[2].0 {
            nearest[2] = (distance, i, alpha);
            nearest.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
    }
    for (slot, &(distance, index, alpha)) in starts[1..].iter_mut().zip(&nearest) {
        if distance.is_finite() {
            let anchor = m.anchors[index];
            let (sa, ca) = alpha.sin_cos();
            *slot = (
                distance,
                [
                    anchor.q[0] + alpha,
                    anchor.q[1] + alpha,
                    anchor.q[2] + alpha,
                ],
                FkSolution {
                    tcp: [
                        ca * anchor.tcp[0] - sa * anchor.tcp[1],
                        sa * anchor.tcp[0] + ca * anchor.tcp[1],
                        anchor.tcp[2],
                    ],
                    phi: anchor.phi + alpha,
                },
            );
        }
    }
    let mut worst = f64::INFINITY;
    for &(distance, q0, start) in &starts {
        if !distance.is_finite() {
            continue;
        }
        // Continuation along the straight joint-space line from the start,
        // in steps of at most MAX_JOINT_STEP, so that Newton follows the
        // start's assembly sheet.
        let dq = [wrap(q[0] - q0[0]), wrap(q[1] - q0[1]), wrap(q[2] - q0[2])];
        let largest = dq.iter().fold(0.0_f64, |acc, d| acc.max(d.abs()));
        let steps = ((largest / MAX_JOINT_STEP).ceil() as usize).max(1);
        let mut current = start;
        let mut reached = true;
        for n in 1..=steps {
            let t = n as f64 / steps as f64;
            let qt = [q0[0] + t * dq[0], q0[1] + t * dq[1], q0[2] + t * dq[2]];
            match newton(m, qt, current) {
                Ok(sol) => current = sol,
                Err(residual) => {
                    worst = worst.min(residual);
                    reached = false;
                    break;
                }
            }
        }
        if reached {
            match branch(m, q, &current) {
                Ok(true) => return finish(current),
                Ok(false) => {}
                Err(e) => return Err(e),
            }
        }
    }
    Err(FkError::NoAssembly {
        residual: if worst.is_finite() { worst } else { m.scale },
    })
}

fn finish(sol: FkSolution) -> Result<FkSolution, FkError> {
    Ok(FkSolution {
        tcp: sol.tcp,
        phi: wrap(sol.phi),
    })
}

/// Whether a converged assembly is on home's branch.
fn branch(m: &Manipulator, q: [f64; 3], sol: &FkSolution) -> Result<bool, FkError> {
    let (s, c) = sol.phi.sin_cos();
    for constraint in &m.constraints[2..] {
        let eq = constraint.equation(sol.tcp).at(c, s);
        let (sq, cq) = q[constraint.arm].sin_cos();
        let g_q = eq.g_q(sq, cq);
        let right = g_q < 0.0;
        if right != (constraint.mode == crate::WorkingMode::Right) {
            return Ok(false);
        }
    }
    let coupled = Coupled::new(&m.constraints, sol.tcp);
    let (sq, cq) = q[m.constraints[0].arm].sin_cos();
    let root = coupled.classify(c, s, sq, cq);
    match judge(m, &root) {
        Verdict::Valid => {
            let (_, jac) = residuals(m, q, sol.tcp, sol.phi);
            let det = jac.determinant();
            if det.abs() < DIRECT_SINGULAR {
                return Err(FkError::Singular(crate::Singularity::Direct {
                    det: det.abs(),
                }));
            }
            Ok((det > 0.0) == m.assembly)
        }
        Verdict::Singular(s) => Err(FkError::Singular(s)),
        Verdict::Other => Ok(false),
    }
}

/// The four length residuals `(|P − U|² − l²)/(2l)` (m) and their Jacobian
/// with respect to (x, y, z, φ), the yaw column divided by the scale.
pub(crate) fn residuals(
    m: &Manipulator,
    q: [f64; 3],
    tcp: [f64; 3],
    phi: f64,
) -> (Vector4<f64>, Matrix4<f64>) {
    let (s, c) = phi.sin_cos();
    let mut r = Vector4::zeros();
    let mut jac = Matrix4::zeros();
    for (row, constraint) in m.constraints.iter().enumerate() {
        let [mx, my, _] = constraint.m;
        let rx = c * mx - s * my;
        let ry = s * mx + c * my;
        let psi = q[constraint.arm] + constraint.theta;
        let (sp, cp) = psi.sin_cos();
        let d = [
            tcp[0] + rx - constraint.a * cp,
            tcp[1] + ry - constraint.a * sp,
            tcp[2] + constraint.dz,
        ];
        let l = constraint.l;
        r[row] = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - l * l) / (2.0 * l);
        jac[(row, 0)] = d[0] / l;
        jac[(row, 1)] = d[1] / l;
        jac[(row, 2)] = d[2] / l;
        jac[(row, 3)] = (d[0] * -ry + d[1] * rx) / (l * m.scale);
    }
    (r, jac)
}

/// Newton on the four length equations; `Err(residual)` if it does not converge.
fn newton(m: &Manipulator, q: [f64; 3], start: FkSolution) -> Result<FkSolution, f64> {
    let mut v = Vector4::new(start.tcp[0], start.tcp[1], start.tcp[2], start.phi);
    let scale = m.scale;
    let mut residual = f64::INFINITY;
    for _ in 0..NEWTON_ITERATIONS {
        let (r, mut jac) = residuals(m, q, [v[0], v[1], v[2]], v[3]);
        // unscale the yaw column for the step
        for row in 0..4 {
            jac[(row, 3)] *= scale;
        }
        residual = r.amax();
        if !residual.is_finite() {
            return Err(f64::INFINITY);
        }
        let Some(delta) = jac.lu().solve(&(-r)) else {
            return Err(residual);
        };
        // Limit the step: a tenth of the scale in position, 0.3 rad in yaw.
        let norm = delta.fixed_rows::<3>(0).norm() / (0.1 * scale) + delta[3].abs() / 0.3;
        let delta = if norm > 1.0 { delta / norm } else { delta };
        v += delta;
        if residual <= 1e-13 * scale && delta.norm() <= 1e-12 * scale {
            return Ok(FkSolution {
                tcp: [v[0], v[1], v[2]],
                phi: v[3],
            });
        }
    }
    if residual <= 1e-11 * scale {
        return Ok(FkSolution {
            tcp: [v[0], v[1], v[2]],
            phi: v[3],
        });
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
