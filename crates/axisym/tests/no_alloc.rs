//! Zero heap allocation in every single-pose IK and FK call and in the SIMD
//! lanes: a counting global allocator counts this thread's allocations
//! around the calls.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use axisym::fk::{self, FkSeed};
use axisym::ik::{self, polynomial, semi_numerical, YawSeed};
use axisym::{arm, presets};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
#[allow(unsafe_code)]
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_in(f: impl FnOnce()) -> u64 {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

#[test]
fn single_pose_calls_do_not_allocate() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        // poses prepared outside the counted region
        let poses: Vec<[f64; 3]> = (0..200)
            .map(|i| {
                let a = i as f64 * 0.031;
                [1.2 + 0.5 * a.cos(), 0.5 * a.sin(), 0.2 * (3.0 * a).sin()]
            })
            .chain([
                [5.0, 0.0, 0.0],      // unreachable
                [0.0, 0.0, 0.0],      // on the axis
                [f64::NAN, 0.0, 0.0], // invalid
                [1e300, -1e300, 0.0], // absurd
            ])
            .collect();
        let qs: Vec<[f64; 3]> = poses[..200]
            .iter()
            .filter_map(|&p| ik::solve(&m, p).ok().map(|s| s.q))
            .collect();
        assert!(qs.len() > 100, "{name}");
        let link = m.arms()[0].links[0];
        let n = allocations_in(|| {
            let mut path = ik::PathIk::new(&m);
            let mut fk_path = fk::PathFk::new(&m);
            for &p in &poses {
                let _ = std::hint::black_box(semi_numerical::solve(&m, p, YawSeed::Reference));
                let _ = std::hint::black_box(semi_numerical::solve(&m, p, YawSeed::Near(0.3)));
                let _ = std::hint::black_box(path.solve(p));
                let _ = std::hint::black_box(polynomial::solve_all(&m, p));
                let _ = std::hint::black_box(polynomial::solve(&m, p, YawSeed::Reference));
                let _ = std::hint::black_box(arm::geometric(&link, p));
                let _ = std::hint::black_box(arm::algebraic(&link, p));
            }
            for &q in &qs {
                // cold (the elimination), along a path (Newton), all assemblies
                let _ = std::hint::black_box(fk::solve(&m, q, FkSeed::Home));
                let _ = std::hint::black_box(fk_path.solve(q));
                let _ = std::hint::black_box(fk::solve_all(&m, q));
                // off home's assembly or without any: other-assembly, unreachable
                let _ = std::hint::black_box(fk::solve(&m, q.map(|v| -v), FkSeed::Home));
                let _ = std::hint::black_box(fk::solve_all(&m, q.map(|v| v + 1.0)));
            }
            let _ = std::hint::black_box(fk::solve(&m, [f64::NAN, 0.0, 0.0], FkSeed::Home));
            let _ = std::hint::black_box(fk::solve(&m, [3.0, -3.0, 0.1], FkSeed::Home));
            let _ = std::hint::black_box(fk::solve(&m, [0.0; 3], FkSeed::Home));
            let _ = std::hint::black_box(fk::solve_all(&m, [f64::INFINITY, 0.0, 0.0]));
            let _ = std::hint::black_box(fk::solve_all(&m, [1e300, -1e300, 0.0]));
        });
        assert_eq!(n, 0, "{name}: {n} heap allocations in single-pose calls");
        // the SIMD lanes, four poses at a time and over a slice (on this
        // thread: `batch::ik` adds only rayon's scheduling)
        let mut out = vec![Err(axisym::IkError::OtherAssembly); poses.len()];
        let n = allocations_in(|| {
            for four in poses.chunks_exact(ik::lanes::LANES) {
                let four: [[f64; 3]; 4] = core::array::from_fn(|i| four[i]);
                let _ = std::hint::black_box(ik::lanes::solve4(&m, &four));
                let _ = std::hint::black_box(ik::lanes::try4(&m, &four));
            }
            ik::lanes::solve_slice(&m, &poses, &mut out);
            for backend in ik::lanes::Backend::ALL {
                ik::lanes::solve_slice_on(backend, &m, &poses, &mut out);
                let four: [[f64; 3]; 4] = core::array::from_fn(|i| poses[i]);
                let _ = std::hint::black_box(ik::lanes::solve4_on(backend, &m, &four));
            }
        });
        assert_eq!(n, 0, "{name}: {n} heap allocations in the SIMD lanes");
        assert!(out.iter().filter(|r| r.is_ok()).count() > 100, "{name}");
    }
}

/// The inverse dynamics (torques, terms, energy, the platform's motion) and
/// its errors allocate nothing per call.
#[test]
fn dynamics_calls_do_not_allocate() {
    use axisym::analysis::Configuration;
    use axisym::dynamics::{platform_motion, Dynamics};
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let mass = axisym::MassModel {
            arm_inertia: [0.1; 3],
            link_mass: vec![0.3],
            platform_mass: 1.0,
            platform_com: [0.01, 0.02, 0.03],
            platform_inertia_z: 0.01,
            payload: 0.5,
            ..Default::default()
        };
        let d = Dynamics::with_mass(&m, &mass).unwrap();
        let c = Configuration::from(m.home());
        let mut singular = c;
        singular.tcp[2] += 0.6;
        let mut nan = c;
        nan.phi = f64::NAN;
        let n = allocations_in(|| {
            for c in [c, singular, nan] {
                for k in 0..50 {
                    let v = k as f64 * 0.1;
                    let qd = [v, -v, 0.5 * v];
                    let _ = std::hint::black_box(d.inverse(&m, &c, qd, [1.0, v, -v]));
                    let _ = std::hint::black_box(d.terms(&m, &c, qd));
                    let _ = std::hint::black_box(d.energy(&m, &c, qd));
                    let _ = std::hint::black_box(platform_motion(&m, &c, qd));
                    let _ = std::hint::black_box(d.link_forces(&m, &c, qd, [1.0, v, -v]));
                }
                let _ = std::hint::black_box(d.inverse(&m, &c, [f64::NAN; 3], [0.0; 3]));
            }
        });
        assert_eq!(n, 0, "{name}: {n} heap allocations in the dynamics");
    }
}

/// The counter works: a call that does allocate is seen.
#[test]
fn the_counter_sees_allocations() {
    let n = allocations_in(|| {
        std::hint::black_box(vec![1u8; 16]);
    });
    assert_eq!(n, 1);
}
