//! Criterion benchmarks of every solver on the presets, over fixed
//! pseudo-random pose sets spread across each workspace (built outside the
//! timed region). Reported per pose. See BENCHMARKS.md for the figures.
//!
//! `cargo bench -p axisym --bench kinematics`

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::fk::{self, FkSeed};
use axisym::ik::{self, polynomial, semi_numerical, YawSeed};
use axisym::{arm, presets, Manipulator};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::hint::black_box;

#[path = "common/tilted.rs"]
mod tilted;
use tilted::tilted;

#[path = "common/floor.rs"]
mod floor;

/// A fixed pseudo-random set of reachable poses of a preset, with their
/// solutions.
struct Poses {
    tcp: Vec<[f64; 3]>,
    q: Vec<[f64; 3]>,
}

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

fn poses(m: &Manipulator, n: usize) -> Poses {
    let mut state = 0x5eed_u64;
    let (mut tcp, mut q) = (Vec::with_capacity(n), Vec::with_capacity(n));
    while tcp.len() < n {
        let r = 0.4 + 1.7 * lcg(&mut state);
        let azimuth = std::f64::consts::TAU * lcg(&mut state);
        let p = [
            r * azimuth.cos(),
            r * azimuth.sin(),
            -0.3 + 0.6 * lcg(&mut state),
        ];
        if let Ok(sol) = ik::solve(m, p) {
            tcp.push(p);
            q.push(sol.q);
        }
    }
    Poses { tcp, q }
}

/// A smooth path: a circle of radius 0.4 m around (1.2, 0, 0), 1 mm steps.
fn path(m: &Manipulator) -> Vec<[f64; 3]> {
    let n = 2513;
    let out: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0]
        })
        .collect();
    assert!(out.iter().all(|&p| ik::solve(m, p).is_ok()));
    out
}

const BENCH_PRESETS: [&str; 3] = [
    "tau-triangular",
    "symmetric-parallel",
    "symmetric-quadrilateral",
];

fn per_pose<F: FnMut(usize)>(
    c: &mut Criterion,
    group: &str,
    n: usize,
    mut run: impl FnMut(&str) -> F,
) {
    let mut g = c.benchmark_group(group);
    g.throughput(Throughput::Elements(1));
    for name in BENCH_PRESETS {
        let mut f = run(name);
        let mut i = 0usize;
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                f(i % n);
                i += 1;
            })
        });
    }
    g.finish();
}

const N: usize = 1024;

fn arm_subproblem(c: &mut Criterion) {
    let link = axisym::Link {
        a: 1.0,
        h: 0.2,
        l: 1.3,
        p: [0.0; 3],
        theta: 0.1,
    };
    let mut state = 7u64;
    let points: Vec<[f64; 3]> = (0..N)
        .map(|_| {
            [
                0.5 + 1.5 * lcg(&mut state),
                -0.5 + lcg(&mut state),
                -0.3 + 0.6 * lcg(&mut state),
            ]
        })
        .collect();
    let mut g = c.benchmark_group("arm-subproblem");
    g.throughput(Throughput::Elements(1));
    let mut i = 0;
    g.bench_function("geometric", |b| {
        b.iter(|| {
            i += 1;
            black_box(arm::geometric(&link, black_box(points[i % N])))
        })
    });
    g.bench_function("algebraic", |b| {
        b.iter(|| {
            i += 1;
            black_box(arm::algebraic(&link, black_box(points[i % N])))
        })
    });
    g.finish();
}

fn ik_semi_numerical_cold(c: &mut Criterion) {
    let robots: Vec<(Manipulator, Poses)> = BENCH_PRESETS
        .iter()
        .map(|n| {
            let m = presets::get(n).unwrap();
            let p = poses(&m, N);
            (m, p)
        })
        .collect();
    let mut k = 0;
    per_pose(c, "ik/semi-numerical-cold", N, |_| {
        let (m, p) = &robots[k];
        k += 1;
        move |i| {
            black_box(semi_numerical::solve(m, black_box(p.tcp[i]), YawSeed::Reference).unwrap());
        }
    });
}

fn ik_semi_numerical_warm(c: &mut Criterion) {
    let robots: Vec<(Manipulator, Vec<[f64; 3]>, Vec<f64>)> = BENCH_PRESETS
        .iter()
        .map(|n| {
            let m = presets::get(n).unwrap();
            let p = path(&m);
            let phi = p.iter().map(|&t| ik::solve(&m, t).unwrap().phi).collect();
            (m, p, phi)
        })
        .collect();
    let mut k = 0;
    let n = robots[0].1.len();
    per_pose(c, "ik/semi-numerical-warm", n, |_| {
        let (m, p, phi) = &robots[k];
        k += 1;
        // seed each pose with the previous pose's yaw, as along a path
        move |i| {
            let seed = YawSeed::Near(phi[(i + n - 1) % n]);
            black_box(semi_numerical::solve(m, black_box(p[i]), seed).unwrap());
        }
    });
}

fn ik_polynomial_all(c: &mut Criterion) {
    let robots: Vec<(Manipulator, Poses)> = BENCH_PRESETS
        .iter()
        .map(|n| {
            let m = presets::get(n).unwrap();
            let p = poses(&m, N);
            (m, p)
        })
        .collect();
    let mut k = 0;
    per_pose(c, "ik/polynomial-all", N, |_| {
        let (m, p) = &robots[k];
        k += 1;
        move |i| {
            black_box(polynomial::solve_all(m, black_box(p.tcp[i])).unwrap());
        }
    });
}

fn fk_bench(c: &mut Criterion) {
    type Fixture = (Manipulator, Vec<[f64; 3]>, Vec<[f64; 3]>, Vec<f64>);
    let robots: Vec<Fixture> = BENCH_PRESETS
        .iter()
        .map(|n| {
            let m = presets::get(n).unwrap();
            let p = path(&m);
            let sols: Vec<_> = p.iter().map(|&t| ik::solve(&m, t).unwrap()).collect();
            let q = sols.iter().map(|s| s.q).collect();
            let phi = sols.iter().map(|s| s.phi).collect();
            (m, p, q, phi)
        })
        .collect();
    let n = robots[0].1.len();
    let mut k = 0;
    per_pose(c, "fk/warm", n, |_| {
        let (m, p, q, phi) = &robots[k];
        k += 1;
        move |i| {
            let j = (i + n - 1) % n;
            let seed = FkSeed::Near {
                q: q[j],
                pose: fk::FkSolution {
                    tcp: p[j],
                    phi: phi[j],
                },
            };
            black_box(fk::solve(m, black_box(q[i]), seed).unwrap());
        }
    });
    let cold: Vec<(Manipulator, Poses)> = BENCH_PRESETS
        .iter()
        .map(|n| {
            let m = presets::get(n).unwrap();
            let p = poses(&m, N);
            (m, p)
        })
        .collect();
    let mut k = 0;
    per_pose(c, "fk/cold", N, |_| {
        let (m, p) = &cold[k];
        k += 1;
        move |i| {
            black_box(fk::solve(m, black_box(p.q[i]), FkSeed::Home).unwrap());
        }
    });
}

/// All assemblies (`fk::solve_all`) on the presets and on the tilted
/// SCARA-Tau, and the cold single-solution FK on the tilted one.
fn fk_all_bench(c: &mut Criterion) {
    let cold: Vec<(Manipulator, Poses)> = BENCH_PRESETS
        .iter()
        .map(|n| {
            let m = presets::get(n).unwrap();
            let p = poses(&m, N);
            (m, p)
        })
        .collect();
    let mut k = 0;
    per_pose(c, "fk/all", N, |_| {
        let (m, p) = &cold[k];
        k += 1;
        move |i| {
            black_box(fk::solve_all(m, black_box(p.q[i])).unwrap());
        }
    });
    let m = tilted();
    let p = poses(&m, N);
    let mut g = c.benchmark_group("fk/general-degree-4");
    g.throughput(Throughput::Elements(1));
    let mut i = 0usize;
    g.bench_function(BenchmarkId::new("all", m.name()), |b| {
        b.iter(|| {
            black_box(fk::solve_all(&m, black_box(p.q[i % N])).unwrap());
            i += 1;
        })
    });
    g.bench_function(BenchmarkId::new("cold", m.name()), |b| {
        b.iter(|| {
            black_box(fk::solve(&m, black_box(p.q[i % N]), FkSeed::Home).unwrap());
            i += 1;
        })
    });
    g.finish();
}

/// Every method on the presets it applies to (cold, reference seed), the
/// numerical baseline among them.
fn ik_methods(c: &mut Criterion) {
    use axisym::ik::Method;
    let cases = [
        (Method::TcpAtJoint, "symmetric-quadrilateral"),
        (Method::Parallel, "symmetric-parallel"),
        (Method::Parallel, "tau-parallel"),
        (Method::Triangular, "tau-triangular"),
        (Method::Triangular, "triangular-411-a"),
        (Method::SemiNumerical, "tau-triangular"),
        (Method::Polynomial, "tau-triangular"),
        (Method::Numerical, "tau-triangular"),
        (Method::Numerical, "symmetric-parallel"),
        (Method::Auto, "symmetric-quadrilateral"),
    ];
    let mut g = c.benchmark_group("ik/method");
    g.throughput(Throughput::Elements(1));
    for (method, name) in cases {
        let m = presets::get(name).unwrap();
        let p = poses(&m, N);
        // only poses the method solves (the numerical baseline may fail some)
        let tcps: Vec<[f64; 3]> = p
            .tcp
            .iter()
            .copied()
            .filter(|&t| ik::solve_with(&m, t, method, YawSeed::Reference).is_ok())
            .collect();
        let n = tcps.len();
        let mut i = 0;
        g.bench_function(BenchmarkId::new(method.name(), name), |b| {
            b.iter(|| {
                i += 1;
                black_box(
                    ik::solve_with(&m, black_box(tcps[i % n]), method, YawSeed::Reference).ok(),
                )
            })
        });
    }
    g.finish();
}

/// The floor every single-pose IK pays (`common/floor.rs`), chained pose to
/// pose over the poses of `ik/method`: the methods' medians are read as
/// multiples of it (BENCHMARKS.md).
fn ik_floor(c: &mut Criterion) {
    let m = presets::get("tau-triangular").unwrap();
    let p = poses(&m, N);
    let mut g = c.benchmark_group("ik/floor");
    g.throughput(Throughput::Elements(1));
    let (mut i, mut carry) = (0, 0.0);
    g.bench_function("sin_cos-sqrt-3atan2", |b| {
        b.iter(|| {
            i += 1;
            carry = floor::floor_pose(black_box(p.tcp[i % N]), carry);
            carry
        })
    });
    g.finish();
}

/// Batch throughput over 100 000 poses, 1 and 2 threads.
fn batch(c: &mut Criterion) {
    let m = presets::get("tau-triangular").unwrap();
    let n = 100_000;
    let tcps: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / 2513.0;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.1 * (3.0 * a).sin()]
        })
        .collect();
    let mut out = vec![Err(axisym::IkError::NoYaw { arm: 1 }); n];
    let mut g = c.benchmark_group("batch");
    g.throughput(Throughput::Elements(n as u64));
    g.sample_size(10);
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(BenchmarkId::new("ik-path", threads), |b| {
            b.iter(|| pool.install(|| axisym::batch::ik_path(&m, &tcps, &mut out).unwrap()))
        });
        g.bench_function(BenchmarkId::new("ik-independent", threads), |b| {
            b.iter(|| pool.install(|| axisym::batch::ik(&m, &tcps, &mut out).unwrap()))
        });
        g.bench_function(BenchmarkId::new("ik-independent-scalar", threads), |b| {
            b.iter(|| pool.install(|| axisym::batch::ik_scalar(&m, &tcps, &mut out).unwrap()))
        });
    }
    // the lanes on each backend this machine runs, one thread, no batching
    for backend in axisym::ik::lanes::Backend::ALL {
        if backend.is_available() {
            let id = BenchmarkId::new("lanes", format!("{backend:?}"));
            g.bench_function(id, |b| {
                b.iter(|| axisym::ik::lanes::solve_slice_on(backend, &m, &tcps, &mut out))
            });
        }
    }
    g.finish();
}

criterion_group!(
    benches,
    ik_floor,
    ik_methods,
    batch,
    arm_subproblem,
    ik_semi_numerical_cold,
    ik_semi_numerical_warm,
    ik_polynomial_all,
    fk_bench,
    fk_all_bench
);
criterion_main!(benches);
