//! Instruction counts per pose of the batch IK of independent poses, the SIMD
//! lanes against the scalar path, under callgrind:
//!
//! ```text
//! cargo build --release -p axisym --example lanes_profile
//! valgrind --tool=callgrind target/release/examples/lanes_profile lanes 20000
//! valgrind --tool=callgrind target/release/examples/lanes_profile scalar 20000
//! ```
//!
//! (Divide the total by the pose count; subtract a run with 0 poses for the
//! set-up.) The poses are the batch benchmark's (`benches/kinematics.rs`).

use axisym::ik::{lanes, semi_numerical, YawSeed};
use axisym::IkError;

fn main() {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "lanes".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    let Some(m) = axisym::presets::get("tau-triangular") else {
        return;
    };
    let tcps: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 2513.0;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.1 * (3.0 * a).sin()]
        })
        .collect();
    let mut out = vec![Err(IkError::NoYaw { arm: 1 }); n];
    if mode == "scalar" {
        for (o, &t) in out.iter_mut().zip(&tcps) {
            *o = semi_numerical::solve(&m, t, YawSeed::Reference);
        }
    } else {
        lanes::solve_slice(&m, &tcps, &mut out);
    }
    let ok = out.iter().filter(|r| r.is_ok()).count();
    println!("{mode}: {ok} of {n} solved");
}
