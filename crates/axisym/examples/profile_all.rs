//! A loop for profilers: all-solutions IK at 200 k poses.
//! `cargo build -p axisym --release --example profile_all && perf record target/release/examples/profile_all`
fn main() {
    let m = axisym::presets::get("tau-triangular").expect("preset");
    let mut n = 0usize;
    for i in 0..200_000 {
        let a = i as f64 * 0.001;
        let tcp = [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0];
        n += axisym::ik::polynomial::solve_all(&m, tcp).map_or(0, |s| s.len());
    }
    println!("{n}");
}
