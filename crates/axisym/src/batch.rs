//! Many poses at once, on all cores (rayon).
//!
//! The poses are cut into fixed chunks of [`CHUNK`]; chunks run in parallel,
//! each one on one thread. Because the chunking does not depend on the
//! number of threads, the results are bit-identical whatever the thread
//! count. Two flavours:
//!
//! * independent poses ([`ik()`], [`fk()`]): every pose from the reference seed
//!   (home, or home's tabulated branch), as a cold single-pose call would;
//! * a path ([`ik_path`], [`fk_path`]): inside each chunk, every pose starts
//!   from the previous one (continuation); the first pose of each chunk
//!   starts from the reference seed.
//!
//! The caller provides the output slice: nothing is allocated.

use crate::manipulator::Manipulator;
use crate::model::error::{FkError, IkError};
use crate::model::solution::{FkSeed, FkSolution, IkSolution, YawSeed};
use crate::solvers::fk::{self, PathFk};
use crate::solvers::ik::{lanes, semi_numerical, PathIk};
use rayon::prelude::*;

/// Poses per chunk.
pub const CHUNK: usize = 1024;

/// The input and output slices differ in length.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("{inputs} inputs but room for {outputs} results")]
pub struct LengthMismatch {
    /// Number of inputs.
    pub inputs: usize,
    /// Number of output slots.
    pub outputs: usize,
}

/// Runs `chunk` on every fixed-size chunk of the inputs and the matching
/// outputs, chunks in parallel.
fn chunked<I: Sync, O: Send>(
    inputs: &[I],
    out: &mut [O],
    chunk: impl Fn(&[I], &mut [O]) + Sync,
) -> Result<(), LengthMismatch> {
    if inputs.len() != out.len() {
        return Err(LengthMismatch {
            inputs: inputs.len(),
            outputs: out.len(),
        });
    }
    out.par_chunks_mut(CHUNK)
        .zip(inputs.par_chunks(CHUNK))
        .for_each(|(o, i)| chunk(i, o));
    Ok(())
}

/// IK of independent poses, in parallel, four at a time in SIMD lanes
/// ([`crate::ik::lanes`]); a pose the lanes cannot finish (an error, a
/// singularity, the fallback of the search) runs on the scalar path, so the
/// statuses are exactly [`semi_numerical::solve`]'s from the reference seed
/// and q, φ agree with it to rounding (≤ 1e-12 rad, `tests/simd.rs`).
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcps: Vec<[f64; 3]> = (0..5000).map(|i| [0.5 + 1.5 * i as f64 / 5000.0, 0.0, 0.0]).collect();
/// let mut out = vec![Err(axisym::IkError::NoYaw { arm: 1 }); tcps.len()];
/// axisym::batch::ik(&m, &tcps, &mut out).unwrap();
/// assert!(out.iter().all(|r| r.is_ok()));
/// ```
///
/// # Errors
///
/// [`LengthMismatch`] when `out` is not as long as `tcps`.
pub fn ik(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    out: &mut [Result<IkSolution, IkError>],
) -> Result<(), LengthMismatch> {
    chunked(tcps, out, |t, o| lanes::solve_slice(m, t, o))
}

/// [`ik()`] on the scalar path only: every pose through
/// [`semi_numerical::solve`] from the reference seed (the reference the
/// SIMD path is measured and tested against).
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let tcps = vec![[1.0, 0.2, 0.1]; 9];
/// let mut a = vec![Err(axisym::IkError::NoYaw { arm: 1 }); tcps.len()];
/// let mut b = a.clone();
/// axisym::batch::ik(&m, &tcps, &mut a).unwrap();
/// axisym::batch::ik_scalar(&m, &tcps, &mut b).unwrap();
/// for (a, b) in a.iter().zip(&b) {
///     assert!((a.as_ref().unwrap().phi - b.as_ref().unwrap().phi).abs() < 1e-12);
/// }
/// ```
///
/// # Errors
///
/// [`LengthMismatch`] when `out` is not as long as `tcps`.
pub fn ik_scalar(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    out: &mut [Result<IkSolution, IkError>],
) -> Result<(), LengthMismatch> {
    chunked(tcps, out, |t, o| {
        for (slot, &tcp) in o.iter_mut().zip(t) {
            *slot = semi_numerical::solve(m, tcp, YawSeed::Reference);
        }
    })
}

/// IK along a path, chunks in parallel, continuation inside each chunk.
///
/// ```
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let tcps: Vec<[f64; 3]> = (0..3000).map(|i| {
///     let a = i as f64 * 0.002;
///     [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0]
/// }).collect();
/// let mut out = vec![Err(axisym::IkError::NoYaw { arm: 1 }); tcps.len()];
/// axisym::batch::ik_path(&m, &tcps, &mut out).unwrap();
/// assert!(out.iter().all(|r| r.is_ok()));
/// ```
///
/// # Errors
///
/// [`LengthMismatch`] when `out` is not as long as `tcps`.
pub fn ik_path(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    out: &mut [Result<IkSolution, IkError>],
) -> Result<(), LengthMismatch> {
    chunked(tcps, out, |t, o| {
        let mut path = PathIk::new(m);
        for (slot, &tcp) in o.iter_mut().zip(t) {
            *slot = path.solve(tcp);
        }
    })
}

/// FK of independent sets of arm angles, in parallel.
///
/// # Errors
///
/// [`LengthMismatch`] when `out` is not as long as `qs`.
pub fn fk(
    m: &Manipulator,
    qs: &[[f64; 3]],
    out: &mut [Result<FkSolution, FkError>],
) -> Result<(), LengthMismatch> {
    chunked(qs, out, |t, o| {
        for (slot, &q) in o.iter_mut().zip(t) {
            *slot = fk::solve(m, q, FkSeed::Home);
        }
    })
}

/// FK along a path of arm angles, chunks in parallel, continuation inside
/// each chunk.
///
/// # Errors
///
/// [`LengthMismatch`] when `out` is not as long as `qs`.
pub fn fk_path(
    m: &Manipulator,
    qs: &[[f64; 3]],
    out: &mut [Result<FkSolution, FkError>],
) -> Result<(), LengthMismatch> {
    chunked(qs, out, |t, o| {
        let mut path = PathFk::new(m);
        for (slot, &q) in o.iter_mut().zip(t) {
            *slot = path.solve(q);
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let a = i as f64 * 0.003;
                [1.2 + 0.45 * a.cos(), 0.45 * a.sin(), 0.1 * (2.0 * a).sin()]
            })
            .collect()
    }

    /// Bit-identical results whatever the number of threads.
    #[test]
    fn deterministic_across_thread_counts() {
        let m = crate::presets::get("tau-quadrilateral").unwrap();
        let tcps = circle(5 * CHUNK + 17);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            let mut a = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
            let mut b = a.clone();
            pool.install(|| {
                ik(&m, &tcps, &mut a).unwrap();
                ik_path(&m, &tcps, &mut b).unwrap();
            });
            (a, b)
        };
        let (one_a, one_b) = run(1);
        for threads in [2, 3, 8] {
            let (a, b) = run(threads);
            for (x, y) in one_a.iter().zip(&a).chain(one_b.iter().zip(&b)) {
                match (x, y) {
                    (Ok(x), Ok(y)) => {
                        assert_eq!(x.phi.to_bits(), y.phi.to_bits());
                        for i in 0..3 {
                            assert_eq!(x.q[i].to_bits(), y.q[i].to_bits());
                        }
                    }
                    (Err(x), Err(y)) => assert_eq!(x, y),
                    _ => panic!("{x:?} vs {y:?}"),
                }
            }
        }
    }

    #[test]
    fn path_chunks_match_a_sequential_path_within_rounding() {
        let m = crate::presets::get("symmetric-quadrilateral").unwrap();
        let tcps = circle(3 * CHUNK);
        let mut out = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
        ik_path(&m, &tcps, &mut out).unwrap();
        let mut path = PathIk::new(&m);
        for (tcp, r) in tcps.iter().zip(&out) {
            let s = path.solve(*tcp).unwrap();
            let b = r.as_ref().unwrap();
            assert!(crate::formulas::arm::wrap(s.phi - b.phi).abs() < 1e-12);
        }
        let qs: Vec<[f64; 3]> = out.iter().map(|r| r.as_ref().unwrap().q).collect();
        let mut back = vec![Err(FkError::NonFinite { arm: 0 }); qs.len()];
        fk_path(&m, &qs, &mut back).unwrap();
        for (tcp, r) in tcps.iter().zip(&back) {
            let p = r.as_ref().unwrap();
            assert!((0..3).all(|i| (p.tcp[i] - tcp[i]).abs() < 1e-9));
        }
    }

    #[test]
    fn length_mismatch_is_an_error_not_a_panic() {
        let m = crate::presets::get("tau-triangular").unwrap();
        let mut out = vec![Err(IkError::NoYaw { arm: 0 }); 2];
        assert_eq!(
            ik(&m, &[[1.0, 0.0, 0.0]], &mut out),
            Err(LengthMismatch {
                inputs: 1,
                outputs: 2
            })
        );
    }
}
