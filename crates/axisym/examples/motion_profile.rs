//! Profiles the motion planner on one task: `cargo run --release -p axisym
//! --example motion_profile [N]` plans the curved sweep N times (for
//! `valgrind --tool=callgrind`, `perf record`, or timing);
//! `[N] [GRID] [PERIOD] [sweep|pick|FILE.csv] [PRESET]` (`pick`: the
//! pick-and-place spline of the Python benchmark; a CSV file: its rows
//! `x,y,z` as the waypoints, such as the benchmark's long tasks written by
//! `bench_motion.py --dump DIR`; `gate`, `gate-jerk`: the instruction-count
//! gate's motion fixtures; the preset tau-triangular unless named).

use axisym::motion::{plan, MotionLimits, Path, PlanOptions};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let preset = std::env::args()
        .nth(5)
        .unwrap_or_else(|| "tau-triangular".into());
    let m = axisym::presets::get(&preset).expect("preset");
    let task = std::env::args().nth(4).unwrap_or_else(|| "sweep".into());
    let waypoints: Vec<[f64; 3]> = if task.ends_with(".csv") {
        std::fs::read_to_string(&task)
            .expect("waypoints file")
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| {
                let v: Vec<f64> = l
                    .split(',')
                    .map(|x| x.trim().parse().expect("number"))
                    .collect();
                [v[0], v[1], v[2]]
            })
            .collect()
    } else if task == "pick" {
        vec![
            [1.0, -0.4, -0.2],
            [1.0, -0.4, -0.05],
            [1.2, 0.0, 0.0],
            [1.4, 0.5, -0.05],
            [1.4, 0.5, -0.2],
        ]
    } else {
        (0..14)
            .map(|i| {
                let u = i as f64 / 13.0;
                [0.6 + 1.3 * u, 0.2 * (3.0 * u).sin(), 0.05 * (2.0 * u).cos()]
            })
            .collect()
    };
    // `gate`, `gate-jerk`: the instruction-count gate's motion fixture
    // (crates/axisym-gate), blended corners, with or without jerk limits
    let gate = task.starts_with("gate");
    let path = if gate {
        let w = [
            [1.0, -0.4, -0.2],
            [1.0, -0.4, -0.05],
            [1.4, 0.5, -0.05],
            [1.4, 0.5, -0.2],
        ];
        Path::blended(&w, 0.02).expect("path")
    } else {
        Path::spline(&waypoints).expect("path")
    };
    let limits = MotionLimits {
        velocity: Some([2.5, 3.0, 3.5]),
        acceleration: Some([25.0, 30.0, 35.0]),
        jerk: (task == "gate-jerk").then_some([600.0; 3]),
        ..Default::default()
    };
    let grid: Option<usize> = std::env::args().nth(2).and_then(|a| a.parse().ok());
    let period: f64 = std::env::args()
        .nth(3)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1e-3);
    let options = PlanOptions {
        grid,
        period,
        ..PlanOptions::default()
    };
    let started = std::time::Instant::now();
    let mut samples = 0;
    for _ in 0..n {
        let t = plan(&m, &path, &limits, &options, None).expect("plan");
        samples += t.samples.len();
    }
    let each = started.elapsed().as_secs_f64() / n as f64;
    let t = plan(&m, &path, &limits, &options, None).expect("plan");
    // every sample's bits folded: equal for equal trajectories
    let checksum = t.samples.iter().fold(0_u64, |h, x| {
        [
            x.s, x.sd, x.sdd, x.q[0], x.q[1], x.q[2], x.qd[0], x.qd[1], x.qd[2], x.qdd[0],
            x.qdd[1], x.qdd[2],
        ]
        .iter()
        .fold(h, |h, v| (h ^ v.to_bits()).wrapping_mul(0x100000001b3))
    });
    println!(
        "{:.3} ms per plan, {} samples, {} gridpoints, {:.6} s optimal, {:.6} s, {checksum:016x}",
        each * 1e3,
        samples / n,
        t.summary.grid_points,
        t.summary.optimal_duration,
        t.summary.duration
    );
}
