//! `axisym presets [NAME]`.

use anyhow::{bail, Result};
use axisym::{presets, robot_file};
use std::io::Write;
use std::process::ExitCode;

/// Lists the presets (no name) or prints one as a robot file.
pub fn run(name: Option<&str>) -> Result<ExitCode> {
    let mut out = std::io::stdout().lock();
    match name {
        None => {
            let width = presets::names().map(str::len).max().unwrap_or(0);
            for n in presets::names() {
                let description = presets::description(n).unwrap_or("");
                writeln!(out, "{n:width$}  {description}")?;
            }
        }
        Some(n) => {
            let Some(spec) = presets::spec(n) else {
                bail!(
                    "unknown preset `{n}`; the presets are: {}",
                    crate::robot::preset_list()
                );
            };
            out.write_all(robot_file::to_toml(&spec).as_bytes())?;
        }
    }
    out.flush()?;
    Ok(ExitCode::SUCCESS)
}
