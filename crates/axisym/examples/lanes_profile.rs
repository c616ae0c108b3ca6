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
//!
//! `lanes_profile time RUNS` times `lanes::solve_slice` on those 100,000
//! poses, one thread: the fastest and the median of RUNS runs of five
//! passes, in ns per pose (for comparing one change with the next; the
//! figures the project quotes come from criterion).

use axisym::ik::{lanes, semi_numerical, YawSeed};
use axisym::IkError;

fn main() {
    let mut args = std::env::args().skip(1);
    let mode = args.next().unwrap_or_else(|| "lanes".into());
    let n: usize = args.next().and_then(|s| s.parse().ok()).unwrap_or(20_000);
    if mode == "time" {
        time(n.min(1000));
        return;
    }
    let Some(m) = axisym::presets::get("tau-triangular") else {
        return;
    };
    let tcps = poses(n);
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

/// The `time` mode (module docs).
fn time(runs: usize) {
    let Some(m) = axisym::presets::get("tau-triangular") else {
        return;
    };
    let n = 100_000;
    let tcps = poses(n);
    let mut out = vec![Err(IkError::NoYaw { arm: 1 }); n];
    let mut per_pose: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let start = std::time::Instant::now();
            for _ in 0..5 {
                lanes::solve_slice(&m, &tcps, &mut out);
                std::hint::black_box(&out);
            }
            start.elapsed().as_secs_f64() / (5 * n) as f64 * 1e9
        })
        .collect();
    per_pose.sort_by(f64::total_cmp);
    println!(
        "lanes on {:?}: fastest {:.1} ns per pose, median {:.1}",
        lanes::Backend::detect(),
        per_pose[0],
        per_pose[per_pose.len() / 2]
    );
}

/// The batch benchmark's poses: `n` points of a spiral around (1.2, 0, 0).
fn poses(n: usize) -> Vec<[f64; 3]> {
    (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 2513.0;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.1 * (3.0 * a).sin()]
        })
        .collect()
}
