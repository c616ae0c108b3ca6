//! The cost of the C ABI in instructions, which `valgrind --tool=callgrind`
//! counts exactly: `ROUNDS` passes over 256 poses, each a cold IK through
//! `axisym_ik` (called through an `extern "C"` function pointer, as from C)
//! or through the Rust call it wraps. The difference of two round counts
//! removes the set-up (see BENCHMARKS.md).
//!
//! `profile_ffi rust|c-abi PRESET ROUNDS`

#![allow(clippy::unwrap_used, missing_docs)]

use axisym::ik::{self, Method, YawSeed};
use axisym_ffi::{axisym_free, axisym_ik, axisym_manipulator, axisym_preset, AXISYM_OK};
use std::ffi::CString;
use std::hint::black_box;
use std::ptr;

type IkFn = unsafe extern "C" fn(
    *const axisym_manipulator,
    *const f64,
    *const f64,
    *mut f64,
    *mut f64,
) -> i32;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, side, name, rounds] = &args[..] else {
        eprintln!("usage: profile_ffi rust|c-abi PRESET ROUNDS");
        std::process::exit(2);
    };
    let rounds: usize = rounds.parse().unwrap();
    let robot = axisym::presets::get(name).unwrap();
    let method = Method::Auto.resolve(&robot).unwrap();
    let tcp: Vec<[f64; 3]> = (0..256)
        .map(|i| {
            let t = f64::from(i) * 0.618_033_988_749_895;
            let r = 0.6 + 1.2 * t.fract();
            let a = std::f64::consts::TAU * (t * 7.0).fract();
            [r * a.cos(), r * a.sin(), 0.2 * (t * 13.0).fract() - 0.1]
        })
        .filter(|&p| ik::solve(&robot, p).is_ok())
        .collect();
    let cname = CString::new(name.as_str()).unwrap();
    let mut m = ptr::null_mut();
    // SAFETY: a NUL-terminated name and a writable pointer.
    assert_eq!(unsafe { axisym_preset(cname.as_ptr(), &mut m) }, AXISYM_OK);
    let ik_c: IkFn = black_box(axisym_ik as IkFn);
    let mut sum = 0.0;
    for _ in 0..rounds {
        for p in &tcp {
            if side == "rust" {
                if let Ok(s) = ik::solve_with(&robot, black_box(*p), method, YawSeed::Reference) {
                    sum += s.phi;
                }
            } else {
                let (mut q, mut phi) = ([0.0; 3], 0.0);
                // SAFETY: a live manipulator and valid pointers.
                if unsafe { ik_c(m, p.as_ptr(), ptr::null(), q.as_mut_ptr(), &mut phi) }
                    == AXISYM_OK
                {
                    sum += phi;
                }
            }
        }
    }
    println!("{} poses x {rounds} rounds, sum of yaw {sum}", tcp.len());
    // SAFETY: made by axisym_preset, freed once.
    unsafe { axisym_free(m) };
}
