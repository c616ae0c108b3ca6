//! No heap allocation in any C ABI call but `axisym_preset` /
//! `axisym_from_toml`: a counting global allocator (as the library's
//! `tests/no_alloc.rs`) counts this thread's allocations around the calls,
//! on good poses, failing poses and bad arguments.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use axisym::presets;
use axisym_ffi::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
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
fn calls_on_a_manipulator_do_not_allocate() {
    for name in presets::names() {
        let cname = CString::new(name).unwrap();
        let mut m = ptr::null_mut();
        // SAFETY: valid pointers.
        assert_eq!(unsafe { axisym_preset(cname.as_ptr(), &mut m) }, AXISYM_OK);
        let poses: Vec<[f64; 3]> = (0..200)
            .map(|i| {
                let a = f64::from(i) * 0.031;
                [1.2 + 0.5 * a.cos(), 0.5 * a.sin(), 0.2 * (3.0 * a).sin()]
            })
            .chain([
                [5.0, 0.0, 0.0],
                [0.0, 0.0, 0.0],
                [f64::NAN, 0.0, 0.0],
                [1e300, -1e300, 0.0],
            ])
            .collect();
        let mut ok = 0;
        let n = allocations_in(|| {
            let (mut q, mut phi, mut tcp, mut yaw) = ([0.0; 3], 0.0, [0.0; 3], 0.0);
            let mut seed: Option<f64> = None;
            let mut fk_seed: Option<([f64; 3], [f64; 4])> = None;
            let mut all_q = [0.0; 3 * AXISYM_MAX_SOLUTIONS];
            let mut all_phi = [0.0; AXISYM_MAX_SOLUTIONS];
            let mut count = 0;
            for p in &poses {
                // SAFETY: a live manipulator, valid pointers (or NULL where allowed).
                unsafe {
                    let s = seed.as_ref().map_or(ptr::null(), ptr::from_ref);
                    let code = axisym_ik(m, p.as_ptr(), s, q.as_mut_ptr(), &mut phi);
                    seed = (code == AXISYM_OK).then_some(phi);
                    let _ = axisym_ik(m, p.as_ptr(), ptr::null(), q.as_mut_ptr(), &mut phi);
                    let _ = axisym_ik_all(
                        m,
                        p.as_ptr(),
                        all_q.as_mut_ptr(),
                        all_phi.as_mut_ptr(),
                        AXISYM_MAX_SOLUTIONS,
                        &mut count,
                    );
                    if code == AXISYM_OK {
                        ok += 1;
                        let (sq, sp) = fk_seed
                            .as_ref()
                            .map_or((ptr::null(), ptr::null()), |(a, b)| {
                                (a.as_ptr(), b.as_ptr())
                            });
                        let c = axisym_fk(m, q.as_ptr(), sq, sp, tcp.as_mut_ptr(), &mut yaw);
                        fk_seed = (c == AXISYM_OK).then_some((q, [tcp[0], tcp[1], tcp[2], yaw]));
                        let _ = axisym_fk(
                            m,
                            q.as_ptr(),
                            ptr::null(),
                            ptr::null(),
                            tcp.as_mut_ptr(),
                            &mut yaw,
                        );
                    }
                    let _ = axisym_fk(
                        m,
                        [3.0, -3.0, 0.1].as_ptr(),
                        ptr::null(),
                        ptr::null(),
                        tcp.as_mut_ptr(),
                        &mut yaw,
                    );
                    let _ = axisym_fk(
                        m,
                        [f64::NAN, 0.0, 0.0].as_ptr(),
                        ptr::null(),
                        ptr::null(),
                        tcp.as_mut_ptr(),
                        &mut yaw,
                    );
                    let _ = axisym_ik(
                        ptr::null(),
                        p.as_ptr(),
                        ptr::null(),
                        q.as_mut_ptr(),
                        &mut phi,
                    );
                    let _ = axisym_home(m, q.as_mut_ptr(), tcp.as_mut_ptr(), &mut yaw);
                    let _ = axisym_ik_method(m);
                    let _ = axisym_status_name(code);
                }
            }
            std::hint::black_box((q, phi, tcp, yaw, all_q, all_phi, count));
        });
        assert!(ok > 100, "{name}: {ok} poses solved");
        assert_eq!(n, 0, "{name}: {n} heap allocations in C ABI calls");
        // SAFETY: made by axisym_preset, freed once.
        unsafe { axisym_free(m) };
    }
}

/// The counter works: making a manipulator allocates, and is seen.
#[test]
fn the_counter_sees_allocations() {
    let mut m = ptr::null_mut();
    // SAFETY: valid pointers; `m` freed once.
    let n = allocations_in(|| unsafe {
        assert_eq!(axisym_preset(c"tau-triangular".as_ptr(), &mut m), AXISYM_OK);
    });
    assert!(n > 0);
    // SAFETY: made by axisym_preset, freed once.
    unsafe { axisym_free(m) };
}
