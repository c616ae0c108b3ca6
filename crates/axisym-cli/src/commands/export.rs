//! `axisym export`: the robot for simulators — a MuJoCo model (MJCF) with
//! its mass model, assembled at home (`axisym::dynamics::Dynamics::mjcf`).

use crate::robot;
use anyhow::{anyhow, bail, Result};
use axisym::dynamics::Dynamics;
use std::path::PathBuf;
use std::process::ExitCode;

/// The options of `axisym export`.
#[derive(clap::Args)]
pub struct Args {
    /// A preset name (see `axisym presets`) or the path of a robot file; its
    /// `[mass]` table is the model's mass (none: massless, every moving
    /// body at MuJoCo's minimum).
    #[arg(short, long, value_name = "R")]
    robot: String,
    /// Write the MuJoCo model (MJCF XML) here ("-": standard output).
    #[arg(long, value_name = "FILE")]
    mjcf: Option<PathBuf>,
}

/// Runs `axisym export`.
pub fn run(args: &Args) -> Result<ExitCode> {
    let Some(path) = &args.mjcf else {
        bail!("nothing to export: give --mjcf FILE");
    };
    let m = robot::resolve(&args.robot)?;
    let mass = m.spec().mass.clone().unwrap_or_default();
    let d = Dynamics::with_mass(&m, &mass)
        .map_err(|e| anyhow!("robot `{}`, [mass]: {e}", args.robot))?;
    let xml = d.mjcf(&m);
    if path.as_os_str() == "-" {
        print!("{xml}");
    } else {
        std::fs::write(path, xml).map_err(|e| anyhow!("cannot write `{}`: {e}", path.display()))?;
    }
    Ok(ExitCode::SUCCESS)
}
