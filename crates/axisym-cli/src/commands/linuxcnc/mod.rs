//! `axisym linuxcnc`: a LinuxCNC configuration for a robot file, and the
//! G-code post-processor that keeps every joint within its limits under it.
//!
//! | file | what |
//! |---|---|
//! | `config` | `axisym linuxcnc config`: INI, HAL, robot file and tool table, the limits derived by `axisym::motion::controller` |
//! | `post` | `axisym linuxcnc post`: a program's feeds lowered to what the joints allow, its report |
//! | `ini` | reading a configuration back: what `post` needs of it, checked |

mod config;
mod ini;
mod post;

use anyhow::Result;
use std::process::ExitCode;

/// The `linuxcnc` subcommands.
#[derive(clap::Subcommand)]
pub enum Command {
    /// Writes a LinuxCNC 2.9 configuration (INI, HAL, robot file, tool
    /// table) for a robot file with [drives]: joint limits from the drives,
    /// axis and trajectory limits derived so that the joints keep theirs
    /// over the work volume
    Config(config::Args),
    /// Post-processes a G-code program for a configuration from `axisym
    /// linuxcnc config`: each feed lowered to what the joints allow there,
    /// moves split where that changes, moves beyond a joint's range refused
    Post(post::Args),
}

/// Runs a subcommand.
pub fn run(command: &Command) -> Result<ExitCode> {
    match command {
        Command::Config(args) => config::run(args),
        Command::Post(args) => post::run(args),
    }
}
