//! A G-code program timed: G4 dwells rest for their seconds at their
//! point, G61 stops exactly at the end of every move until G64, G64 P
//! keeps the path within P of each corner and G64 alone restores the
//! default blend.

// Exact values are the point where compared exactly (rest: q̇ = 0).
#![allow(clippy::unwrap_used, clippy::float_cmp)] // a failed unwrap is a failed test

use axisym::motion::gcode::{read, GcodePath, DEFAULT_BLEND};
use axisym::motion::{plan, MotionLimits, PlanOptions, Trajectory};

const START: [f64; 3] = [1.2, 0.0, 0.0];

fn limits() -> MotionLimits {
    MotionLimits {
        velocity: Some([3.0; 3]),
        acceleration: Some([30.0; 3]),
        ..Default::default()
    }
}

fn path_of(text: &str) -> GcodePath {
    let program = read(text, START, [0.0; 3]).unwrap();
    GcodePath::new(&program, DEFAULT_BLEND).unwrap()
}

fn timed(path: &GcodePath, limits: &MotionLimits) -> Trajectory {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    plan(&m, &path.path, limits, &PlanOptions::default(), None).unwrap()
}

/// The first and last time the robot is at rest at `s`, its TCP fixed.
fn rest_span(traj: &Trajectory, s: f64) -> (f64, f64) {
    let resting: Vec<_> = traj
        .samples
        .iter()
        .filter(|x| (x.s - s).abs() < 1e-12 && x.qd == [0.0; 3])
        .collect();
    assert!(!resting.is_empty(), "no sample at rest at s = {s}");
    assert!(resting.iter().all(|x| x.tcp == resting[0].tcp));
    (resting[0].t, resting[resting.len() - 1].t)
}

/// The slowest path speed of the samples within `reach` of `s`.
fn slowest_near(traj: &Trajectory, s: f64, reach: f64) -> f64 {
    traj.samples
        .iter()
        .filter(|x| (x.s - s).abs() <= reach)
        .map(|x| x.sd)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn g4_dwell_rests_at_its_point_for_p_seconds() {
    // a rest before the first move, one midway along a straight line (no
    // corner there), one at the end
    let program = |p: &str| {
        format!("G21 G90\nG4 P0.2\nG1 X1300 F60000\nG4 P{p}\nG1 X1400\nG1 Y100\nG4 P0.3\nM2\n")
    };
    let path = path_of(&program("0.5"));
    let s = path.path.waypoint_s();
    assert_eq!(
        path.path.dwells(),
        [(0.0, 0.2), (s[1], 0.5), (path.path.length(), 0.3)]
    );
    for limits in [
        limits(),
        MotionLimits {
            jerk: Some([600.0; 3]),
            ..limits()
        },
    ] {
        let traj = timed(&path, &limits);
        let period = PlanOptions::default().period;
        let span = |(from, to): (f64, f64)| to - from;
        let near = |a: f64, b: f64| (a - b).abs() <= period + 1e-9;
        let first = rest_span(&traj, 0.0);
        assert!(first.0 == 0.0 && near(span(first), 0.2), "{first:?}");
        let middle = rest_span(&traj, s[1]);
        assert!(near(span(middle), 0.5), "{middle:?}");
        let last = rest_span(&traj, path.path.length());
        assert!(near(last.1, traj.summary.duration) && near(span(last), 0.3));
        // against the same stop without the time: P longer
        let stop = timed(&path_of(&program("0")), &limits);
        let grown = traj.summary.duration - (stop.summary.duration + 0.5);
        assert!(grown.abs() <= 2.0 * period + 1e-9, "{grown}");
        let optimum = traj.summary.second_order_optimum - stop.summary.second_order_optimum;
        assert!((optimum - 0.5).abs() < 1e-9, "{optimum}");
    }
}

#[test]
fn g61_stops_exactly_at_every_corner_until_g64() {
    // corners at the ends of moves 1 to 4; moves 2 and 3 in G61 (one an
    // arc, whose chord corners keep their blend), the others in G64
    let text = |mode: &str| {
        format!(
            "G21 G90\nG1 X1300 F60000\n{mode} G1 Y100\nG3 X1200 Y200 I-100 J0\nG64 G1 X1100\nG1 Y0\n"
        )
    };
    let exact = path_of(&text("G61"));
    let blended = path_of(&text("G64"));
    let s = exact.path.waypoint_s().to_vec();
    let corner = |path: &GcodePath, move_index: usize| {
        let (_, to) = path.span_of(move_index).unwrap();
        to
    };
    let (c2, c3) = (corner(&exact, 1), corner(&exact, 2));
    assert_eq!(exact.path.stops(), [c2, c3], "waypoints {s:?}");
    assert!(blended.path.stops().is_empty());
    let (e, b) = (timed(&exact, &limits()), timed(&blended, &limits()));
    let top = e.samples.iter().map(|x| x.sd).fold(0.0, f64::max);
    for (c, move_index) in [(c2, 1), (c3, 2)] {
        // at rest at the corner: the samples either side of it come to it
        // at the speed a period of the acceleration leaves
        let at_exact = slowest_near(&e, c, 1e-3);
        assert!(at_exact < 0.02 * top, "exact stop: {at_exact} of {top}");
        let at_blend = slowest_near(&b, corner(&blended, move_index), 1e-3);
        assert!(at_blend > 0.1 * top, "blend: {at_blend} of {top}");
        assert!(at_blend > 10.0 * at_exact);
    }
    // the chord corners inside the G61 arc are passed moving
    let (from, to) = exact.span_of(2).unwrap();
    let inside = e
        .samples
        .iter()
        .filter(|x| x.s > from + 0.02 && x.s < to - 0.02)
        .map(|x| x.sd)
        .fold(f64::INFINITY, f64::min);
    assert!(inside > 0.1 * top, "{inside} of {top}");
}

#[test]
fn g64_p_keeps_the_path_within_p_of_each_corner() {
    // 0.2 mm, then 2 mm, then G64 alone: the default 0.5 mm
    let text = "G21 G90\nG64 P0.2 G1 X1300 F60000\nG1 Y100\nG64 P2 G1 X1200\nG1 Y200\nG64 G1 X1300\nG1 Y300\n";
    let path = path_of(text);
    let corners = [
        ([1.3, 0.0, 0.0], 0.2e-3),
        ([1.3, 0.1, 0.0], 0.2e-3),
        ([1.2, 0.1, 0.0], 2e-3),
        ([1.2, 0.2, 0.0], 2e-3),
        ([1.3, 0.2, 0.0], DEFAULT_BLEND),
    ];
    for (point, tolerance) in corners {
        let d = path.path.distance_to(point);
        assert!(
            d <= tolerance * (1.0 + 1e-6) && d >= 0.9 * tolerance,
            "{point:?}: {d} for {tolerance}"
        );
    }
    // and timed, the samples keep it
    let traj = timed(&path, &limits());
    for (point, tolerance) in corners {
        let nearest = traj
            .samples
            .iter()
            .map(|x| {
                (0..3)
                    .map(|k| (x.tcp[k] - point[k]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(f64::INFINITY, f64::min);
        assert!(nearest >= 0.9 * tolerance - 1e-9, "{point:?}: {nearest}");
    }
}
