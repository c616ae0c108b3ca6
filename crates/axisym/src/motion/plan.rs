//! The planner: path → joint path → time-optimal timing → (jerk pass) →
//! samples at the servo period, each a solved pose, checked against every
//! limit.

use super::binding::Binding;
use super::error::MotionError;
use super::joint_path::{grid, point, points4, turns_to, GridPoint};
use super::limits::{MotionLimits, PlanOptions};
use super::path::Path;
use super::progress::Progress;
use super::time_law::{PathState, TimeLaw};
use super::topp::{time_optimal, Scale, TorqueRows};
use super::trajectory::{BindingRun, Peaks, Sample, Summary, Trajectory};
use crate::analysis::Configuration;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use alloc::vec::Vec;
use core::sync::atomic::{AtomicUsize, Ordering};

/// Inverse dynamics for the torque limits and columns: the drive torques at
/// a closed configuration with joint rates and accelerations (N·m), `None`
/// where they cannot be computed (a singular pose). `Sync`: a long
/// trajectory's samples are computed on all cores.
pub trait InverseDynamics: Sync {
    /// `τ(q, q̇, q̈)` at the configuration `c`.
    fn torque(
        &self,
        m: &Manipulator,
        c: &Configuration,
        qd: [f64; 3],
        qdd: [f64; 3],
    ) -> Option<[f64; 3]>;
}

/// Gridpoints over the whole path when none is asked for, before the
/// refinement where the path or the joint path turns.
const AUTO_GRID: usize = 300;
/// ... and at least one a this many metres of path.
const AUTO_SPACING: f64 = 5e-3;
/// One more gridpoint per this much turning of the TCP path (rad).
const TURN_PER_POINT: f64 = 1.0_f64.to_radians();

/// Samples a chunk of the (parallel) sampling.
const SAMPLE_CHUNK: usize = 64;
/// Samples below which they are solved on the calling thread: handing
/// chunks to the thread pool costs a wake-up of its threads (tens of
/// microseconds, far more and unevenly on a busy or virtual machine) that
/// a short trajectory does not win back. About 1.5 ms of work on one core
/// (a sample's IK in SIMD lanes, derivatives and checks: about 2,900
/// instructions, 0.35 µs).
const PARALLEL_SAMPLES: usize = 4096;

struct Stretch {
    points: Vec<GridPoint>,
    /// `(s, ṡ_max, ṡ_opt)` of the first timing.
    speed_curve: Vec<[f64; 3]>,
    law: TimeLaw,
    binding: Vec<Binding>,
    jerk_passes: usize,
    /// The second-order optimum of the given limits (the first timing).
    optimum: f64,
    /// The lower bound of its third-order optimum.
    third_order: f64,
    /// The limit (and arm) that makes it last longer than `optimum`, if
    /// one does ([`super::jerk_bound::Floor::cause`]).
    cause: Option<(&'static str, usize)>,
}

fn torque_rows(
    m: &Manipulator,
    points: &[GridPoint],
    dynamics: &dyn InverseDynamics,
) -> Result<Vec<TorqueRows>, MotionError> {
    points
        .iter()
        .map(|p| {
            let c = p.configuration();
            let g = dynamics.torque(m, &c, [0.0; 3], [0.0; 3]);
            let a = dynamics.torque(m, &c, [0.0; 3], p.dq);
            let b = dynamics.torque(m, &c, p.dq, p.ddq);
            match (g, a, b) {
                (Some(g), Some(a), Some(b)) => Ok(TorqueRows {
                    a: [a[0] - g[0], a[1] - g[1], a[2] - g[2]],
                    b: [b[0] - g[0], b[1] - g[1], b[2] - g[2]],
                    g,
                }),
                _ => Err(MotionError::Infeasible { s: p.s }),
            }
        })
        .collect()
}

/// The grid's `s` values on a stretch `[a, b]` of a path of `length`:
/// `count` over the whole path spread uniformly, or (`None`) on each piece
/// of the path (line, blend, spline segment) uniformly, as many as the
/// piece's share of [`AUTO_GRID`] (or of one per [`AUTO_SPACING`] of path,
/// whichever is more) plus one per [`TURN_PER_POINT`] of its
/// turning; with the points where the path's own feed changes, sorted and
/// without near-duplicates.
fn grid_s(path: &Path, (a, b): (f64, f64), length: f64, count: Option<usize>) -> Vec<f64> {
    let mut s_values = Vec::new();
    let mut uniform = |from: f64, to: f64, n: usize| {
        let n = n.max(1);
        for j in 0..n {
            s_values.push(from + (to - from) * j as f64 / n as f64);
        }
    };
    match count {
        Some(total) => {
            let n = ((total as f64) * (b - a) / length).round() as usize;
            uniform(a, b, n.max(2));
        }
        None => {
            let breaks: Vec<f64> = path.breaks().collect();
            for piece in breaks.windows(2) {
                let (from, to) = (piece[0].max(a), piece[1].min(b));
                if to <= from {
                    continue;
                }
                let share = (AUTO_GRID as f64).max(length / AUTO_SPACING) * (to - from) / length;
                let turn = turning(path, from, to) / TURN_PER_POINT;
                uniform(from, to, (share + turn).ceil() as usize);
            }
        }
    }
    s_values.push(b);
    if path.has_feeds() {
        s_values.extend(
            path.waypoint_s()
                .iter()
                .copied()
                .filter(|s| *s > a && *s < b),
        );
    }
    s_values.sort_by(f64::total_cmp);
    let close = 1e-9 * (b - a).max(1e-9);
    s_values.dedup_by(|later, kept| *later - *kept < close);
    // the stretch's end itself, never a point just before it
    if let Some(last) = s_values.last_mut() {
        *last = b;
    }
    s_values
}

/// How much the TCP path turns over `[from, to]` (∫ |p''| ds, sampled).
fn turning(path: &Path, from: f64, to: f64) -> f64 {
    path.turning(from, to, 64)
}

/// Times a path under the limits and samples it at the period.
///
/// The steps, each documented in its module: the path is split at its
/// stops (sharp corners, and its dwells, [`Path::with_dwells`], the robot
/// at rest between the stretches for their seconds); on each stretch the IK runs on a grid of `s`
/// (chosen from the path's and the joint path's curvature, or
/// `options.grid` points over the whole path) with the exact `q'`, `q''`
/// ([`crate::analysis::path_derivatives()`]); TOPP-RA gives the time-optimal
/// `ṡ(s)` under the velocity, acceleration, TCP and torque limits; with
/// jerk limits, a moving average of width `max_k a_k/j_k` makes `s̈`
/// continuous and jerk passes tighten the limits locally wherever a sample
/// exceeds one, re-running the timing (with the duration bounded first:
/// a trajectory that would exceed `options.max_samples` is refused before
/// any jerk pass); the moving parts are stretched uniformly so that the
/// whole lasts a whole number of periods; then every sample is solved by
/// the IK and checked, and if any limit is exceeded on the samples the
/// trajectory is stretched uniformly by exactly what it needs (velocity
/// scales as `1/λ`, acceleration `1/λ²`, jerk `1/λ³`) and sampled again.
///
/// ```
/// use axisym::motion::{plan, MotionLimits, Path, PlanOptions};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let path = Path::spline(&[[1.0, 0.0, 0.0], [1.3, 0.2, 0.05], [1.6, 0.0, 0.0]]).unwrap();
/// let limits = MotionLimits {
///     velocity: Some([2.0; 3]),
///     acceleration: Some([20.0; 3]),
///     ..Default::default()
/// };
/// let traj = plan(&m, &path, &limits, &PlanOptions::default(), None).unwrap();
/// let first = traj.samples.first().unwrap();
/// let last = traj.samples.last().unwrap();
/// assert_eq!((first.t, first.qd), (0.0, [0.0; 3]));
/// assert!((last.t - traj.summary.duration).abs() < 1e-12 && last.qd == [0.0; 3]);
/// assert!(traj.summary.peaks.velocity.iter().all(|f| *f <= 1.0 + 1e-6));
/// # Ok::<(), axisym::motion::MotionError>(())
/// ```
///
/// # Errors
///
/// Bad limits or options ([`MotionError::InvalidLimit`],
/// [`MotionError::MissingLimit`], [`MotionError::InvalidOption`],
/// [`MotionError::GridSize`], [`MotionError::NoMassModel`]); a path the
/// robot cannot follow ([`MotionError::is_path_error`]: out of reach, near a
/// singularity, changing assembly, or a limit not met even at rest), with
/// where along it.
pub fn plan(
    m: &Manipulator,
    path: &Path,
    limits: &MotionLimits,
    options: &PlanOptions,
    dynamics: Option<&dyn InverseDynamics>,
) -> Result<Trajectory, MotionError> {
    plan_with_progress(m, path, limits, options, dynamics, &|_| {})
}

/// [`plan()`], calling `progress` as it goes: after each stretch of the
/// path is timed, and after each chunk of samples is solved (for a long
/// trajectory from several threads, in no particular order; the counts only
/// grow within a step).
/// The result is [`plan()`]'s, whatever `progress` does.
///
/// ```
/// use axisym::motion::{plan_with_progress, MotionLimits, Path, PlanOptions, Progress};
/// use std::sync::Mutex;
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let path = Path::spline(&[[1.0, 0.0, 0.0], [1.3, 0.2, 0.05], [1.6, 0.0, 0.0]])?;
/// let limits = MotionLimits {
///     velocity: Some([2.0; 3]),
///     acceleration: Some([20.0; 3]),
///     ..Default::default()
/// };
/// let seen = Mutex::new(Vec::new());
/// let traj = plan_with_progress(&m, &path, &limits, &PlanOptions::default(), None, &|p| {
///     seen.lock().unwrap().push(p)
/// })?;
/// let seen = seen.into_inner().unwrap();
/// assert!(seen.contains(&Progress::Timing { s: path.length(), length: path.length() }));
/// let solved = seen.iter().filter_map(|p| match p {
///     Progress::Sampling { done, .. } => Some(*done),
///     _ => None,
/// });
/// assert_eq!(solved.max(), Some(traj.samples.len()));
/// # Ok::<(), axisym::motion::MotionError>(())
/// ```
///
/// # Errors
///
/// As [`plan()`].
pub fn plan_with_progress(
    m: &Manipulator,
    path: &Path,
    limits: &MotionLimits,
    options: &PlanOptions,
    dynamics: Option<&dyn InverseDynamics>,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Trajectory, MotionError> {
    limits.validate()?;
    options.validate()?;
    if limits.torque.is_some() && dynamics.is_none() {
        return Err(MotionError::NoMassModel);
    }
    let length = path.length();
    let mut bounds = Vec::new();
    let mut from = 0.0;
    for stop in path.stops() {
        bounds.push((from, stop));
        from = stop;
    }
    bounds.push((from, length));
    let rests = super::dwell::rests(path, &bounds);
    // what the whole lasts at least, stretch by stretch as they are timed
    let mut floor: f64 = rests.iter().sum();
    let max_points = super::limits::GRID_RANGE.1;
    let mut stretches = Vec::with_capacity(bounds.len());
    for &(a, b) in &bounds {
        let s_values = grid_s(path, (a, b), length, options.grid);
        let points = grid(
            m,
            path,
            s_values,
            options.grid.is_none(),
            options.max_condition,
            max_points / bounds.len(),
        )?;
        super::position::check(limits.position, points.iter().map(|p| (p.s, p.tcp, p.q)))?;
        let torque = match dynamics {
            Some(d) if limits.torque.is_some() => Some(torque_rows(m, &points, d)?),
            _ => None,
        };
        if let (Some(limit), Some(rows)) = (limits.torque, torque.as_deref()) {
            // at rest at both ends of the stretch the drives hold the pose
            for (p, t) in [(points.first(), rows.first()), (points.last(), rows.last())] {
                if let (Some(p), Some(t)) = (p, t) {
                    if let Some(k) =
                        (0..3).find(|&k| !(t.g[k].abs() <= limit[k] * super::topp::MARGIN))
                    {
                        return Err(MotionError::HoldingTorque {
                            s: p.s,
                            drive: k + 1,
                            torque: t.g[k],
                            limit: limit[k],
                        });
                    }
                }
            }
        }
        let scales = alloc::vec![Scale::default(); points.len()];
        let profile = time_optimal(&points, limits, torque.as_deref(), &scales)?;
        let speed_curve = profile
            .s
            .iter()
            .zip(&profile.x_max)
            .zip(&profile.x)
            .map(|((s, x_max), x)| [*s, x_max.sqrt(), x.max(0.0).sqrt()])
            .collect();
        let law = TimeLaw::new(&profile)?;
        let optimum = law.optimal_duration();
        // with jerk limits, the accelerations the timing starts from
        let window = match (limits.jerk, limits.acceleration) {
            (Some(jerk), Some(accel)) => (0..3).map(|k| accel[k] / jerk[k]).fold(0.0, f64::max),
            _ => 0.0,
        };
        let second_order = |alpha: f64| {
            let scaled = super::jerk_timing::scaled(points.len(), alpha);
            let profile = time_optimal(&points, limits, torque.as_deref(), &scaled)?;
            let law = TimeLaw::new(&profile)?;
            Ok::<_, MotionError>((law.optimal_duration(), (law, profile.binding)))
        };
        let accelerating = super::jerk_timing::accelerating_time(&profile);
        let start = super::jerk_scale::choose(
            optimum,
            accelerating,
            window,
            (law, profile.binding),
            second_order,
        )?;
        // and the scale whose window spans its own timing
        let spanning = match super::jerk_scale::spanning(start.scale) {
            Some(alpha) => Some((alpha, second_order(alpha)?)),
            None => None,
        };
        let planned = spanning
            .as_ref()
            .map_or(f64::INFINITY, |(alpha, (d, _))| d + alpha * window);
        let least = super::jerk_bound::floor(
            &points,
            optimum,
            (start.duration + start.scale * window).min(planned),
            limits,
        );
        floor += least.planned;
        // refused before the jerk passes, whose work grows with the duration
        let count = floor / options.period * (1.0 - 1e-12);
        if count > options.max_samples as f64 {
            return Err(MotionError::TooManySamples {
                duration: floor,
                samples: count.ceil(),
                max: options.max_samples,
                limit: least.cause,
            });
        }
        let (law, binding) = start.timed;
        let mut stretch = Stretch {
            speed_curve,
            law,
            binding,
            points,
            jerk_passes: 0,
            optimum,
            third_order: least.third_order,
            cause: least.cause,
        };
        if let Some(jerk) = limits.jerk.filter(|_| window > 0.0) {
            let timing = super::jerk_timing::JerkTiming {
                points: &stretch.points,
                limits,
                torque: torque.as_deref(),
                jerk,
                period: options.period,
            };
            let (law, binding) = (stretch.law, stretch.binding);
            let mut best = timing.run(start.scale, start.scale * window, law, binding, false)?;
            if let Some((alpha, (_, (law, binding)))) = spanning {
                let other = timing.run(alpha, alpha * window, law, binding, true)?;
                if other.0.duration() < best.0.duration() {
                    best = other;
                }
            }
            (stretch.law, stretch.binding, stretch.jerk_passes) = best;
        }
        stretches.push(stretch);
        progress(Progress::Timing { s: b, length });
    }
    let timed = Timed { stretches, rests };
    sample_and_check(m, path, limits, options, dynamics, timed, progress)
}

/// The timed stretches and the rests between them ([`super::dwell`]).
struct Timed {
    stretches: Vec<Stretch>,
    rests: Vec<f64>,
}

fn sample_and_check(
    m: &Manipulator,
    path: &Path,
    limits: &MotionLimits,
    options: &PlanOptions,
    dynamics: Option<&dyn InverseDynamics>,
    timed: Timed,
    progress: &(dyn Fn(Progress) + Sync),
) -> Result<Trajectory, MotionError> {
    let Timed {
        mut stretches,
        rests,
    } = timed;
    let rest: f64 = rests.iter().sum();
    let period = options.period;
    let optimal: f64 = stretches.iter().map(|s| s.law.optimal_duration()).sum();
    let jerk_window = stretches.first().map_or(0.0, |s| s.law.window());
    let mut lambda = 1.0;
    let mut samples = Vec::new();
    let mut statics = Vec::new();
    let mut peaks = Peaks::default();
    for attempt in 0..6 {
        // whole periods: stretch every moving part alike, not the rests
        let moving: f64 = stretches.iter().map(|s| s.law.duration()).sum();
        let (count, rounding) = super::dwell::whole_periods(moving, rest, period);
        if count > options.max_samples as f64 {
            return Err(MotionError::TooManySamples {
                duration: moving + rest,
                samples: count,
                max: options.max_samples,
                limit: stretches.iter().find_map(|s| s.cause),
            });
        }
        lambda *= rounding;
        stretches = stretches
            .into_iter()
            .map(|s| Stretch {
                law: s.law.stretched(rounding),
                ..s
            })
            .collect();
        samples = sample(
            m,
            path,
            &stretches,
            &rests,
            count as usize,
            period,
            dynamics,
            limits.torque.is_some(),
            &mut statics,
            &|done| {
                progress(Progress::Sampling {
                    done,
                    total: count as usize + 1,
                    attempt,
                })
            },
        )?;
        super::position::check(limits.position, samples.iter().map(|x| (x.s, x.tcp, x.q)))?;
        let (p, need) = super::check::check(&samples, &statics, limits, path, period);
        peaks = p;
        if need <= 1.0 || attempt == 5 {
            break;
        }
        stretches = stretches
            .into_iter()
            .map(|s| Stretch {
                law: s.law.stretched(need),
                ..s
            })
            .collect();
        lambda *= need;
    }
    let mut binding: Vec<BindingRun> = Vec::new();
    for s in &stretches {
        for (i, b) in s.binding.iter().enumerate() {
            // consecutive intervals share the gridpoint: equal to the bit
            let (from, to) = (s.points[i].s, s.points[i + 1].s);
            match binding.last_mut() {
                Some(run) if run.binding == *b && run.to.to_bits() == from.to_bits() => run.to = to,
                _ => binding.push(BindingRun {
                    from,
                    to,
                    binding: *b,
                }),
            }
        }
    }
    let duration = samples.last().map_or(0.0, |s| s.t);
    let second_order: f64 = stretches.iter().map(|s| s.optimum).sum::<f64>() + rest;
    let jerk = limits.jerk.is_some();
    Ok(Trajectory {
        summary: Summary {
            duration,
            optimal_duration: optimal,
            second_order_optimum: second_order,
            jerk_cost: (jerk && second_order > 0.0).then(|| duration / second_order - 1.0),
            third_order_lower_bound: jerk
                .then(|| stretches.iter().map(|s| s.third_order).sum::<f64>() + rest),
            dwell_time: rest,
            length: path.length(),
            grid_points: stretches.iter().map(|s| s.points.len()).sum(),
            jerk_window,
            jerk_passes: stretches.iter().map(|s| s.jerk_passes).max().unwrap_or(0),
            time_stretch: lambda,
            binding,
            peaks,
            speed_curve: stretches
                .iter()
                .flat_map(|s| s.speed_curve.iter().copied())
                .collect(),
        },
        samples,
    })
}

/// Samples the stretches one after the other at the period, each sample a
/// pose solved by the IK with its exact derivatives.
#[allow(clippy::too_many_arguments)]
fn sample(
    m: &Manipulator,
    path: &Path,
    stretches: &[Stretch],
    rests: &[f64],
    count: usize,
    period: f64,
    dynamics: Option<&dyn InverseDynamics>,
    statics_wanted: bool,
    statics: &mut Vec<[f64; 3]>,
    solved: &(dyn Fn(usize) + Sync),
) -> Result<Vec<Sample>, MotionError> {
    let done = AtomicUsize::new(0);
    // between the stretches, at rest where the one before ends
    let starts = super::dwell::starts(stretches.iter().map(|s| s.law.duration()), rests);
    let last_s = path.length();
    let state_at = |k: usize| {
        let t = k as f64 * period;
        let j = starts.partition_point(|t0| *t0 <= t).saturating_sub(1);
        let mut state = stretches[j].law.at(t - starts[j]);
        if k == count {
            state.s = last_s;
            state.sd = 0.0;
            state.sdd = 0.0;
        }
        (t, j, state)
    };
    let make = |k: usize, t: f64, state: &PathState, p: &GridPoint| -> (Sample, [f64; 3]) {
        let mut qd = [0.0; 3];
        let mut qdd = [0.0; 3];
        let mut tcp_velocity = [0.0; 3];
        let mut tcp_acceleration = [0.0; 3];
        for i in 0..3 {
            qd[i] = p.dq[i] * state.sd;
            qdd[i] = p.dq[i] * state.sdd + p.ddq[i] * state.sd * state.sd;
            tcp_velocity[i] = p.dp[i] * state.sd;
            tcp_acceleration[i] = p.dp[i] * state.sdd + p.ddp[i] * state.sd * state.sd;
        }
        let c = p.configuration();
        let tau = dynamics.and_then(|d| d.torque(m, &c, qd, qdd));
        // the torque at rest there: what a uniform stretch leaves (for a
        // torque limit's check), and what the drives hold at the ends
        let at_rest = match dynamics {
            Some(d) if statics_wanted || k == 0 || k == count => {
                d.torque(m, &c, [0.0; 3], [0.0; 3]).unwrap_or([0.0; 3])
            }
            _ => [0.0; 3],
        };
        let sample = Sample {
            t,
            s: state.s,
            sd: state.sd,
            sdd: state.sdd,
            tcp: p.tcp,
            tcp_velocity,
            tcp_acceleration,
            phi: p.phi,
            q: p.q,
            qd,
            qdd,
            tau,
        };
        (sample, at_rest)
    };
    // Chunks of samples, each sample's IK seeded from the sample before its
    // group of four (the chunk's first group from the grid's nearest
    // point), the four solved together in SIMD lanes: the samples do not
    // depend on the thread count.
    let chunk =
        |c: usize, slots: &mut [Sample], rests: &mut [[f64; 3]]| -> Result<(), MotionError> {
            let from = c * SAMPLE_CHUNK;
            let (_, j, state) = state_at(from);
            let points = &stretches[j].points;
            let nearest = points
                .partition_point(|p| p.s < state.s)
                .min(points.len() - 1);
            let mut near = points[nearest];
            let n = slots.len();
            let mut put = |i: usize, (sample, at_rest): (Sample, [f64; 3])| {
                slots[i] = sample;
                rests[i] = at_rest;
            };
            let mut i = 0;
            while i < n {
                let k = from + i;
                if n - i >= 4 {
                    let states: [(f64, usize, PathState); 4] =
                        core::array::from_fn(|l| state_at(k + l));
                    let solved =
                        points4(m, path, states.map(|(_, _, st)| st.s), f64::INFINITY, &near)?;
                    for (l, (p, (t, _, st))) in solved.iter().zip(&states).enumerate() {
                        put(i + l, make(k + l, *t, st, p));
                    }
                    near = solved[3];
                    i += 4;
                } else {
                    let (t, _, st) = state_at(k);
                    let p = point(m, path, st.s, f64::INFINITY, Some(&near))?;
                    put(i, make(k, t, &st, &p));
                    near = p;
                    i += 1;
                }
            }
            solved(done.fetch_add(n, Ordering::Relaxed) + n);
            Ok(())
        };
    // every slot is written by its chunk (or the whole call fails)
    let blank = Sample {
        t: 0.0,
        s: 0.0,
        sd: 0.0,
        sdd: 0.0,
        tcp: [0.0; 3],
        tcp_velocity: [0.0; 3],
        tcp_acceleration: [0.0; 3],
        phi: 0.0,
        q: [0.0; 3],
        qd: [0.0; 3],
        qdd: [0.0; 3],
        tau: None,
    };
    let mut out = alloc::vec![blank; count + 1];
    statics.clear();
    statics.resize(count + 1, [0.0; 3]);
    // the same chunks on one thread or on all: the same samples
    let parallel = cfg!(feature = "std") && out.len() >= PARALLEL_SAMPLES;
    #[cfg(feature = "std")]
    if parallel {
        use rayon::prelude::*;
        let results: Vec<Result<(), MotionError>> = out
            .par_chunks_mut(SAMPLE_CHUNK)
            .zip(statics.par_chunks_mut(SAMPLE_CHUNK))
            .enumerate()
            .map(|(c, (slots, rests))| chunk(c, slots, rests))
            .collect();
        // the first failure along the path
        results.into_iter().collect::<Result<(), MotionError>>()?;
    }
    if !parallel {
        for (c, (slots, rests)) in out
            .chunks_mut(SAMPLE_CHUNK)
            .zip(statics.chunks_mut(SAMPLE_CHUNK))
            .enumerate()
        {
            chunk(c, slots, rests)?;
        }
    }
    if dynamics.is_none() {
        statics.clear();
    }
    // the angles continued from sample to sample across ±π
    for k in 1..out.len() {
        let (before, after) = out.split_at_mut(k);
        let (prev, next) = (&before[k - 1], &mut after[0]);
        for i in 0..3 {
            next.q[i] += turns_to(prev.q[i], next.q[i]);
        }
        next.phi += turns_to(prev.phi, next.phi);
    }
    // the ends at rest exactly, holding the pose
    for end in [0, out.len().saturating_sub(1)] {
        if let Some(sample) = out.get_mut(end) {
            if let (Some(_), Some(g)) = (sample.tau, statics.get(end)) {
                sample.tau = Some(*g);
            }
            sample.sd = 0.0;
            sample.sdd = 0.0;
            sample.qd = [0.0; 3];
            sample.qdd = [0.0; 3];
            sample.tcp_velocity = [0.0; 3];
            sample.tcp_acceleration = [0.0; 3];
        }
    }
    Ok(out)
}
