//! The Rust side of the Python batch timing (`python/bench_batch.py`): the
//! library's batch API, `axisym::batch::ik_path` (what `Manipulator.ik(xyz,
//! "semi-numerical")` runs), on the same poses.
//!
//! ```sh
//! cargo bench -p axisym-py --bench rust_batch -- [N] [PRESET] [RUNS]
//! ```
//!
//! Prints the median wall time over the runs and a hash of the results
//! (XOR of the bits of q and phi, and the status counts) that the Python
//! script prints too, to show that both computed the same numbers.

use std::time::Instant;

/// The poses: a Weyl sequence over the box |x|, |y| ≤ 2.2 m, |z| ≤ 0.4 m,
/// computed with the same floating-point operations as the Python script.
fn poses(n: usize) -> Vec<f64> {
    const A: [f64; 3] = [
        0.754_877_666_246_692_7,
        0.569_840_290_998_053_3,
        0.245_122_333_753_307_3,
    ];
    const LO: [f64; 3] = [-2.2, -2.2, -0.4];
    const SPAN: [f64; 3] = [4.4, 4.4, 0.8];
    let mut out = Vec::with_capacity(3 * n);
    for i in 0..n {
        for k in 0..3 {
            let t = (i as f64 * A[k]).fract();
            out.push(LO[k] + SPAN[k] * t);
        }
    }
    out
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let n: usize = args
        .first()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let name = args.get(1).map_or("tau-triangular", String::as_str);
    let runs: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let Some(m) = axisym::presets::get(name) else {
        eprintln!("unknown preset `{name}`");
        std::process::exit(2);
    };
    let xyz: Vec<[f64; 3]> = poses(n)
        .chunks_exact(3)
        .map(|t| [t[0], t[1], t[2]])
        .collect();
    let mut out = vec![Err(axisym::IkError::OtherAssembly); n];
    let mut times = Vec::new();
    for _ in 0..runs {
        let start = Instant::now();
        if let Err(e) = axisym::batch::ik_path(&m, &xyz, &mut out) {
            eprintln!("{e}");
            std::process::exit(2);
        }
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    if times.is_empty() {
        return;
    }
    // the bits of q (row-major) then phi, NaN for a failed row, as the Python side
    let q = out
        .iter()
        .flat_map(|r| r.as_ref().map_or([f64::NAN; 3], |s| s.q));
    let phi = out.iter().map(|r| r.as_ref().map_or(f64::NAN, |s| s.phi));
    let hash = q.chain(phi).fold(0u64, |h, v| h ^ v.to_bits());
    let mut counts = [0usize; 5];
    for r in &out {
        let code = match r {
            Ok(_) => 0,
            Err(e) => ["ok", "unreachable", "singular", "no-convergence", "invalid"]
                .iter()
                .position(|s| *s == e.status())
                .unwrap_or(4),
        };
        counts[code] += 1;
    }
    println!(
        "rust batch ik (axisym::batch::ik_path): {n} poses on {name}, {} threads: median {:.3} s over {runs} runs \
         (min {:.3}, max {:.3}); hash {hash:016x}; status counts {counts:?}",
        rayon::current_num_threads(),
        times[times.len() / 2],
        times[0],
        times[times.len() - 1],
    );
}
