//! The subcommands.

pub mod analyze;
pub mod calibrate;
pub mod design;
pub mod draw;
pub mod dynamics;
pub mod export;
pub mod fk;
pub mod fk_all;
pub mod ik;
pub mod ik_all;
pub mod presets;
pub mod rehome;
pub mod serve;
pub mod trajectory;
pub mod verify;
pub mod workspace;
