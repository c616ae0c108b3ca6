//! The path through the kinematics: on a grid of `s`, the IK (by
//! continuation, on the robot's branch) and the exact joint derivatives
//! `q'(s)`, `q''(s)` of [`crate::analysis::path_derivatives()`]; the grid
//! chosen from the path's curvature and refined where the joint path bends.

use super::error::MotionError;
use super::path::{Path, PathPoint};
use crate::analysis::path_derivatives::along;
use crate::analysis::Configuration;
use crate::ik::{lanes, semi_numerical, IkSolution, YawSeed};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::solution::PoseTrig;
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
    /// `φ'(s)`: the predictor of the next point's yaw seed.
    pub dphi: f64,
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

/// `q` unwrapped to within π of `near` (the IK gives angles in (−π, π]; a
/// path's joint angles are continuous).
pub(crate) fn unwrap_near(q: [f64; 3], near: Option<&GridPoint>) -> [f64; 3] {
    let Some(near) = near else { return q };
    core::array::from_fn(|k| q[k] + turns_to(near.q[k], q[k]))
}

/// Solves one point of the path: the IK seeded from `near`, a point of the
/// path close by, with its yaw carried to `s` to first order
/// (`φ + φ' Δs`: continuation with a predictor), or from the reference seed
/// without one; its angles continued from `near`'s; the derivatives; the
/// singularity bound.
pub(crate) fn point(
    m: &Manipulator,
    path: &Path,
    s: f64,
    max_condition: f64,
    near: Option<&GridPoint>,
) -> Result<GridPoint, MotionError> {
    let at = path.at(s);
    let seed = near.map_or(YawSeed::Reference, |n| {
        YawSeed::Near(n.phi + n.dphi * (s - n.s))
    });
    let sol = semi_numerical::solve(m, at.p, seed).map_err(|reason| MotionError::Unreachable {
        s,
        tcp: at.p,
        reason,
    })?;
    completed(m, path, s, &at, sol, None, max_condition, near)
}

/// Four points of the path at once, each as [`point`] with `near`: the IK
/// of the four in SIMD lanes ([`lanes::try4_near`], each yaw seeded from
/// `near` carried to its own `s`), the scalar solver for a lane they leave.
pub(crate) fn points4(
    m: &Manipulator,
    path: &Path,
    s: [f64; 4],
    max_condition: f64,
    near: &GridPoint,
) -> Result<[GridPoint; 4], MotionError> {
    let at = s.map(|s| path.at(s));
    let seeds = s.map(|s| near.phi + near.dphi * (s - near.s));
    let lanes = lanes::try4_near_with_trig(m, &at.map(|a| a.p), &seeds);
    let mut out = [*near; 4];
    for j in 0..4 {
        let (sol, trig) = match lanes[j] {
            Some((sol, trig)) => (sol, Some(trig)),
            None => (
                semi_numerical::solve(m, at[j].p, YawSeed::Near(seeds[j])).map_err(|reason| {
                    MotionError::Unreachable {
                        s: s[j],
                        tcp: at[j].p,
                        reason,
                    }
                })?,
                None,
            ),
        };
        out[j] = completed(
            m,
            path,
            s[j],
            &at[j],
            sol,
            trig.as_ref(),
            max_condition,
            Some(near),
        )?;
    }
    Ok(out)
}

/// A point from its IK solution (and the solver's sines and cosines of
/// it, where it gave them): the angles continued from `near`'s, the
/// derivatives, the singularity bound.
#[allow(clippy::too_many_arguments)]
fn completed(
    m: &Manipulator,
    path: &Path,
    s: f64,
    at: &PathPoint,
    sol: IkSolution,
    trig: Option<&PoseTrig>,
    max_condition: f64,
    near: Option<&GridPoint>,
) -> Result<GridPoint, MotionError> {
    // the derivatives do not depend on the turn the angles are counted in
    let c = Configuration::new(at.p, sol);
    let d = along(m, &c, trig, at.dp, at.ddp, max_condition.is_finite())
        .map_err(|reason| MotionError::NoDerivative { s, reason })?;
    let condition = if max_condition.is_finite() {
        d.condition_bound()
    } else {
        0.0
    };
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
        q: unwrap_near(sol.q, near),
        phi: near.map_or(sol.phi, |n| sol.phi + turns_to(n.phi, sol.phi)),
        dq: d.dq,
        ddq: d.ddq,
        dphi: d.dphi,
        feed: path.feed_at(s),
    })
}

/// The whole turns that bring `angle` within π of `near` (zero when it
/// already is: the common case, without a rounding call).
#[inline]
pub(crate) fn turns_to(near: f64, angle: f64) -> f64 {
    let tau = 2.0 * core::f64::consts::PI;
    let d = near - angle;
    if d.abs() <= core::f64::consts::PI {
        0.0
    } else {
        tau * (d / tau).round()
    }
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

/// An interval is bisected where the joint tangent `q'` changes by more than
/// this fraction of its size between its ends.
const REFINE: f64 = 0.02;

/// Deepest bisection of an interval where the IK's step is not what the
/// derivatives predict: 2⁻¹⁶ of the grid's spacing.
const BRIDGE_DEPTH: usize = 16;

/// Where the step from `a` to `b` is not what the derivatives predict,
/// bisects until it is (pushing the points in between), or until the
/// interval is so short that the jump is real: then the path changes
/// branch there, or meets the singularity that the solver reports first.
fn bridge(
    m: &Manipulator,
    path: &Path,
    a: &GridPoint,
    b: &GridPoint,
    max_condition: f64,
    depth: usize,
    out: &mut Vec<GridPoint>,
) -> Result<(), MotionError> {
    let Err(jump) = check_continuity(a, b) else {
        return Ok(());
    };
    if depth == BRIDGE_DEPTH {
        return Err(jump);
    }
    let mid = point(m, path, 0.5 * (a.s + b.s), max_condition, Some(a))?;
    bridge(m, path, a, &mid, max_condition, depth + 1, out)?;
    out.push(mid);
    bridge(m, path, &mid, b, max_condition, depth + 1, out)
}

/// Gridpoints per piece of the continuation that runs on its own thread.
const GRID_CHUNK: usize = 48;

/// Two solutions of the same pose on the same branch (the angles modulo a
/// turn): distinct roots are far further apart than this (rad).
const SAME_ROOT: f64 = 1e-7;

/// The IK continued along `s_values` from `start` (or from the reference
/// seed), four points at a time in SIMD lanes ([`points4`], each yaw
/// predicted from the point before the four), bridged where a step is not
/// what the derivatives predict.
fn continue_from(
    m: &Manipulator,
    path: &Path,
    s_values: &[f64],
    max_condition: f64,
    start: Option<&GridPoint>,
    out: &mut Vec<GridPoint>,
) -> Result<(), MotionError> {
    let mut prev = start.copied();
    let mut i = 0;
    while i < s_values.len() {
        // four at a time in SIMD lanes, each seeded from the point before
        // the four; bridged one by one
        if let (Some(p0), Some(four)) = (prev, s_values.get(i..i + 4)) {
            let s4 = [four[0], four[1], four[2], four[3]];
            if let Ok(solved) = points4(m, path, s4, max_condition, &p0) {
                let mut last = p0;
                for p in solved {
                    bridge(m, path, &last, &p, max_condition, 0, out)?;
                    out.push(p);
                    last = p;
                }
                prev = Some(last);
                i += 4;
                continue;
            }
        }
        // one at a time: the first point, the last few, and where the four
        // failed (so an error is the one the sequential continuation meets)
        let p = point(m, path, s_values[i], max_condition, prev.as_ref())?;
        if let Some(prev) = prev {
            bridge(m, path, &prev, &p, max_condition, 0, out)?;
        }
        out.push(p);
        prev = Some(p);
        i += 1;
    }
    Ok(())
}

/// Gridpoints below which the continuation runs on the calling thread:
/// handing pieces to the thread pool costs a wake-up of its threads (tens
/// of microseconds, and on a busy or virtual machine far more, and unevenly)
/// and a cold start and a re-solved join for each piece, which a short path
/// does not win back. About 1.5 ms of work on one core (a gridpoint's IK,
/// derivatives and bound in SIMD lanes: about 2,600 instructions, 0.35 µs).
const PARALLEL_GRID: usize = 4096;

/// The continuation along `s_values`: on the calling thread for fewer than
/// [`PARALLEL_GRID`] points, else in parallel pieces
/// ([`continued_in_pieces`]); the same points either way (to rounding).
fn continued(
    m: &Manipulator,
    path: &Path,
    s_values: &[f64],
    max_condition: f64,
) -> Result<Vec<GridPoint>, MotionError> {
    if cfg!(feature = "std") && s_values.len() >= PARALLEL_GRID {
        return continued_in_pieces(m, path, s_values, max_condition);
    }
    let mut points = Vec::with_capacity(s_values.len() + 16);
    continue_from(m, path, s_values, max_condition, None, &mut points)?;
    Ok(points)
}

/// The continuation along `s_values`, in pieces of [`GRID_CHUNK`] run in
/// parallel. Every piece but the first starts from the reference seed; at
/// each join the piece's first point is solved again from the last point
/// before it and must be the same root (then the piece is taken, its angles
/// counted in the same turn), else the piece is continued again from there.
/// So the result is the sequential continuation's (to rounding), whatever
/// the thread count.
fn continued_in_pieces(
    m: &Manipulator,
    path: &Path,
    s_values: &[f64],
    max_condition: f64,
) -> Result<Vec<GridPoint>, MotionError> {
    let pieces: Vec<&[f64]> = s_values.chunks(GRID_CHUNK).collect();
    let speculative = |piece: &[f64]| {
        let mut out = Vec::with_capacity(piece.len() + 16);
        continue_from(m, path, piece, max_condition, None, &mut out).map(|()| out)
    };
    let rest = pieces.get(1..).unwrap_or_default();
    // the first piece (not speculative: it starts the path) beside the others
    #[cfg(feature = "std")]
    let (first, solved): (_, Vec<_>) = {
        use rayon::prelude::*;
        rayon::join(
            || pieces.first().map(|p| speculative(p)),
            || rest.par_iter().map(|p| speculative(p)).collect(),
        )
    };
    #[cfg(not(feature = "std"))]
    let (first, solved): (_, Vec<_>) = (
        pieces.first().map(|p| speculative(p)),
        rest.iter().map(|p| speculative(p)).collect(),
    );
    let mut points = match first {
        Some(first) => first?,
        None => Vec::new(),
    };
    points.reserve(s_values.len());
    let tau = 2.0 * core::f64::consts::PI;
    for (piece, result) in rest.iter().zip(solved) {
        let Some(prev) = points.last().copied() else {
            break;
        };
        let joined = result.ok().and_then(|mut solved| {
            let head = point(m, path, piece[0], max_condition, Some(&prev)).ok()?;
            let first = *solved.first()?;
            let turns = |a: f64, b: f64| ((a - b) / tau).round();
            let q_turns: [f64; 3] = core::array::from_fn(|k| turns(head.q[k], first.q[k]));
            let phi_turns = turns(head.phi, first.phi);
            let same = (0..3)
                .all(|k| (head.q[k] - first.q[k] - tau * q_turns[k]).abs() <= SAME_ROOT)
                && (head.phi - first.phi - tau * phi_turns).abs() <= SAME_ROOT;
            if !same {
                return None;
            }
            for p in &mut solved {
                for k in 0..3 {
                    p.q[k] += tau * q_turns[k];
                }
                p.phi += tau * phi_turns;
            }
            solved[0] = head;
            Some(solved)
        });
        match joined {
            Some(solved) => {
                bridge(m, path, &prev, &solved[0], max_condition, 0, &mut points)?;
                points.extend(solved);
            }
            None => continue_from(m, path, piece, max_condition, Some(&prev), &mut points)?,
        }
    }
    Ok(points)
}

/// The gridpoints at `s_values` (sorted, within one stretch between stops),
/// then, with `refine`, refined by bisection where the joint tangent turns
/// by more than [`REFINE`] between neighbours (three passes at most, `max_points`
/// in all). Where the IK's step between neighbours is not what the
/// derivatives predict, the interval is bisected first ([`bridge`]).
pub(crate) fn grid(
    m: &Manipulator,
    path: &Path,
    s_values: Vec<f64>,
    refine: bool,
    max_condition: f64,
    max_points: usize,
) -> Result<Vec<GridPoint>, MotionError> {
    let mut points = continued(m, path, &s_values, max_condition)?;
    if refine {
        for _ in 0..3 {
            let mut refined = Vec::with_capacity(points.len() * 2);
            let mut changed = false;
            for pair in points.windows(2) {
                refined.push(pair[0]);
                let (a, b) = (&pair[0], &pair[1]);
                let scale =
                    a.dq.iter()
                        .chain(b.dq.iter())
                        .fold(0.0_f64, |m, v| m.max(v.abs()));
                let turn = (0..3).fold(0.0_f64, |m, k| m.max((b.dq[k] - a.dq[k]).abs()));
                if turn > REFINE * scale && points.len() + refined.len() < max_points {
                    // the midpoint's IK seeded from its left neighbour
                    let mid = point(m, path, 0.5 * (a.s + b.s), max_condition, Some(a))?;
                    bridge(m, path, a, &mid, max_condition, 0, &mut refined)?;
                    refined.push(mid);
                    bridge(m, path, &mid, b, max_condition, 0, &mut refined)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn at(s: f64, q: [f64; 3], dq: [f64; 3]) -> GridPoint {
        GridPoint {
            s,
            tcp: [0.0; 3],
            dp: [1.0, 0.0, 0.0],
            ddp: [0.0; 3],
            q,
            phi: 0.0,
            dq,
            ddq: [0.0; 3],
            dphi: 0.0,
            feed: None,
        }
    }

    #[test]
    fn a_step_the_derivatives_predict_is_continuous_and_a_jump_is_not() {
        let a = at(0.0, [0.1, 0.2, 0.3], [1.0, -2.0, 0.5]);
        let b = at(0.01, [0.11, 0.18, 0.305], [1.0, -2.0, 0.5]);
        assert!(check_continuity(&a, &b).is_ok());
        let jumped = at(0.01, [0.11, 0.18 + 0.05, 0.305], [1.0, -2.0, 0.5]);
        match check_continuity(&a, &jumped) {
            Err(MotionError::BranchChange { from, to, jump }) => {
                assert_eq!((from, to), (0.0, 0.01));
                assert!((jump - 0.05).abs() < 1e-12);
            }
            other => panic!("{other:?}"),
        }
    }

    /// The continuation in parallel pieces is the sequential one, point for
    /// point (to rounding), with the bridges where the sequential one has
    /// them; also across the ±π wrap of the angles.
    #[test]
    fn pieces_give_the_sequential_continuation() {
        for name in ["tau-triangular", "symmetric-parallel", "tau-quadrilateral"] {
            let m = crate::presets::get(name).unwrap();
            let h = m.home().tcp;
            // a loop around the axis through home: the arm angles wrap
            let waypoints: Vec<[f64; 3]> = (0..=24)
                .map(|i| {
                    let a = i as f64 * 0.2;
                    let r = (h[0] * h[0] + h[1] * h[1]).sqrt();
                    [r * a.cos(), r * a.sin(), h[2] + 0.02 * (3.0 * a).sin()]
                })
                .collect();
            let path = Path::spline(&waypoints).unwrap();
            let s_values: Vec<f64> = (0..=500)
                .map(|i| path.length() * i as f64 / 500.0)
                .collect();
            let mut sequential = Vec::new();
            continue_from(&m, &path, &s_values, 1e3, None, &mut sequential).unwrap();
            let pieces = continued_in_pieces(&m, &path, &s_values, 1e3).unwrap();
            assert_eq!(pieces.len(), sequential.len(), "{name}");
            for (a, b) in pieces.iter().zip(&sequential) {
                assert_eq!(a.s.to_bits(), b.s.to_bits());
                for k in 0..3 {
                    assert!(
                        (a.q[k] - b.q[k]).abs() < 1e-12,
                        "{name} at {}: {a:?} vs {b:?}",
                        a.s
                    );
                }
                assert!((a.phi - b.phi).abs() < 1e-12, "{name} at {}", a.s);
            }
            // the loop turns the angles through more than π: the pieces'
            // turns were counted from their joins
            let first = sequential.first().unwrap().q[0];
            assert!(
                sequential.iter().any(|p| (p.q[0] - first).abs() > 4.0),
                "{name}"
            );
        }
    }

    #[test]
    fn angles_are_continued_across_the_wrap() {
        let near = at(0.0, [3.1, -3.1, 0.0], [0.0; 3]);
        let q = unwrap_near([-3.1, 3.1, 0.1], Some(&near));
        let tau = 2.0 * core::f64::consts::PI;
        assert!((q[0] - (tau - 3.1)).abs() < 1e-12);
        assert!((q[1] - (3.1 - tau)).abs() < 1e-12);
        assert!((q[2] - 0.1).abs() < 1e-15);
    }
}
