//! `axisym analyze`: per pose, the IK, the IK Jacobian, the yaw gradient,
//! the conditioning, the parasitic yaw and the distance to the nearest
//! singularity.
//!
//! Columns: `x,y,z,q1,q2,q3,phi,phi_p,j11,…,j33,dphi_dx,dphi_dy,dphi_dz,
//! cond,sv1,sv2,sv3,singularity,status` with `j_ik = ∂q_i/∂(x, y, z)_k`
//! (rad/m, or °/m with `--degrees`), `cond` the condition number of that
//! matrix, `sv1 ≥ sv2 ≥ sv3` its singular values (rad/m or °/m) and
//! `singularity` the scaled distance to the nearest singularity (0…1). φ_p
//! uses φ_m from a workspace scan of [`PHI_M_RESOLUTION`]² cells, done once
//! at the start.

use crate::stream::{self, Io};
use anyhow::Result;
use axisym::analysis::merit::ParasiticYaw;
use axisym::analysis::{self, AnalysisError};
use axisym::ik::YawSeed;
use axisym::Manipulator;
use std::process::ExitCode;

/// Cells per side of the workspace scan that gives φ_m.
pub const PHI_M_RESOLUTION: usize = 100;

/// The output columns after `x,y,z`.
pub const COLUMNS: [&str; 23] = [
    "q1",
    "q2",
    "q3",
    "phi",
    "phi_p",
    "j11",
    "j12",
    "j13",
    "j21",
    "j22",
    "j23",
    "j31",
    "j32",
    "j33",
    "dphi_dx",
    "dphi_dy",
    "dphi_dz",
    "cond",
    "sv1",
    "sv2",
    "sv3",
    "singularity",
    "status",
];

/// φ_m of a manipulator: the workspace scan's, or home's yaw offset if no
/// cell of the scan is reachable.
pub fn parasitic_yaw(m: &Manipulator) -> ParasiticYaw {
    ParasiticYaw::of(m, PHI_M_RESOLUTION).unwrap_or_else(|| {
        let h = m.home();
        ParasiticYaw::new(analysis::merit::yaw_offset(h.tcp, h.phi))
    })
}

/// Runs the analysis on every row of the input (status and exit codes as `ik`).
pub fn run(m: &Manipulator, io: Io<'_>) -> Result<ExitCode> {
    let yaw = parasitic_yaw(m);
    let unit = if io.degrees {
        f64::to_degrees
    } else {
        std::convert::identity
    };
    let header: Vec<&str> = ["x", "y", "z"].into_iter().chain(COLUMNS).collect();
    let mut previous: Option<f64> = None;
    stream::run_rows(&io, ["x", "y", "z"], &header, |fields, tcp, out| {
        for v in fields {
            out.maybe(v)?;
        }
        let seed = previous.map_or(YawSeed::Reference, YawSeed::Near);
        let result = analysis::analyze_with_seed(m, tcp, seed);
        previous = result.as_ref().ok().map(|a| a.configuration.phi);
        match result {
            Ok(a) => {
                let c = a.configuration;
                for v in c.q {
                    out.number(unit(v))?;
                }
                out.number(unit(c.phi))?;
                out.number(unit(yaw.phi_p(c.tcp, c.phi)))?;
                for i in 0..3 {
                    for k in 0..3 {
                        out.number(unit(a.ik.dq_dx[(i, k)]))?;
                    }
                }
                for k in 0..3 {
                    out.number(unit(a.ik.dphi_dx[k]))?;
                }
                out.number(a.conditioning.condition)?;
                for s in a.conditioning.singular_values {
                    out.number(unit(s))?;
                }
                out.number(a.singularity.nearest())?;
                out.text("ok")?;
                out.end_row()?;
                Ok(Ok(()))
            }
            Err(e) => {
                let status = status(&e);
                for _ in 0..COLUMNS.len() - 1 {
                    out.maybe(None)?;
                }
                out.text(status)?;
                out.end_row()?;
                Ok(Err(status))
            }
        }
    })
}

fn status(e: &AnalysisError) -> &'static str {
    e.status()
}
