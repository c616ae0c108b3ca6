//! Criterion benchmarks of the stiffness (`axisym::stiffness`, issue 30):
//! one call of `Stiffness::at` (the 9-coordinate energy condensed onto the
//! platform, its compliance and translational extremes) at 64 solved poses
//! along a short TCP path, with links and drives and with the arms as
//! beams too; one call of `Stiffness::modes` (mass matrix and the
//! generalized eigenproblem); and the k_min map over a 400 × 400
//! workspace scan (the scan, then the map, on every core). See
//! BENCHMARKS.md for the figures.
//!
//! `cargo bench -p axisym --bench stiffness`

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::analysis::workspace::{Workspace, WorkspaceOptions};
use axisym::analysis::Configuration;
use axisym::stiffness::{stiffness_map, Stiffness};
use axisym::{ik, presets, ArmBeam, MassModel, PerArm, StiffnessModel};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;
use std::time::Duration;

fn model(beams: bool) -> StiffnessModel {
    StiffnessModel {
        link_ea: Some(PerArm::Each([2.0e7, 2.0e7, 1.5e7])),
        drive: Some(PerArm::All(2.0e5)),
        beam: beams.then(|| ArmBeam::uniform(7.0e10, 2.6e10, 8.0e-4, 4.0e-7, 8.0e-7)),
        ..Default::default()
    }
}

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

fn per_pose(c: &mut Criterion) {
    for name in ["tau-triangular", "symmetric-parallel", "triangular-411-a"] {
        let m = presets::get(name).unwrap();
        let h = m.home();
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
        for (beams, what) in [(false, "links+drives"), (true, "links+drives+beams")] {
            let s = Stiffness::with_model(&m, &model(beams)).unwrap();
            let mut i = 0;
            c.bench_function(&format!("stiffness/at/{what}/{name}"), |b| {
                b.iter(|| {
                    i = (i + 1) % poses.len();
                    black_box(s.at(&m, black_box(&poses[i])).unwrap())
                })
            });
        }
        let s = Stiffness::with_model(&m, &model(true)).unwrap();
        let mass = mass();
        let mut i = 0;
        c.bench_function(&format!("stiffness/modes/{name}"), |b| {
            b.iter(|| {
                i = (i + 1) % poses.len();
                black_box(s.modes(&m, black_box(&poses[i]), &mass).unwrap())
            })
        });
    }
}

fn map(c: &mut Criterion) {
    let mut group = c.benchmark_group("stiffness/map-400");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    let m = presets::get("tau-triangular").unwrap();
    let s = Stiffness::with_model(&m, &model(true)).unwrap();
    let options = WorkspaceOptions {
        resolution: 400,
        ..Default::default()
    };
    group.bench_function("scan+k_min/tau-triangular", |b| {
        b.iter(|| {
            let w = Workspace::scan(&m, &options);
            black_box(stiffness_map(&m, &s, None, &w))
        })
    });
    let w = Workspace::scan(&m, &options);
    group.bench_function("k_min only/tau-triangular", |b| {
        b.iter(|| black_box(stiffness_map(&m, &s, None, black_box(&w))))
    });
    let mass = mass();
    group.bench_function("k_min+f1 only/tau-triangular", |b| {
        b.iter(|| black_box(stiffness_map(&m, &s, Some(&mass), black_box(&w))))
    });
    group.finish();
}

criterion_group!(benches, per_pose, map);
criterion_main!(benches);
