//! The SCARA-Tau with its sphere centres at four heights, shared by the
//! benchmarks and the `profile_fk` example (`#[path]`-included).

use axisym::Manipulator;

/// `tau-triangular` with every upper-arm joint raised by 5, 10, 15 cm (arm
/// by arm) and its platform joints by 0.3 of that, home re-closed by the
/// link lengths: the FK's eliminated equation is then the general one of
/// degree 4 (every preset has level centres: degree 2).
pub fn tilted() -> Manipulator {
    let m0 = axisym::presets::get("tau-triangular").expect("preset");
    let h = m0.home();
    let mut spec = m0.spec().clone();
    spec.name = "tau-triangular-tilted".into();
    let (s, c) = h.phi.sin_cos();
    for (i, arm) in spec.arms.iter_mut().enumerate() {
        for link in arm.links.iter_mut() {
            let dh = 0.05 * (i as f64 + 1.0);
            link.h += dh;
            link.p[2] += 0.3 * dh;
            let p = [
                h.tcp[0] + c * link.p[0] - s * link.p[1],
                h.tcp[1] + s * link.p[0] + c * link.p[1],
                h.tcp[2] + link.p[2],
            ];
            let psi = h.q[i] + link.theta;
            let u = [link.a * psi.cos(), link.a * psi.sin(), link.h];
            link.l = ((p[0] - u[0]).powi(2) + (p[1] - u[1]).powi(2) + (p[2] - u[2]).powi(2)).sqrt();
        }
    }
    spec.home.tcp = h.tcp;
    spec.home.yaw = h.phi;
    Manipulator::new(spec).expect("tilted manipulator")
}
