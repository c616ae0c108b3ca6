//! `axisym fk`: arm angles to TCP position and yaw, row by row.

use crate::stream::{self, Columns, Io};
use anyhow::Result;
use axisym::fk::PathFk;
use axisym::Manipulator;
use std::process::ExitCode;

/// Runs the forward kinematics on every row of the input (DESIGN §4).
pub fn run(m: &Manipulator, io: Io<'_>) -> Result<ExitCode> {
    let columns = Columns {
        input: ["q1", "q2", "q3"],
        output: ["x", "y", "z", "phi"],
    };
    let degrees = io.degrees;
    let mut path = PathFk::new(m);
    stream::run(&io, &columns, |q| {
        let q = if degrees { q.map(f64::to_radians) } else { q };
        let sol = path.solve(q).map_err(|e| e.status())?;
        let phi = if degrees {
            sol.phi.to_degrees()
        } else {
            sol.phi
        };
        let [x, y, z] = sol.tcp;
        Ok([x, y, z, phi])
    })
}
