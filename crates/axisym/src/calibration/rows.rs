//! The measurements as the fit takes them: a row's readings, its pose on
//! the model, its TCP residual, and the stacked identification Jacobian.

use super::closure::Geometry;
use super::error::CalibrationError;
use super::jacobian::tcp_jacobian;
use super::measurement::Measurement;
use crate::fk::{self, FkSeed};
use crate::Manipulator;
use nalgebra::DMatrix;

#[derive(Clone, Copy)]
pub(super) struct Row {
    pub(super) number: usize,
    pub(super) meas: Measurement,
    pub(super) pose: [f64; 4],
    /// Its pose at the nominal parameters.
    pub(super) nominal: [f64; 4],
}

pub(super) fn norm3(e: [f64; 3]) -> f64 {
    (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
}

pub(super) fn error_of(meas: &Measurement, pose: [f64; 4]) -> [f64; 3] {
    [
        pose[0] - meas.tcp[0],
        pose[1] - meas.tcp[1],
        pose[2] - meas.tcp[2],
    ]
}

/// The nominal pose of a row's readings, or why the row is unusable.
pub(super) fn start_pose(
    m: &Manipulator,
    meas: &Measurement,
    row: usize,
    limit: f64,
) -> Result<[f64; 4], CalibrationError> {
    meas.check(row)?;
    let sol = fk::solve(m, meas.q, FkSeed::Home)
        .map_err(|error| CalibrationError::NotAssembled { row, error })?;
    let pose = [sol.tcp[0], sol.tcp[1], sol.tcp[2], sol.phi];
    let distance = norm3(error_of(meas, pose));
    if !(distance <= limit) {
        return Err(CalibrationError::Unreachable {
            row,
            distance,
            limit,
        });
    }
    Ok(pose)
}

/// The stacked identification Jacobian (3 rows per measurement).
pub(super) fn stacked(g: &Geometry, rows: &[Row]) -> Result<DMatrix<f64>, CalibrationError> {
    let mut j = DMatrix::zeros(3 * rows.len(), g.len());
    for (k, row) in rows.iter().enumerate() {
        let jk = tcp_jacobian(g, row.meas.q, row.pose)
            .ok_or(CalibrationError::LostAssembly { row: row.number })?;
        j.view_mut((3 * k, 0), (3, g.len())).copy_from(&jk);
    }
    Ok(j)
}
