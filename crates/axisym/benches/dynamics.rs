//! Criterion benchmarks of the inverse dynamics (`axisym::dynamics`): one
//! call of `Dynamics::inverse` (τ from q, q̇, q̈ at a solved pose), of
//! `Dynamics::terms` (M, Coriolis, gravity) and of the FK + inverse of one
//! trajectory sample, warm along a path; 64 poses along a short TCP path. See BENCHMARKS.md for the figures.
//!
//! `cargo bench -p axisym --bench dynamics`

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::analysis::Configuration;
use axisym::dynamics::Dynamics;
use axisym::{fk, ik, presets, MassModel};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn mass() -> MassModel {
    MassModel {
        arm_inertia: [0.08, 0.05, 0.06],
        link_mass: vec![0.4],
        platform_mass: 1.7,
        platform_com: [0.03, -0.02, 0.05],
        platform_inertia_z: 0.02,
        payload: 0.8,
        ..Default::default()
    }
}

fn dynamics(c: &mut Criterion) {
    for name in ["tau-triangular", "symmetric-parallel", "triangular-411-a"] {
        let m = presets::get(name).unwrap();
        let d = Dynamics::with_mass(&m, &mass()).unwrap();
        let h = m.home();
        // 64 poses along a short TCP path, solved once outside the loop
        let poses: Vec<Configuration> = {
            let mut path = ik::PathIk::new(&m);
            (0..64)
                .map(|i| {
                    let t = i as f64 / 64.0;
                    let tcp = [
                        h.tcp[0] + 0.05 * t,
                        h.tcp[1] + 0.04 * t,
                        h.tcp[2] - 0.03 * t,
                    ];
                    Configuration::new(tcp, path.solve(tcp).unwrap())
                })
                .collect()
        };
        let (qd, qdd) = ([0.8, -0.5, 0.6], [3.0, -2.0, 4.0]);
        let mut i = 0;
        c.bench_function(&format!("dynamics/inverse/{name}"), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                black_box(d.inverse(&m, black_box(&poses[i]), qd, qdd).unwrap())
            })
        });
        c.bench_function(&format!("dynamics/terms/{name}"), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                black_box(d.terms(&m, black_box(&poses[i]), qd).unwrap())
            })
        });
        let qs: Vec<[f64; 3]> = poses.iter().map(|c| c.q).collect();
        let mut path = fk::PathFk::new(&m);
        c.bench_function(&format!("dynamics/fk+inverse, warm/{name}"), |b| {
            b.iter(|| {
                i = (i + 1) % qs.len();
                let q = qs[i];
                let sol = path.solve(black_box(q)).unwrap();
                let c = Configuration {
                    tcp: sol.tcp,
                    phi: sol.phi,
                    q,
                };
                black_box(d.inverse(&m, &c, qd, qdd).unwrap())
            })
        });
    }
}

criterion_group!(benches, dynamics);
criterion_main!(benches);
