//! The C ABI of [`axisym`]: inverse and forward kinematics of 3-DOF
//! axis-symmetric parallel manipulators, callable from C, C++ and motion
//! controllers. The header `include/axisym.h` is generated from this file by
//! cbindgen (the test `header_is_current` regenerates it with
//! `AXISYM_BLESS=1` and fails when the committed one differs).
//!
//! # Contract
//!
//! * **Status codes.** Every function returns `int`: [`AXISYM_OK`] (0), a
//!   positive code that is the command line's status keyword of the failed
//!   pose ([`AXISYM_UNREACHABLE`], [`AXISYM_SINGULAR`],
//!   [`AXISYM_NO_CONVERGENCE`], [`AXISYM_INVALID`], [`AXISYM_OTHER_ASSEMBLY`]),
//!   or a negative code for a call that is wrong in itself
//!   ([`AXISYM_E_ARGUMENT`], [`AXISYM_E_UNKNOWN_PRESET`],
//!   [`AXISYM_E_ROBOT_FILE`], [`AXISYM_E_INTERNAL`]).
//!   [`axisym_status_name`] names every code.
//! * **Outputs are untouched on failure**: they are written only when the
//!   call returns [`AXISYM_OK`] (and the `error` buffer only on failure).
//! * **Seeds.** A NULL seed is a cold solve (`ik::solve_with` from
//!   `YawSeed::Reference`, `fk::solve` from `FkSeed::Home`). A seed is the
//!   previous *ok* result of a path: then the call is exactly the next row of
//!   `axisym ik` / `axisym fk`, so a loop that feeds back every ok result and
//!   passes NULL after a failed row reproduces the command line bit for bit.
//! * **No allocation** in any call but [`axisym_preset`] and
//!   [`axisym_from_toml`] (and [`axisym_free`], which releases).
//! * **No panic crosses the boundary**: every function catches one and
//!   returns [`AXISYM_E_INTERNAL`].
//! * **Thread safety**: a manipulator is immutable; share one between
//!   threads freely, call any function on it concurrently. There is no
//!   global state.
//!
//! ```
//! use axisym_ffi::*;
//! use std::ptr;
//! let mut m = ptr::null_mut();
//! // SAFETY: valid pointers, NUL-terminated name; `m` freed once.
//! unsafe {
//!     assert_eq!(axisym_preset(c"tau-triangular".as_ptr(), &mut m), AXISYM_OK);
//!     let (mut q, mut phi) = ([0.0; 3], 0.0);
//!     let target = [1.2, 0.0, 0.0];
//!     assert_eq!(axisym_ik(m, target.as_ptr(), ptr::null(), q.as_mut_ptr(), &mut phi), AXISYM_OK);
//!     let (mut tcp, mut yaw) = ([0.0; 3], 0.0);
//!     assert_eq!(axisym_fk(m, q.as_ptr(), ptr::null(), ptr::null(), tcp.as_mut_ptr(), &mut yaw), AXISYM_OK);
//!     assert!((tcp[0] - 1.2).abs() < 1e-9 && (yaw - phi).abs() < 1e-9);
//!     axisym_free(m);
//! }
//! ```

mod raw;

use axisym::fk::{self, FkSeed, FkSolution};
use axisym::ik::{self, polynomial, Method, YawSeed};
use axisym::{presets, robot_file, Manipulator};
use std::ffi::{c_char, c_int, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The pose was solved; the outputs hold the result.
pub const AXISYM_OK: c_int = 0;
/// Status `unreachable`: the TCP is out of reach, or no yaw closes the
/// coupled arm on home's branch, or the solution is another assembly mode.
pub const AXISYM_UNREACHABLE: c_int = 1;
/// Status `singular`: at (or within the solver's resolution of) a singularity.
pub const AXISYM_SINGULAR: c_int = 2;
/// Status `no-convergence`: the forward kinematics found no assembly on
/// home's branch for these joint angles.
pub const AXISYM_NO_CONVERGENCE: c_int = 3;
/// Status `invalid`: a NaN or infinite input (or an IK method that does not
/// apply).
pub const AXISYM_INVALID: c_int = 4;
/// Status `other-assembly` (reserved for the forward kinematics): assemblies
/// exist for these joint angles, but none is home's.
pub const AXISYM_OTHER_ASSEMBLY: c_int = 5;
/// A required pointer is NULL or misaligned, or an argument is out of its
/// range (e.g. exactly one of the two FK seed pointers given).
pub const AXISYM_E_ARGUMENT: c_int = -1;
/// `axisym_preset`: no built-in manipulator has this name.
pub const AXISYM_E_UNKNOWN_PRESET: c_int = -2;
/// `axisym_from_toml`: the text is not a valid robot file (the message, with
/// line, column and field, is written to `error`).
pub const AXISYM_E_ROBOT_FILE: c_int = -3;
/// Internal failure: a panic was caught, or the library reported a status
/// this build does not know. Please report it.
pub const AXISYM_E_INTERNAL: c_int = -4;
/// The most IK solutions of one pose ([`axisym_ik_all`]).
pub const AXISYM_MAX_SOLUTIONS: usize = 32;

/// The pose statuses by code: the library's status keywords (`IkError::status`,
/// `FkError::status`, the command line's `status` column). A keyword maps to
/// its index here, so a status is added in one place.
const STATUS_NAMES: [&CStr; 6] = [
    c"ok",
    c"unreachable",
    c"singular",
    c"no-convergence",
    c"invalid",
    c"other-assembly",
];

/// The names of the negative codes, from [`AXISYM_E_ARGUMENT`] down.
const ERROR_NAMES: [&CStr; 4] = [
    c"bad-argument",
    c"unknown-preset",
    c"invalid-robot-file",
    c"internal-failure",
];

/// The code of a library status keyword; [`AXISYM_E_INTERNAL`] for one this
/// build does not know.
fn code_of(keyword: &str) -> c_int {
    STATUS_NAMES
        .iter()
        .position(|name| name.to_bytes() == keyword.as_bytes())
        .and_then(|i| c_int::try_from(i).ok())
        .unwrap_or(AXISYM_E_INTERNAL)
}

/// Runs `f`, turning a panic into [`AXISYM_E_INTERNAL`].
fn guard(f: impl FnOnce() -> c_int) -> c_int {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or(AXISYM_E_INTERNAL)
}

/// A manipulator, opaque to C: validated, immutable, safe to share between
/// threads. Made by [`axisym_preset`] or [`axisym_from_toml`], released by
/// [`axisym_free`].
///
/// ```
/// fn shareable<T: Send + Sync>() {}
/// shareable::<axisym_ffi::axisym_manipulator>();
/// ```
#[allow(non_camel_case_types)]
pub struct axisym_manipulator {
    robot: Manipulator,
    /// The IK method: `auto` resolved on this robot, as `axisym ik` does.
    method: Method,
}

impl axisym_manipulator {
    fn new(robot: Manipulator) -> Self {
        let method = m_auto(&robot);
        axisym_manipulator { robot, method }
    }

    /// The manipulator.
    ///
    /// ```
    /// use axisym_ffi::*;
    /// let mut m = std::ptr::null_mut();
    /// // SAFETY: valid pointers; `m` freed once.
    /// unsafe {
    ///     axisym_preset(c"tau-parallel".as_ptr(), &mut m);
    ///     assert_eq!((*m).robot().name(), "tau-parallel");
    ///     axisym_free(m);
    /// }
    /// ```
    pub fn robot(&self) -> &Manipulator {
        &self.robot
    }

    /// The IK method [`axisym_ik`] uses: the robot's `auto` method.
    ///
    /// ```
    /// use axisym_ffi::*;
    /// let mut m = std::ptr::null_mut();
    /// // SAFETY: valid pointers; `m` freed once.
    /// unsafe {
    ///     axisym_preset(c"tau-parallel".as_ptr(), &mut m);
    ///     assert_eq!((*m).method(), axisym::ik::Method::Parallel);
    ///     axisym_free(m);
    /// }
    /// ```
    pub fn method(&self) -> Method {
        self.method
    }
}

/// `auto` on `m`, which always resolves.
fn m_auto(m: &Manipulator) -> Method {
    Method::Auto.resolve(m).unwrap_or(Method::SemiNumerical)
}

/// Hands a new manipulator to the caller.
fn give(robot: Manipulator, out: std::ptr::NonNull<*mut axisym_manipulator>) -> c_int {
    let handle = Box::into_raw(Box::new(axisym_manipulator::new(robot)));
    // SAFETY: `out` was checked by `raw::out` on the caller's pointer.
    unsafe { raw::write(out, [handle]) };
    AXISYM_OK
}

/// Makes the built-in manipulator `name` (`axisym presets` lists them) and
/// stores it in `*out`; free it with `axisym_free`.
///
/// Returns `AXISYM_OK`, `AXISYM_E_UNKNOWN_PRESET`, or
/// `AXISYM_E_ARGUMENT` when `name` or `out` is NULL. `*out` is written
/// only on success.
///
/// ```c
/// axisym_manipulator *m = NULL;
/// if (axisym_preset("tau-triangular", &m) != AXISYM_OK) { /* unknown name */ }
/// axisym_free(m);
/// ```
///
/// # Safety
///
/// `name` is NULL or a NUL-terminated string; `out` is NULL or valid for a
/// write of one pointer.
#[no_mangle]
pub unsafe extern "C" fn axisym_preset(
    name: *const c_char,
    out: *mut *mut axisym_manipulator,
) -> c_int {
    guard(|| {
        // SAFETY: NULL or NUL-terminated (caller).
        let (Some(name), Some(out)) = (unsafe { raw::c_str(name) }, raw::out(out)) else {
            return AXISYM_E_ARGUMENT;
        };
        let Some(spec) = name.to_str().ok().and_then(presets::spec) else {
            return AXISYM_E_UNKNOWN_PRESET;
        };
        match Manipulator::new(spec) {
            Ok(robot) => give(robot, out),
            Err(_) => AXISYM_E_INTERNAL,
        }
    })
}

/// Makes a manipulator from the text of a robot file (TOML, the format of
/// `axisym presets NAME`) and stores it in `*out`; free it with
/// `axisym_free`.
///
/// Returns `AXISYM_OK`; `AXISYM_E_ROBOT_FILE` when the text is not a
/// valid robot file, with the message (line, column, field and what is
/// wrong, as the command line prints after the file name) written to
/// `error`; `AXISYM_E_ARGUMENT` when `text` or `out` is NULL (the message
/// says which). The message is truncated to `error_len − 1` bytes (at a
/// UTF-8 character boundary) and NUL-terminated; `error` may be NULL (or
/// `error_len` 0) for no message. `*out` is written only on success, `error`
/// only on failure.
///
/// ```c
/// char error[256];
/// axisym_manipulator *m = NULL;
/// int s = axisym_from_toml(text, &m, error, sizeof error);
/// if (s != AXISYM_OK) fprintf(stderr, "%s: %s\n", axisym_status_name(s), error);
/// ```
///
/// # Safety
///
/// `text` is NULL or a NUL-terminated string; `out` is NULL or valid for a
/// write of one pointer; `error` is NULL or valid for writes of `error_len`
/// bytes.
#[no_mangle]
pub unsafe extern "C" fn axisym_from_toml(
    text: *const c_char,
    out: *mut *mut axisym_manipulator,
    error: *mut c_char,
    error_len: usize,
) -> c_int {
    guard(|| {
        let fail = |code: c_int, message: &str| {
            // SAFETY: NULL or `error_len` bytes (caller).
            unsafe { raw::write_message(error, error_len, message) };
            code
        };
        let Some(out) = raw::out(out) else {
            return fail(AXISYM_E_ARGUMENT, "`out` is NULL or misaligned");
        };
        // SAFETY: NULL or NUL-terminated (caller).
        let Some(text) = (unsafe { raw::c_str(text) }) else {
            return fail(AXISYM_E_ARGUMENT, "`text` is NULL");
        };
        let Ok(text) = text.to_str() else {
            return fail(AXISYM_E_ROBOT_FILE, "the robot file is not valid UTF-8");
        };
        match robot_file::parse(text) {
            Ok(robot) => give(robot, out),
            Err(e) => fail(AXISYM_E_ROBOT_FILE, &e.to_string()),
        }
    })
}

/// Releases a manipulator. NULL is a no-op.
///
/// ```c
/// axisym_free(m);
/// m = NULL;
/// ```
///
/// # Safety
///
/// `m` is NULL or a manipulator from `axisym_preset` /
/// `axisym_from_toml` not freed before and not in use by another call.
#[no_mangle]
pub unsafe extern "C" fn axisym_free(m: *mut axisym_manipulator) {
    if m.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: made by `Box::into_raw` in `give`, freed once (caller).
        drop(unsafe { Box::from_raw(m) });
    }));
}

/// The inverse kinematics of one pose: TCP position `tcp` (x, y, z in
/// metres, frame F) to arm angles `q` (q1, q2, q3, rad, in (−π, π]) and the
/// parasitic yaw `*phi` (rad), with the robot's `auto` method (as
/// `axisym ik`; `axisym_ik_method` names it).
///
/// `seed_phi` NULL: a cold solve (the yaw tabulated on home's branch at
/// build time). `seed_phi` the yaw of the previous pose's *ok* result: the
/// path continuation of `axisym ik` (`YawSeed::Near`); after a failed pose
/// pass NULL, as the command line restarts from the reference seed. The
/// seed is read before anything is written, so `seed_phi` may be `phi`. (A
/// NaN seed is the paper's seed, eq. 13, as in the library.)
///
/// Returns `AXISYM_OK`, a pose status (1–4), or `AXISYM_E_ARGUMENT` for
/// a NULL or misaligned `m`, `tcp`, `q` or `phi`. `q` and `*phi` are
/// written only on success. No allocation.
///
/// ```c
/// double tcp[3] = {1.2, 0.0, 0.0}, q[3], phi;
/// const double *seed = NULL;                 /* cold for the first pose */
/// int s = axisym_ik(m, tcp, seed, q, &phi);  /* next pose: seed = s == AXISYM_OK ? &phi : NULL */
/// ```
///
/// # Safety
///
/// `m` is NULL or a live manipulator; `tcp` is NULL or 3 readable doubles;
/// `seed_phi` is NULL or 1 readable double; `q` is NULL or 3 writable
/// doubles; `phi` is NULL or 1 writable double.
#[no_mangle]
pub unsafe extern "C" fn axisym_ik(
    m: *const axisym_manipulator,
    tcp: *const f64,
    seed_phi: *const f64,
    q: *mut f64,
    phi: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: NULL or live / readable (caller).
        let (Some(h), Some(tcp)) = (unsafe { raw::shared(m) }, unsafe { raw::read(tcp) }) else {
            return AXISYM_E_ARGUMENT;
        };
        let (Some(q), Some(phi)) = (raw::out(q), raw::out(phi)) else {
            return AXISYM_E_ARGUMENT;
        };
        let seed = if seed_phi.is_null() {
            YawSeed::Reference
        } else {
            // SAFETY: readable (caller).
            match unsafe { raw::read(seed_phi) } {
                Some([s]) => YawSeed::Near(s),
                None => return AXISYM_E_ARGUMENT,
            }
        };
        match ik::solve_with(&h.robot, tcp, h.method, seed) {
            Ok(sol) => {
                // SAFETY: checked, writable (caller).
                unsafe {
                    raw::write(q, sol.q);
                    raw::write(phi, [sol.phi]);
                }
                AXISYM_OK
            }
            Err(e) => code_of(e.status()),
        }
    })
}

/// The forward kinematics of one set of arm angles: `q` (q1, q2, q3, rad)
/// to the TCP position `tcp` (m) and the yaw `*phi` (rad).
///
/// The seed is the previous configuration of a path, given by two pointers
/// that are both NULL (a cold solve, `FkSeed::Home`: from the assembled
/// configurations tabulated on home's branch) or both non-NULL:
/// `seed_q`, the previous arm angles (3 doubles), and `seed_pose`, the
/// previous *ok* result there (x, y, z, phi: 4 doubles), as `axisym fk`
/// does for the next row (`FkSeed::Near`); pass NULL, NULL after a failed
/// row. The library follows the assembly from the seed along the straight
/// joint-space line from `seed_q` to `q`, so `seed_pose` must be the
/// assembly at `seed_q` (a seed with a NaN is ignored, as in the library).
/// The seed is read before anything is written, so it may be the outputs.
///
/// Returns `AXISYM_OK`, a pose status (2–5), or `AXISYM_E_ARGUMENT` for
/// a NULL or misaligned `m`, `q`, `tcp` or `phi`, or exactly one seed
/// pointer NULL. `tcp` and `*phi` are written only on success. No
/// allocation.
///
/// ```c
/// double q[3] = {0.1, 0.9, -0.6}, tcp[3], phi, q0[3], pose[4];
/// int s = axisym_fk(m, q, NULL, NULL, tcp, &phi);      /* cold */
/// /* on a path, after an ok row at q0 with result pose = {x, y, z, phi}: */
/// s = axisym_fk(m, q, q0, pose, tcp, &phi);
/// ```
///
/// # Safety
///
/// `m` is NULL or a live manipulator; `q` is NULL or 3 readable doubles;
/// `seed_q` NULL or 3 and `seed_pose` NULL or 4 readable doubles; `tcp` is
/// NULL or 3 writable doubles; `phi` NULL or 1 writable double.
#[no_mangle]
pub unsafe extern "C" fn axisym_fk(
    m: *const axisym_manipulator,
    q: *const f64,
    seed_q: *const f64,
    seed_pose: *const f64,
    tcp: *mut f64,
    phi: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: NULL or live / readable (caller).
        let (Some(h), Some(q)) = (unsafe { raw::shared(m) }, unsafe { raw::read(q) }) else {
            return AXISYM_E_ARGUMENT;
        };
        let (Some(tcp), Some(phi)) = (raw::out(tcp), raw::out(phi)) else {
            return AXISYM_E_ARGUMENT;
        };
        let seed = match (seed_q.is_null(), seed_pose.is_null()) {
            (true, true) => FkSeed::Home,
            // SAFETY: readable (caller).
            (false, false) => match unsafe { (raw::read(seed_q), raw::read(seed_pose)) } {
                (Some(q0), Some([x, y, z, phi0])) => FkSeed::Near {
                    q: q0,
                    pose: FkSolution {
                        tcp: [x, y, z],
                        phi: phi0,
                    },
                },
                _ => return AXISYM_E_ARGUMENT,
            },
            _ => return AXISYM_E_ARGUMENT,
        };
        match fk::solve(&h.robot, q, seed) {
            Ok(sol) => {
                // SAFETY: checked, writable (caller).
                unsafe {
                    raw::write(tcp, sol.tcp);
                    raw::write(phi, [sol.phi]);
                }
                AXISYM_OK
            }
            Err(e) => code_of(e.status()),
        }
    })
}

/// Every solution of the inverse kinematics of one pose, in every working
/// mode and assembly (the polynomial method, as `axisym ik --all`; home's
/// branch first when it is among them): up to `capacity` solutions into
/// `q` (`capacity` × 3 doubles, row-major) and `phi` (`capacity` doubles),
/// and their total number into `*count` (at most `AXISYM_MAX_SOLUTIONS`;
/// more than `capacity` means the arrays hold only the first `capacity`).
/// With `capacity` 0, `q` and `phi` may be NULL: a query of the count.
///
/// Returns `AXISYM_OK`; `AXISYM_UNREACHABLE` when the pose has no
/// solution (`*count` untouched); `AXISYM_INVALID` for a non-finite TCP;
/// `AXISYM_E_ARGUMENT` for a NULL or misaligned pointer (or NULL arrays
/// with a non-zero `capacity`). No allocation.
///
/// ```c
/// double q[AXISYM_MAX_SOLUTIONS][3], phi[AXISYM_MAX_SOLUTIONS];
/// size_t n;
/// int s = axisym_ik_all(m, tcp, &q[0][0], phi, AXISYM_MAX_SOLUTIONS, &n);
/// ```
///
/// # Safety
///
/// `m` is NULL or a live manipulator; `tcp` is NULL or 3 readable doubles;
/// `q` is NULL or `3 × capacity` and `phi` NULL or `capacity` writable
/// doubles; `count` is NULL or 1 writable `size_t`.
#[no_mangle]
pub unsafe extern "C" fn axisym_ik_all(
    m: *const axisym_manipulator,
    tcp: *const f64,
    q: *mut f64,
    phi: *mut f64,
    capacity: usize,
    count: *mut usize,
) -> c_int {
    guard(|| {
        // SAFETY: NULL or live / readable (caller).
        let (Some(h), Some(tcp)) = (unsafe { raw::shared(m) }, unsafe { raw::read(tcp) }) else {
            return AXISYM_E_ARGUMENT;
        };
        let Some(count) = raw::out(count) else {
            return AXISYM_E_ARGUMENT;
        };
        let arrays = if capacity == 0 {
            None
        } else {
            match (raw::out(q), raw::out(phi)) {
                (Some(q), Some(phi)) => Some((q, phi)),
                _ => return AXISYM_E_ARGUMENT,
            }
        };
        let solutions = match polynomial::solve_all(&h.robot, tcp) {
            Ok(s) if s.is_empty() => return AXISYM_UNREACHABLE,
            Ok(s) => s,
            Err(e) => return code_of(e.status()),
        };
        if let Some((q, phi)) = arrays {
            for (i, s) in solutions.iter().take(capacity).enumerate() {
                // SAFETY: `i < capacity`: in bounds (caller).
                unsafe {
                    for (j, &qj) in s.q.iter().enumerate() {
                        raw::write_at(q, 3 * i + j, qj);
                    }
                    raw::write_at(phi, i, s.phi);
                }
            }
        }
        // SAFETY: checked, writable (caller).
        unsafe { raw::write(count, [solutions.len()]) };
        AXISYM_OK
    })
}

/// The home configuration of the robot file: arm angles `q` (rad), TCP
/// `tcp` (m) and yaw `*phi` (rad).
///
/// Returns `AXISYM_OK` or `AXISYM_E_ARGUMENT` for a NULL or misaligned
/// pointer (outputs then untouched). No allocation.
///
/// ```c
/// double q[3], tcp[3], phi;
/// axisym_home(m, q, tcp, &phi);
/// ```
///
/// # Safety
///
/// `m` is NULL or a live manipulator; `q` and `tcp` are NULL or 3 writable
/// doubles; `phi` NULL or 1 writable double.
#[no_mangle]
pub unsafe extern "C" fn axisym_home(
    m: *const axisym_manipulator,
    q: *mut f64,
    tcp: *mut f64,
    phi: *mut f64,
) -> c_int {
    guard(|| {
        // SAFETY: NULL or live (caller).
        let Some(h) = (unsafe { raw::shared(m) }) else {
            return AXISYM_E_ARGUMENT;
        };
        let (Some(q), Some(tcp), Some(phi)) = (raw::out(q), raw::out(tcp), raw::out(phi)) else {
            return AXISYM_E_ARGUMENT;
        };
        let home = h.robot.home();
        // SAFETY: checked, writable (caller).
        unsafe {
            raw::write(q, home.q);
            raw::write(tcp, home.tcp);
            raw::write(phi, [home.phi]);
        }
        AXISYM_OK
    })
}

/// The name of the IK method `axisym_ik` uses on `m` (the robot's `auto`
/// method, e.g. `"triangular"`): a static string; `"unknown"` for NULL.
///
/// ```c
/// printf("IK method: %s\n", axisym_ik_method(m));
/// ```
///
/// # Safety
///
/// `m` is NULL or a live manipulator.
#[no_mangle]
pub unsafe extern "C" fn axisym_ik_method(m: *const axisym_manipulator) -> *const c_char {
    // SAFETY: NULL or live (caller).
    let name = catch_unwind(|| unsafe { raw::shared(m) }.map(|h| method_name(h.method)));
    name.ok().flatten().unwrap_or(c"unknown").as_ptr()
}

/// The method's name as a static C string.
fn method_name(method: Method) -> &'static CStr {
    match method {
        Method::Auto => c"auto",
        Method::SemiNumerical => c"semi-numerical",
        Method::TcpAtJoint => c"tcp-at-joint",
        Method::Parallel => c"parallel",
        Method::Triangular => c"triangular",
        Method::Polynomial => c"polynomial",
        Method::Numerical => c"numerical",
    }
}

/// The name of a status code: `"ok"`, the command line's status keyword for
/// 1–5 (`"unreachable"`, `"singular"`, `"no-convergence"`, `"invalid"`,
/// `"other-assembly"`), `"bad-argument"`, `"unknown-preset"`,
/// `"invalid-robot-file"`, `"internal-failure"` for −1 to −4, and
/// `"unknown"` for any other number. A static string, never NULL.
///
/// ```c
/// puts(axisym_status_name(AXISYM_SINGULAR));   /* "singular" */
/// ```
#[no_mangle]
pub extern "C" fn axisym_status_name(status: c_int) -> *const c_char {
    catch_unwind(|| status_name(status))
        .unwrap_or(c"unknown")
        .as_ptr()
}

/// The name of a status code (see [`axisym_status_name`]).
fn status_name(status: c_int) -> &'static CStr {
    let name = if status >= 0 {
        usize::try_from(status)
            .ok()
            .and_then(|i| STATUS_NAMES.get(i))
    } else {
        usize::try_from(-i64::from(status) - 1)
            .ok()
            .and_then(|i| ERROR_NAMES.get(i))
    };
    name.copied().unwrap_or(c"unknown")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_library_keyword_has_a_code() {
        for (code, keyword) in [
            (
                AXISYM_UNREACHABLE,
                axisym::IkError::NoYaw { arm: 1 }.status(),
            ),
            (AXISYM_UNREACHABLE, axisym::IkError::OtherAssembly.status()),
            (
                AXISYM_INVALID,
                axisym::IkError::NonFinite { coordinate: "x" }.status(),
            ),
            (
                AXISYM_INVALID,
                axisym::FkError::NonFinite { arm: 1 }.status(),
            ),
            (
                AXISYM_NO_CONVERGENCE,
                axisym::FkError::NoAssembly { residual: 1.0 }.status(),
            ),
        ] {
            assert_eq!(code_of(keyword), code, "{keyword}");
        }
        assert_eq!(code_of("singular"), AXISYM_SINGULAR);
        assert_eq!(code_of("other-assembly"), AXISYM_OTHER_ASSEMBLY);
        assert_eq!(code_of("no-such-status"), AXISYM_E_INTERNAL);
    }

    #[test]
    fn codes_and_names_agree() {
        for (i, name) in STATUS_NAMES.iter().enumerate() {
            let code = c_int::try_from(i).unwrap_or(c_int::MAX);
            // SAFETY: static NUL-terminated strings.
            let got = unsafe { CStr::from_ptr(axisym_status_name(code)) };
            assert_eq!(&got, name);
            assert_eq!(code_of(name.to_str().unwrap_or("")), code);
        }
        for (code, name) in [
            (AXISYM_E_ARGUMENT, c"bad-argument"),
            (AXISYM_E_UNKNOWN_PRESET, c"unknown-preset"),
            (AXISYM_E_ROBOT_FILE, c"invalid-robot-file"),
            (AXISYM_E_INTERNAL, c"internal-failure"),
            (-5, c"unknown"),
            (6, c"unknown"),
            (c_int::MIN, c"unknown"),
            (c_int::MAX, c"unknown"),
        ] {
            // SAFETY: static NUL-terminated strings.
            assert_eq!(unsafe { CStr::from_ptr(axisym_status_name(code)) }, name);
        }
    }

    #[test]
    fn every_method_has_its_name() {
        for method in Method::ALL {
            assert_eq!(method_name(method).to_str(), Ok(method.name()));
        }
    }

    #[test]
    fn a_message_is_truncated_at_a_character_and_terminated() {
        let mut buf = [1 as c_char; 6];
        // SAFETY: 6 writable bytes.
        unsafe { raw::write_message(buf.as_mut_ptr(), buf.len(), "abcdé fgh") };
        // SAFETY: NUL-terminated by the call.
        let got = unsafe { CStr::from_ptr(buf.as_ptr()) };
        assert_eq!(got.to_bytes(), b"abcd"); // 'é' is two bytes: cut before it
                                             // SAFETY: length 0 writes nothing.
        unsafe { raw::write_message(buf.as_mut_ptr(), 0, "xyz") };
        assert_eq!(buf[0], b'a' as c_char);
    }
}
