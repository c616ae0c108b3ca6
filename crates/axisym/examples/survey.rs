//! Prints, for every preset, the radial sweep at y = z = 0: where IK solves,
//! the yaw range, and the worst closure and FK round trip.
//!
//! `cargo run -p axisym --release --example survey`

fn main() {
    for name in axisym::presets::names() {
        let spec = axisym::presets::spec(name).expect("listed");
        let m = match axisym::Manipulator::new(spec) {
            Ok(m) => m,
            Err(e) => {
                println!("{name}: INVALID: {e}");
                continue;
            }
        };
        let mut path = axisym::ik::PathIk::new(&m);
        let (mut first, mut last) = (None, None);
        let (mut phi_min, mut phi_max) = (f64::MAX, f64::MIN);
        let mut worst_closure = 0.0_f64;
        let mut worst_fk = 0.0_f64;
        let mut cold_mismatch = 0;
        let mut errors = std::collections::BTreeMap::new();
        let mut gaps = 0;
        for i in 0..=2400 {
            let x = 0.1 + i as f64 * 0.001;
            let tcp = [x, 0.0, 0.0];
            match path.solve(tcp) {
                Ok(s) => {
                    if first.is_none() {
                        first = Some(x);
                    }
                    if last.is_some_and(|l: f64| x - l > 0.0015) {
                        gaps += 1;
                    }
                    last = Some(x);
                    phi_min = phi_min.min(s.phi);
                    phi_max = phi_max.max(s.phi);
                    worst_closure = worst_closure.max(m.max_closure_error(s.q, tcp, s.phi));
                    if let Ok(cold) = axisym::ik::solve(&m, tcp) {
                        if (cold.phi - s.phi).abs() > 1e-9 {
                            cold_mismatch += 1;
                        }
                    }
                    match axisym::fk::solve(&m, s.q, axisym::fk::FkSeed::Home) {
                        Ok(f) => {
                            let d = (f.tcp[0] - x).abs().max(f.tcp[1].abs()).max(f.tcp[2].abs());
                            worst_fk = worst_fk.max(d);
                        }
                        Err(e) => *errors.entry(format!("fk {}", e.status())).or_insert(0) += 1,
                    }
                }
                Err(e) => *errors.entry(e.status().to_string()).or_insert(0) += 1,
            }
        }
        let h = m.home();
        println!(
            "{name}: {} home q=[{:.1},{:.1},{:.1}]deg ok x in [{:?}, {:?}] gaps {gaps} phi [{:.1}, {:.1}]deg closure {:.1e} fk {:.1e} cold-mismatch {cold_mismatch} {:?}",
            m.structure().clustering(),
            h.q[0].to_degrees(), h.q[1].to_degrees(), h.q[2].to_degrees(),
            first, last, phi_min.to_degrees(), phi_max.to_degrees(), worst_closure, worst_fk, errors
        );
    }
}
