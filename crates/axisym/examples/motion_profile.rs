//! Profiles the motion planner on one task: `cargo run --release -p axisym
//! --example motion_profile [N]` plans the curved sweep N times (for
//! `valgrind --tool=callgrind`, `perf record`, or timing);
//! `[N] [GRID] [PERIOD] [sweep|pick]` (`pick`: the pick-and-place spline of
//! the Python benchmark).

use axisym::motion::{plan, MotionLimits, Path, PlanOptions};

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(100);
    let m = axisym::presets::get("tau-triangular").expect("preset");
    let task = std::env::args().nth(4).unwrap_or_else(|| "sweep".into());
    let waypoints: Vec<[f64; 3]> = if task == "pick" {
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
    let path = Path::spline(&waypoints).expect("path");
    let limits = MotionLimits {
        velocity: Some([2.5, 3.0, 3.5]),
        acceleration: Some([25.0, 30.0, 35.0]),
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
    println!(
        "{:.3} ms per plan, {} samples, {} gridpoints, {:.6} s",
        each * 1e3,
        samples / n,
        t.summary.grid_points,
        t.summary.optimal_duration
    );
}
