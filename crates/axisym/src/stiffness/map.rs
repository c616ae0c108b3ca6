//! The stiffness and the lowest natural frequency over the workspace's
//! (r, z) grid: what `axisym workspace --map stiffness` and `--map
//! frequency` draw.
//!
//! The grid, its statuses and each reachable cell's configuration are a
//! [`Workspace`] scan's (the TCP at `(r, 0, z)`); this adds, per reachable
//! cell and in parallel (rayon), [`CartesianStiffness::k_min`] and, with a
//! mass model, [`Modes::lowest`]. A reachable cell where the structure has no
//! finite stiffness is marked singular.

use super::model::Stiffness;
#[cfg(doc)]
use super::{CartesianStiffness, Modes};
use crate::analysis::workspace::{CellStatus, Workspace};
use crate::analysis::Configuration;
use crate::manipulator::Manipulator;
use crate::model::mass::MassModel;
use alloc::vec::Vec;
use rayon::prelude::*;

/// One cell of a [`StiffnessMap`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StiffnessMapCell {
    /// The smallest translational stiffness (N/m): reachable and not
    /// singular cells only.
    pub k_min: Option<f64>,
    /// The lowest natural frequency (Hz), with a mass model (and some
    /// mass).
    pub f1: Option<f64>,
    /// Reachable, but the structure has no finite stiffness here.
    pub singular: bool,
}

/// `k_min` (and `f1`) on a workspace's grid, row-major as its cells.
#[derive(Debug, Clone, PartialEq)]
pub struct StiffnessMap {
    resolution: usize,
    cells: Vec<StiffnessMapCell>,
}

impl StiffnessMap {
    /// The cell at column `i` (r) and row `j` (z).
    pub fn cell(&self, i: usize, j: usize) -> &StiffnessMapCell {
        &self.cells[j * self.resolution + i]
    }

    /// Every cell, row-major.
    pub fn cells(&self) -> &[StiffnessMapCell] {
        &self.cells
    }

    /// The cell `(i, j)` of the smallest `k_min`, and that value (N/m).
    pub fn softest(&self) -> Option<((usize, usize), f64)> {
        self.worst(|c| c.k_min)
    }

    /// The cell `(i, j)` of the lowest `f1`, and that value (Hz).
    pub fn lowest_frequency(&self) -> Option<((usize, usize), f64)> {
        self.worst(|c| c.f1)
    }

    fn worst(
        &self,
        value: impl Fn(&StiffnessMapCell) -> Option<f64>,
    ) -> Option<((usize, usize), f64)> {
        let n = self.resolution;
        self.cells
            .iter()
            .enumerate()
            .filter_map(|(k, c)| value(c).map(|v| ((k % n, k / n), v)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// Rows of cells per parallel task.
const ROWS_PER_TASK: usize = 4;

/// The stiffness map over a scanned workspace (see the module docs).
///
/// ```
/// use axisym::analysis::workspace::{Workspace, WorkspaceOptions};
/// use axisym::{PerArm, StiffnessModel};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let model = StiffnessModel { link_ea: Some(PerArm::All(2.0e7)), ..Default::default() };
/// let s = axisym::stiffness::Stiffness::with_model(&m, &model).unwrap();
/// let w = Workspace::scan(&m, &WorkspaceOptions { resolution: 20, ..Default::default() });
/// let map = axisym::stiffness::stiffness_map(&m, &s, None, &w);
/// let (_, k_min) = map.softest().unwrap();
/// assert!(k_min > 0.0);
/// ```
pub fn stiffness_map(
    m: &Manipulator,
    stiffness: &Stiffness,
    mass: Option<&MassModel>,
    w: &Workspace,
) -> StiffnessMap {
    let n = w.resolution();
    let mut cells = alloc::vec![StiffnessMapCell::default(); n * n];
    cells
        .par_chunks_mut(n * ROWS_PER_TASK)
        .enumerate()
        .for_each(|(task, rows)| {
            for (k, out) in rows.iter_mut().enumerate() {
                let (i, j) = (k % n, task * ROWS_PER_TASK + k / n);
                let cell = w.cell(i, j);
                let Some(f) = cell
                    .figures
                    .filter(|_| cell.status == CellStatus::Reachable)
                else {
                    continue;
                };
                let conf = Configuration {
                    tcp: [w.r(i), 0.0, w.z(j)],
                    phi: f.phi,
                    q: f.q,
                };
                match stiffness.at(m, &conf) {
                    Ok(k) => {
                        out.k_min = Some(k.k_min());
                        out.f1 = mass
                            .and_then(|mass| stiffness.modes(m, &conf, mass).ok())
                            .and_then(|modes| modes.lowest());
                    }
                    Err(_) => out.singular = true,
                }
            }
        });
    StiffnessMap {
        resolution: n,
        cells,
    }
}
