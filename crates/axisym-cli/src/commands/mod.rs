//! The subcommands.

pub mod fk;
pub mod ik;
pub mod ik_all;
pub mod presets;
