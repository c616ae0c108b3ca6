//! The motion planner: every sample a solved pose on the path, rest at both
//! ends, time in whole periods, every limit held on the samples (from the
//! samples' derivatives and from finite differences of `q`), bad input named,
//! a path the robot cannot follow refused with where; on presets and on
//! random manipulators of every clustering.

// Exact values are the point where compared exactly (t = 0 at the start,
// rest exactly at the ends); per-arm loops index several arrays.
#![allow(clippy::float_cmp, clippy::needless_range_loop)]

mod common;

use axisym::motion::{
    plan, plan_with_progress, MotionError, MotionLimits, Path, PlanOptions, Progress, Trajectory,
};
use axisym::Manipulator;
use common::{random_manipulator, Clustering, CLUSTERINGS};
use proptest::prelude::*;

fn limits() -> MotionLimits {
    MotionLimits {
        velocity: Some([2.5, 3.0, 3.5]),
        acceleration: Some([25.0, 30.0, 35.0]),
        ..Default::default()
    }
}

/// Checks the contract of a trajectory; returns the largest fraction of a
/// limit seen, by kind: (velocity, acceleration, jerk).
fn check(
    m: &Manipulator,
    path: &Path,
    traj: &Trajectory,
    limits: &MotionLimits,
    period: f64,
) -> [f64; 3] {
    let s = &traj.samples;
    assert!(s.len() >= 3);
    let (first, last) = (&s[0], &s[s.len() - 1]);
    assert_eq!(first.t, 0.0);
    assert_eq!(
        (first.qd, first.qdd, last.qd, last.qdd),
        ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3])
    );
    assert_eq!(first.s, 0.0);
    assert!((last.s - path.length()).abs() < 1e-12);
    let mut worst = [0.0_f64; 3];
    for (k, x) in s.iter().enumerate() {
        // time in whole periods, strictly increasing
        assert!(
            (x.t - k as f64 * period).abs() < 1e-9 * (1.0 + x.t),
            "t[{k}]"
        );
        // on the path, and a pose that closes
        let on = path.at(x.s).p;
        for i in 0..3 {
            assert!((on[i] - x.tcp[i]).abs() < 1e-12);
        }
        assert!(m.max_closure_error(x.q, x.tcp, x.phi) < 1e-10 * m.scale());
        for i in 0..3 {
            if let Some(v) = limits.velocity {
                worst[0] = worst[0].max(x.qd[i].abs() / v[i]);
            }
            if let Some(a) = limits.acceleration {
                worst[1] = worst[1].max(x.qdd[i].abs() / a[i]);
            }
        }
        if k > 0 && k + 1 < s.len() {
            for i in 0..3 {
                let (qm, q0, qp) = (s[k - 1].q[i], x.q[i], s[k + 1].q[i]);
                if let Some(v) = limits.velocity {
                    worst[0] = worst[0].max(((qp - qm) / (2.0 * period)).abs() / v[i]);
                }
                if let Some(a) = limits.acceleration {
                    worst[1] =
                        worst[1].max(((qp - 2.0 * q0 + qm) / (period * period)).abs() / a[i]);
                }
                // the derivatives are those of the samples
                let fd = (qp - qm) / (2.0 * period);
                let scale = limits.velocity.map_or(1.0, |v| v[i]);
                assert!(
                    (fd - x.qd[i]).abs() < 2e-2 * scale,
                    "qd[{k}][{i}] {fd} vs {}",
                    x.qd[i]
                );
            }
        }
        if let Some(j) = limits.jerk {
            if k + 1 < s.len() {
                for i in 0..3 {
                    worst[2] = worst[2].max(((s[k + 1].qdd[i] - x.qdd[i]) / period).abs() / j[i]);
                }
            }
        }
    }
    worst
}

#[test]
fn the_radial_sweep_is_timed_within_the_limits_on_every_preset() {
    let waypoints: Vec<[f64; 3]> = (0..=15).map(|i| [0.6 + 0.1 * i as f64, 0.0, 0.0]).collect();
    let path = Path::spline(&waypoints).unwrap();
    for name in [
        "tau-triangular",
        "tau-quadrilateral",
        "symmetric-parallel",
        "triangular-411-a",
    ] {
        let m = axisym::presets::get(name).unwrap();
        let limits = limits();
        let traj = match plan(&m, &path, &limits, &PlanOptions::default(), None) {
            Ok(t) => t,
            // a preset whose workspace ends before 2.1 m refuses with where
            Err(e) => {
                assert!(e.is_path_error(), "{name}: {e}");
                continue;
            }
        };
        let worst = check(&m, &path, &traj, &limits, 1e-3);
        assert!(worst[0] <= 1.001 && worst[1] <= 1.001, "{name}: {worst:?}");
        // time-optimal: some limit is reached
        assert!(worst[0].max(worst[1]) > 0.99, "{name}: {worst:?}");
        assert!(traj.summary.duration >= traj.summary.optimal_duration);
        assert!(
            traj.summary.duration < traj.summary.optimal_duration + 2e-3,
            "{name}"
        );
    }
}

/// A long trajectory runs its grid and its samples on all cores (a short
/// one on the calling thread): the same samples, bit for bit, on one thread
/// and on two, and within every limit.
#[test]
fn a_long_trajectory_is_the_same_on_one_thread_and_on_two() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let waypoints: Vec<[f64; 3]> = (0..14)
        .map(|i| {
            let u = i as f64 / 13.0;
            [0.6 + 1.3 * u, 0.2 * (3.0 * u).sin(), 0.05 * (2.0 * u).cos()]
        })
        .collect();
    let path = Path::spline(&waypoints).unwrap();
    let options = PlanOptions {
        grid: Some(1500),
        period: 1e-4,
        ..PlanOptions::default()
    };
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| plan(&m, &path, &limits(), &options, None).unwrap())
    };
    let (one, two) = (run(1), run(2));
    assert!(one.summary.grid_points >= 1500 && one.samples.len() > 5000);
    assert_eq!(one.samples.len(), two.samples.len());
    for (a, b) in one.samples.iter().zip(&two.samples) {
        let bits = |s: &axisym::motion::Sample| {
            let mut v = vec![s.t, s.s, s.phi];
            v.extend(s.q.iter().chain(&s.qd).chain(&s.qdd).chain(&s.tcp));
            v.into_iter().map(f64::to_bits).collect::<Vec<_>>()
        };
        assert_eq!(bits(a), bits(b), "at t = {}", a.t);
    }
    let worst = check(&m, &path, &one, &limits(), options.period);
    assert!(worst[0] <= 1.001 && worst[1] <= 1.001, "{worst:?}");
}

#[test]
fn jerk_limits_hold_on_the_samples_and_cost_time() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let waypoints = [
        [1.0, -0.4, -0.2],
        [1.0, -0.4, -0.05],
        [1.4, 0.5, -0.05],
        [1.4, 0.5, -0.2],
    ];
    let path = Path::blended(&waypoints, 0.02).unwrap();
    let second = plan(&m, &path, &limits(), &PlanOptions::default(), None).unwrap();
    let jerk = MotionLimits {
        jerk: Some([400.0, 500.0, 600.0]),
        ..limits()
    };
    let third = plan(&m, &path, &jerk, &PlanOptions::default(), None).unwrap();
    let worst = check(&m, &path, &third, &jerk, 1e-3);
    assert!(
        worst[0] <= 1.001 && worst[1] <= 1.001 && worst[2] <= 1.02,
        "{worst:?}"
    );
    assert!(third.summary.duration > second.summary.duration);
    assert!(third.summary.jerk_window > 0.0);
    // the blended path passes within its tolerance of the corners
    for corner in &waypoints[1..3] {
        assert!(path.distance_to(*corner) <= 0.02 + 1e-12);
    }
}

#[test]
fn a_low_jerk_limit_costs_what_the_move_needs() {
    // a 0.1 m line at 20 rad/s²: the smoothing window a/j would be 20 s at
    // j = 1, against a move whose jerk-limited optimum takes ~1.5 s (the
    // slowest joint's own rest-to-rest time, which bounds it from below)
    let path = Path::blended(&[[1.2, 0.0, 0.0], [1.3, 0.0, 0.0]], 0.0).unwrap();
    for name in ["tau-quadrilateral", "tau-triangular", "symmetric-parallel"] {
        let m = axisym::presets::get(name).unwrap();
        for j in [1.0, 10.0, 50.0] {
            let limits = MotionLimits {
                velocity: Some([2.0; 3]),
                acceleration: Some([20.0; 3]),
                jerk: Some([j; 3]),
                ..Default::default()
            };
            let traj = plan(&m, &path, &limits, &PlanOptions::default(), None).unwrap();
            let worst = check(&m, &path, &traj, &limits, 1e-3);
            assert!(
                worst[0] <= 1.001 && worst[1] <= 1.001 && worst[2] <= 1.02,
                "{name}, j {j}: {worst:?}"
            );
            let s = &traj.summary;
            let bound = s.third_order_lower_bound.unwrap();
            assert!(
                s.duration <= 1.05 * bound,
                "{name}, j {j}: {} s against at least {bound} s",
                s.duration
            );
            println!(
                "{name}, j {j}: {:.4} s, {:.4}× the bound {bound:.4} s (window {:.4} s, a/j {:.4} s)",
                s.duration,
                s.duration / bound,
                s.jerk_window,
                20.0 / j
            );
        }
    }
}

#[test]
fn tcp_limits_and_feeds_hold() {
    let m = axisym::presets::get("symmetric-parallel").unwrap();
    let waypoints = [[1.0, 0.0, 0.0], [1.3, 0.2, 0.05], [1.6, 0.0, 0.0]];
    let path = Path::spline(&waypoints)
        .unwrap()
        .with_feeds(vec![0.8, 0.3])
        .unwrap();
    let limits = MotionLimits {
        feed: Some(1.0),
        tcp_acceleration: Some(5.0),
        ..limits()
    };
    let traj = plan(&m, &path, &limits, &PlanOptions::default(), None).unwrap();
    check(&m, &path, &traj, &limits, 1e-3);
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let split = path.waypoint_s()[1];
    for s in &traj.samples {
        let feed = if s.s < split { 0.8 } else { 0.3 };
        assert!(
            norm(s.tcp_velocity) <= feed * (1.0 + 1e-6),
            "{} at s = {}",
            norm(s.tcp_velocity),
            s.s
        );
        assert!(norm(s.tcp_acceleration) <= 5.0 * (1.0 + 1e-6));
    }
    assert!(traj.summary.peaks.feed > 0.29);
}

#[test]
fn a_sharp_corner_is_taken_at_rest() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let waypoints = [[1.0, 0.0, 0.0], [1.3, 0.0, 0.0], [1.3, 0.3, 0.0]];
    let path = Path::blended(&waypoints, 0.0).unwrap();
    assert_eq!(path.stops().len(), 1);
    let traj = plan(&m, &path, &limits(), &PlanOptions::default(), None).unwrap();
    check(&m, &path, &traj, &limits(), 1e-3);
    let corner = traj
        .samples
        .iter()
        .min_by(|a, b| (a.s - 0.3).abs().total_cmp(&(b.s - 0.3).abs()))
        .unwrap();
    assert!(corner.sd < 0.05, "{}", corner.sd);
}

#[test]
fn progress_reports_each_step_and_changes_nothing() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    // a sharp corner: two stretches, timed one after the other
    let path = Path::blended(&[[1.0, 0.0, 0.0], [1.3, 0.0, 0.0], [1.3, 0.3, 0.0]], 0.0).unwrap();
    let limits = MotionLimits {
        jerk: Some([400.0, 500.0, 600.0]),
        ..limits()
    };
    let options = PlanOptions::default();
    let seen = std::sync::Mutex::new(Vec::new());
    let traj = plan_with_progress(&m, &path, &limits, &options, None, &|p| {
        seen.lock().unwrap().push(p)
    })
    .unwrap();
    let alone = plan(&m, &path, &limits, &options, None).unwrap();
    assert_eq!(traj.samples, alone.samples);
    let seen = seen.into_inner().unwrap();
    let timing: Vec<f64> = seen
        .iter()
        .filter_map(|p| match p {
            Progress::Timing { s, length } => {
                assert_eq!(*length, path.length());
                Some(*s)
            }
            _ => None,
        })
        .collect();
    assert_eq!(timing, vec![path.stops()[0], path.length()]);
    // the timing comes first, then the samples; every attempt reaches all
    let first_sample = seen
        .iter()
        .position(|p| matches!(p, Progress::Sampling { .. }))
        .unwrap();
    assert_eq!(first_sample, timing.len());
    let attempts = seen
        .iter()
        .filter_map(|p| match p {
            Progress::Sampling { attempt, .. } => Some(*attempt),
            _ => None,
        })
        .max()
        .unwrap();
    for a in 0..=attempts {
        let done: Vec<usize> = seen
            .iter()
            .filter_map(|p| match p {
                Progress::Sampling {
                    done,
                    total,
                    attempt,
                } if *attempt == a => {
                    assert!(*done <= *total && *done > 0);
                    Some(*done)
                }
                _ => None,
            })
            .collect();
        assert_eq!(done.iter().max(), Some(&traj.samples.len()), "attempt {a}");
    }
    assert!(seen.iter().all(|p| (0.0..=1.0).contains(&p.fraction())));
}

#[test]
fn bad_input_is_named() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let path = Path::spline(&[[1.0, 0.0, 0.0], [1.2, 0.0, 0.0]]).unwrap();
    let o = PlanOptions::default();
    let bad = |l: MotionLimits| plan(&m, &path, &l, &o, None).unwrap_err();
    assert!(matches!(
        bad(MotionLimits::default()),
        MotionError::MissingLimit { .. }
    ));
    let nan = MotionLimits {
        velocity: Some([1.0, f64::NAN, 1.0]),
        ..limits()
    };
    assert!(matches!(
        bad(nan),
        MotionError::InvalidLimit { field: "velocity", arm: Some(2), value } if value.is_nan()
    ));
    let zero = MotionLimits {
        acceleration: Some([1.0, 1.0, 0.0]),
        ..limits()
    };
    assert!(matches!(
        bad(zero),
        MotionError::InvalidLimit {
            field: "acceleration",
            arm: Some(3),
            ..
        }
    ));
    let neg = MotionLimits {
        feed: Some(-1.0),
        ..limits()
    };
    assert!(matches!(
        bad(neg),
        MotionError::InvalidLimit {
            field: "feed",
            arm: None,
            ..
        }
    ));
    let torque = MotionLimits {
        torque: Some([1.0; 3]),
        ..limits()
    };
    assert_eq!(bad(torque), MotionError::NoMassModel);
    for period in [0.0, -1e-3, f64::NAN, 2.0] {
        let e = plan(&m, &path, &limits(), &PlanOptions { period, ..o }, None).unwrap_err();
        assert!(
            matches!(
                e,
                MotionError::InvalidOption {
                    option: "period",
                    ..
                }
            ),
            "{e}"
        );
    }
    let e = plan(
        &m,
        &path,
        &limits(),
        &PlanOptions { grid: Some(3), ..o },
        None,
    )
    .unwrap_err();
    assert!(matches!(e, MotionError::GridSize { requested: 3, .. }));
    let e = plan(
        &m,
        &path,
        &limits(),
        &PlanOptions {
            grid: Some(usize::MAX),
            ..o
        },
        None,
    )
    .unwrap_err();
    assert!(matches!(e, MotionError::GridSize { .. }));
    for max_samples in [0, axisym::motion::MAX_SAMPLES + 1] {
        let e = plan(
            &m,
            &path,
            &limits(),
            &PlanOptions { max_samples, ..o },
            None,
        )
        .unwrap_err();
        assert!(
            matches!(
                e,
                MotionError::InvalidOption {
                    option: "max_samples",
                    ..
                }
            ),
            "{e}"
        );
    }
    // a cap one below the trajectory's periods refuses it, naming both;
    // the cap at its periods takes it
    let whole = plan(&m, &path, &limits(), &o, None).unwrap();
    let cap = (whole.summary.duration / o.period).round() as usize - 1;
    let e = plan(
        &m,
        &path,
        &limits(),
        &PlanOptions {
            max_samples: cap,
            ..o
        },
        None,
    )
    .unwrap_err();
    assert!(
        matches!(e, MotionError::TooManySamples { max, samples, .. } if max == cap && samples > cap as f64),
        "{e}"
    );
    assert!(plan(
        &m,
        &path,
        &limits(),
        &PlanOptions {
            max_samples: cap + 1,
            ..o
        },
        None
    )
    .is_ok());
    assert_eq!(
        Path::spline(&[[1.0, 0.0, 0.0], [1.0, 0.0, 0.0]]).unwrap_err(),
        MotionError::DuplicateWaypoint { row: 2 }
    );
    assert!(!MotionError::DuplicateWaypoint { row: 2 }.is_path_error());
}

#[test]
fn a_path_out_of_reach_is_refused_with_where() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let path = Path::spline(&[[1.0, 0.0, 0.0], [5.0, 0.0, 0.0]]).unwrap();
    let e = plan(&m, &path, &limits(), &PlanOptions::default(), None).unwrap_err();
    assert!(e.is_path_error(), "{e}");
    match e {
        MotionError::Unreachable { s, tcp, .. } => {
            assert!(s > 0.0 && s < 4.0);
            assert!(tcp[0] > 1.0 && tcp[0] < 5.0);
        }
        MotionError::Singular { s, .. } | MotionError::NoDerivative { s, .. } => assert!(s > 0.0),
        other => panic!("{other}"),
    }
}

#[test]
fn the_duration_converges_with_the_grid() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let path = Path::spline(&[[0.8, -0.3, 0.0], [1.2, 0.2, 0.1], [1.7, 0.0, -0.1]]).unwrap();
    let duration = |n: usize| {
        plan(
            &m,
            &path,
            &limits(),
            &PlanOptions {
                grid: Some(n),
                period: 1e-4,
                ..Default::default()
            },
            None,
        )
        .unwrap()
        .summary
        .optimal_duration
    };
    let (d250, d1000, d4000) = (duration(250), duration(1000), duration(4000));
    // from above (the constraints hold at both ends of every interval), and
    // first order in the spacing
    assert!(
        d250 >= d1000 - 1e-9 && d1000 >= d4000 - 1e-9,
        "{d250} {d1000} {d4000}"
    );
    assert!(
        (d1000 - d4000) < 0.5 * (d250 - d1000) + 1e-6,
        "{d250} {d1000} {d4000}"
    );
    assert!((d1000 - d4000) / d4000 < 2e-3);
}

fn clustering() -> impl Strategy<Value = Clustering> {
    prop::sample::select(CLUSTERINGS.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// On random manipulators of every clustering, a random smooth path
    /// near home and random limits: the planner either refuses the path as
    /// one the robot cannot follow, or every limit holds on the samples.
    #[test]
    fn random_manipulators_paths_and_limits(
        seed in any::<u64>(), c in clustering(),
        offsets in prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), 3),
        v in 1.0f64..5.0, a in 5.0f64..60.0,
        // high jerk limits (the given accelerations) and low ones (scaled to the move)
        jerk in prop::option::of(prop_oneof![200.0f64..2000.0, 0.5f64..50.0]),
    ) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        let reach = 0.05 * m.scale();
        let mut waypoints = vec![g.tcp];
        for (dx, dy, dz) in &offsets {
            let last = *waypoints.last().unwrap();
            waypoints.push([last[0] + reach * dx, last[1] + reach * dy, last[2] + 0.5 * reach * dz]);
        }
        let Ok(path) = Path::spline(&waypoints) else { return Ok(()) };
        let limits = MotionLimits {
            velocity: Some([v, 1.2 * v, 0.8 * v]),
            acceleration: Some([a, 0.7 * a, 1.3 * a]),
            jerk: jerk.map(|j| [j, j, j]),
            ..Default::default()
        };
        match plan(m, &path, &limits, &PlanOptions::default(), None) {
            Ok(traj) => {
                let worst = check(m, &path, &traj, &limits, 1e-3);
                prop_assert!(worst[0] <= 1.001 && worst[1] <= 1.001 && worst[2] <= 1.02, "{:?}", worst);
            }
            Err(e) => prop_assert!(e.is_path_error(), "{}", e),
        }
    }
}

/// The samples at rest at `s` (its TCP fixed): the first and last time.
fn rest_span(traj: &Trajectory, s: f64) -> (f64, f64) {
    let resting: Vec<_> = traj
        .samples
        .iter()
        .filter(|x| (x.s - s).abs() < 1e-12 && x.qd == [0.0; 3] && x.sd == 0.0)
        .collect();
    assert!(!resting.is_empty(), "no sample at rest at s = {s}");
    for x in &resting {
        assert_eq!(x.tcp, resting[0].tcp, "the TCP moves during the rest");
    }
    (resting[0].t, resting[resting.len() - 1].t)
}

#[test]
fn a_dwell_rests_at_its_point_for_its_seconds() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    // a dwell midway along a straight line (no corner there), and rests
    // before the start and after the end
    let w = [
        [1.0, -0.3, 0.0],
        [1.2, -0.3, 0.0],
        [1.4, -0.3, 0.0],
        [1.4, 0.0, 0.0],
    ];
    let bare = Path::blended(&w, 5e-3).unwrap();
    let stopping = bare.clone().with_dwells(&[(1, 0.0)]).unwrap();
    let path = bare
        .clone()
        .with_dwells(&[(0, 0.2), (1, 0.5), (3, 0.3)])
        .unwrap();
    assert!(bare.stops().is_empty());
    assert_eq!(path.stops(), [path.waypoint_s()[1]]);
    for limits in [
        limits(),
        MotionLimits {
            jerk: Some([600.0; 3]),
            ..limits()
        },
    ] {
        let o = PlanOptions::default();
        let stop = plan(&m, &stopping, &limits, &o, None).unwrap();
        let traj = plan(&m, &path, &limits, &o, None).unwrap();
        check(&m, &path, &traj, &limits, o.period);
        let p = o.period;
        let within = |span: (f64, f64), from: f64, seconds: f64| {
            let long = span.1 - span.0;
            assert!(
                (long - seconds).abs() <= p + 1e-9 && (span.0 - from).abs() <= p + 1e-9,
                "rest {span:?}, {seconds} s from {from} s wanted"
            );
        };
        within(rest_span(&traj, 0.0), 0.0, 0.2);
        let middle = rest_span(&traj, path.waypoint_s()[1]);
        within(middle, middle.0, 0.5);
        let end = traj.summary.duration;
        within(rest_span(&traj, path.length()), end - 0.3, 0.3);
        // the dwells add their time, and only that: the motion is the
        // same as with a bare stop there
        let grown = traj.summary.duration - stop.summary.duration;
        assert!((grown - 1.0).abs() <= 2.0 * p + 1e-9, "{grown}");
        assert_eq!(traj.summary.dwell_time, 1.0);
        let optimum = traj.summary.second_order_optimum - stop.summary.second_order_optimum;
        assert!((optimum - 1.0).abs() < 1e-9, "{optimum}");
    }
    // a dwell inside a corner blend is refused
    let corner = [[1.0, -0.3, 0.0], [1.4, -0.3, 0.0], [1.4, 0.3, 0.0]];
    let e = Path::blended(&corner, 5e-3)
        .unwrap()
        .with_dwells(&[(1, 0.5)])
        .unwrap_err();
    assert!(matches!(e, MotionError::InvalidOption { .. }), "{e}");
    assert!(Path::blended(&corner, 0.0)
        .unwrap()
        .with_dwells(&[(1, 0.5)])
        .is_ok());
}

#[test]
fn the_jerk_cost_is_measured_against_the_given_limits() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let path = Path::blended(&[[1.0, -0.3, 0.0], [1.4, -0.3, 0.0], [1.4, 0.3, 0.0]], 5e-3).unwrap();
    let o = PlanOptions::default();
    let second = plan(&m, &path, &limits(), &o, None).unwrap().summary;
    assert_eq!(
        (second.jerk_cost, second.third_order_lower_bound),
        (None, None)
    );
    assert!((second.second_order_optimum - second.optimal_duration).abs() < 1e-12);
    for jerk in [2000.0, 300.0, 50.0] {
        let limits = MotionLimits {
            jerk: Some([jerk; 3]),
            ..limits()
        };
        let s = plan(&m, &path, &limits, &o, None).unwrap().summary;
        // the optimum of the limits as given, not as the jerk pass left them
        assert!((s.second_order_optimum - second.second_order_optimum).abs() < 1e-12);
        assert!(s.optimal_duration >= s.second_order_optimum - 1e-12);
        let cost = s.jerk_cost.unwrap();
        assert!((cost - (s.duration / s.second_order_optimum - 1.0)).abs() < 1e-12);
        let bound = s.third_order_lower_bound.unwrap();
        assert!(
            bound >= s.second_order_optimum && bound <= s.duration,
            "{bound} within [{}, {}]",
            s.second_order_optimum,
            s.duration
        );
        println!(
            "jerk {jerk}: {:.4} s, {:+.1} % of {:.4} s, third-order optimum ≥ {bound:.4} s",
            s.duration,
            100.0 * cost,
            s.second_order_optimum
        );
    }
}

#[test]
fn any_limits_are_timed_or_refused_in_bounded_work() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let path = Path::blended(
        &[[1.0, -0.3, 0.0], [1.1, -0.3, 0.0], [1.1, -0.2, 0.0]],
        5e-3,
    )
    .unwrap();
    // a small cap: every trajectory accepted is short, in a debug build too
    let o = PlanOptions {
        max_samples: 5000,
        ..PlanOptions::default()
    };
    let values = [1e-9, 1e-3, 1.0, 1e4, 1e9];
    let (mut timed, mut refused) = (0, 0);
    for v in values {
        for a in values {
            for j in values {
                let limits = MotionLimits {
                    velocity: Some([v; 3]),
                    acceleration: Some([a; 3]),
                    jerk: Some([j; 3]),
                    ..Default::default()
                };
                let started = std::time::Instant::now();
                match plan(&m, &path, &limits, &o, None) {
                    Ok(t) => {
                        let s = &t.summary;
                        assert!(s.duration.is_finite() && t.samples.len() <= o.max_samples + 1);
                        assert!(t.samples.iter().all(|x| x.q.iter().all(|q| q.is_finite())));
                        assert!(s.jerk_cost.is_some_and(f64::is_finite));
                        timed += 1;
                    }
                    Err(MotionError::TooManySamples { max, samples, .. }) => {
                        assert!(max == o.max_samples && samples > max as f64);
                        refused += 1;
                    }
                    Err(e) => panic!("v {v:e}, a {a:e}, j {j:e}: {e}"),
                }
                println!(
                    "benchmark: v {v:e}, a {a:e}, j {j:e}: {:.1} ms",
                    started.elapsed().as_secs_f64() * 1e3
                );
            }
        }
    }
    assert!(timed > 0 && refused > 0, "{timed} timed, {refused} refused");
}
