//! Why a calibration or a plan failed.

use crate::{FkError, ModelError};

/// A row that was not used, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct SkippedRow {
    /// The row (from 1).
    pub row: usize,
    /// Why.
    pub error: CalibrationError,
}

/// The message of [`CalibrationError::TooManySkipped`]: how many rows were
/// skipped for each reason, and the first of each.
fn too_many_skipped(usable: usize, total: usize, needed: usize, skipped: &[SkippedRow]) -> String {
    let mut kinds: Vec<(&'static str, usize, &SkippedRow)> = Vec::new();
    for s in skipped {
        let kind = match s.error {
            CalibrationError::NonFinite { .. } => "with a missing or non-numeric value",
            CalibrationError::NotAssembled { .. } => {
                "whose readings the nominal model cannot assemble"
            }
            CalibrationError::Unreachable { .. } => {
                "whose TCP is far from where the model puts the readings"
            }
            _ => "unusable",
        };
        match kinds.iter_mut().find(|k| k.0 == kind) {
            Some(k) => k.1 += 1,
            None => kinds.push((kind, 1, s)),
        }
    }
    let reasons: Vec<String> = kinds
        .iter()
        .map(|(kind, n, first)| format!("{n} {kind} (first: {})", first.error))
        .collect();
    format!(
        "{usable} of {total} rows usable, at least {needed} needed; skipped: {}",
        reasons.join("; ")
    )
}

/// Why [`identify`](fn@super::identify) or [`plan`](fn@super::plan) failed.
/// Rows count from 1, in the order the measurements were given, unless
/// [`super::Options::row_numbers`] numbers them.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrationError {
    /// Fewer scalar observations (3 per measurement) than identifiable
    /// parameters.
    #[error(
        "{measurements} measurements give {} equations, fewer than the {identifiable} \
         identifiable parameters: at least {needed} measurements are needed",
        3 * measurements
    )]
    TooFewMeasurements {
        /// Measurements usable.
        measurements: usize,
        /// Parameters that the data could identify.
        identifiable: usize,
        /// The smallest number of measurements that suffices.
        needed: usize,
    },
    /// A value of a measurement is NaN or infinite (or missing).
    #[error("row {row}: `{column}` is not a finite number")]
    NonFinite {
        /// The row (from 1).
        row: usize,
        /// `q1`, `q2`, `q3`, `x`, `y` or `z`.
        column: &'static str,
    },
    /// The joint readings of a row cannot be assembled on home's branch by
    /// the nominal model.
    #[error("row {row}: the joint readings cannot be assembled: {error}")]
    NotAssembled {
        /// The row (from 1).
        row: usize,
        /// What the forward kinematics said.
        error: FkError,
    },
    /// The measured TCP of a row is so far from where the nominal model puts
    /// its readings that no configuration near them reaches it.
    #[error(
        "row {row}: the measured TCP is {distance:.4} m from where the model puts these readings \
         (more than {limit:.4} m): no configuration near them reaches it"
    )]
    Unreachable {
        /// The row (from 1).
        row: usize,
        /// Distance between the measured and the modelled TCP (m).
        distance: f64,
        /// The largest distance accepted (m).
        limit: f64,
    },
    /// A name given to fix is not a parameter of the model.
    #[error("`{name}` is not a parameter of this manipulator (they are named like {example})")]
    UnknownParameter {
        /// The name given.
        name: String,
        /// An existing name, as an example.
        example: String,
    },
    /// During the fit a row's readings stopped assembling (the model left
    /// the region where the measurements make sense).
    #[error("row {row}: the forward kinematics lost the assembly during the fit")]
    LostAssembly {
        /// The row (from 1).
        row: usize,
    },
    /// The calibrated parameters do not describe a valid manipulator.
    #[error("the calibrated model is not valid: {0}")]
    Model(#[from] ModelError),
    /// No valid candidate configuration was found for a plan.
    #[error("only {found} candidate configurations in the region are usable, {needed} are needed")]
    TooFewCandidates {
        /// Usable candidates.
        found: usize,
        /// The number asked for.
        needed: usize,
    },
    /// A parameter vector of the wrong length, or an error model applied to
    /// a manipulator it was not made from.
    #[error("the parameter vector has {found} values, the error model {expected}, or the model is not this manipulator's")]
    Mismatch {
        /// Values the model needs.
        expected: usize,
        /// Values given.
        found: usize,
    },
    /// Too many rows were skipped as unusable (see
    /// [`super::Options::skip_bad_rows`]) for the rest to identify the model.
    #[error("{}", too_many_skipped(*usable, *total, *needed, skipped))]
    TooManySkipped {
        /// Rows usable.
        usable: usize,
        /// Rows given.
        total: usize,
        /// The smallest number of rows that suffices.
        needed: usize,
        /// Every skipped row and why.
        skipped: Vec<SkippedRow>,
    },
    /// An option is out of range.
    #[error("option `{option}`: {rule}")]
    InvalidOption {
        /// The option.
        option: &'static str,
        /// What it must be.
        rule: &'static str,
    },
}
