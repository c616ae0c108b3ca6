//! The semi-numerical method on four independent poses at once, in SIMD
//! lanes: one AVX register of four f64 where the CPU has AVX2 and FMA
//! (chosen at run time, [`Backend`]), else `wide::f64x4` (two SSE2 or NEON
//! registers, or one AVX register when the whole build targets AVX).
//!
//! Every pose starts from the reference seed ([`YawSeed::Reference`]), as
//! [`semi_numerical::solve`] does for a cold pose, or with [`try4_near`]
//! from a yaw of its own ([`YawSeed::Near`]: a path tracker's prediction,
//! as the motion planner's samples use it). The lanes run together:
//!
//! 1. the TCP checks (finite, within the crude reach of every link);
//! 2. the seed from the manipulator's seed table (the cell's index and the
//!    radial interpolation in the lanes, the cell's line read per lane), or
//!    the given one;
//! 3. Newton on the eliminated equation `E(φ)` of eq. (14)/(15), with masks:
//!    a lane stops when its step is at rounding level or in the quadratic
//!    regime, exactly as the scalar iteration does. [`solve_slice`] runs
//!    the iterations of two groups of four interleaved, so that the latency
//!    of one group's chain of dependent operations hides the other's;
//! 4. the arm angle of the coupled arm, the closure of both its links and the
//!    verdict of home's branch (DESIGN §2);
//! 5. the other arms (eq. 10–12 in vector form) and the assembly check
//!    (DESIGN §3).
//!
//! A lane is finished on the scalar path ([`semi_numerical::solve`], from the
//! start) whenever it needs anything else: a non-finite or unreachable TCP,
//! a Newton iteration that does not settle, an ill-conditioned root φ
//! ([`YAW_NOISE`]) or arm angle ([`CONDITIONED`], [`CRAMER_CONDITIONED`]), a
//! verdict other than valid, a singular or out-of-reach arm, another
//! assembly mode. So every error, and every branch rule, is the scalar
//! solver's own.
//!
//! Inside: `lane.rs` (what the kernel needs of a four-lane vector, and its
//! portable implementation), `kernel.rs` (steps 1–5, generic over the lane
//! type), `avx2.rs` (the AVX2 + FMA lane type and the run-time dispatch to
//! it: the crate's only `unsafe` code, with its safety argument).
//!
//! # Accuracy
//!
//! The lanes compute the scalar solver's formulas, in its order (on AVX2
//! with fused multiply-adds where a product meets a sum); `sin_cos` and
//! `atan2` are vector polynomials (Cephes / VCL, Cody–Waite reduction)
//! within 2 ε and 2 ulp of the platform's libm, `sqrt` is the hardware's.
//! So a lane's φ and q agree with the scalar solver's to rounding: the
//! property tests in `tests/simd.rs` check ≤ 1e-12 rad on every preset and
//! on random manipulators of every clustering and size, on every backend
//! the machine runs. A lane is accepted only when each of its tests passes
//! with a relative margin of [`MARGIN`] past its threshold: within that
//! margin, a rounding-level difference could flip the scalar solver's
//! decision, and the lane is redone on the scalar path instead. The
//! statuses are therefore the scalar solver's.
//!
//! # Determinism
//!
//! Lanes do not mix: the result of a pose depends only on the pose and the
//! [`Backend`] (not on the poses it shares a vector with, nor on its place
//! in the slice), so it is the same on every run and at every thread count.
//! The two backends can differ from each other in the last bits.
//!
//! ```
//! use axisym::ik::{lanes, semi_numerical, YawSeed};
//! let m = axisym::presets::get("tau-triangular").unwrap();
//! let tcps = [[1.0, 0.2, 0.1], [1.3, -0.4, 0.0], [f64::NAN, 0.0, 0.0], [0.9, 0.5, -0.1]];
//! let out = lanes::solve4(&m, &tcps);
//! for (tcp, r) in tcps.iter().zip(&out) {
//!     let scalar = semi_numerical::solve(&m, *tcp, YawSeed::Reference);
//!     match (r, &scalar) {
//!         (Ok(a), Ok(b)) => assert!((a.phi - b.phi).abs() < 1e-12),
//!         (Err(a), Err(b)) => assert_eq!(a, b),
//!         _ => panic!("statuses differ"),
//!     }
//! }
//! ```

mod kernel;
mod lane;

#[cfg(all(feature = "std", target_arch = "x86_64"))]
mod avx2;

#[cfg(doc)]
use super::semi_numerical;
use crate::manipulator::Manipulator;
use crate::model::error::IkError;
#[cfg(doc)]
use crate::model::solution::YawSeed;
use crate::model::solution::{IkSolution, PoseTrig};

pub use kernel::{CONDITIONED, CRAMER_CONDITIONED, LANES, MARGIN, YAW_NOISE};

/// The vector instructions the lanes run on.
///
/// [`try4`], [`solve4`] and [`solve_slice`] use [`Backend::detect`]: AVX2
/// with FMA where the CPU has them (checked once per call, at run time), the
/// portable `wide::f64x4` otherwise. Both give the scalar solver's statuses
/// and agree with it to 1e-12 rad; they can differ from each other in the
/// last bits (FMA rounds once where the portable path rounds twice), so a
/// result is bit-identical on one machine, run after run and at any thread
/// count, not across CPUs with different features.
///
/// ```
/// use axisym::ik::lanes::Backend;
/// let best = Backend::detect();
/// assert!(best.is_available());
/// assert!(Backend::Portable.is_available());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Backend {
    /// `wide::f64x4`: one AVX register when the whole build targets AVX,
    /// else two SSE2 (x86-64) or NEON (aarch64) registers; a scalar
    /// emulation elsewhere.
    Portable,
    /// AVX2 and FMA on x86-64, in a kernel compiled for them and chosen at
    /// run time (needs the `std` feature for the detection).
    Avx2Fma,
}

impl Backend {
    /// Every backend, in order of preference (fastest last).
    pub const ALL: [Backend; 2] = [Backend::Portable, Backend::Avx2Fma];

    /// The fastest backend this CPU and build can run.
    ///
    /// ```
    /// let b = axisym::ik::lanes::Backend::detect();
    /// println!("lanes on {b:?}");
    /// ```
    pub fn detect() -> Backend {
        if Backend::Avx2Fma.is_available() {
            Backend::Avx2Fma
        } else {
            Backend::Portable
        }
    }

    /// Whether this CPU and build can run the backend.
    ///
    /// ```
    /// use axisym::ik::lanes::Backend;
    /// let usable: Vec<Backend> = Backend::ALL.into_iter().filter(|b| b.is_available()).collect();
    /// assert_eq!(usable[0], Backend::Portable);
    /// ```
    pub fn is_available(self) -> bool {
        match self {
            Backend::Portable => true,
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            Backend::Avx2Fma => avx2::available(),
            #[cfg(not(all(feature = "std", target_arch = "x86_64")))]
            Backend::Avx2Fma => false,
        }
    }
}

/// The kernel on four TCPs, on `backend` if it is available, else on the
/// portable one.
#[inline]
fn lanes_on(backend: Backend, m: &Manipulator, tcps: &[[f64; 3]; LANES]) -> kernel::LaneSolutions {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if backend == Backend::Avx2Fma {
        if let Some(s) = avx2::lanes(m, tcps) {
            return s;
        }
    }
    let _ = backend;
    kernel::lanes::<wide::f64x4>(m, tcps)
}

/// The lanes alone on four poses: `Some` where a lane solved its pose,
/// `None` where the pose needs the scalar path (see the module docs).
/// Every `Some` agrees with [`semi_numerical::solve`] from the reference
/// seed to rounding. Runs on [`Backend::detect`].
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let h = m.home().tcp;
/// let out = axisym::ik::lanes::try4(&m, &[h, h, [f64::NAN; 3], h]);
/// assert!(out[0].is_some() && out[2].is_none());
/// ```
pub fn try4(m: &Manipulator, tcps: &[[f64; 3]; LANES]) -> [Option<IkSolution>; LANES] {
    try4_on(Backend::detect(), m, tcps)
}

/// [`try4`] on a chosen backend (the portable one if `backend` is not
/// available here).
///
/// ```
/// use axisym::ik::lanes::{try4_on, Backend};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let h = m.home().tcp;
/// for b in Backend::ALL {
///     assert!(try4_on(b, &m, &[h; 4]).iter().all(|s| s.is_some()));
/// }
/// ```
pub fn try4_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]; LANES],
) -> [Option<IkSolution>; LANES] {
    lanes_on(backend, m, tcps).solutions()
}

/// [`try4`] with each pose's yaw started from its own seed (`near`, as
/// [`semi_numerical::solve`] with [`YawSeed::Near`] starts it: a path
/// tracker's predicted yaw). `Some` where a lane solved its pose, and then
/// it agrees with that scalar call to rounding; `None` where the pose
/// needs the scalar path (a non-finite seed always does). Runs on
/// [`Backend::detect`].
///
/// ```
/// use axisym::ik::{lanes, semi_numerical, YawSeed};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcps = [[1.0, 0.2, 0.1], [1.01, 0.2, 0.1], [1.02, 0.2, 0.1], [1.03, 0.2, 0.1]];
/// let start = semi_numerical::solve(&m, tcps[0], YawSeed::Reference).unwrap();
/// let out = lanes::try4_near(&m, &tcps, &[start.phi; 4]);
/// for (tcp, lane) in tcps.iter().zip(&out) {
///     let scalar = semi_numerical::solve(&m, *tcp, YawSeed::Near(start.phi)).unwrap();
///     assert!((lane.unwrap().phi - scalar.phi).abs() < 1e-12);
/// }
/// ```
pub fn try4_near(
    m: &Manipulator,
    tcps: &[[f64; 3]; LANES],
    near: &[f64; LANES],
) -> [Option<IkSolution>; LANES] {
    try4_near_on(Backend::detect(), m, tcps, near)
}

/// [`try4_near`] on a chosen backend (the portable one if `backend` is not
/// available here).
///
/// ```
/// use axisym::ik::lanes::{try4_near_on, Backend};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let home = m.home();
/// for b in Backend::ALL {
///     let out = try4_near_on(b, &m, &[home.tcp; 4], &[home.phi, home.phi, f64::NAN, home.phi]);
///     assert!(out[0].is_some() && out[2].is_none());
/// }
/// ```
pub fn try4_near_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]; LANES],
    near: &[f64; LANES],
) -> [Option<IkSolution>; LANES] {
    lanes_near_on(backend, m, tcps, near).solutions()
}

/// [`try4_near`] with each solution's sines and cosines, as the lanes
/// computed them (for the path derivatives of the motion planner).
pub(crate) fn try4_near_with_trig(
    m: &Manipulator,
    tcps: &[[f64; 3]; LANES],
    near: &[f64; LANES],
) -> [Option<(IkSolution, PoseTrig)>; LANES] {
    lanes_near_on(Backend::detect(), m, tcps, near).solutions_with_trig()
}

#[inline]
fn lanes_near_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]; LANES],
    near: &[f64; LANES],
) -> kernel::LaneSolutions {
    // a lane without a finite seed is the scalar path's (it falls back to
    // the reference seed there)
    let mut tcps = *tcps;
    for (tcp, phi) in tcps.iter_mut().zip(near) {
        if !phi.is_finite() {
            *tcp = [f64::NAN; 3];
        }
    }
    let near = near.map(|phi| if phi.is_finite() { phi } else { 0.0 });
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if backend == Backend::Avx2Fma {
        if let Some(s) = avx2::lanes_near(m, &tcps, &near) {
            return s;
        }
    }
    let _ = backend;
    kernel::lanes_near::<wide::f64x4>(m, &tcps, &near)
}

/// Solves four independent poses, each from the reference seed: the lanes
/// where they can, the scalar [`semi_numerical::solve`] for the others.
/// Runs on [`Backend::detect`].
///
/// ```
/// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
/// let tcps = [[1.4, -0.3, 0.2], [1.2, 0.1, 0.0], [1e300, 0.0, 0.0], [1.3, 0.3, 0.1]];
/// let out = axisym::ik::lanes::solve4(&m, &tcps);
/// assert!(out[0].is_ok() && out[1].is_ok() && out[3].is_ok());
/// assert!(matches!(out[2], Err(axisym::IkError::OutOfReach { .. })));
/// ```
pub fn solve4(m: &Manipulator, tcps: &[[f64; 3]; LANES]) -> [Result<IkSolution, IkError>; LANES] {
    solve4_on(Backend::detect(), m, tcps)
}

/// [`solve4`] on a chosen backend (the portable one if `backend` is not
/// available here).
///
/// ```
/// use axisym::ik::lanes::{solve4_on, Backend};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let out = solve4_on(Backend::Portable, &m, &[[1.0, 0.2, 0.1]; 4]);
/// assert!(out.iter().all(|r| r.is_ok()));
/// ```
pub fn solve4_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]; LANES],
) -> [Result<IkSolution, IkError>; LANES] {
    let lanes = try4_on(backend, m, tcps);
    core::array::from_fn(|lane| kernel::or_scalar(m, tcps[lane], lanes[lane]))
}

/// Solves independent poses into `out` (as many slots as `tcps`; extra
/// slots on either side are left alone), four at a time as [`solve4`]
/// does (a last group of fewer than four is padded with NaN lanes), so a
/// pose's result is the one [`solve4`] gives it, to the bit.
/// Allocates nothing. Runs on [`Backend::detect`], chosen once for the
/// whole slice.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcps: Vec<[f64; 3]> = (0..10).map(|i| [0.8 + 0.05 * i as f64, 0.1, 0.0]).collect();
/// let mut out = vec![Err(axisym::IkError::NoYaw { arm: 1 }); tcps.len()];
/// axisym::ik::lanes::solve_slice(&m, &tcps, &mut out);
/// assert!(out.iter().all(|r| r.is_ok()));
/// ```
pub fn solve_slice(m: &Manipulator, tcps: &[[f64; 3]], out: &mut [Result<IkSolution, IkError>]) {
    solve_slice_on(Backend::detect(), m, tcps, out);
}

/// [`solve_slice`] on a chosen backend (the portable one if `backend` is
/// not available here).
///
/// ```
/// use axisym::ik::lanes::{solve_slice_on, Backend};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcps = vec![[1.0, 0.2, 0.1]; 9];
/// let mut a = vec![Err(axisym::IkError::NoYaw { arm: 1 }); 9];
/// let mut b = a.clone();
/// solve_slice_on(Backend::Portable, &m, &tcps, &mut a);
/// solve_slice_on(Backend::detect(), &m, &tcps, &mut b);
/// for (a, b) in a.iter().zip(&b) {
///     assert!((a.as_ref().unwrap().phi - b.as_ref().unwrap().phi).abs() < 1e-12);
/// }
/// ```
pub fn solve_slice_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]],
    out: &mut [Result<IkSolution, IkError>],
) {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if backend == Backend::Avx2Fma && avx2::solve_slice(m, tcps, out) {
        return;
    }
    let _ = backend;
    kernel::solve_slice::<wide::f64x4>(m, tcps, out);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sines and cosines the lanes give with a solution are those of
    /// its angles (to rounding), on every backend and preset.
    #[test]
    fn the_lanes_trig_is_that_of_their_angles() {
        let mut checked = 0;
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let h = m.home();
            let tcps: [[f64; 3]; LANES] = core::array::from_fn(|i| {
                let d = 0.01 * i as f64;
                [h.tcp[0] + d, h.tcp[1] - 0.5 * d, h.tcp[2] + 0.3 * d]
            });
            for backend in Backend::ALL {
                let out = lanes_near_on(backend, &m, &tcps, &[h.phi; LANES]).solutions_with_trig();
                for (sol, trig) in out.iter().flatten() {
                    let (sin, cos) = sol.phi.sin_cos();
                    assert!((trig.phi[0] - cos).abs() < 1e-14, "{name}");
                    assert!((trig.phi[1] - sin).abs() < 1e-14, "{name}");
                    for (row, k) in m.constraints.iter().enumerate() {
                        let (sin, cos) = (sol.q[k.arm] + k.theta).sin_cos();
                        assert!((trig.psi[row][0] - cos).abs() < 1e-13, "{name} link {row}");
                        assert!((trig.psi[row][1] - sin).abs() < 1e-13, "{name} link {row}");
                    }
                    checked += 1;
                }
            }
        }
        assert!(checked >= 4 * crate::presets::names().count(), "{checked}");
    }
}
