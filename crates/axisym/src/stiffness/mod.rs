//! Elastostatics and vibration of the closed chain (issue 30): the
//! Cartesian stiffness at the TCP, its compliance, the deflection under a
//! wrench, the translational stiffness's extremes, and the natural
//! frequencies and mode shapes.
//!
//! # The model (the robot file's `[stiffness]`, [`StiffnessModel`](crate::StiffnessModel))
//!
//! A virtual-joint model (VJM, after Pashkevich, Chablat & Wenger) in 9
//! coordinates: the platform's 6 (translation of the TCP and small
//! rotation about it, in the base frame; the platform may tilt and yaw) and
//! the 3 arm angles (not assumed rigid). Its elastic energy, about an
//! unloaded pose, for small displacements:
//!
//! * each **link** an axial spring `k = EA/l` (ball joints at both ends: it
//!   carries only tension);
//! * each **drive** a torsional spring `κ` between the motor, held at its
//!   commanded angle, and the arm (rigid when not given);
//! * optionally each **upper arm** an Euler–Bernoulli cantilever from the
//!   column to the centroid of its joints, whose tip carries them rigidly
//!   (6×6 tip compliance from `E`, `G`, `A`, `I`, `J` and its length; see
//!   `beam.rs`), in series with its links.
//!
//! The 9×9 stiffness ([`Stiffness::joint_matrix`]) is condensed onto the
//! platform by a Schur complement over the arm angles
//! ([`Stiffness::at`]); every derivative is exact (the derivation is in
//! `assembly.rs`). The **geometric stiffness** of a preload (the links'
//! tensions under gravity or a process force turning with them) is left
//! out: the stiffness is that of the unloaded structure, and a deflection
//! is its first-order response.
//!
//! With a mass model ([`MassModel`](crate::MassModel), the dynamics'
//! `[mass]`), [`Stiffness::modes`] solves `K u = ω² M u` in the same 9
//! coordinates (the mass matrix is documented in `modes.rs`).
//!
//! | file | what |
//! |---|---|
//! | `model.rs` | [`Stiffness`]: the model checked and laid out once, per link and arm |
//! | `beam.rs` | an upper arm as a cantilever: its tip compliance and where its tip is |
//! | `assembly.rs` | the energy at a pose, arm by arm, in 9 coordinates; the condensation |
//! | `cartesian.rs` | [`CartesianStiffness`]: `K`, `C`, `k_min`/`k_max` and directions, [`Deflection`] |
//! | `modes.rs` | the mass matrix, the generalized eigenproblem, [`Modes`] |
//! | `map.rs` | `k_min` and `f1` over the workspace's (r, z) grid, in parallel (`std`) |
//! | `error.rs` | [`StiffnessError`] |
//!
//! ```
//! use axisym::stiffness::Stiffness;
//! use axisym::{PerArm, StiffnessModel};
//! let m = axisym::presets::get("tau-triangular").unwrap();
//! let model = StiffnessModel {
//!     link_ea: Some(PerArm::Each([2.0e7, 2.0e7, 1.5e7])), // N
//!     drive: Some(PerArm::All(2.0e5)),                    // N·m/rad
//!     ..Default::default()
//! };
//! let s = Stiffness::with_model(&m, &model)?;
//! let k = s.at_tcp(&m, [1.1, 0.2, -0.1])?;
//! assert!((k.matrix * k.compliance - nalgebra::Matrix6::identity()).amax() < 1e-6);
//! let u = k.deflection([0.0, 0.0, -100.0, 0.0, 0.0, 0.0])?; // 100 N down
//! println!("{:.2} µm, yaw {:.2e} rad", -u.translation[2] * 1e6, u.yaw());
//! # Ok::<(), axisym::stiffness::StiffnessError>(())
//! ```

mod assembly;
mod beam;
mod cartesian;
mod error;
#[cfg(feature = "std")]
mod map;
mod model;
mod modes;

pub use beam::MAX_ARM_LINKS;
pub use cartesian::{CartesianStiffness, Deflection, STIFFNESS_SINGULAR};
pub use error::StiffnessError;
#[cfg(feature = "std")]
pub use map::{stiffness_map, StiffnessMap, StiffnessMapCell};
pub use model::Stiffness;
pub use modes::{Modes, MASSLESS};
