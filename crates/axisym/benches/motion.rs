//! The motion planner on real tasks: `cargo bench -p axisym --bench motion`.
//!
//! * `motion/plan/<robot>/<task>`: a whole timing (IK on the grid, exact
//!   derivatives, TOPP-RA, sampling at 1 ms with an IK per sample, checks),
//!   under joint velocity and acceleration limits;
//! * `motion/jerk/...`: the same with jerk limits (the jerk passes);
//! * `motion/path_derivatives`: `q'`, `q''` at one pose.

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::analysis::{path_derivatives, Configuration};
use axisym::motion::{plan, MotionLimits, Path, PlanOptions};
use criterion::{criterion_group, criterion_main, Criterion};
use std::hint::black_box;

fn sweep() -> Vec<[f64; 3]> {
    (0..14)
        .map(|i| {
            let u = i as f64 / 13.0;
            [0.6 + 1.3 * u, 0.2 * (3.0 * u).sin(), 0.05 * (2.0 * u).cos()]
        })
        .collect()
}

fn pick_and_place() -> Vec<[f64; 3]> {
    vec![
        [1.0, -0.4, -0.2],
        [1.0, -0.4, -0.05],
        [1.4, 0.5, -0.05],
        [1.4, 0.5, -0.2],
    ]
}

fn bench(c: &mut Criterion) {
    let limits = MotionLimits {
        velocity: Some([2.5, 3.0, 3.5]),
        acceleration: Some([25.0, 30.0, 35.0]),
        ..Default::default()
    };
    let jerk = MotionLimits {
        jerk: Some([600.0; 3]),
        ..limits
    };
    let options = PlanOptions::default();
    let tasks = [
        ("sweep", Path::spline(&sweep()).unwrap()),
        (
            "pick-and-place",
            Path::blended(&pick_and_place(), 0.02).unwrap(),
        ),
    ];
    for robot in ["tau-triangular", "symmetric-parallel"] {
        let m = axisym::presets::get(robot).unwrap();
        for (task, path) in &tasks {
            c.bench_function(&format!("motion/plan/{robot}/{task}"), |b| {
                b.iter(|| plan(&m, black_box(path), &limits, &options, None).unwrap())
            });
            c.bench_function(&format!("motion/jerk/{robot}/{task}"), |b| {
                b.iter(|| plan(&m, black_box(path), &jerk, &options, None).unwrap())
            });
        }
    }
    let m = axisym::presets::get("tau-triangular").unwrap();
    let tcp = [1.3, 0.1, -0.05];
    let conf = Configuration::new(tcp, axisym::ik::solve(&m, tcp).unwrap());
    c.bench_function("motion/path_derivatives", |b| {
        b.iter(|| {
            path_derivatives(&m, black_box(&conf), [0.6, 0.8, 0.0], [1.0, -0.5, 0.2]).unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
