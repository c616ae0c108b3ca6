//! Prints IK along a radial sweep for one preset: `cargo run -p axisym --example probe -- NAME X0 X1 STEP`.
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let m = axisym::presets::get(&args[1]).expect("preset");
    let (x0, x1, step): (f64, f64, f64) = (args[2].parse().unwrap(), args[3].parse().unwrap(), args[4].parse().unwrap());
    let mut path = axisym::ik::PathIk::new(&m);
    let mut x = x0;
    while x <= x1 + 1e-12 {
        let tcp = [x, 0.0, 0.0];
        let warm = path.solve(tcp);
        let cold = axisym::ik::solve(&m, tcp);
        println!("{x:.4} warm {:?}\n       cold {:?}", warm.map(|s| s.phi.to_degrees()), cold.map(|s| s.phi.to_degrees()));
        x += step;
    }
}
