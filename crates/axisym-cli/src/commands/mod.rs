//! The subcommands.

pub mod fk;
pub mod ik;
pub mod presets;
