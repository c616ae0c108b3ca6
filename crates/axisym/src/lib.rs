#![doc = include_str!("../../../README.md")]
//!
//! # The crate's layers
//!
//! Each file imports only from its own layer and the layers below it, and no
//! two files import each other, directly or through others
//! (`scripts/check-layers` checks both; tests may import anything). A
//! folder is a layer:
//!
//! | layer | folder | what | may import |
//! |---|---|---|---|
//! | 0 | `math.rs` | the `f64` functions `core` lacks (`libm`, for `no_std`) | — |
//! | 1 | `model/` | plain data: [`Link`], [`WorkingMode`], [`ManipulatorSpec`], [`Singularity`], [`ik::Method`], solutions and seeds, the errors | 0 |
//! | 2 | `formulas/` | the [arm sub-problem](arm), the length equation, the coupled arm's eliminated yaw equation and its roots, closure, structure detection, [`Applicability`] | 0–1 |
//! | 3 | `manipulator/` | the validated, immutable [`Manipulator`] type and its seed table | 0–2 |
//! | 4 | `solvers/` | every [IK method](ik) and the [forward kinematics](fk), with the helpers they share below them | 0–3 |
//! | 5 | `construction/` | [`Manipulator::new`] (validation, home, branch, applicability, seed table), [`presets`], [`robot_file`] | 0–4 |
//! | 6 | `analysis/`, `batch.rs`, `calibration/`, `design/`, `dynamics/`, `stiffness/` | [`analysis`] (Jacobians, singularities, figures of merit, workspace), [`batch`], [`calibration`], [`design`], [`dynamics`], [`stiffness`] | 0–5 |
//!
//! # Features
//!
//! * `std` (default): the robot file (TOML), the rayon batches, the
//!   workspace scan, calibration and design synthesis, and the platform's
//!   libm. Without it the crate is
//!   `#![no_std]` with `alloc`: every solver, the presets, the analysis of
//!   one pose, with its math from the [`libm`] crate. The SIMD lanes'
//!   run-time choice of AVX2 needs `std` (its CPU-feature detection);
//!   without it they run on the portable backend.
//!
//! # Unsafe code
//!
//! One module: the AVX2 + FMA lanes (`solvers/ik/lanes/avx2.rs`), whose
//! intrinsics run only after the CPU was found to have both features (its
//! module docs give the argument). Everything else is safe Rust, and
//! `unsafe_code` is denied crate-wide.
#![cfg_attr(not(feature = "std"), no_std)]
#![deny(unsafe_code)]

extern crate alloc;

mod math;

mod model;

mod formulas;

mod manipulator;

mod solvers;

mod construction;
#[cfg(test)]
mod test_support;

/// The guide's chapters (`docs/guide/`), run as doc tests like the README
/// above: their Rust examples stay compiled and checked.
#[cfg(doctest)]
mod guide {
    #[doc = include_str!("../../../docs/guide/robot-files.md")]
    mod robot_files {}
    #[doc = include_str!("../../../docs/guide/kinematics.md")]
    mod kinematics {}
    #[doc = include_str!("../../../docs/guide/analysis.md")]
    mod analysis {}
    #[doc = include_str!("../../../docs/guide/design.md")]
    mod design {}
    #[doc = include_str!("../../../docs/guide/c-and-linuxcnc.md")]
    mod c_and_linuxcnc {}
    #[doc = include_str!("../../../docs/guide/python.md")]
    mod python {}
    #[doc = include_str!("../../../docs/guide/performance.md")]
    mod performance {}
    #[doc = include_str!("../../../docs/guide/stiffness.md")]
    mod stiffness {}
}

pub mod analysis;
#[cfg(feature = "std")]
pub mod batch;
#[cfg(feature = "std")]
pub mod calibration;
#[cfg(feature = "std")]
pub mod design;
pub mod dynamics;
pub mod motion;
pub mod stiffness;

pub use construction::presets;
pub use construction::rehome;
#[cfg(feature = "std")]
pub use construction::robot_file;
pub use formulas::arm;
pub use solvers::{fk, ik};

pub use formulas::applicability::{Applicability, EXACT_GEOMETRY};
pub use formulas::structure::Structure;
pub use manipulator::Manipulator;
pub use model::drives::Drives;
pub use model::error::{FkError, HomeSlip, IkError, LinkField, ModelError};
pub use model::link::{Link, WorkingMode};
pub use model::mass::{MassModel, STANDARD_GRAVITY};
pub use model::method::{ParallelMismatch, WhyNot};
pub use model::singularity::{Singularity, SingularityKind, ARM_LINK_SINGULAR, YAW_MERGE_SINGULAR};
pub use model::solution::{FkSolution, IkSolution, YawSeed};
pub use model::spec::{
    Arm, Home, HomeConfiguration, Limits, ManipulatorSpec, HOME_TOLERANCE, STRUCTURE_TOLERANCE,
};
pub use model::stiffness::{ArmBeam, PerArm, StiffnessModel};
