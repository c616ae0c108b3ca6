//! `axisym rehome FILE`: solves an edited robot file's home again and writes
//! the file closed (`axisym::rehome`).

use anyhow::{anyhow, Context, Result};
use axisym::rehome::{self, Keep};
use axisym::robot_file;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// What to keep of the file's home.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum KeepArg {
    /// Home's TCP; the yaw is solved nearest the file's.
    Tcp,
    /// The arms' readings at home (the file's `q`, else those of its pose);
    /// the pose is found by the forward kinematics, nearest the file's.
    Readings,
}

/// `axisym rehome`.
#[derive(clap::Args)]
pub struct Args {
    /// The robot file (TOML) whose home no longer closes.
    #[arg(value_name = "FILE")]
    pub robot: PathBuf,
    /// What to keep of the file's home.
    #[arg(long, value_enum, default_value = "tcp")]
    pub keep: KeepArg,
    /// Where to write the closed file (default, or "-": standard output).
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
}

/// Reads the file, solves its home, writes the result; reports the change
/// on standard error.
pub fn run(args: &Args) -> Result<ExitCode> {
    let name = args.robot.display();
    let text = std::fs::read_to_string(&args.robot)
        .map_err(|e| anyhow!("cannot read robot file `{name}`: {e}"))?;
    let spec = robot_file::parse_spec(&text).map_err(|e| anyhow!("robot file `{name}`, {e}"))?;
    let keep = match args.keep {
        KeepArg::Tcp => Keep::Tcp,
        KeepArg::Readings => Keep::Readings,
    };
    let fixed = rehome::rehome(&spec, keep).map_err(|e| {
        // name the field as the parser would
        let at = robot_file::parse(&text).err();
        match at {
            Some(at) => {
                anyhow!("robot file `{name}`, home cannot be solved again ({e}); as it is: {at}")
            }
            None => anyhow!("robot file `{name}`: home cannot be solved again: {e}"),
        }
    })?;
    let out = robot_file::to_toml(&fixed);
    match args.output.as_deref() {
        None => std::io::stdout().lock().write_all(out.as_bytes())?,
        Some(p) if p == Path::new("-") => std::io::stdout().lock().write_all(out.as_bytes())?,
        Some(p) => {
            std::fs::write(p, &out).with_context(|| format!("cannot write `{}`", p.display()))?
        }
    }
    let (old, new) = (spec.home, fixed.home);
    let mut err = std::io::stderr().lock();
    writeln!(
        err,
        "rehome: tcp [{:.6}, {:.6}, {:.6}] -> [{:.6}, {:.6}, {:.6}] m, yaw {:.6} -> {:.6} deg",
        old.tcp[0],
        old.tcp[1],
        old.tcp[2],
        new.tcp[0],
        new.tcp[1],
        new.tcp[2],
        old.yaw.to_degrees(),
        new.yaw.to_degrees()
    )?;
    Ok(ExitCode::SUCCESS)
}
