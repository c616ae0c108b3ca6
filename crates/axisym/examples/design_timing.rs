//! Where one design evaluation spends its time, on one thread:
//! building the candidate manipulator (validation, home, the seed table)
//! and solving and analysing the 151-pose sweep.
//!
//! ```sh
//! cargo run --release -p axisym --example design_timing
//! ```

use axisym::design::{objective::evaluate, Constraints, Region};
use std::time::Instant;

fn main() {
    let paths = Region::sweep(0.6, 1.9, 0.0).paths().unwrap_or_default();
    for name in [
        "symmetric-parallel",
        "tau-quadrilateral",
        "triangular-411-a",
    ] {
        let Some(spec) = axisym::presets::spec(name) else {
            continue;
        };
        let n = 400;
        let mut best_build = f64::INFINITY;
        let mut best_eval = f64::INFINITY;
        for _ in 0..5 {
            let t = Instant::now();
            let mut ms = Vec::with_capacity(n);
            for _ in 0..n {
                ms.extend(axisym::Manipulator::new(spec.clone()).ok());
            }
            best_build = best_build.min(t.elapsed().as_secs_f64() / n as f64);
            let t = Instant::now();
            let mut span = 0.0;
            for m in &ms {
                span += evaluate(m, &paths, &Constraints::default())
                    .figures
                    .map_or(0.0, |f| f.yaw_span);
            }
            best_eval = best_eval.min(t.elapsed().as_secs_f64() / n as f64);
            std::hint::black_box(span);
        }
        println!(
            "{name:<20} build {:>6.1} µs   sweep (151 poses: IK + Jacobian + SVD) {:>6.1} µs   per evaluation {:>6.1} µs",
            best_build * 1e6,
            best_eval * 1e6,
            (best_build + best_eval) * 1e6
        );
    }
}
