//! FK after IK along a radial sweep: `cargo run -p axisym --example probe_fk -- NAME X0 X1 STEP`.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let m = axisym::presets::get(&args[1]).expect("preset");
    let (x0, x1, step): (f64, f64, f64) = (args[2].parse().unwrap(), args[3].parse().unwrap(), args[4].parse().unwrap());
    let mut x = x0;
    while x <= x1 + 1e-12 {
        let tcp = [x, 0.0, 0.0];
        if let Ok(s) = axisym::ik::solve(&m, tcp) {
            let f = axisym::fk::solve(&m, s.q, axisym::fk::FkSeed::Home);
            println!("{x:.4} q={:?} fk {:?}", s.q.map(f64::to_degrees), f);
        }
        x += step;
    }
}
