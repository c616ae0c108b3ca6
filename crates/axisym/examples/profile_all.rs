//! A loop for profilers: all-solutions IK at 200 k poses (or the count
//! given), along a circle.
//! `cargo build -p axisym --release --example profile_all && perf record target/release/examples/profile_all`
//! (instructions per pose: callgrind at two counts, the difference).
fn main() {
    let m = axisym::presets::get("tau-triangular").expect("preset");
    let count: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200_000);
    let mut n = 0usize;
    for i in 0..count {
        let a = i as f64 * 0.001;
        let tcp = [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0];
        n += axisym::ik::polynomial::solve_all(&m, tcp).map_or(0, |s| s.len());
    }
    println!("{n}");
}
