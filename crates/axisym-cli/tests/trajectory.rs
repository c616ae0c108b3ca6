//! End-to-end tests of `axisym trajectory`: the file it writes, read back
//! and checked against what the command promises, with references written
//! here rather than taken from the library: the natural cubic spline through
//! the waypoints (chord-length knots), the limits from finite differences of
//! the `q` columns at the period, the feed a G-code line allows from the IK
//! differenced along the line, and the degrees as the radians converted.
#![allow(clippy::unwrap_used, clippy::float_cmp)] // a failed unwrap is a failed test

mod common;

use common::run;
use std::path::Path;

/// Per-arm limits, different for each arm so that a mix-up shows.
const VELOCITY: [f64; 3] = [2.2, 2.8, 3.4];
const ACCELERATION: [f64; 3] = [20.0, 27.0, 34.0];
const JERK: [f64; 3] = [450.0, 600.0, 750.0];
const PERIOD: f64 = 1e-3;

/// `axisym trajectory --robot ROBOT ARGS` on `stdin`, with the limits
/// [`VELOCITY`] and [`ACCELERATION`] where `args` gives none of its own.
fn trajectory(robot: &str, args: &[&str], stdin: &str) -> (i32, String, String) {
    let (velocity, acceleration) = (triple(VELOCITY), triple(ACCELERATION));
    let mut all = vec!["trajectory", "--robot", robot];
    if !args.contains(&"--velocity") {
        all.extend(["--velocity", &velocity]);
    }
    if !args.contains(&"--acceleration") {
        all.extend(["--acceleration", &acceleration]);
    }
    all.extend_from_slice(args);
    run(&all, stdin)
}

fn triple(v: [f64; 3]) -> String {
    format!("{},{},{}", v[0], v[1], v[2])
}

/// Waypoints of a wavy path through the middle of the workspace, rising and
/// falling, not one of the shipped examples.
fn waypoints() -> Vec<[f64; 3]> {
    (0..11)
        .map(|i| {
            let u = f64::from(i) / 10.0;
            [
                0.75 + 0.9 * u,
                0.22 * (5.0 * u).sin() - 0.05,
                -0.12 + 0.08 * (7.0 * u).cos(),
            ]
        })
        .collect()
}

fn waypoint_csv(points: &[[f64; 3]]) -> String {
    let mut s = String::from("x,y,z\n");
    for p in points {
        s.push_str(&format!("{},{},{}\n", p[0], p[1], p[2]));
    }
    s
}

/// The CSV the command wrote: its header and its rows of numbers.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

/// The natural cubic spline through `points` with chord-length knots: the
/// knots and, per coordinate, the second derivatives at the knots.
struct Spline {
    knots: Vec<f64>,
    points: Vec<[f64; 3]>,
    second: Vec<[f64; 3]>,
}

impl Spline {
    fn natural(points: &[[f64; 3]]) -> Self {
        let n = points.len();
        let mut knots = vec![0.0];
        for w in points.windows(2) {
            let d = ((w[1][0] - w[0][0]).powi(2)
                + (w[1][1] - w[0][1]).powi(2)
                + (w[1][2] - w[0][2]).powi(2))
            .sqrt();
            knots.push(knots.last().unwrap() + d);
        }
        let mut second = vec![[0.0; 3]; n];
        for c in 0..3 {
            // the tridiagonal system of the interior second derivatives
            // (Thomas algorithm), M_0 = M_{n-1} = 0
            let h: Vec<f64> = knots.windows(2).map(|w| w[1] - w[0]).collect();
            let mut diag = vec![0.0; n];
            let mut rhs = vec![0.0; n];
            for i in 1..n - 1 {
                diag[i] = 2.0 * (h[i - 1] + h[i]);
                rhs[i] = 6.0
                    * ((points[i + 1][c] - points[i][c]) / h[i]
                        - (points[i][c] - points[i - 1][c]) / h[i - 1]);
            }
            for i in 2..n - 1 {
                let f = h[i - 1] / diag[i - 1];
                diag[i] -= f * h[i - 1];
                rhs[i] -= f * rhs[i - 1];
            }
            for i in (1..n - 1).rev() {
                let next = if i + 1 < n - 1 { second[i + 1][c] } else { 0.0 };
                second[i][c] = (rhs[i] - h[i] * next) / diag[i];
            }
        }
        Spline {
            knots,
            points: points.to_vec(),
            second,
        }
    }

    fn length(&self) -> f64 {
        *self.knots.last().unwrap()
    }

    fn at(&self, u: f64) -> [f64; 3] {
        let u = u.clamp(0.0, self.length());
        let i = self
            .knots
            .windows(2)
            .position(|w| u <= w[1])
            .unwrap_or(self.knots.len() - 2);
        let (a, b) = (self.knots[i], self.knots[i + 1]);
        let h = b - a;
        let (wa, wb) = ((b - u) / h, (u - a) / h);
        let mut out = [0.0; 3];
        for (c, o) in out.iter_mut().enumerate() {
            let (ma, mb) = (self.second[i][c], self.second[i + 1][c]);
            *o = wa * self.points[i][c]
                + wb * self.points[i + 1][c]
                + ((wa.powi(3) - wa) * ma + (wb.powi(3) - wb) * mb) * h * h / 6.0;
        }
        out
    }

    /// The distance of `p` from the curve, searched near the parameter
    /// `hint` (samples come in order along the path), and the parameter of
    /// the nearest point.
    fn distance(&self, p: [f64; 3], hint: f64) -> (f64, f64) {
        let dist = |u: f64| {
            let c = self.at(u);
            ((c[0] - p[0]).powi(2) + (c[1] - p[1]).powi(2) + (c[2] - p[2]).powi(2)).sqrt()
        };
        // a coarse scan ahead of the hint, then golden sections
        let (mut best, mut best_d) = (hint, dist(hint));
        let step = 2e-4;
        for k in 1..400 {
            let u = hint + step * f64::from(k);
            if u > self.length() {
                break;
            }
            let d = dist(u);
            if d < best_d {
                (best, best_d) = (u, d);
            }
        }
        let (mut lo, mut hi) = ((best - step).max(0.0), (best + step).min(self.length()));
        let g = 0.5 * (5.0_f64.sqrt() - 1.0);
        for _ in 0..60 {
            let (x1, x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if dist(x1) < dist(x2) {
                hi = x2;
            } else {
                lo = x1;
            }
        }
        let u = 0.5 * (lo + hi);
        (dist(u), u)
    }
}

/// The columns of a sample row.
struct Row<'a>(&'a [f64]);

impl Row<'_> {
    fn t(&self) -> f64 {
        self.0[0]
    }
    fn tcp(&self) -> [f64; 3] {
        [self.0[1], self.0[2], self.0[3]]
    }
    fn phi(&self) -> f64 {
        self.0[4]
    }
    fn q(&self) -> [f64; 3] {
        [self.0[5], self.0[6], self.0[7]]
    }
    fn qd(&self) -> [f64; 3] {
        [self.0[8], self.0[9], self.0[10]]
    }
    fn qdd(&self) -> [f64; 3] {
        [self.0[11], self.0[12], self.0[13]]
    }
}

/// The largest |value| / limit over the rows and arms.
fn peak(rows: &[Vec<f64>], limit: [f64; 3], value: impl Fn(usize, usize) -> f64) -> f64 {
    let mut out = 0.0_f64;
    for i in 0..rows.len() {
        for (k, l) in limit.iter().enumerate() {
            out = out.max(value(i, k).abs() / l);
        }
    }
    out
}

/// Velocity and acceleration limits held on the written samples, both in
/// the rate columns and in the finite differences of `q` at the period.
fn assert_limits_hold(rows: &[Vec<f64>], velocity: [f64; 3], acceleration: [f64; 3]) {
    let n = rows.len();
    let q = |i: usize, k: usize| Row(&rows[i]).q()[k];
    assert!(peak(rows, velocity, |i, k| Row(&rows[i]).qd()[k]) <= 1.001);
    assert!(peak(rows, acceleration, |i, k| Row(&rows[i]).qdd()[k]) <= 1.001);
    let inner = &rows[1..n - 1];
    let fd_v = peak(inner, velocity, |i, k| {
        (q(i + 2, k) - q(i, k)) / (2.0 * PERIOD)
    });
    let fd_a = peak(inner, acceleration, |i, k| {
        (q(i + 2, k) - 2.0 * q(i + 1, k) + q(i, k)) / (PERIOD * PERIOD)
    });
    assert!(fd_v <= 1.001, "velocity from the q columns: {fd_v}");
    assert!(fd_a <= 1.001, "acceleration from the q columns: {fd_a}");
    // and the limits are used, not undercut by a wide margin
    assert!(fd_v.max(fd_a) > 0.95, "{fd_v} {fd_a}");
}

#[test]
fn the_written_samples_lie_on_the_spline_hold_the_limits_and_close() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("timed.csv");
    let report = dir.path().join("report.json");
    let points = waypoints();
    for robot in ["tau-quadrilateral", "symmetric-parallel"] {
        let (code, stdout, err) = trajectory(
            robot,
            &[
                "-o",
                out.to_str().unwrap(),
                "--report",
                report.to_str().unwrap(),
            ],
            &waypoint_csv(&points),
        );
        assert_eq!(code, 0, "{robot}: {err}");
        assert!(stdout.is_empty());
        assert!(err.starts_with("trajectory: "), "{err}");
        let (header, rows) = read_csv(&out);
        assert_eq!(
            header.join(","),
            "t,x,y,z,phi,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3"
        );
        assert!(rows.iter().all(|r| r.len() == 14));
        let n = rows.len();
        assert!(n > 100);
        // t from 0 by the period
        for (i, r) in rows.iter().enumerate() {
            approx::assert_abs_diff_eq!(Row(r).t(), i as f64 * PERIOD, epsilon = 1e-9);
        }
        // at rest at both waypoints at the ends
        for (r, p) in [(&rows[0], points[0]), (&rows[n - 1], points[10])] {
            assert_eq!(Row(r).qd(), [0.0; 3]);
            assert_eq!(Row(r).qdd(), [0.0; 3]);
            for (at, waypoint) in Row(r).tcp().iter().zip(p) {
                approx::assert_abs_diff_eq!(*at, waypoint, epsilon = 1e-12);
            }
        }
        // every TCP on the spline through the waypoints, in order along it
        let spline = Spline::natural(&points);
        let mut u = 0.0;
        let mut worst = 0.0_f64;
        for r in &rows {
            let (d, at) = spline.distance(Row(r).tcp(), u);
            worst = worst.max(d);
            u = at;
        }
        assert!(worst < 1e-6, "{robot}: {worst} m from the spline");
        approx::assert_relative_eq!(u, spline.length(), epsilon = 1e-9);
        // every row's pose closes all six links
        let m = axisym::presets::get(robot).unwrap();
        for r in &rows {
            let e = m.max_closure_error(Row(r).q(), Row(r).tcp(), Row(r).phi());
            assert!(e < 1e-11, "{robot}: closure {e} m at t = {}", Row(r).t());
        }
        assert_limits_hold(&rows, VELOCITY, ACCELERATION);
        // the report says what the file holds
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        assert_eq!(json["samples"].as_u64().unwrap() as usize, n);
        approx::assert_abs_diff_eq!(
            json["duration"].as_f64().unwrap(),
            Row(&rows[n - 1]).t(),
            epsilon = 1e-9
        );
        approx::assert_relative_eq!(
            json["length"].as_f64().unwrap(),
            spline.length(),
            max_relative = 0.01
        );
        for k in 0..3 {
            let v = json["peaks"]["velocity"][k].as_f64().unwrap();
            let measured = peak(&rows, [VELOCITY[k]; 3], |i, _| Row(&rows[i]).qd()[k]);
            approx::assert_abs_diff_eq!(v, measured, epsilon = 1e-6);
        }
    }
}

#[test]
fn degrees_are_the_radians_converted() {
    let dir = tempfile::tempdir().unwrap();
    let waypoints = waypoint_csv(&waypoints());
    let radians = dir.path().join("rad.csv");
    let degrees = dir.path().join("deg.csv");
    let to_deg = |v: [f64; 3]| triple(v.map(f64::to_degrees));
    let (code, _, err) = trajectory(
        "tau-triangular",
        &["-o", radians.to_str().unwrap()],
        &waypoints,
    );
    assert_eq!(code, 0, "{err}");
    // the limits in degrees too
    let (code, _, err) = trajectory(
        "tau-triangular",
        &[
            "--degrees",
            "--velocity",
            &to_deg(VELOCITY),
            "--acceleration",
            &to_deg(ACCELERATION),
            "-o",
            degrees.to_str().unwrap(),
        ],
        &waypoints,
    );
    assert_eq!(code, 0, "{err}");
    let (_, rad) = read_csv(&radians);
    let (_, deg) = read_csv(&degrees);
    assert_eq!(rad.len(), deg.len());
    for (r, d) in rad.iter().zip(&deg) {
        for c in 0..4 {
            approx::assert_relative_eq!(r[c], d[c], epsilon = 1e-12, max_relative = 1e-9);
        }
        for c in 4..14 {
            approx::assert_relative_eq!(
                r[c].to_degrees(),
                d[c],
                epsilon = 1e-9,
                max_relative = 1e-9
            );
        }
    }
}

#[test]
fn jerk_limits_hold_on_the_written_samples_and_their_cost_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("timed.csv");
    let report = dir.path().join("report.json");
    let (code, _, err) = trajectory(
        "tau-quadrilateral",
        &[
            "--jerk",
            &triple(JERK),
            "-o",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ],
        &waypoint_csv(&waypoints()),
    );
    assert_eq!(code, 0, "{err}");
    let (_, rows) = read_csv(&out);
    assert_limits_hold(&rows, VELOCITY, ACCELERATION);
    let n = rows.len();
    let qdd = |i: usize, k: usize| Row(&rows[i]).qdd()[k];
    let q = |i: usize, k: usize| Row(&rows[i]).q()[k];
    let from_columns = peak(&rows[..n - 1], JERK, |i, k| {
        (qdd(i + 1, k) - qdd(i, k)) / PERIOD
    });
    assert!(
        from_columns <= 1.02,
        "jerk from the qdd columns: {from_columns}"
    );
    // the third difference of q: the jerk half a period off, from q alone
    let from_q = peak(&rows[..n - 3], JERK, |i, k| {
        (q(i + 3, k) - 3.0 * q(i + 2, k) + 3.0 * q(i + 1, k) - q(i, k)) / PERIOD.powi(3)
    });
    assert!(from_q <= 1.02, "jerk from the q columns: {from_q}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let (duration, optimal, tightened) = (
        json["duration"].as_f64().unwrap(),
        json["second_order_optimum"].as_f64().unwrap(),
        json["optimal_duration"].as_f64().unwrap(),
    );
    assert!(
        duration > tightened && tightened >= optimal,
        "{duration} {tightened} {optimal}"
    );
    // the cost against the optimum of the limits as given, not as the jerk
    // pass tightened them
    let cost = json["jerk_cost"].as_f64().unwrap();
    approx::assert_relative_eq!(cost, duration / optimal - 1.0, epsilon = 1e-12);
    let bound = json["third_order_lower_bound"].as_f64().unwrap();
    assert!(bound >= optimal && bound <= duration, "{bound}");
    assert!(
        err.contains(&format!(
            "jerk-limited: {duration:.4} s, {:+.1} %",
            100.0 * (duration / optimal - 1.0)
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "time-optimal under velocity/acceleration: {optimal:.4} s"
        )),
        "{err}"
    );
    assert!(
        err.contains(&format!(
            "the jerk-limited optimum takes at least {bound:.4} s"
        )),
        "{err}"
    );
}

#[test]
fn a_jerk_limit_too_small_for_the_samples_is_refused_at_once_naming_it() {
    // j = 1e-9 on arm 2: its own rest-to-rest move takes ~3,300 s, beyond
    // 10⁷ samples at a 0.1 ms period (a jerk-limited timing no longer costs
    // a/j, so the joints' own bound is what refuses it)
    let (code, _, err) = trajectory(
        "tau-quadrilateral",
        &[
            "--acceleration",
            "30,30,30",
            "--jerk",
            "1,1e-9,1",
            "--period",
            "0.0001",
            "-o",
            "-",
        ],
        &waypoint_csv(&waypoints()),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("more than 10000000") && err.contains("the jerk limit of arm 2 makes it so"),
        "{err}"
    );
}

#[test]
fn a_feed_move_without_f_exits_2_naming_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let program = dir.path().join("p.ngc");
    std::fs::write(&program, "G21 G90\nG0 X1300\nG1 Y100\n").unwrap();
    let out = dir.path().join("timed.csv");
    let (code, _, err) = trajectory(
        "tau-quadrilateral",
        &[
            "--gcode",
            program.to_str().unwrap(),
            "--start",
            "1.2,0,0",
            "-o",
            out.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("line 3: G1 with no feed rate"), "{err}");
    assert!(!out.exists());
}

#[test]
fn gcode_dwells_and_exact_stops_are_timed_and_reported_per_line() {
    let dir = tempfile::tempdir().unwrap();
    let program = dir.path().join("p.ngc");
    std::fs::write(
        &program,
        "G21 G90\nG1 X1300 F60000\nG4 P0.25\nG61 G1 Y100\nG64 G1 X1200\nG1 Y0\nM2\n",
    )
    .unwrap();
    let out = dir.path().join("timed.csv");
    let report = dir.path().join("report.json");
    let (code, _, err) = trajectory(
        "tau-quadrilateral",
        &[
            "--gcode",
            program.to_str().unwrap(),
            "--start",
            "1.2,0,0",
            "-o",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let lines = json["gcode"].as_array().unwrap();
    let field = |i: usize, key: &str| lines[i][key].clone();
    assert_eq!(lines.len(), 4, "{json}");
    assert_eq!(field(0, "dwell").as_f64(), Some(0.25));
    assert!(field(1, "dwell").is_null() && field(3, "dwell").is_null());
    let exact: Vec<bool> = (0..4)
        .map(|i| field(i, "exact_stop").as_bool().unwrap())
        .collect();
    assert_eq!(exact, [false, true, false, false]);
    assert_eq!(json["dwell_time"].as_f64(), Some(0.25));
    // at rest after line 2 for the dwell: consecutive equal rows of q
    let (_, rows) = read_csv(&out);
    let corner = [1.3, 0.0, 0.0];
    let resting = rows
        .iter()
        .filter(|r| {
            let tcp = Row(r).tcp();
            (0..3).all(|k| (tcp[k] - corner[k]).abs() < 1e-9) && Row(r).qd() == [0.0; 3]
        })
        .count();
    assert!(
        (resting as f64 * PERIOD - 0.25).abs() <= 2.0 * PERIOD,
        "{resting} samples at rest"
    );
}

#[test]
fn a_gcode_line_reports_the_feed_the_joints_allow_and_the_feeds_hold() {
    let dir = tempfile::tempdir().unwrap();
    let program = dir.path().join("p.ngc");
    // two straight moves at a feed the joints cannot give on the first, and
    // a slow second one they can: from the start (program zero) in mm
    std::fs::write(
        &program,
        "G21 G90 G17\nN10 G1 X420 Y180 Z-40 F15000\nN20 G1 X300 Y-120 F1200\nM2\n",
    )
    .unwrap();
    let origin = [0.95, -0.05, -0.08];
    let out = dir.path().join("timed.csv");
    let report = dir.path().join("report.json");
    let velocity = [0.25, 0.3, 0.35];
    let (code, _, err) = trajectory(
        "tau-triangular",
        &[
            "--gcode",
            program.to_str().unwrap(),
            "--origin",
            &triple(origin),
            "--start",
            &triple(origin),
            "--velocity",
            &triple(velocity),
            "-o",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let lines = json["gcode"].as_array().unwrap();
    assert_eq!(lines.len(), 2, "{json}");
    // the first line's allowed feed, from the IK differenced along it
    let m = axisym::presets::get("tau-triangular").unwrap();
    let from = origin;
    let to = [origin[0] + 0.42, origin[1] + 0.18, origin[2] - 0.04];
    let length = (0..3)
        .map(|c| (to[c] - from[c]).powi(2))
        .sum::<f64>()
        .sqrt();
    let point = |s: f64| std::array::from_fn(|c| from[c] + (to[c] - from[c]) * s / length);
    let mut tracker = axisym::ik::PathIk::new(&m);
    let mut allowed = f64::INFINITY;
    let mut arm = 0;
    let h = 1e-6;
    for j in 1..32 {
        let s = length * f64::from(j) / 32.0;
        let back = tracker.solve(point(s - h)).unwrap().q;
        let ahead = tracker.solve(point(s + h)).unwrap().q;
        for k in 0..3 {
            let dq_ds = (ahead[k] - back[k]) / (2.0 * h);
            let bound = velocity[k] / dq_ds.abs();
            if bound < allowed {
                (allowed, arm) = (bound, k + 1);
            }
        }
    }
    let first = &lines[0];
    assert_eq!(first["line"], 2);
    assert_eq!(first["code"], "G1");
    approx::assert_relative_eq!(first["programmed_feed"].as_f64().unwrap(), 0.25);
    // the report samples the ends too, so it may only be lower
    let reported = first["allowed_feed"].as_f64().unwrap();
    assert!(
        reported <= allowed * (1.0 + 1e-6) && reported > 0.9 * allowed,
        "{reported} against {allowed}"
    );
    assert_eq!(first["limited_by_arm"].as_u64().unwrap() as usize, arm);
    assert!(
        allowed < 0.25,
        "the test wants a line the joints slow: {allowed}"
    );
    assert!(
        err.contains(&format!(
            "line 2: G1 programmed 15000 mm/min, the joints allow {:.0} (arm {arm})",
            reported * 60e3
        )),
        "{err}"
    );
    // the joint velocity limits hold, and so does the second line's feed:
    // the TCP speed from the xyz columns where the samples lie on it
    let (_, rows) = read_csv(&out);
    assert_limits_hold(&rows, velocity, ACCELERATION);
    let end = [to[0] - 0.12, to[1] - 0.3, to[2]];
    let mut fastest = 0.0_f64;
    for w in rows.windows(3) {
        if on_segment(Row(&w[1]).tcp(), to, end, 2e-3) {
            let d: f64 = (0..3)
                .map(|c| (Row(&w[2]).tcp()[c] - Row(&w[0]).tcp()[c]).powi(2))
                .sum::<f64>()
                .sqrt();
            fastest = fastest.max(d / (2.0 * PERIOD));
        }
    }
    assert!(fastest > 0.019 && fastest <= 0.02 * 1.001, "{fastest} m/s");
}

/// Whether `p` lies on the straight segment `a`–`b`, at least `margin` from
/// both of its ends (beyond the corners' blends).
fn on_segment(p: [f64; 3], a: [f64; 3], b: [f64; 3], margin: f64) -> bool {
    let d: [f64; 3] = std::array::from_fn(|c| b[c] - a[c]);
    let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    let along = (0..3).map(|c| (p[c] - a[c]) * d[c]).sum::<f64>() / length;
    let off: f64 = (0..3)
        .map(|c| (p[c] - a[c] - along * d[c] / length).powi(2))
        .sum::<f64>()
        .sqrt();
    along > margin && along < length - margin && off < 1e-9
}

#[test]
fn plots_are_written_as_png_and_svg() {
    let dir = tempfile::tempdir().unwrap();
    let plots = dir.path().join("plots");
    let (code, _, err) = trajectory(
        "tau-triangular",
        &[
            "--jerk",
            &triple(JERK),
            "-o",
            dir.path().join("t.csv").to_str().unwrap(),
            "--plot",
            plots.to_str().unwrap(),
        ],
        &waypoint_csv(&waypoints()),
    );
    assert_eq!(code, 0, "{err}");
    for name in ["speed", "joints"] {
        let png = std::fs::read(plots.join(format!("{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png");
        let svg = std::fs::read_to_string(plots.join(format!("{name}.svg"))).unwrap();
        assert!(
            svg.contains("<svg") && svg.contains("<polyline"),
            "{name}.svg"
        );
    }
}

#[test]
fn a_path_the_robot_cannot_follow_exits_1_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("timed.csv");
    let mut points = waypoints();
    points.push([2.6, 0.0, -0.1]);
    let (code, _, err) = trajectory(
        "tau-triangular",
        &["-o", out.to_str().unwrap()],
        &waypoint_csv(&points),
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("the path leaves the workspace at s = "),
        "{err}"
    );
    assert!(err.contains("nothing written"), "{err}");
    assert!(!out.exists());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

/// `-o` naming a device or a pipe (`/dev/null`, `/dev/stdout`, a FIFO) is
/// written in place: the whole-file write through a temporary renamed into
/// place would replace it with a regular file (for `/dev/null`, breaking
/// every program on the machine that reads or writes it).
#[test]
fn an_output_that_is_a_pipe_is_written_in_place_not_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("samples.fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, _, err) = trajectory(
        "tau-quadrilateral",
        &["-o", fifo.to_str().unwrap()],
        &waypoint_csv(&waypoints()),
    );
    assert_eq!(code, 0, "{err}");
    let text = reader.join().unwrap();
    assert!(
        text.starts_with("t,x,y,z,phi,q1"),
        "{}",
        &text[..text.len().min(80)]
    );
    assert!(text.lines().count() > 100);
    let kind = std::fs::metadata(&fifo).unwrap().file_type();
    assert!(kind.is_fifo(), "the FIFO was replaced: {kind:?}");
    assert!(!dir.path().join("samples.fifo.partial").exists());
}
