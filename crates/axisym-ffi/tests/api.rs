//! The C ABI called from Rust: the same results as the library bit for bit
//! (cold, and along a path exactly as the command line seeds it), the
//! documented codes for every bad argument, outputs untouched on failure.

#![allow(clippy::unwrap_used, clippy::float_cmp)] // tests: exact equality is the point

use axisym::fk::{self, PathFk};
use axisym::ik::{self, Method, YawSeed};
use axisym::presets;
use axisym_ffi::*;
use std::ffi::{c_char, CStr, CString};
use std::ptr;

fn preset(name: &str) -> *mut axisym_manipulator {
    let name = CString::new(name).unwrap();
    let mut m = ptr::null_mut();
    // SAFETY: valid pointers.
    assert_eq!(unsafe { axisym_preset(name.as_ptr(), &mut m) }, AXISYM_OK);
    assert!(!m.is_null());
    m
}

fn status(code: i32) -> &'static str {
    // SAFETY: a static NUL-terminated string.
    unsafe { CStr::from_ptr(axisym_status_name(code)) }
        .to_str()
        .unwrap()
}

/// The radial sweep with unreachable and invalid rows among it, so that the
/// restart after a failed row is exercised too.
fn path() -> Vec<[f64; 3]> {
    let mut p: Vec<[f64; 3]> = (0..=150)
        .map(|i| [0.5 + 0.01 * f64::from(i), 0.0, 0.0])
        .collect();
    p.insert(40, [5.0, 0.0, 0.0]);
    p.insert(90, [f64::NAN, 0.0, 0.0]);
    p.insert(91, [1.3, 0.3, 0.1]);
    p
}

#[test]
fn ik_and_fk_along_a_path_equal_the_library_bit_for_bit() {
    for name in presets::names() {
        let robot = presets::get(name).unwrap();
        let method = Method::Auto.resolve(&robot).unwrap();
        let m = preset(name);
        // the command line's `ik` loop (crates/axisym-cli/src/commands/ik.rs)
        let mut previous: Option<f64> = None;
        let mut c_seed: Option<f64> = None;
        let mut qs = Vec::new();
        for tcp in path() {
            let want = ik::solve_with(
                &robot,
                tcp,
                method,
                previous.map_or(YawSeed::Reference, YawSeed::Near),
            );
            previous = want.as_ref().ok().map(|s| s.phi);
            let (mut q, mut phi) = ([7.0; 3], 7.0);
            let seed = c_seed.as_ref().map_or(ptr::null(), ptr::from_ref);
            // SAFETY: valid pointers.
            let code = unsafe { axisym_ik(m, tcp.as_ptr(), seed, q.as_mut_ptr(), &mut phi) };
            match want {
                Ok(sol) => {
                    assert_eq!(code, AXISYM_OK, "{name} {tcp:?}");
                    assert_eq!(
                        q.map(f64::to_bits),
                        sol.q.map(f64::to_bits),
                        "{name} {tcp:?}"
                    );
                    assert_eq!(phi.to_bits(), sol.phi.to_bits(), "{name} {tcp:?}");
                    c_seed = Some(phi);
                    qs.push(q);
                }
                Err(e) => {
                    assert_eq!(status(code), e.status(), "{name} {tcp:?}");
                    assert_eq!((q, phi), ([7.0; 3], 7.0), "outputs touched on failure");
                    c_seed = None;
                    qs.push([f64::NAN; 3]);
                }
            }
        }
        assert!(
            qs.iter().filter(|q| q[0].is_finite()).count() > 140,
            "{name}"
        );
        // the command line's `fk` loop (PathFk)
        let mut path = PathFk::new(&robot);
        let mut seed: Option<([f64; 3], [f64; 4])> = None;
        for q in qs {
            let want = path.solve(q);
            let (mut tcp, mut phi) = ([7.0; 3], 7.0);
            let (sq, sp) = seed
                .as_ref()
                .map_or((ptr::null(), ptr::null()), |(q0, p0)| {
                    (q0.as_ptr(), p0.as_ptr())
                });
            // SAFETY: valid pointers.
            let code = unsafe { axisym_fk(m, q.as_ptr(), sq, sp, tcp.as_mut_ptr(), &mut phi) };
            match want {
                Ok(sol) => {
                    assert_eq!(code, AXISYM_OK, "{name} {q:?}");
                    assert_eq!(
                        tcp.map(f64::to_bits),
                        sol.tcp.map(f64::to_bits),
                        "{name} {q:?}"
                    );
                    assert_eq!(phi.to_bits(), sol.phi.to_bits(), "{name} {q:?}");
                    seed = Some((q, [tcp[0], tcp[1], tcp[2], phi]));
                }
                Err(e) => {
                    assert_eq!(status(code), e.status(), "{name} {q:?}");
                    assert_eq!((tcp, phi), ([7.0; 3], 7.0), "outputs touched on failure");
                    seed = None;
                }
            }
        }
        // SAFETY: made by axisym_preset, freed once.
        unsafe { axisym_free(m) };
    }
}

#[test]
fn cold_calls_equal_the_library() {
    let robot = presets::get("tau-quadrilateral").unwrap();
    let m = preset("tau-quadrilateral");
    let tcp = [1.1, 0.3, -0.1];
    let want = ik::solve(&robot, tcp).unwrap();
    let (mut q, mut phi) = ([0.0; 3], 0.0);
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { axisym_ik(m, tcp.as_ptr(), ptr::null(), q.as_mut_ptr(), &mut phi) },
        AXISYM_OK
    );
    assert_eq!((q, phi), (want.q, want.phi));
    let back = fk::solve(&robot, q, fk::FkSeed::Home).unwrap();
    let (mut t, mut yaw) = ([0.0; 3], 0.0);
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe {
            axisym_fk(
                m,
                q.as_ptr(),
                ptr::null(),
                ptr::null(),
                t.as_mut_ptr(),
                &mut yaw,
            )
        },
        AXISYM_OK
    );
    assert_eq!((t, yaw), (back.tcp, back.phi));
    // every solution, as the polynomial method gives them
    let all = ik::polynomial::solve_all(&robot, tcp).unwrap();
    let (mut qa, mut pa, mut n) = (
        [[9.0; 3]; AXISYM_MAX_SOLUTIONS],
        [9.0; AXISYM_MAX_SOLUTIONS],
        0,
    );
    // SAFETY: arrays of AXISYM_MAX_SOLUTIONS.
    let code = unsafe {
        axisym_ik_all(
            m,
            tcp.as_ptr(),
            qa.as_mut_ptr().cast(),
            pa.as_mut_ptr(),
            AXISYM_MAX_SOLUTIONS,
            &mut n,
        )
    };
    assert_eq!(code, AXISYM_OK);
    assert_eq!(n, all.len());
    for (i, s) in all.iter().enumerate() {
        assert_eq!((qa[i], pa[i]), (s.q, s.phi));
    }
    assert_eq!(qa[n], [9.0; 3], "written past the count");
    // a capacity of one: the first solution, the full count
    let (mut q1, mut p1, mut n1) = ([0.0; 3], 0.0, 0);
    // SAFETY: arrays of one.
    assert_eq!(
        unsafe { axisym_ik_all(m, tcp.as_ptr(), q1.as_mut_ptr(), &mut p1, 1, &mut n1) },
        AXISYM_OK
    );
    assert_eq!((q1, p1, n1), (qa[0], pa[0], n));
    // a query of the count
    let mut n0 = 0;
    // SAFETY: capacity 0 allows NULL arrays.
    assert_eq!(
        unsafe {
            axisym_ik_all(
                m,
                tcp.as_ptr(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
                &mut n0,
            )
        },
        AXISYM_OK
    );
    assert_eq!(n0, n);
    // unreachable: the count untouched
    let mut n2 = 77;
    // SAFETY: as above.
    assert_eq!(
        unsafe {
            axisym_ik_all(
                m,
                [9.0, 0.0, 0.0].as_ptr(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
                &mut n2,
            )
        },
        AXISYM_UNREACHABLE
    );
    assert_eq!(n2, 77);
    // home
    let (mut hq, mut ht, mut hp) = ([0.0; 3], [0.0; 3], 0.0);
    // SAFETY: valid pointers.
    assert_eq!(
        unsafe { axisym_home(m, hq.as_mut_ptr(), ht.as_mut_ptr(), &mut hp) },
        AXISYM_OK
    );
    let home = robot.home();
    assert_eq!((hq, ht, hp), (home.q, home.tcp, home.phi));
    // SAFETY: a live manipulator; a static string back.
    let method = unsafe { CStr::from_ptr(axisym_ik_method(m)) };
    assert_eq!(
        method.to_str().unwrap(),
        Method::Auto.resolve(&robot).unwrap().name()
    );
    // SAFETY: made by axisym_preset, freed once.
    unsafe { axisym_free(m) };
}

#[test]
fn every_bad_argument_has_its_code_and_leaves_outputs_alone() {
    let m = preset("tau-triangular");
    let tcp = [1.2, 0.0, 0.0];
    let (mut q, mut phi) = ([7.0; 3], 7.0);
    let null = ptr::null::<axisym_manipulator>();
    // SAFETY: every pointer is NULL or valid.
    unsafe {
        assert_eq!(
            axisym_ik(null, tcp.as_ptr(), ptr::null(), q.as_mut_ptr(), &mut phi),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_ik(m, ptr::null(), ptr::null(), q.as_mut_ptr(), &mut phi),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_ik(m, tcp.as_ptr(), ptr::null(), ptr::null_mut(), &mut phi),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_ik(
                m,
                tcp.as_ptr(),
                ptr::null(),
                q.as_mut_ptr(),
                ptr::null_mut()
            ),
            AXISYM_E_ARGUMENT
        );
        // a misaligned pointer
        let bytes = [0u8; 40];
        let odd = bytes.as_ptr().wrapping_add(1).cast::<f64>();
        assert_eq!(
            axisym_ik(m, odd, ptr::null(), q.as_mut_ptr(), &mut phi),
            AXISYM_E_ARGUMENT
        );
        assert_eq!((q, phi), ([7.0; 3], 7.0));
        assert_eq!(
            axisym_ik(
                m,
                [f64::NAN, 0.0, 0.0].as_ptr(),
                ptr::null(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_INVALID
        );
        assert_eq!(
            axisym_ik(
                m,
                [5.0, 0.0, 0.0].as_ptr(),
                ptr::null(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_UNREACHABLE
        );
        assert_eq!((q, phi), ([7.0; 3], 7.0));

        let qh = (*m).robot().home().q;
        let seed = [1.0, 0.0, 0.0, 0.0];
        assert_eq!(
            axisym_fk(
                null,
                qh.as_ptr(),
                ptr::null(),
                ptr::null(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_fk(
                m,
                ptr::null(),
                ptr::null(),
                ptr::null(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_fk(
                m,
                qh.as_ptr(),
                qh.as_ptr(),
                ptr::null(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_fk(
                m,
                qh.as_ptr(),
                ptr::null(),
                seed.as_ptr(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_fk(
                m,
                qh.as_ptr(),
                ptr::null(),
                ptr::null(),
                ptr::null_mut(),
                &mut phi
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_fk(
                m,
                qh.as_ptr(),
                ptr::null(),
                ptr::null(),
                q.as_mut_ptr(),
                ptr::null_mut()
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_fk(
                m,
                [f64::INFINITY, 0.0, 0.0].as_ptr(),
                ptr::null(),
                ptr::null(),
                q.as_mut_ptr(),
                &mut phi
            ),
            AXISYM_INVALID
        );
        assert_eq!((q, phi), ([7.0; 3], 7.0));

        let mut n = 5;
        assert_eq!(
            axisym_ik_all(m, tcp.as_ptr(), ptr::null_mut(), ptr::null_mut(), 4, &mut n),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_ik_all(
                m,
                tcp.as_ptr(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
                ptr::null_mut()
            ),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            axisym_ik_all(
                m,
                [f64::NAN, 0.0, 0.0].as_ptr(),
                ptr::null_mut(),
                ptr::null_mut(),
                0,
                &mut n
            ),
            AXISYM_INVALID
        );
        assert_eq!(n, 5);
        assert_eq!(
            axisym_home(null, q.as_mut_ptr(), q.as_mut_ptr(), &mut phi),
            AXISYM_E_ARGUMENT
        );
        assert_eq!(
            CStr::from_ptr(axisym_ik_method(null)).to_str().unwrap(),
            "unknown"
        );

        let mut out = ptr::null_mut();
        assert_eq!(
            axisym_preset(c"no-such-robot".as_ptr(), &mut out),
            AXISYM_E_UNKNOWN_PRESET
        );
        assert_eq!(axisym_preset(ptr::null(), &mut out), AXISYM_E_ARGUMENT);
        assert_eq!(
            axisym_preset(c"tau-triangular".as_ptr(), ptr::null_mut()),
            AXISYM_E_ARGUMENT
        );
        assert!(out.is_null());
        axisym_free(m);
    }
}

#[test]
fn a_bad_robot_file_gives_the_library_message_truncated_and_terminated() {
    let text = axisym::robot_file::to_toml(&presets::spec("tau-triangular").unwrap())
        .replacen("l = ", "l = -", 1);
    let want = axisym::robot_file::parse(&text).unwrap_err().to_string();
    let ctext = CString::new(text).unwrap();
    let mut out = ptr::null_mut();
    let mut buf = [1 as c_char; 512];
    // SAFETY: valid pointers, `buf.len()` bytes.
    let code = unsafe { axisym_from_toml(ctext.as_ptr(), &mut out, buf.as_mut_ptr(), buf.len()) };
    assert_eq!(code, AXISYM_E_ROBOT_FILE);
    assert!(out.is_null());
    // SAFETY: NUL-terminated by the call.
    assert_eq!(
        unsafe { CStr::from_ptr(buf.as_ptr()) }.to_str().unwrap(),
        want
    );
    assert!(want.contains("must be positive"), "{want}");
    let mut small = [1 as c_char; 16];
    // SAFETY: as above.
    unsafe { axisym_from_toml(ctext.as_ptr(), &mut out, small.as_mut_ptr(), small.len()) };
    // SAFETY: NUL-terminated by the call.
    assert_eq!(
        unsafe { CStr::from_ptr(small.as_ptr()) }.to_str().unwrap(),
        &want[..15]
    );
    // no buffer: still the code
    // SAFETY: NULL buffer allowed.
    assert_eq!(
        unsafe { axisym_from_toml(ctext.as_ptr(), &mut out, ptr::null_mut(), 99) },
        AXISYM_E_ROBOT_FILE
    );
    // NULL text, with the message saying so
    // SAFETY: as above.
    assert_eq!(
        unsafe { axisym_from_toml(ptr::null(), &mut out, buf.as_mut_ptr(), buf.len()) },
        AXISYM_E_ARGUMENT
    );
    // SAFETY: NUL-terminated by the call.
    assert!(unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_str()
        .unwrap()
        .contains("`text`"));
    // a good file
    let good = CString::new(axisym::robot_file::to_toml(
        &presets::spec("tau-parallel").unwrap(),
    ))
    .unwrap();
    // SAFETY: as above.
    assert_eq!(
        unsafe { axisym_from_toml(good.as_ptr(), &mut out, buf.as_mut_ptr(), buf.len()) },
        AXISYM_OK
    );
    // SAFETY: made by axisym_from_toml, freed once.
    unsafe {
        assert_eq!((*out).robot().name(), "tau-parallel");
        axisym_free(out);
    }
}

#[test]
fn the_solution_count_constant_is_the_library_s() {
    assert_eq!(AXISYM_MAX_SOLUTIONS, ik::polynomial::MAX_SOLUTIONS);
}
