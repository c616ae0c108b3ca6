#![doc = include_str!("../../../README.md")]
#![forbid(unsafe_code)]

pub mod analysis;
mod applicability;
pub mod arm;
pub mod batch;
pub mod design;
mod error;
pub mod fk;
mod home;
pub mod ik;
mod length_equation;
mod model;
pub mod presets;
pub mod robot_file;
mod seed_table;
mod singularity;
mod structure;
mod yaw_roots;

pub use applicability::{Applicability, ParallelMismatch, WhyNot, EXACT_GEOMETRY};
pub use error::{FkError, IkError, LinkField, ModelError};
pub use fk::FkSolution;
pub use ik::{IkSolution, YawSeed};
pub use model::{
    Arm, Home, HomeConfiguration, Limits, Link, Manipulator, ManipulatorSpec, WorkingMode,
    HOME_TOLERANCE, STRUCTURE_TOLERANCE,
};
pub use singularity::{Singularity, SingularityKind, ARM_LINK_SINGULAR, YAW_MERGE_SINGULAR};
pub use structure::Structure;
