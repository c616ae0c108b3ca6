//! A loop for profilers: IK along a circle, 2 M poses, with a method
//! (default semi-numerical) and a preset (default tau-triangular).
//! `cargo build -p axisym --release --example profile_ik && perf record target/release/examples/profile_ik [METHOD] [PRESET]`
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let method: axisym::ik::Method = args
        .get(1)
        .map_or("semi-numerical", String::as_str)
        .parse()
        .expect("a method");
    let m = axisym::presets::get(args.get(2).map_or("tau-triangular", String::as_str))
        .expect("a preset");
    let n = 2513;
    let path: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0]
        })
        .collect();
    let mut sum = 0.0;
    let mut seed = axisym::ik::YawSeed::Reference;
    let rounds: usize = args.get(3).map_or(800, |r| r.parse().expect("a count"));
    for _ in 0..rounds {
        for &p in &path {
            match axisym::ik::solve_with(&m, p, method, seed) {
                Ok(s) => {
                    sum += s.phi;
                    seed = axisym::ik::YawSeed::Near(s.phi);
                }
                Err(_) => seed = axisym::ik::YawSeed::Reference,
            }
        }
    }
    println!("{sum}");
}
