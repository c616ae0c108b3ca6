//! `POST /api/design?r0=&r1=&z=&evaluations=`: the joint layout for least
//! parasitic yaw span over a radial sweep (`axisym::design`, as `axisym
//! design --region r0:r1`), from the current robot. The answer holds the
//! designed robot file; the robot is not replaced (the page offers to).

use crate::error::ApiError;
use crate::params::Params;
use crate::robot::Robot;
use axisym::design::{DesignProblem, Evaluation, Optimiser, Outcome, Region};
use axisym::robot_file;
use serde::Serialize;

/// The most candidate evaluations of one request: a few seconds at most.
pub const MAX_DESIGN_EVALUATIONS: usize = 5000;
/// Evaluations when not given: a fraction of a second.
pub const DEFAULT_DESIGN_EVALUATIONS: usize = 400;

/// A layout's figures over the region. The yaw figures are given in
/// radians (`yaw_span`, `yaw_rms`, as the library and the rest of the API
/// give angles) and in degrees (`yaw_span_deg`, `yaw_rms_deg`: the numbers
/// `axisym design` prints).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figures {
    /// Span of `φ_p` (rad).
    pub yaw_span: Option<f64>,
    /// Span of `φ_p` (degrees), as `axisym design` prints it.
    pub yaw_span_deg: Option<f64>,
    /// RMS of `φ_p` about its mean (rad).
    pub yaw_rms: Option<f64>,
    /// RMS of `φ_p` about its mean (degrees), as `axisym design` prints it.
    pub yaw_rms_deg: Option<f64>,
    /// Worst condition number.
    pub worst_condition: Option<f64>,
    /// Fraction of the poses solved.
    pub reachable: Option<f64>,
    /// The constraints it violates (empty when feasible).
    pub violations: Vec<String>,
}

impl Figures {
    fn of(e: &Evaluation) -> Self {
        Figures {
            yaw_span: e.figures.map(|f| f.yaw_span),
            yaw_span_deg: e.figures.map(|f| f.yaw_span.to_degrees()),
            yaw_rms: e.figures.map(|f| f.yaw_rms),
            yaw_rms_deg: e.figures.map(|f| f.yaw_rms.to_degrees()),
            worst_condition: e.figures.map(|f| f.worst_condition),
            reachable: e.figures.map(|f| f.reachable),
            violations: e.violations.iter().map(ToString::to_string).collect(),
        }
    }
}

/// A free parameter's start and designed value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Change {
    /// Its name, as `axisym design --free` spells it (`a13`, `px31`).
    pub name: String,
    /// The start value.
    pub start: f64,
    /// The designed value.
    pub value: f64,
}

/// The designed layout.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// `improved`, `no-improvement` or `insensitive`.
    pub outcome: &'static str,
    /// Whether the result meets every constraint.
    pub feasible: bool,
    /// The start layout's figures.
    pub before: Figures,
    /// The result's.
    pub after: Figures,
    /// The free parameters.
    pub changes: Vec<Change>,
    /// Evaluations used.
    pub evaluations: usize,
    /// Time of the search (s).
    pub seconds: f64,
    /// The designed robot file.
    pub robot_file: String,
}

/// `POST /api/design`.
///
/// # Errors
///
/// [`ApiError::BadParameter`] for a bad number, `r0 ≥ r1`, evaluations
/// out of 1 to [`MAX_DESIGN_EVALUATIONS`]; [`ApiError::RobotFile`] for a
/// problem the design cannot run (its message).
pub fn design(robot: &Robot, params: &Params) -> Result<Design, ApiError> {
    let m = &robot.manipulator;
    let home = m.home().tcp;
    let r_home = home[0].hypot(home[1]);
    let r0 = params.optional_number("r0")?.unwrap_or(0.7 * r_home);
    let r1 = params.optional_number("r1")?.unwrap_or(1.3 * r_home);
    let z = params.optional_number("z")?.unwrap_or(home[2]);
    if !(0.0 <= r0 && r0 < r1) {
        return Err(ApiError::parameter(
            "r0",
            format!("the range {r0}..{r1} m is empty or below 0"),
        ));
    }
    let evaluations = params.count(
        "evaluations",
        (1, MAX_DESIGN_EVALUATIONS),
        DEFAULT_DESIGN_EVALUATIONS,
        "evaluations",
    )?;
    let start = std::time::Instant::now();
    let problem = DesignProblem::new(m.clone(), Region::sweep(r0, r1, z));
    let optimiser = Optimiser {
        evaluations,
        ..Optimiser::default()
    };
    let result = problem
        .solve(&optimiser)
        .map_err(|e| ApiError::RobotFile(format!("the design cannot run: {e}")))?;
    let changes = result
        .parameters
        .iter()
        .zip(result.start.iter().zip(&result.values))
        .map(|(p, (&start, &value))| Change {
            name: p.id.to_string(),
            start,
            value,
        })
        .collect();
    Ok(Design {
        outcome: match result.outcome {
            Outcome::Improved => "improved",
            Outcome::NoImprovement => "no-improvement",
            Outcome::Insensitive => "insensitive",
            _ => "other",
        },
        feasible: result.feasible(),
        before: Figures::of(&result.before),
        after: Figures::of(&result.after),
        changes,
        evaluations: result.evaluations,
        seconds: start.elapsed().as_secs_f64(),
        robot_file: robot_file::to_toml(&result.spec),
    })
}
