//! `axisym_ik` through the C ABI next to the Rust call it wraps, on every
//! preset, in one run: the cost of the boundary (pointer checks,
//! `catch_unwind`, the status mapping). The C function is called through an
//! `extern "C"` function pointer hidden from the optimiser, as a C caller
//! calls it (no inlining across the boundary). See BENCHMARKS.md.
//!
//! `cargo bench -p axisym-ffi --bench ffi`

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::ik::{self, YawSeed};
use axisym::presets;
use axisym_ffi::{axisym_free, axisym_ik, axisym_manipulator, axisym_preset, AXISYM_OK};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::ffi::CString;
use std::hint::black_box;
use std::ptr;

type IkFn = unsafe extern "C" fn(
    *const axisym_manipulator,
    *const f64,
    *const f64,
    *mut f64,
    *mut f64,
) -> std::ffi::c_int;

/// 256 poses around the workspace (r 0.6–1.8 m, all azimuths, z ±0.2 m).
fn poses() -> Vec<[f64; 3]> {
    (0..256)
        .map(|i| {
            let t = f64::from(i) * 0.618_033_988_749_895;
            let r = 0.6 + 1.2 * t.fract();
            let a = std::f64::consts::TAU * (t * 7.0).fract();
            [r * a.cos(), r * a.sin(), 0.2 * (t * 13.0).fract() - 0.1]
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("ik cold: C ABI vs Rust");
    let all = poses();
    let ik_c: IkFn = black_box(axisym_ik as IkFn);
    for name in presets::names() {
        let robot = presets::get(name).unwrap();
        let method = ik::Method::Auto.resolve(&robot).unwrap();
        let tcp: Vec<[f64; 3]> = all
            .iter()
            .copied()
            .filter(|&p| ik::solve(&robot, p).is_ok())
            .collect();
        let cname = CString::new(name).unwrap();
        let mut m = ptr::null_mut();
        // SAFETY: a NUL-terminated name and a writable pointer.
        assert_eq!(unsafe { axisym_preset(cname.as_ptr(), &mut m) }, AXISYM_OK);
        let mut i = 0;
        group.bench_function(BenchmarkId::new("rust", name), |b| {
            b.iter(|| {
                i = (i + 1) % tcp.len();
                ik::solve_with(&robot, black_box(tcp[i]), method, YawSeed::Reference)
            })
        });
        let mut i = 0;
        group.bench_function(BenchmarkId::new("c-abi", name), |b| {
            let (mut q, mut phi) = ([0.0; 3], 0.0);
            b.iter(|| {
                i = (i + 1) % tcp.len();
                // SAFETY: a live manipulator and valid pointers.
                let code =
                    unsafe { ik_c(m, tcp[i].as_ptr(), ptr::null(), q.as_mut_ptr(), &mut phi) };
                black_box((code, q, phi))
            })
        });
        // SAFETY: made by axisym_preset, freed once.
        unsafe { axisym_free(m) };
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
