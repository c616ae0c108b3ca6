//! Kinematic analysis (paper §I, §V-A): Jacobians, singularities, figures
//! of merit, the parasitic yaw and the workspace.
//!
//! | module | what |
//! |---|---|
//! | [`jacobian`] | `∂q/∂(x, y, z)`, `∂φ/∂(x, y, z)`, `∂(x, y, z)/∂q`, `∂φ/∂q` by implicit differentiation of the four independent length equations |
//! | [`singularities`] | scaled distances to the inverse (Type 1) and direct (Type 2) singularities, and which one |
//! | [`merit`] | singular values and condition number of the IK Jacobian; `φ_m` and `φ_p` of eq. (13) |
//! | [`path_derivatives()`] | `q'(s)`, `φ'(s)`, `q''(s)`, `φ''(s)` along a TCP path, exactly: what the motion planner needs |
//! | [`workspace`] | the reachable workspace in the half-plane (r, z) with the robot's limits, on a grid in parallel |
//!
//! Everything takes a [`Configuration`] (a closed pose: from the IK or the
//! FK) or a TCP, and returns values; nothing is cached in the manipulator.
//! The per-pose functions use fixed-size matrices only and do not allocate.
//!
//! ```
//! use axisym::analysis;
//! let m = axisym::presets::get("tau-quadrilateral").unwrap();
//! let a = analysis::analyze(&m, [1.2, 0.3, 0.1])?;
//! let [s1, _, s3] = a.conditioning.singular_values; // rad/m
//! assert!(a.conditioning.condition >= 1.0 && s1 >= s3);
//! assert!(a.singularity.kind().is_none() && a.singularity.nearest() > 1e-3);
//! // φ_p needs φ_m, which needs a workspace scan: compute it once.
//! let yaw = analysis::merit::ParasiticYaw::of(&m, 40).unwrap();
//! let phi_p = yaw.phi_p(a.configuration.tcp, a.configuration.phi);
//! assert!(phi_p.abs() < 0.5);
//! # Ok::<(), analysis::AnalysisError>(())
//! ```

mod configuration;
mod differentials;
pub mod jacobian;
pub mod merit;
pub(crate) mod path_derivatives;
mod pose;
pub mod singularities;
#[cfg(feature = "std")]
pub mod workspace;

pub use configuration::{AnalysisError, Configuration};
pub use path_derivatives::{path_derivatives, PathDerivatives};
pub use pose::{analyze, analyze_configuration, analyze_with_seed, PoseAnalysis};
