//! Batches of poses: the work behind `Manipulator.ik` and `Manipulator.fk`,
//! in plain Rust (no Python types), so that `benches/rust_batch.rs` times
//! exactly the code the bindings run.
//!
//! Two modes:
//!
//! * **chunked** (the default): the rows are cut into chunks of [`CHUNK`]
//!   rows, in order; each chunk is one path (`ik::PathIk` / `fk::PathFk`,
//!   started afresh), and the chunks are solved in parallel with rayon. The
//!   chunk boundaries do not depend on the number of threads, so neither do
//!   the results.
//! * **path**: one path over all rows, on one thread, exactly as the command
//!   line solves a file (each row starts from the previous one's solution;
//!   after a failed row the next starts again from the reference seed).
//!
//! Outputs are flat row-major buffers; a failed row gets NaN in its values and
//! a non-zero [`Status`] code, never a NaN with an `ok` status.

use axisym::fk::PathFk;
use axisym::ik::PathIk;
use axisym::{IkError, Manipulator};
use rayon::prelude::*;

/// Rows per chunk in the chunked mode.
pub const CHUNK: usize = 1024;

/// The status of one row, as a small integer (the array `status` in Python).
/// The names are the command line's status keywords.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum Status {
    /// Solved.
    Ok = 0,
    /// Out of reach in the working modes on home's branch.
    Unreachable = 1,
    /// At (or within the solver's resolution of) a singularity.
    Singular = 2,
    /// The forward kinematics found no assembly.
    NoConvergence = 3,
    /// A non-finite input, or a method that does not apply.
    Invalid = 4,
}

/// The status names, indexed by code.
pub const STATUS_NAMES: [&str; 5] = ["ok", "unreachable", "singular", "no-convergence", "invalid"];

impl Status {
    /// The status of a command-line status keyword; an unknown keyword (a
    /// newer library) counts as `invalid`.
    pub fn from_keyword(keyword: &str) -> Status {
        match keyword {
            "ok" => Status::Ok,
            "unreachable" => Status::Unreachable,
            "singular" => Status::Singular,
            "no-convergence" => Status::NoConvergence,
            _ => Status::Invalid,
        }
    }
}

/// The IK methods the bindings know (the command line's `--method`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// The fastest exact method that applies (currently semi-numerical).
    Auto,
    /// Semi-numerical (paper §V-B).
    SemiNumerical,
}

/// The method names, as the command line spells them.
pub const METHOD_NAMES: [&str; 2] = ["auto", "semi-numerical"];

impl Method {
    /// Parses a method name; `None` for an unknown one.
    pub fn parse(name: &str) -> Option<Method> {
        match name {
            "auto" => Some(Method::Auto),
            "semi-numerical" => Some(Method::SemiNumerical),
            _ => None,
        }
    }
}

/// A path IK solver for one method.
struct IkPath<'m> {
    path: PathIk<'m>,
}

impl<'m> IkPath<'m> {
    fn new(m: &'m Manipulator, method: Method) -> Self {
        match method {
            Method::Auto | Method::SemiNumerical => IkPath {
                path: PathIk::new(m),
            },
        }
    }

    #[inline]
    fn solve(&mut self, tcp: [f64; 3]) -> Result<axisym::IkSolution, IkError> {
        self.path.solve(tcp)
    }
}

/// Results of a batch: `values` has `width` numbers per row.
#[derive(Debug, Clone, PartialEq)]
pub struct Rows {
    /// Row-major, `width` per row; NaN in failed rows.
    pub values: Vec<f64>,
    /// Yaw φ per row; NaN in failed rows.
    pub phi: Vec<f64>,
    /// Status code per row.
    pub status: Vec<u8>,
}

impl Rows {
    fn new(n: usize, width: usize) -> Self {
        Rows {
            values: vec![f64::NAN; n * width],
            phi: vec![f64::NAN; n],
            status: vec![Status::Invalid as u8; n],
        }
    }
}

/// Runs `solve_chunk` over the rows, chunked and parallel or as one path.
fn run<F>(input: &[f64], path: bool, solve_chunk: F) -> Rows
where
    F: Fn(&[f64], &mut [f64], &mut [f64], &mut [u8]) + Sync,
{
    let n = input.len() / 3;
    let mut rows = Rows::new(n, 3);
    let input = &input[..3 * n];
    if path {
        solve_chunk(input, &mut rows.values, &mut rows.phi, &mut rows.status);
    } else {
        input
            .par_chunks(3 * CHUNK)
            .zip(rows.values.par_chunks_mut(3 * CHUNK))
            .zip(rows.phi.par_chunks_mut(CHUNK))
            .zip(rows.status.par_chunks_mut(CHUNK))
            .for_each(|(((inp, values), phi), status)| solve_chunk(inp, values, phi, status));
    }
    rows
}

/// Inverse kinematics of `xyz` (3 numbers per row): `values` are q1, q2, q3.
pub fn ik(m: &Manipulator, method: Method, xyz: &[f64], path: bool) -> Rows {
    run(xyz, path, |inp, q, phi, status| {
        let mut solver = IkPath::new(m, method);
        for (((tcp, q), phi), status) in inp
            .chunks_exact(3)
            .zip(q.chunks_exact_mut(3))
            .zip(phi.iter_mut())
            .zip(status.iter_mut())
        {
            match solver.solve([tcp[0], tcp[1], tcp[2]]) {
                Ok(sol) => {
                    q.copy_from_slice(&sol.q);
                    *phi = sol.phi;
                    *status = Status::Ok as u8;
                }
                Err(e) => *status = Status::from_keyword(e.status()) as u8,
            }
        }
    })
}

/// Forward kinematics of `q` (3 angles per row): `values` are x, y, z.
pub fn fk(m: &Manipulator, q: &[f64], path: bool) -> Rows {
    run(q, path, |inp, xyz, phi, status| {
        let mut solver = PathFk::new(m);
        for (((angles, xyz), phi), status) in inp
            .chunks_exact(3)
            .zip(xyz.chunks_exact_mut(3))
            .zip(phi.iter_mut())
            .zip(status.iter_mut())
        {
            match solver.solve([angles[0], angles[1], angles[2]]) {
                Ok(pose) => {
                    xyz.copy_from_slice(&pose.tcp);
                    *phi = pose.phi;
                    *status = Status::Ok as u8;
                }
                Err(e) => *status = Status::from_keyword(e.status()) as u8,
            }
        }
    })
}

/// The largest |link-length error| (m) over all six links per row, see
/// `Manipulator::max_closure_error`; NaN for a row with a non-finite input
/// (the library's maximum would ignore it).
pub fn max_closure_error(m: &Manipulator, q: &[f64], xyz: &[f64], phi: &[f64]) -> Vec<f64> {
    let mut out = vec![f64::NAN; phi.len()];
    out.par_chunks_mut(CHUNK)
        .zip(q.par_chunks(3 * CHUNK))
        .zip(xyz.par_chunks(3 * CHUNK))
        .zip(phi.par_chunks(CHUNK))
        .for_each(|(((out, q), xyz), phi)| {
            for (((e, q), tcp), &phi) in out
                .iter_mut()
                .zip(q.chunks_exact(3))
                .zip(xyz.chunks_exact(3))
                .zip(phi)
            {
                let finite = q.iter().chain(tcp).all(|v| v.is_finite()) && phi.is_finite();
                if finite {
                    *e = m.max_closure_error([q[0], q[1], q[2]], [tcp[0], tcp[1], tcp[2]], phi);
                }
            }
        });
    out
}
