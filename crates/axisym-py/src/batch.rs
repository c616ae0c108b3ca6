//! Batches of poses: the work behind `Manipulator.ik`, `Manipulator.fk` and
//! `Manipulator.ik_all`, in plain Rust (no Python types): the library's
//! batch API where it applies, and the flat row-major buffers NumPy wants.
//!
//! Three ways to seed a batch ([`Seeding`]):
//!
//! * **chunks** (the default): the rows are cut into chunks of [`CHUNK`]
//!   rows, in order; each chunk is one path (each row starts from the
//!   previous row's solution, the chunk's first row from the reference
//!   seed), and the chunks are solved in parallel with rayon. This is
//!   `axisym::batch::ik_path` / `fk_path`. The chunk boundaries do not depend
//!   on the number of threads, so neither do the results.
//! * **path**: one path over all rows, on one thread, exactly as the command
//!   line solves a file.
//! * **independent**: every row from the reference seed, in parallel
//!   (`axisym::batch::ik` / `fk`), as single-pose calls would.
//!
//! After a failed row a path starts again from the reference seed. A failed
//! row gets NaN in its values and a non-zero [`Status`] code, never a NaN
//! with an `ok` status.

use axisym::fk::PathFk;
use axisym::fk::{FkSeed, FkSolution};
use axisym::ik::polynomial::{self, ArmMode};
use axisym::ik::{self, Method, YawSeed};
use axisym::{analysis, FkError, IkError, IkSolution, Manipulator};
use rayon::prelude::*;

/// Rows per chunk in the chunked mode.
pub const CHUNK: usize = axisym::batch::CHUNK;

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
    /// The forward kinematics found assemblies, none of them home's.
    OtherAssembly = 5,
}

/// The status names, indexed by code.
pub const STATUS_NAMES: [&str; 6] = [
    "ok",
    "unreachable",
    "singular",
    "no-convergence",
    "invalid",
    "other-assembly",
];

impl Status {
    /// The status of a command-line status keyword; an unknown keyword (a
    /// newer library) counts as `invalid`.
    pub fn from_keyword(keyword: &str) -> Status {
        match keyword {
            "ok" => Status::Ok,
            "unreachable" => Status::Unreachable,
            "singular" => Status::Singular,
            "no-convergence" => Status::NoConvergence,
            "other-assembly" => Status::OtherAssembly,
            _ => Status::Invalid,
        }
    }
}

/// The method names (`ik::Method::ALL`), as the command line spells them.
pub fn method_names() -> Vec<&'static str> {
    Method::ALL.iter().map(|m| m.name()).collect()
}

/// A path IK solver for one method: each pose is seeded with the previous
/// pose's yaw, after a failure from the reference seed (as `ik::PathIk`,
/// which it is for the semi-numerical method).
struct IkPath<'m> {
    m: &'m Manipulator,
    method: Method,
    previous: Option<f64>,
}

impl<'m> IkPath<'m> {
    fn new(m: &'m Manipulator, method: Method) -> Self {
        IkPath {
            m,
            method,
            previous: None,
        }
    }

    #[inline]
    fn solve(&mut self, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
        let seed = self.previous.map_or(YawSeed::Reference, YawSeed::Near);
        let result = ik::solve_with(self.m, tcp, self.method, seed);
        self.previous = result.as_ref().ok().map(|s| s.phi);
        result
    }
}

/// Solves one pose from the reference seed (a single-pose call).
pub fn ik_one(m: &Manipulator, method: Method, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
    ik::solve_with(m, tcp, method, YawSeed::Reference)
}

/// How the rows of a batch are seeded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Seeding {
    /// Chunks of [`CHUNK`] rows, each a path, in parallel (`axisym::batch::ik_path`).
    Chunks,
    /// One path over all rows, on one thread (the command line).
    Path,
    /// Every row from the reference seed, in parallel (`axisym::batch::ik`).
    Independent,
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

/// Converts the library's per-row results into flat buffers.
fn collect<T, E>(
    results: &[Result<T, E>],
    split: impl Fn(&T) -> ([f64; 3], f64),
    status: impl Fn(&E) -> &'static str,
) -> Rows {
    let mut rows = Rows::new(results.len(), 3);
    for (((r, values), phi), code) in results
        .iter()
        .zip(rows.values.chunks_exact_mut(3))
        .zip(rows.phi.iter_mut())
        .zip(rows.status.iter_mut())
    {
        match r {
            Ok(sol) => {
                let (v, p) = split(sol);
                values.copy_from_slice(&v);
                *phi = p;
                *code = Status::Ok as u8;
            }
            Err(e) => *code = Status::from_keyword(status(e)) as u8,
        }
    }
    rows
}

fn triples(flat: &[f64]) -> Vec<[f64; 3]> {
    flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()
}

/// Inverse kinematics of `xyz` (3 numbers per row): `values` are q1, q2, q3.
///
/// The semi-numerical method in the chunked and independent modes runs the
/// library's batch API (`axisym::batch::ik_path`, `axisym::batch::ik`: SIMD
/// lanes, within 1e-12 rad of the single-pose solver, the same statuses);
/// independent rows with `auto` too; other methods the same chunking with
/// `ik::solve_with`.
pub fn ik(m: &Manipulator, method: Method, xyz: &[f64], seeding: Seeding) -> Rows {
    let tcps = triples(xyz);
    let mut out: Vec<Result<IkSolution, IkError>> = vec![Err(IkError::OtherAssembly); tcps.len()];
    let semi = method.resolve(m) == Ok(Method::SemiNumerical);
    match seeding {
        Seeding::Path => {
            let mut path = IkPath::new(m, method);
            for (slot, &tcp) in out.iter_mut().zip(&tcps) {
                *slot = path.solve(tcp);
            }
        }
        Seeding::Chunks if semi => {
            // lengths are equal by construction
            let _ = axisym::batch::ik_path(m, &tcps, &mut out);
        }
        // independent rows with `auto`: the SIMD batch too (as `axisym ik
        // --independent`), which agrees with every applicable method to
        // 1e-12 rad and is the fastest on many independent poses
        Seeding::Independent if semi || method == Method::Auto => {
            let _ = axisym::batch::ik(m, &tcps, &mut out);
        }
        Seeding::Chunks | Seeding::Independent => {
            let independent = seeding == Seeding::Independent;
            out.par_chunks_mut(CHUNK)
                .zip(tcps.par_chunks(CHUNK))
                .for_each(|(o, t)| {
                    let mut path = IkPath::new(m, method);
                    for (slot, &tcp) in o.iter_mut().zip(t) {
                        if independent {
                            path.previous = None;
                        }
                        *slot = path.solve(tcp);
                    }
                });
        }
    }
    collect(&out, |s| (s.q, s.phi), IkError::status)
}

/// Forward kinematics of `q` (3 angles per row): `values` are x, y, z.
/// Chunked: `axisym::batch::fk_path`; independent: `axisym::batch::fk`
/// (every row from home); path: one `fk::PathFk` over all rows.
pub fn fk(m: &Manipulator, q: &[f64], seeding: Seeding) -> Rows {
    let qs = triples(q);
    let mut out: Vec<Result<FkSolution, FkError>> =
        vec![Err(FkError::NonFinite { arm: 1 }); qs.len()];
    match seeding {
        Seeding::Path => {
            let mut path = PathFk::new(m);
            for (slot, &q) in out.iter_mut().zip(&qs) {
                *slot = path.solve(q);
            }
        }
        Seeding::Chunks => {
            let _ = axisym::batch::fk_path(m, &qs, &mut out);
        }
        Seeding::Independent => {
            let _ = axisym::batch::fk(m, &qs, &mut out);
        }
    }
    collect(&out, |s| (s.tcp, s.phi), FkError::status)
}

/// FK of one set of angles from home (a single-configuration call).
pub fn fk_one(m: &Manipulator, q: [f64; 3]) -> Result<FkSolution, FkError> {
    axisym::fk::solve(m, q, FkSeed::Home)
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

/// The inverse-kinematics Jacobian of every pose: the IK of [`ik()`] (same
/// method and seeding), then `analysis::jacobian::ik_jacobian` at each solved
/// configuration. Returns the IK rows and, per row, `∂(q1, q2, q3, φ)/∂(x, y,
/// z)` as 12 numbers (4 rows of 3, row-major; NaN where the IK or the
/// Jacobian fails, with the status of the failure).
pub fn jacobian(
    m: &Manipulator,
    method: Method,
    xyz: &[f64],
    seeding: Seeding,
) -> (Rows, Vec<f64>) {
    let mut rows = ik(m, method, xyz, seeding);
    let mut jac = vec![f64::NAN; 12 * rows.phi.len()];
    jac.par_chunks_mut(12 * CHUNK)
        .zip(rows.status.par_chunks_mut(CHUNK))
        .zip(rows.values.par_chunks(3 * CHUNK))
        .zip(rows.phi.par_chunks(CHUNK))
        .zip(xyz.par_chunks(3 * CHUNK))
        .for_each(|((((jac, status), q), phi), tcp)| {
            for ((((j, s), q), &phi), tcp) in jac
                .chunks_exact_mut(12)
                .zip(status.iter_mut())
                .zip(q.chunks_exact(3))
                .zip(phi)
                .zip(tcp.chunks_exact(3))
            {
                if *s != Status::Ok as u8 {
                    continue;
                }
                let c = analysis::Configuration {
                    tcp: [tcp[0], tcp[1], tcp[2]],
                    phi,
                    q: [q[0], q[1], q[2]],
                };
                match analysis::jacobian::ik_jacobian(m, &c) {
                    Ok(d) => {
                        for i in 0..3 {
                            for k in 0..3 {
                                j[3 * i + k] = d.dq_dx[(i, k)];
                            }
                        }
                        for k in 0..3 {
                            j[9 + k] = d.dphi_dx[k];
                        }
                    }
                    Err(e) => *s = Status::from_keyword(e.status()) as u8,
                }
            }
        });
    (rows, jac)
}
