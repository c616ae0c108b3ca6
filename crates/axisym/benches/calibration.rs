//! Criterion benchmarks of the calibration: identifying a perturbed preset
//! from 60 measurements (noise 10 µm), and planning 60 poses from a
//! 10,000-candidate grid. See BENCHMARKS.md for the figures.
//!
//! `cargo bench -p axisym --bench calibration`

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::calibration::{self, ErrorModel, Measurement, Options, PlanOptions};
use axisym::fk::{self, FkSeed};
use axisym::{presets, Manipulator};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

/// 60 measurements of a perturbed preset (σ 0.5 mm, 0.05°, offsets 0.1°;
/// uniform of the same spread) at a plan's poses, 10 µm noise.
fn measurements(m: &Manipulator) -> Vec<Measurement> {
    let model = ErrorModel::new(m);
    let mut v = model.values(m.spec());
    let mut s = 0xCA11_u64;
    for (i, p) in model.parameters().iter().enumerate() {
        let spread = match p.kind {
            calibration::Kind::Offset => 0.1_f64.to_radians(),
            calibration::Kind::Theta => 0.05_f64.to_radians(),
            _ => 0.5e-3,
        };
        v[i] += spread * 3f64.sqrt() * (2.0 * lcg(&mut s) - 1.0);
    }
    let real = Manipulator::new(model.apply(m, &v).unwrap()).unwrap();
    let plan = calibration::plan(
        m,
        120,
        &PlanOptions {
            candidates: 2000,
            ..Default::default()
        },
    )
    .unwrap();
    plan.configurations
        .iter()
        .filter_map(|c| {
            let seed = FkSeed::Near {
                q: c.q,
                pose: fk::FkSolution {
                    tcp: c.tcp,
                    phi: c.phi,
                },
            };
            let x = fk::solve(&real, c.q, seed).ok()?.tcp;
            // within the nominal model's reach of the reading (identify
            // rejects a row further away): near direct singularities the
            // build errors move this robot's TCP by centimetres
            if (0..3).any(|k| (x[k] - c.tcp[k]).abs() > 0.05 * m.scale()) {
                return None;
            }
            Some(Measurement {
                q: c.q,
                tcp: x.map(|xi| xi + 10e-6 * 3f64.sqrt() * (2.0 * lcg(&mut s) - 1.0)),
            })
        })
        .take(60)
        .collect()
}

fn identify(c: &mut Criterion) {
    let mut group = c.benchmark_group("calibration/identify-60");
    group.sample_size(20);
    for name in [
        "tau-quadrilateral",
        "symmetric-quadrilateral",
        "triangular-411-b",
    ] {
        let m = presets::get(name).unwrap();
        let rows = measurements(&m);
        assert_eq!(rows.len(), 60);
        group.bench_function(name, |b| {
            b.iter(|| calibration::identify(&m, black_box(&rows), &Options::default()).unwrap())
        });
    }
    group.finish();
}

fn plan(c: &mut Criterion) {
    let mut group = c.benchmark_group("calibration/plan-60-of-10000");
    group.sample_size(10);
    let m = presets::get("tau-quadrilateral").unwrap();
    group.bench_function("tau-quadrilateral", |b| {
        b.iter(|| calibration::plan(&m, 60, black_box(&PlanOptions::default())).unwrap())
    });
    group.finish();
}

criterion_group!(benches, identify, plan);
criterion_main!(benches);
