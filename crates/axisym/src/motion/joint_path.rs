//! The path through the kinematics: on a grid of `s`, the IK (by
//! continuation, on the robot's branch) and the exact joint derivatives
//! `q'(s)`, `q''(s)` of [`crate::analysis::path_derivatives`]; the grid
//! chosen from the path's curvature and refined where the joint path bends.

use super::error::MotionError;
use super::path::Path;
use crate::analysis::{path_derivatives, Configuration};
use crate::ik::PathIk;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use alloc::vec::Vec;

/// One gridpoint of the joint path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GridPoint {
    pub s: f64,
    pub tcp: [f64; 3],
    pub dp: [f64; 3],
    pub ddp: [f64; 3],
    pub q: [f64; 3],
    pub phi: f64,
    pub dq: [f64; 3],
    pub ddq: [f64; 3],
    /// The path's own speed limit here (m/s), if any.
    pub feed: Option<f64>,
}

impl GridPoint {
    pub(crate) fn configuration(&self) -> Configuration {
        Configuration {
            tcp: self.tcp,
            phi: self.phi,
            q: self.q,
        }
    }
}

/// Solves one point of the path: IK from the tracker, derivatives, the
/// singularity bound.
pub(crate) fn point(
    m: &Manipulator,
    path: &Path,
    s: f64,
    ik: &mut PathIk,
    max_condition: f64,
) -> Result<GridPoint, MotionError> {
    let at = path.at(s);
    let sol = ik.solve(at.p).map_err(|reason| MotionError::Unreachable {
        s,
        tcp: at.p,
        reason,
    })?;
    let c = Configuration::new(at.p, sol);
    let d = path_derivatives(m, &c, at.dp, at.ddp)
        .map_err(|reason| MotionError::NoDerivative { s, reason })?;
    let condition = d.condition_bound();
    if !(condition <= max_condition) {
        return Err(MotionError::Singular {
            s,
            condition,
            bound: max_condition,
        });
    }
    Ok(GridPoint {
        s,
        tcp: at.p,
        dp: at.dp,
        ddp: at.ddp,
        q: sol.q,
        phi: sol.phi,
        dq: d.dq,
        ddq: d.ddq,
        feed: path.feed_at(s),
    })
}

/// The joint step between two gridpoints that the second-order Taylor
/// prediction does not explain, larger than this (rad) plus half the step,
/// is a jump to another branch.
const JUMP: f64 = 1e-3;

fn check_continuity(a: &GridPoint, b: &GridPoint) -> Result<(), MotionError> {
    let h = b.s - a.s;
    let mut worst = 0.0_f64;
    let mut allowed = f64::INFINITY;
    for k in 0..3 {
        let predicted = a.dq[k] * h + 0.5 * a.ddq[k] * h * h;
        let step = b.q[k] - a.q[k];
        worst = worst.max((step - predicted).abs());
        allowed = allowed.min(JUMP + 0.5 * predicted.abs().max(step.abs()).min(10.0));
    }
    if worst > allowed {
        return Err(MotionError::BranchChange {
            from: a.s,
            to: b.s,
            jump: worst,
        });
    }
    Ok(())
}

/// The gridpoints of one stretch `[from, to]` of the path (between stops):
/// `intervals` uniform intervals, plus every point of `extra` inside the
/// stretch (where the path's own feed changes), then, with `refine`,
/// refined by bisection where the joint tangent turns by more than 2 %
/// between neighbours (three passes at most, `max_points` in all).
#[allow(clippy::too_many_arguments)]
pub(crate) fn grid(
    m: &Manipulator,
    path: &Path,
    (from, to): (f64, f64),
    intervals: usize,
    extra: &[f64],
    refine: bool,
    max_condition: f64,
    max_points: usize,
) -> Result<Vec<GridPoint>, MotionError> {
    let mut ik = PathIk::new(m);
    let n = intervals.max(2);
    let mut s_values: Vec<f64> = (0..=n)
        .map(|j| {
            if j == n {
                to
            } else {
                from + (to - from) * j as f64 / n as f64
            }
        })
        .chain(extra.iter().copied().filter(|s| *s > from && *s < to))
        .collect();
    s_values.sort_by(f64::total_cmp);
    let close = 1e-9 * (to - from).max(1e-9);
    s_values.dedup_by(|b, a| *b - *a < close);
    let mut points = Vec::with_capacity(s_values.len());
    for s in s_values {
        let p = point(m, path, s, &mut ik, max_condition)?;
        if let Some(prev) = points.last() {
            check_continuity(prev, &p)?;
        }
        points.push(p);
    }
    if refine {
        for _ in 0..3 {
            let mut refined = Vec::with_capacity(points.len() * 2);
            let mut changed = false;
            let mut ik_mid = PathIk::new(m);
            for pair in points.windows(2) {
                refined.push(pair[0]);
                let (a, b) = (&pair[0], &pair[1]);
                let scale =
                    a.dq.iter()
                        .chain(b.dq.iter())
                        .fold(0.0_f64, |m, v| m.max(v.abs()));
                let turn = (0..3).fold(0.0_f64, |m, k| m.max((b.dq[k] - a.dq[k]).abs()));
                if turn > 0.02 * scale && points.len() + refined.len() < max_points {
                    // seed the midpoint's IK from its left neighbour
                    let _ = ik_mid.solve(a.tcp);
                    let mid = point(m, path, 0.5 * (a.s + b.s), &mut ik_mid, max_condition)?;
                    check_continuity(a, &mid)?;
                    check_continuity(&mid, b)?;
                    refined.push(mid);
                    changed = true;
                }
            }
            if let Some(last) = points.last() {
                refined.push(*last);
            }
            points = refined;
            if !changed {
                break;
            }
        }
    }
    Ok(points)
}
