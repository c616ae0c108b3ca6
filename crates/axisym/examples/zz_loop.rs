//! scratch
use axisym::ik::lanes;
use axisym::IkError;
fn main() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let n = 100_000;
    let tcps: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 2513.0;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.1 * (3.0 * a).sin()]
        })
        .collect();
    let mut out = vec![Err(IkError::NoYaw { arm: 1 }); n];
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(50);
    let scalar = std::env::args().nth(2).is_some();
    let mut all = vec![];
    for _ in 0..reps {
        let t = std::time::Instant::now();
        for _ in 0..5 {
            if scalar {
                axisym::batch::ik_scalar(&m, &tcps, &mut out).unwrap();
            } else {
                lanes::solve_slice(&m, &tcps, &mut out);
            }
            std::hint::black_box(&out);
        }
        all.push(t.elapsed().as_secs_f64() / (5 * n) as f64 * 1e9);
    }
    all.sort_by(|a, b| a.partial_cmp(b).unwrap());
    println!("min {:.1} median {:.1} ns/pose", all[0], all[all.len() / 2]);
}
