//! Layer 1, plain data: links and working modes, the robot-file spec
//! (with the drives' limits, the mass model and the stiffness model), the
//! singularity kinds and thresholds, the method names, the solutions and
//! seeds, and the errors. Imports nothing from the crate but this folder
//! (and the `math` shim).

pub(crate) mod drives;
pub(crate) mod error;
pub(crate) mod link;
pub(crate) mod mass;
pub(crate) mod method;
pub(crate) mod singularity;
pub(crate) mod solution;
pub(crate) mod spec;
pub(crate) mod stiffness;
