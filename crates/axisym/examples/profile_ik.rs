//! A loop for profilers: warm semi-numerical IK along a circle, 2 M poses.
//! `cargo build -p axisym --release --example profile_ik && perf record target/release/examples/profile_ik`
fn main() {
    let m = axisym::presets::get("tau-triangular").expect("preset");
    let n = 2513;
    let path: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0]
        })
        .collect();
    let mut ik = axisym::ik::PathIk::new(&m);
    let mut sum = 0.0;
    for _ in 0..800 {
        for &p in &path {
            sum += ik.solve(p).map_or(0.0, |s| s.phi);
        }
    }
    println!("{sum}");
}
