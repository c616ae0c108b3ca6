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
use axisym::ik::polynomial::{self, ArmMode};
use axisym::ik::{PathIk, YawSeed};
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
    /// Every real root of the degree-8 yaw polynomial, the valid one nearest
    /// the seed (`ik::polynomial::solve`).
    Polynomial,
}

/// The method names, as the command line spells them.
pub const METHOD_NAMES: [&str; 3] = ["auto", "semi-numerical", "polynomial"];

impl Method {
    /// Parses a method name; `None` for an unknown one.
    pub fn parse(name: &str) -> Option<Method> {
        match name {
            "auto" => Some(Method::Auto),
            "semi-numerical" => Some(Method::SemiNumerical),
            "polynomial" => Some(Method::Polynomial),
            _ => None,
        }
    }
}

/// A path IK solver for one method: each pose is seeded with the previous
/// pose's yaw, after a failure from the reference seed (as `ik::PathIk`).
enum IkPath<'m> {
    SemiNumerical(PathIk<'m>),
    Polynomial(&'m Manipulator, Option<f64>),
}

impl<'m> IkPath<'m> {
    fn new(m: &'m Manipulator, method: Method) -> Self {
        match method {
            Method::Auto | Method::SemiNumerical => IkPath::SemiNumerical(PathIk::new(m)),
            Method::Polynomial => IkPath::Polynomial(m, None),
        }
    }

    #[inline]
    fn solve(&mut self, tcp: [f64; 3]) -> Result<axisym::IkSolution, IkError> {
        match self {
            IkPath::SemiNumerical(path) => path.solve(tcp),
            IkPath::Polynomial(m, previous) => {
                let seed = previous.map_or(YawSeed::Reference, YawSeed::Near);
                let result = polynomial::solve(m, tcp, seed);
                *previous = result.as_ref().ok().map(|s| s.phi);
                result
            }
        }
    }
}

/// Solves one pose from the reference seed (a single-pose call).
pub fn ik_one(
    m: &Manipulator,
    method: Method,
    tcp: [f64; 3],
) -> Result<axisym::IkSolution, IkError> {
    IkPath::new(m, method).solve(tcp)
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

/// Every solution of every pose (`ik::polynomial::solve_all`), flattened:
/// solution `k` belongs to pose `pose[k]`; poses in order, each pose's
/// solutions in the library's order (home's branch first).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AllRows {
    /// The pose (row of the input) of each solution.
    pub pose: Vec<i64>,
    /// q1, q2, q3 per solution, row-major.
    pub q: Vec<f64>,
    /// Yaw per solution.
    pub phi: Vec<f64>,
    /// The arms' modes per solution, as letters ("RLL"; M for mixed).
    pub modes: Vec<String>,
    /// Whether each solution is on home's branch.
    pub home_branch: Vec<bool>,
    /// Per pose: the status (`invalid` for a non-finite TCP, `unreachable`
    /// when it has no solution in any mode).
    pub status: Vec<u8>,
    /// Per pose: how many solutions.
    pub count: Vec<i64>,
}

/// All solutions of every pose of `xyz` (3 numbers per row), in parallel
/// (no seed: the result does not depend on chunks or threads).
pub fn ik_all(m: &Manipulator, xyz: &[f64]) -> AllRows {
    let parts: Vec<AllRows> = xyz
        .par_chunks(3 * CHUNK)
        .enumerate()
        .map(|(c, inp)| {
            let mut out = AllRows::default();
            for (i, tcp) in inp.chunks_exact(3).enumerate() {
                let row = (c * CHUNK + i) as i64;
                match polynomial::solve_all(m, [tcp[0], tcp[1], tcp[2]]) {
                    Ok(all) => {
                        for s in &all {
                            out.pose.push(row);
                            out.q.extend_from_slice(&s.q);
                            out.phi.push(s.phi);
                            out.modes.push(s.modes.iter().map(|&m| letter(m)).collect());
                            out.home_branch.push(s.home_branch);
                        }
                        out.count.push(all.len() as i64);
                        out.status.push(if all.is_empty() {
                            Status::Unreachable as u8
                        } else {
                            Status::Ok as u8
                        });
                    }
                    Err(e) => {
                        out.count.push(0);
                        out.status.push(Status::from_keyword(e.status()) as u8);
                    }
                }
            }
            out
        })
        .collect();
    let mut all = AllRows::default();
    for p in parts {
        all.pose.extend(p.pose);
        all.q.extend(p.q);
        all.phi.extend(p.phi);
        all.modes.extend(p.modes);
        all.home_branch.extend(p.home_branch);
        all.status.extend(p.status);
        all.count.extend(p.count);
    }
    all
}

fn letter(mode: ArmMode) -> char {
    mode.letter()
}
