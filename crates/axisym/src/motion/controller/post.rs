//! The post-processor's plan: along each move of a program, the feed the
//! joints allow at a Cartesian planner's limits, and the pieces a move is
//! cut into where that feed changes.
//!
//! At a point `p` of a move with unit tangent `u`, at TCP speed `v` and a
//! tangential acceleration the planner keeps within `A`:
//!
//! * joint velocity `q̇_k = v (J u)_k`, so `v ≤ margin · v_k / |(J u)_k|`;
//! * joint acceleration `q̈_k = J_k p̈ + v² uᵀ H_k u` with `‖p̈‖ ≤ A`, so
//!   `v ≤ √((a_k − A ‖J_k‖) / |uᵀ H_k u|)`.
//!
//! At a corner that the planner blends, the tangent turns from one move's
//! to the next: the directions between them are checked too, on both sides.

use super::error::ControllerError;
use super::volume::WorkVolume;
use crate::analysis::{path_derivatives, Configuration};
use crate::manipulator::Manipulator;
use crate::motion::gcode::{Move, MoveKind, PathMode, Program};
use crate::solvers::ik::PathIk;
use alloc::vec::Vec;
use core::f64::consts::PI;

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// The most points a move is sampled at.
const MAX_SAMPLES: usize = 20_000;

/// What the post-processor works with: the planner's TCP limits and how
/// finely it looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PostOptions {
    /// The speed of a rapid (G0) in the planner (m/s): its `[TRAJ]`
    /// maximum velocity.
    pub rapid: f64,
    /// The TCP acceleration the planner may use (m/s²): its `[TRAJ]`
    /// maximum acceleration, for the time estimate.
    pub acceleration: f64,
    /// Each axis's acceleration limit `a_axis` (m/s²): the planner keeps
    /// `|p̈_i| ≤ a_axis` on every axis, so `|J_k p̈| ≤ ‖J_k‖₁ a_axis`, and
    /// what is left of each joint's acceleration limit bounds the feed
    /// through the velocity-product term.
    pub axis_acceleration: f64,
    /// A move is cut where the allowed feed changes by more than this
    /// share (0.1: ±10 %).
    pub split: f64,
    /// The spacing of the points along a move (m).
    pub step: f64,
    /// The share of each joint's velocity limit the feeds aim at (below 1,
    /// for what the planner's interpolation adds).
    pub velocity_margin: f64,
    /// The robot-frame position of the program's zero (m).
    pub origin: [f64; 3],
    /// The volume the planner's limits were derived for (its axis limits):
    /// a move that leaves it is refused.
    pub volume: Option<WorkVolume>,
}

impl PostOptions {
    /// Options with a planner's rapid speed and acceleration, and the
    /// defaults: 10 % split, 1 mm steps, 99 % of the velocity limits.
    pub fn new(rapid: f64, acceleration: f64, axis_acceleration: f64) -> Self {
        PostOptions {
            rapid,
            acceleration,
            axis_acceleration,
            split: 0.1,
            step: 1e-3,
            velocity_margin: 0.99,
            origin: [0.0; 3],
            volume: None,
        }
    }
}

/// What sets a piece's feed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limiter {
    /// The programmed feed (or the rapid speed): the joints allow more.
    Programmed,
    /// Arm `arm`'s velocity limit (from 1).
    Velocity {
        /// The arm.
        arm: usize,
    },
    /// Arm `arm`'s acceleration limit, through the velocity-product term.
    Acceleration {
        /// The arm.
        arm: usize,
    },
}

/// A piece of a move, between two fractions of it, with its feed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Piece {
    /// Where it starts and ends (fractions of the move, 0 to 1).
    pub t: [f64; 2],
    /// Its feed (m/s).
    pub feed: f64,
    /// What sets it.
    pub limiter: Limiter,
}

/// One move's plan.
#[derive(Debug, Clone, PartialEq)]
pub struct MovePlan {
    /// The move's index in the program.
    pub index: usize,
    /// The programmed feed (m/s; a rapid's: [`PostOptions::rapid`]).
    pub programmed: f64,
    /// The pieces, in order, covering 0 to 1.
    pub pieces: Vec<Piece>,
}

impl MovePlan {
    /// The smallest feed of its pieces, and what sets it.
    pub fn allowed(&self) -> (f64, Limiter) {
        self.pieces
            .iter()
            .fold((f64::INFINITY, Limiter::Programmed), |(f, l), p| {
                if p.feed < f {
                    (p.feed, p.limiter)
                } else {
                    (f, l)
                }
            })
    }

    /// Whether the move runs as programmed (one piece at its feed).
    pub fn unchanged(&self) -> bool {
        self.pieces.len() == 1 && self.pieces[0].limiter == Limiter::Programmed
    }
}

/// A program with every move's feed what the joints allow.
#[derive(Debug, Clone, PartialEq)]
pub struct PostPlan {
    /// The program.
    pub program: Program,
    /// Each move's plan, in order.
    pub moves: Vec<MovePlan>,
    /// The options it was made with.
    pub options: PostOptions,
    /// An estimate of the time the planner takes (s): each piece at its
    /// feed, accelerating at the axis-limited tangential acceleration
    /// (half of it on arcs), stopping at exact stops, reversals and dwells.
    pub estimated_time: f64,
}

/// One sampled point: the allowed feed and what sets it.
#[derive(Clone, Copy)]
struct Allowed {
    feed: f64,
    limiter: Limiter,
}

impl Allowed {
    fn min(self, other: Allowed) -> Allowed {
        if other.feed < self.feed {
            other
        } else {
            self
        }
    }
}

/// The feed the joints allow at `tcp` moving along `u` ([`Allowed`]), the
/// readings there for the position check.
fn allowed_at(
    m: &Manipulator,
    ik: &mut PathIk<'_>,
    line: usize,
    tcp: [f64; 3],
    directions: &[[f64; 3]],
    options: &PostOptions,
) -> Result<Allowed, ControllerError> {
    let drives = &m.spec().drives;
    let (Some(v), Some(a)) = (drives.velocity, drives.acceleration) else {
        return Err(ControllerError::MissingDrive {
            field: if drives.velocity.is_none() {
                "velocity"
            } else {
                "acceleration"
            },
        });
    };
    let sol = ik
        .solve(tcp)
        .map_err(|reason| ControllerError::Unreachable { line, tcp, reason })?;
    if let (Some(range), Some(arm)) = (drives.position, drives.outside_position(sol.q)) {
        let r = range[arm - 1];
        return Err(ControllerError::PositionLimit {
            line,
            tcp,
            arm,
            q_degrees: sol.q[arm - 1].to_degrees(),
            range_degrees: [r[0].to_degrees(), r[1].to_degrees()],
        });
    }
    // after the IK and the position check: a point beyond a joint's range
    // is named as such, even outside the volume
    if let Some(volume) = options.volume {
        // within rounding of the program's numbers
        let slack = 1e-9 * (1.0 + tcp.iter().fold(0.0_f64, |a, b| a.max(b.abs())));
        let grown = WorkVolume {
            min: volume.min.map(|v| v - slack),
            max: volume.max.map(|v| v + slack),
        };
        if !grown.contains(tcp) {
            return Err(ControllerError::OutsideVolume {
                line,
                tcp,
                min: volume.min,
                max: volume.max,
            });
        }
    }
    let c = Configuration::new(tcp, sol);
    let mut best = Allowed {
        feed: f64::INFINITY,
        limiter: Limiter::Programmed,
    };
    for &u in directions {
        let d = path_derivatives(m, &c, u, [0.0; 3])
            .map_err(|_| ControllerError::Singular { line, tcp })?;
        for k in 0..3 {
            let j = d.dq_dx;
            // |J_k p̈| ≤ ‖J_k‖₁ a_axis with each axis within a_axis
            let row = j[(k, 0)].abs() + j[(k, 1)].abs() + j[(k, 2)].abs();
            let by_velocity = options.velocity_margin * v[k] / d.dq[k].abs();
            let room = a[k] - options.axis_acceleration * row;
            if room <= 0.0 {
                return Err(ControllerError::NoRoom {
                    line,
                    tcp,
                    arm: k + 1,
                    acceleration: options.axis_acceleration,
                });
            }
            let by_acceleration = (room / d.ddq[k].abs()).sqrt();
            best = best
                .min(Allowed {
                    feed: by_velocity,
                    limiter: Limiter::Velocity { arm: k + 1 },
                })
                .min(Allowed {
                    feed: by_acceleration,
                    limiter: Limiter::Acceleration { arm: k + 1 },
                });
        }
    }
    Ok(best)
}

/// How many half turns an arc sweeps (rounded up; 1 for a line): its
/// pieces sweep at most 180° each, so that each is one unambiguous G2/G3.
fn half_turns(mv: &Move) -> usize {
    match mv.kind {
        MoveKind::Arc { turns, .. } => ((turns.abs() / PI).ceil() as usize).max(1),
        _ => 1,
    }
}

/// The number of intervals a move is sampled in: about every `step`
/// metres, at most every 2° of an arc, at least 8, a multiple of its half
/// turns (so that they end on samples).
fn fractions(mv: &Move, step: f64) -> usize {
    let by_length = (mv.length() / step).ceil();
    let by_angle = match mv.kind {
        MoveKind::Arc { turns, .. } => (turns.abs() / (2.0 * PI / 180.0)).ceil(),
        _ => 0.0,
    };
    let halves = half_turns(mv);
    let n = (by_length.max(by_angle).max(8.0) as usize).min(MAX_SAMPLES);
    n.div_ceil(halves) * halves
}

/// The unit directions between `a` and `b` (a blended corner's tangents).
fn between(a: [f64; 3], b: [f64; 3]) -> Vec<[f64; 3]> {
    [0.25, 0.5, 0.75]
        .iter()
        .filter_map(|&w| {
            let d = [0, 1, 2].map(|k| (1.0 - w) * a[k] + w * b[k]);
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            (n > 1e-9).then(|| d.map(|x| x / n))
        })
        .collect()
}

/// The plan of `program` on `m` (whose `[drives]` give the joint limits)
/// for a planner with `options`' limits.
///
/// ```
/// use axisym::motion::controller::{post, PostOptions};
/// use axisym::motion::gcode::read;
/// let mut m = axisym::presets::spec("tau-triangular").unwrap();
/// m.drives.velocity = Some([0.5; 3]);
/// m.drives.acceleration = Some([20.0; 3]);
/// let m = axisym::Manipulator::new(m).unwrap();
/// let program = read("G1 X1500 F60000\n", [1.2, 0.0, 0.0], [0.0; 3])?;
/// let plan = post(&m, &program, &PostOptions::new(1.0, 2.0, 2.0)).unwrap();
/// let (allowed, _) = plan.moves[0].allowed();
/// assert!(allowed < 1.0); // 60 m/min is more than the joints allow
/// # Ok::<(), axisym::motion::gcode::GcodeError>(())
/// ```
///
/// # Errors
///
/// [`ControllerError::PositionLimit`] or [`ControllerError::Unreachable`]
/// naming the line of the first move that leaves a joint's range or the
/// workspace anywhere along it; [`ControllerError::NoRoom`] where the
/// acceleration leaves a joint no room; [`ControllerError::MissingDrive`],
/// [`ControllerError::InvalidOption`] for bad input.
pub fn post(
    m: &Manipulator,
    program: &Program,
    options: &PostOptions,
) -> Result<PostPlan, ControllerError> {
    for (option, value, ok) in [
        ("rapid", options.rapid, options.rapid > 0.0),
        (
            "acceleration",
            options.acceleration,
            options.acceleration > 0.0,
        ),
        (
            "axis_acceleration",
            options.axis_acceleration,
            options.axis_acceleration > 0.0,
        ),
        ("split", options.split, options.split > 0.0),
        ("step", options.step, options.step > 1e-6),
        (
            "velocity_margin",
            options.velocity_margin,
            options.velocity_margin > 0.0 && options.velocity_margin <= 1.0,
        ),
    ] {
        if !(ok && value.is_finite()) {
            return Err(ControllerError::InvalidOption {
                option,
                value,
                rule: "a positive finite number (a margin at most 1, a step above 1 µm)",
            });
        }
    }
    let mut ik = PathIk::new(m);
    // per move, the allowed feed at each sampled fraction
    let mut sampled: Vec<Vec<(f64, Allowed)>> = Vec::with_capacity(program.moves.len());
    for mv in &program.moves {
        let n = fractions(mv, options.step);
        let mut row = Vec::with_capacity(n + 1);
        for j in 0..=n {
            let t = j as f64 / n as f64;
            let u = mv.tangent_at(t);
            // no allocation per sample: the tangent itself, or none
            let tangent = [u];
            let directions: &[[f64; 3]] = if u.iter().all(|x| *x == 0.0) {
                &[]
            } else {
                &tangent
            };
            row.push((
                t,
                allowed_at(m, &mut ik, mv.line, mv.point_at(t), directions, options)?,
            ));
        }
        sampled.push(row);
    }
    // blended corners: the tangents between, on both sides
    for i in 1..program.moves.len() {
        let (a, b) = (&program.moves[i - 1], &program.moves[i]);
        if a.mode == PathMode::ExactStop || a.length() < 1e-9 || b.length() < 1e-9 {
            continue;
        }
        let directions = between(a.tangent_at(1.0), b.tangent_at(0.0));
        if directions.is_empty() {
            continue;
        }
        let corner = allowed_at(m, &mut ik, b.line, b.start, &directions, options)?;
        if let Some(last) = sampled[i - 1].last_mut() {
            last.1 = last.1.min(corner);
        }
        if let Some(first) = sampled[i].first_mut() {
            first.1 = first.1.min(corner);
        }
    }
    let mut moves = Vec::with_capacity(program.moves.len());
    for (index, (mv, row)) in program.moves.iter().zip(&sampled).enumerate() {
        let programmed = mv.feed.unwrap_or(options.rapid);
        moves.push(MovePlan {
            index,
            programmed,
            pieces: pieces(
                row,
                programmed,
                options.split,
                (row.len() - 1) / half_turns(mv),
            ),
        });
    }
    let estimated_time = estimate(program, &moves, options);
    Ok(PostPlan {
        program: program.clone(),
        moves,
        options: *options,
        estimated_time,
    })
}

/// Cuts a move where its allowed feed changes by more than `split`, each
/// piece at the smallest feed along it (and never above `programmed`); a
/// piece stays within one sector of `per_sector` samples (an arc's half
/// turn).
fn pieces(row: &[(f64, Allowed)], programmed: f64, split: f64, per_sector: usize) -> Vec<Piece> {
    let capped = |a: Allowed| {
        if a.feed >= programmed {
            Allowed {
                feed: programmed,
                limiter: Limiter::Programmed,
            }
        } else {
            a
        }
    };
    let mut out: Vec<(Piece, usize)> = Vec::new();
    let mut start = 0;
    while start + 1 < row.len() {
        let sector = start / per_sector;
        let sector_end = ((sector + 1) * per_sector).min(row.len() - 1);
        let mut low = capped(row[start].1).min(capped(row[start + 1].1));
        let mut high = capped(row[start].1).feed.max(capped(row[start + 1].1).feed);
        let mut end = start + 1;
        while end < sector_end {
            let a = capped(row[end + 1].1);
            if high.max(a.feed) > low.feed.min(a.feed) * (1.0 + split) {
                break;
            }
            low = low.min(a);
            high = high.max(a.feed);
            end += 1;
        }
        let piece = Piece {
            t: [row[start].0, row[end].0],
            feed: low.feed,
            limiter: low.limiter,
        };
        // a piece at the same feed as the one before, in the same sector,
        // joins it
        match out.last_mut() {
            #[allow(clippy::float_cmp)] // equal feeds, from one value
            Some((p, s)) if *s == sector && p.feed == piece.feed && p.limiter == piece.limiter => {
                p.t[1] = piece.t[1];
            }
            _ => out.push((piece, sector)),
        }
        start = end;
    }
    out.into_iter().map(|(p, _)| p).collect()
}

/// The time of a stretch of length `l` entered at `v0`, left at `v1`, at
/// most `v`, accelerating at `a` (a trapezoid, or a triangle).
fn trapezoid(l: f64, v0: f64, v1: f64, v: f64, a: f64) -> f64 {
    let peak = ((2.0 * a * l + v0 * v0 + v1 * v1) / 2.0).sqrt().min(v);
    let ramp = (peak - v0) / a + (peak - v1) / a;
    let ramp_length = (peak * peak - v0 * v0) / (2.0 * a) + (peak * peak - v1 * v1) / (2.0 * a);
    ramp + ((l - ramp_length).max(0.0)) / peak
}

/// [`PostPlan::estimated_time`]: forward and backward passes over the
/// pieces' speeds, then each piece's trapezoid, and the dwells.
fn estimate(program: &Program, moves: &[MovePlan], options: &PostOptions) -> f64 {
    // (length, top speed, acceleration, must stop after)
    let mut stretches = Vec::new();
    for (mv, plan) in program.moves.iter().zip(moves) {
        let u = mv.tangent_at(0.0);
        let largest = u.iter().fold(0.0_f64, |a, b| a.max(b.abs())).max(1e-9);
        let mut a = (options.axis_acceleration / largest).min(options.acceleration);
        if mv.kind.is_arc() {
            a *= 0.5;
        }
        let length = mv.length();
        for (k, p) in plan.pieces.iter().enumerate() {
            let last = k + 1 == plan.pieces.len();
            let stop = last && mv.mode == PathMode::ExactStop;
            stretches.push((length * (p.t[1] - p.t[0]), p.feed, a, stop));
        }
    }
    let n = stretches.len();
    // the speed at each junction: at most both sides' feeds; 0 at the ends
    let mut v = alloc::vec![0.0_f64; n + 1];
    for i in 1..n {
        v[i] = if stretches[i - 1].3 {
            0.0
        } else {
            stretches[i - 1].1.min(stretches[i].1)
        };
    }
    for i in 0..n {
        let (l, _, a, _) = stretches[i];
        v[i + 1] = v[i + 1].min((v[i] * v[i] + 2.0 * a * l).sqrt());
    }
    for i in (0..n).rev() {
        let (l, _, a, _) = stretches[i];
        v[i] = v[i].min((v[i + 1] * v[i + 1] + 2.0 * a * l).sqrt());
    }
    let moving: f64 = (0..n)
        .map(|i| {
            let (l, top, a, _) = stretches[i];
            if l > 0.0 {
                trapezoid(l, v[i], v[i + 1], top, a)
            } else {
                0.0
            }
        })
        .sum();
    moving + program.dwells.iter().map(|d| d.seconds).sum::<f64>()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_trapezoid_and_a_triangle() {
        // 1 m at up to 1 m/s, 1 m/s²: 1 s up (0.5 m), 1 s down, no cruise
        assert!((trapezoid(1.0, 0.0, 0.0, 1.0, 1.0) - 2.0).abs() < 1e-12);
        // 3 m: 1 s up, 1 s down (1 m in all), 2 m at 1 m/s
        assert!((trapezoid(3.0, 0.0, 0.0, 1.0, 1.0) - 4.0).abs() < 1e-12);
        // 0.25 m, a triangle: up to 0.5 m/s in 0.5 s, down in 0.5 s
        assert!((trapezoid(0.25, 0.0, 0.0, 1.0, 1.0) - 1.0).abs() < 1e-12);
        // already at speed: 2 m in 2 s
        assert!((trapezoid(2.0, 1.0, 1.0, 1.0, 1.0) - 2.0).abs() < 1e-12);
    }
}
