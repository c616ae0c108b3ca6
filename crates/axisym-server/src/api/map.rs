//! `GET /api/map?n=200`: the workspace of the half-plane (r, z) as a grid
//! (`axisym::analysis::workspace`, scanned on every core): each cell's
//! status, condition number, `φ_p` and distance to the singularities.

use crate::error::ApiError;
use crate::params::Params;
use crate::robot::Robot;
use axisym::analysis::workspace::{CellStatus, Workspace, WorkspaceOptions};
use serde::Serialize;

/// The most cells per side the server scans (the library allows more; a
/// page needs no more, and the answer's size stays below 10 MB).
pub const MAX_MAP_RESOLUTION: usize = 400;
/// Cells per side when `n` is not given.
pub const DEFAULT_MAP_RESOLUTION: usize = 200;

/// The status words, in the order of the codes of [`Map::status`].
pub const STATUS_WORDS: [&str; 7] = [
    "reachable",
    "unreachable",
    "singular",
    "collision",
    "joint-limit",
    "disconnected",
    "other",
];

fn code(status: CellStatus) -> u8 {
    match status {
        CellStatus::Reachable => 0,
        CellStatus::Unreachable => 1,
        CellStatus::Singular => 2,
        CellStatus::Collision => 3,
        CellStatus::JointLimit => 4,
        CellStatus::Disconnected => 5,
        _ => 6,
    }
}

/// A scanned grid: `resolution` × `resolution` cells, row-major by z
/// (row 0 at `z[0]`), r along the rows (column 0 at `r[0]`); cell `(i, j)`
/// is centred at `r[0] + (i + ½)·dr`, `z[0] + (j + ½)·dz`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Map {
    /// Cells per side.
    pub resolution: usize,
    /// `[r_min, r_max]` (m).
    pub r: [f64; 2],
    /// `[z_min, z_max]` (m).
    pub z: [f64; 2],
    /// `φ_m` of the scan (rad).
    pub phi_m: Option<f64>,
    /// The words of the status codes.
    pub legend: [&'static str; 7],
    /// Each cell's status code (an index into `legend`).
    pub status: Vec<u8>,
    /// Condition number, where the IK solves the cell's centre.
    pub condition: Vec<Option<f32>>,
    /// `φ_p` (rad), where the IK solves the cell's centre.
    pub phi_p: Vec<Option<f32>>,
    /// Scaled distance to the nearest singularity.
    pub singularity: Vec<Option<f32>>,
    /// Reachable cells.
    pub reachable: usize,
    /// Area of the reachable region (m²).
    pub area: f64,
    /// Time of the scan (s).
    pub seconds: f64,
}

/// The cells per side of a request (`n`, 2 to [`MAX_MAP_RESOLUTION`]).
///
/// # Errors
///
/// [`ApiError::BadParameter`] for `n` out of range or not a whole number.
pub fn resolution(params: &Params) -> Result<usize, ApiError> {
    params.count(
        "n",
        (2, MAX_MAP_RESOLUTION),
        DEFAULT_MAP_RESOLUTION,
        "cells per side",
    )
}

/// Scans the robot's workspace at `n` × `n` cells (n is brought into 2 to
/// [`MAX_MAP_RESOLUTION`]).
pub fn scan(robot: &Robot, n: usize) -> Map {
    let start = std::time::Instant::now();
    let options = WorkspaceOptions {
        resolution: n.clamp(2, MAX_MAP_RESOLUTION),
        ..WorkspaceOptions::default()
    };
    let w = Workspace::scan(&robot.manipulator, &options);
    let b = w.bounds();
    let cells = w.cells();
    let figure = |f: fn(&axisym::analysis::workspace::CellFigures) -> f64| -> Vec<Option<f32>> {
        cells
            .iter()
            .map(|c| {
                c.figures
                    .as_ref()
                    .map(f)
                    .filter(|v| v.is_finite())
                    .map(|v| v as f32)
            })
            .collect()
    };
    let summary = w.summary();
    Map {
        resolution: w.resolution(),
        r: b.r,
        z: b.z,
        phi_m: w.phi_m(),
        legend: STATUS_WORDS,
        status: cells.iter().map(|c| code(c.status)).collect(),
        condition: figure(|f| f.condition),
        phi_p: figure(|f| f.phi_p),
        singularity: figure(|f| f.singularity),
        reachable: summary.reachable,
        area: summary.area,
        seconds: start.elapsed().as_secs_f64(),
    }
}
