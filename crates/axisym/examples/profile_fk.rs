//! A loop for profilers and instruction counts: forward kinematics of the
//! arm angles of a fixed pseudo-random set of reachable poses.
//!
//! ```sh
//! cargo build -p axisym --release --example profile_fk
//! target/release/examples/profile_fk cold tau-triangular 20      # 20 passes over 1024 poses
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null \
//!   target/release/examples/profile_fk all tilted 2
//! ```
//!
//! Modes: `cold` (`fk::solve` from home), `all` (`fk::solve_all`), `warm`
//! (`fk::PathFk` along a circle). Robot: a preset, or `tilted` (SCARA-Tau
//! with its upper-arm joints at four heights, so that the eliminated
//! equation is the general one of degree 4). Prints the time per call.

#[path = "../benches/common/tilted.rs"]
mod tilted;
use tilted::tilted;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mode = args.get(1).map_or("cold", String::as_str).to_string();
    let robot = args.get(2).map_or("tau-triangular", String::as_str);
    let passes: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(10);
    let m = if robot == "tilted" {
        tilted()
    } else {
        axisym::presets::get(robot).expect("preset")
    };
    // reachable poses spread over the workspace, as the benchmarks'
    let mut state = 0x5eed_u64;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut qs = Vec::new();
    if mode == "warm" {
        for i in 0..2513 {
            let a = std::f64::consts::TAU * i as f64 / 2513.0;
            if let Ok(s) = axisym::ik::solve(&m, [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0]) {
                qs.push(s.q);
            }
        }
    } else {
        while qs.len() < 1024 {
            let r = 0.4 + 1.7 * next();
            let azimuth = std::f64::consts::TAU * next();
            let p = [r * azimuth.cos(), r * azimuth.sin(), -0.3 + 0.6 * next()];
            if let Ok(s) = axisym::ik::solve(&m, p) {
                qs.push(s.q);
            }
        }
    }
    let start = std::time::Instant::now();
    let mut count = 0usize;
    for _ in 0..passes {
        let mut path = axisym::fk::PathFk::new(&m);
        for &q in &qs {
            count += match mode.as_str() {
                "all" => axisym::fk::solve_all(&m, q).map_or(0, |s| s.len()),
                "warm" => usize::from(path.solve(q).is_ok()),
                _ => usize::from(axisym::fk::solve(&m, q, axisym::fk::FkSeed::Home).is_ok()),
            };
        }
    }
    let calls = passes * qs.len();
    println!(
        "{mode} {}: {:.0} ns per call, {count} results over {calls} calls",
        m.name(),
        start.elapsed().as_nanos() as f64 / calls as f64
    );
}
