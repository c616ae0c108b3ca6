//! The length error of a link at a configuration: `|P_ij − U_ij| − l_ij`
//! (paper eq. 1–6), for every link of the robot file, parallelogram
//! partners included.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::link::Link;
use crate::model::spec::Arm;
use alloc::vec::Vec;

pub(crate) fn link_error(link: &Link, q: f64, tcp: [f64; 3], cos_phi: f64, sin_phi: f64) -> f64 {
    let [mx, my, mz] = link.p;
    let p = [
        tcp[0] + cos_phi * mx - sin_phi * my,
        tcp[1] + sin_phi * mx + cos_phi * my,
        tcp[2] + mz,
    ];
    // U at q + θ by the angle sum, as the solvers' link constants have it
    // (for a huge q, `q + θ` would round θ away)
    let (sq, cq) = q.sin_cos();
    let (st, ct) = link.theta.sin_cos();
    let (cp, sp) = (cq * ct - sq * st, sq * ct + cq * st);
    let u = [link.a * cp, link.a * sp, link.h];
    let d = [p[0] - u[0], p[1] - u[1], p[2] - u[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - link.l
}

pub(crate) fn closure(arms: &[Arm], q: [f64; 3], tcp: [f64; 3], phi: f64) -> Vec<Vec<f64>> {
    let (s, c) = phi.sin_cos();
    arms.iter()
        .enumerate()
        .map(|(i, arm)| {
            arm.links
                .iter()
                .map(|link| link_error(link, q[i], tcp, c, s))
                .collect()
        })
        .collect()
}
