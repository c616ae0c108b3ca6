//! `Manipulator.fk_all`: every assembly of the platform for each row of arm
//! angles (`axisym::fk::solve_all`), as flat arrays.

use crate::batch::{Status, CHUNK};
use axisym::fk;
use axisym::Manipulator;
use rayon::prelude::*;

/// Every assembly of N rows, flattened over all M solutions.
#[derive(Debug, Default)]
pub struct FkAllRows {
    /// The row of the input each solution belongs to.
    pub pose: Vec<i64>,
    /// x, y, z per solution, row-major.
    pub tcp: Vec<f64>,
    /// Yaw per solution.
    pub phi: Vec<f64>,
    /// `home`, `other` or `singular` per solution.
    pub assembly: Vec<&'static str>,
    /// The forward Jacobian's signed determinant per solution.
    pub det: Vec<f64>,
    /// Per row: the status (`unreachable` when no assembly exists).
    pub status: Vec<u8>,
    /// Per row: how many assemblies.
    pub count: Vec<i64>,
}

/// All assemblies of every row of `q` (3 numbers per row), in parallel (no
/// seed: the result does not depend on chunks or threads).
pub fn fk_all(m: &Manipulator, q: &[f64]) -> FkAllRows {
    let parts: Vec<FkAllRows> = q
        .par_chunks(3 * CHUNK)
        .enumerate()
        .map(|(c, inp)| {
            let mut out = FkAllRows::default();
            for (i, q) in inp.chunks_exact(3).enumerate() {
                let row = (c * CHUNK + i) as i64;
                match fk::solve_all(m, [q[0], q[1], q[2]]) {
                    Ok(all) => {
                        for s in &all {
                            out.pose.push(row);
                            out.tcp.extend_from_slice(&s.tcp);
                            out.phi.push(s.phi);
                            out.assembly.push(s.assembly.name());
                            out.det.push(s.det);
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
    let mut all = FkAllRows::default();
    for p in parts {
        all.pose.extend(p.pose);
        all.tcp.extend(p.tcp);
        all.phi.extend(p.phi);
        all.assembly.extend(p.assembly);
        all.det.extend(p.det);
        all.status.extend(p.status);
        all.count.extend(p.count);
    }
    all
}
