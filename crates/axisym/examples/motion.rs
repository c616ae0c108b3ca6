//! Times two tasks on two presets: the paper's radial sweep (0.5 → 2.0 m,
//! read from `examples/radial-sweep.csv`) as a spline, and a pick-and-place
//! cycle (lift, traverse, lower) as a polyline with 5 mm corner blends; with
//! and without jerk limits.
//!
//! `cargo run --release -p axisym --example motion`

use axisym::motion::{plan, MotionLimits, Path, PlanOptions};
use std::time::Instant;

fn radial_sweep() -> Vec<[f64; 3]> {
    let text = include_str!("../../../examples/radial-sweep.csv");
    text.lines()
        .skip(1)
        .filter_map(|line| {
            let v: Vec<f64> = line
                .split(',')
                .filter_map(|c| c.trim().parse().ok())
                .collect();
            (v.len() == 3).then(|| [v[0], v[1], v[2]])
        })
        .collect()
}

fn pick_and_place() -> Vec<[f64; 3]> {
    // pick at (1.0, -0.4, -0.2), place at (1.4, 0.5, -0.2), 0.15 m clearance
    vec![
        [1.0, -0.4, -0.2],
        [1.0, -0.4, -0.05],
        [1.4, 0.5, -0.05],
        [1.4, 0.5, -0.2],
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let limits = MotionLimits {
        velocity: Some([3.0, 3.0, 3.0]),
        acceleration: Some([30.0, 30.0, 30.0]),
        ..Default::default()
    };
    let jerk = MotionLimits {
        jerk: Some([600.0, 600.0, 600.0]),
        ..limits
    };
    println!(
        "{:<18} {:<15} {:>9} {:>9} {:>9} {:>6} {:>9}",
        "robot", "task", "optimal", "jerk-lim", "ratio", "grid", "plan ms"
    );
    for robot in ["tau-triangular", "symmetric-parallel"] {
        let m = axisym::presets::get(robot).ok_or("no such preset")?;
        let tasks = [
            ("radial sweep", Path::spline(&radial_sweep())?),
            ("pick and place", Path::blended(&pick_and_place(), 5e-3)?),
        ];
        for (task, path) in &tasks {
            let started = Instant::now();
            let second = plan(&m, path, &limits, &PlanOptions::default(), None)?;
            let elapsed = started.elapsed().as_secs_f64() * 1e3;
            let third = plan(&m, path, &jerk, &PlanOptions::default(), None)?;
            println!(
                "{robot:<18} {task:<15} {:>8.4}s {:>8.4}s {:>9.3} {:>6} {:>9.2}",
                second.summary.duration,
                third.summary.duration,
                third.summary.duration / second.summary.duration,
                second.summary.grid_points,
                elapsed
            );
            let p = third.summary.peaks;
            println!(
                "    peaks (jerk-limited): v {:.4?} a {:.4?} j {:.4?}; window {:.4} s, {} passes, stretch {:.5}",
                p.velocity, p.acceleration, p.jerk, third.summary.jerk_window, third.summary.jerk_passes, third.summary.time_stretch
            );
            println!(
                "    jerk cost {:+.1} % over the second-order optimum {:.4} s; the jerk-limited optimum ≥ {:.4} s",
                100.0 * third.summary.jerk_cost.unwrap_or(0.0),
                third.summary.second_order_optimum,
                third.summary.third_order_lower_bound.unwrap_or(0.0)
            );
        }
    }
    Ok(())
}
