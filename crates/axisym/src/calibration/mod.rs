//! Kinematic calibration: identify a real robot's geometry and encoder
//! offsets from measured TCP positions, and plan where to measure.
//!
//! The error model ([`ErrorModel`]) holds every geometric parameter of every
//! *distinct* link — `a`, `θ`, `h`, `l`, `p` — and one encoder offset per arm
//! ([`crate::Arm::offset`]). The two links of a vertical parallelogram share
//! their parameters, so the parallelogram stays exact, as the model requires.
//!
//! [`identify`](fn@identify) fits the parameters to measurements ([`Measurement`]: joint
//! readings and the TCP measured in the base frame F) by Levenberg–Marquardt
//! on the TCP residuals `fk(q; p) − x`, with the identification Jacobian
//! from implicit differentiation of the closure equations
//! ([`jacobian::identification`]). Directions of the parameter space that no
//! TCP measurement can see ([`Gauge`]) are fixed at their nominal values and
//! reported by name. [`plan`](fn@plan) chooses the joint configurations to measure.
//!
//! ```
//! use axisym::calibration::{self, Measurement, Options};
//! let m = axisym::presets::get("tau-triangular").unwrap();
//! // a "real" robot whose second encoder is off by 0.1°
//! let mut spec = m.spec().clone();
//! spec.arms[1].offset = 0.1_f64.to_radians();
//! let real = axisym::Manipulator::new(spec).unwrap();
//! let options = calibration::PlanOptions { candidates: 500, ..Default::default() };
//! let plan = calibration::plan(&m, 30, &options).unwrap();
//! let measurements: Vec<Measurement> = plan
//!     .configurations
//!     .iter()
//!     .map(|c| {
//!         let x = axisym::fk::solve(&real, c.q, axisym::fk::FkSeed::Home).unwrap();
//!         Measurement { q: c.q, tcp: x.tcp }
//!     })
//!     .collect();
//! let cal = calibration::identify(&m, &measurements, &Options::default()).unwrap();
//! assert!(cal.before.rms > 1e-4 && cal.after.rms < 1e-9);
//! ```

/// The guide's calibration chapter, its examples tested with the crate's.
#[cfg(doctest)]
#[doc = include_str!("../../../../docs/guide/calibration.md")]
struct GuideCalibration;

mod accuracy;
mod bound;
mod closure;
mod covariance;
mod diagnosis;
mod error;
mod fit;
pub mod identifiability;
mod identify;
pub mod jacobian;
mod measurement;
mod parameters;
mod plan;
mod prior;
mod region;
mod rows;
mod setup;
mod spread;

pub use accuracy::{Accuracy, PREDICTION_POSES, USE_CONDITION};
pub use bound::bound90;
pub use covariance::{Covariance, PoseError, PosePrediction, Predictor};
pub use diagnosis::{Failure, ACCURACY_FACTOR, CONDITION_LIMIT, NOISE_FACTOR};
pub use error::{CalibrationError, SkippedRow};
pub use identifiability::{Gauge, Observability};
pub use identify::{identify, Calibration, Estimate, Options, Residuals};
pub use measurement::Measurement;
pub use parameters::{ErrorModel, Kind, Parameter};
pub use plan::{plan, Plan, PlanOptions};
pub use prior::Prior;
pub use region::{Region, SingularMargin, SINGULAR_MARGIN};
