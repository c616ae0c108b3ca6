//! Design synthesis: choose the joint layout of a manipulator for least
//! parasitic yaw (or best conditioning) over a task region (paper §VI and
//! its refs. \[5\], \[7\], \[8\]).
//!
//! A [`DesignProblem`] is a start manipulator, free parameters with bounds
//! ([`parameters`]), properties to keep ([`Keep`]), a task region
//! ([`Region`]), an objective and constraints ([`objective`]). The home pose
//! stays fixed and every link length follows from it, so every candidate is
//! assembled at home; one that fails validation is infeasible, never a
//! panic. The search ([`optimise`]) is a multi-start Nelder–Mead (argmin)
//! with a bounded number of evaluations, in parallel and deterministic for a
//! seed whatever the number of threads.
//!
//! | module | concept |
//! |---|---|
//! | [`parameters`] | free parameters by name, bounds, kept properties, the parametrisation that keeps home fixed |
//! | [`region`] | a radial sweep, or an (r, z) box on a grid |
//! | [`objective`] | yaw span, yaw RMS, worst condition number, GCI, reachable fraction; constraints; the evaluation of a candidate |
//! | [`optimise`] | multi-start Nelder–Mead, fixed budget, deterministic |
//!
//! ```
//! use axisym::design::{DesignProblem, Optimiser, Region};
//! let m = axisym::presets::get("symmetric-parallel").unwrap();
//! let problem = DesignProblem::new(m, Region::sweep(0.6, 1.9, 0.0));
//! let result = problem.solve(&Optimiser { evaluations: 120, ..Default::default() })?;
//! let (before, after) = (result.before.figures.unwrap(), result.after.figures.unwrap());
//! assert!(result.feasible() && after.yaw_span < before.yaw_span);
//! let text = axisym::robot_file::to_toml(&result.spec); // a robot file
//! assert!(axisym::robot_file::parse(&text).is_ok());
//! # Ok::<(), axisym::design::DesignError>(())
//! ```

mod error;
mod names;
pub mod objective;
pub mod optimise;
pub mod parameters;
pub mod region;

pub use error::DesignError;
pub use names::{Field, Keep, ParameterId};
pub use objective::{Constraints, Evaluation, Figure, Figures, Objective, Violation};
pub use optimise::Optimiser;
pub use parameters::Parameter;
pub use region::Region;

use crate::{Manipulator, ManipulatorSpec};
use parameters::Parametrisation;

/// A design problem: what to change, where the robot must work, what to
/// minimise and what must hold.
#[derive(Debug, Clone)]
pub struct DesignProblem {
    /// The start manipulator: its layout is the first candidate.
    pub base: Manipulator,
    /// The task region.
    pub region: Region,
    /// The free parameters; `None`: [`parameters::default_parameters`].
    pub parameters: Option<Vec<Parameter>>,
    /// Properties of the coupled arm to keep.
    pub keep: Vec<Keep>,
    /// What is minimised.
    pub objective: Objective,
    /// What must hold.
    pub constraints: Constraints,
}

/// The outcome of a design run.
#[derive(Debug, Clone)]
pub struct DesignResult {
    /// The best candidate, named `<start>-designed`, its description saying
    /// how it was obtained, with the constraints' limits.
    pub spec: ManipulatorSpec,
    /// The same, validated.
    pub manipulator: Manipulator,
    /// The start manipulator's evaluation.
    pub before: Evaluation,
    /// The best candidate's evaluation.
    pub after: Evaluation,
    /// The free parameters.
    pub parameters: Vec<Parameter>,
    /// Their start values.
    pub start: Vec<f64>,
    /// Their best values.
    pub values: Vec<f64>,
    /// Evaluations used.
    pub evaluations: usize,
}

impl DesignResult {
    /// Whether the best candidate satisfies every constraint.
    pub fn feasible(&self) -> bool {
        self.after.feasible()
    }
}

impl DesignProblem {
    /// A problem with the default free parameters, no kept property, least
    /// yaw span, and the default constraints with the base's `[limits]`.
    pub fn new(base: Manipulator, region: Region) -> Self {
        let constraints = Constraints {
            limits: base.spec().limits,
            ..Constraints::default()
        };
        DesignProblem {
            base,
            region,
            parameters: None,
            keep: Vec::new(),
            objective: Objective::default(),
            constraints,
        }
    }

    /// The free parameters: the given ones or the defaults.
    pub fn free_parameters(&self) -> Vec<Parameter> {
        self.parameters.clone().unwrap_or_else(|| {
            parameters::default_parameters(&self.base, &self.keep, self.region.spans_heights())
        })
    }

    /// Evaluates a description over the region with the constraints.
    pub fn evaluate(&self, spec: ManipulatorSpec, paths: &[Vec<[f64; 3]>]) -> Evaluation {
        match Manipulator::new(spec) {
            Ok(m) => {
                let mut e = objective::evaluate(&m, paths, &self.constraints);
                for keep in &self.keep {
                    if let Err(why) = m.applicability().applies(keep.method()) {
                        e.violations.push(Violation::Invalid {
                            reason: format!("`{keep}` lost: {why}"),
                        });
                    }
                }
                e
            }
            Err(e) => Evaluation::invalid(e.to_string()),
        }
    }

    /// Runs the search.
    ///
    /// # Errors
    ///
    /// A [`DesignError`] for a problem that cannot be run (bad region,
    /// parameters, bounds, kept properties, constraints or budget). A
    /// problem whose constraints no candidate meets is not an error: the
    /// result is then not [`feasible`](DesignResult::feasible) and says what
    /// its best candidate violates.
    pub fn solve(&self, optimiser: &Optimiser) -> Result<DesignResult, DesignError> {
        self.solve_with_progress(optimiser, &|| {})
    }

    /// As [`solve`](Self::solve), calling `progress` after each evaluation
    /// (from the worker threads).
    ///
    /// # Errors
    ///
    /// As [`solve`](Self::solve).
    pub fn solve_with_progress(
        &self,
        optimiser: &Optimiser,
        progress: &(dyn Fn() + Sync),
    ) -> Result<DesignResult, DesignError> {
        if optimiser.evaluations == 0 {
            return Err(DesignError::NoEvaluations);
        }
        if let Some(max) = self.constraints.max_condition {
            if !(max.is_finite() && max > 0.0) {
                return Err(DesignError::BadConstraint {
                    what: format!("the maximum condition number must be positive, it is {max}"),
                });
            }
        }
        if !(self.constraints.limit_margin.is_finite()) {
            return Err(DesignError::BadConstraint {
                what: "the limit margin must be finite".into(),
            });
        }
        let paths = self.region.paths()?;
        self.check_reach(&paths)?;
        let free = self.free_parameters();
        if free.is_empty() {
            return Err(DesignError::NoParameters);
        }
        let param = Parametrisation::new(&self.base, free, &self.keep)?;
        let with_limits = |mut spec: ManipulatorSpec| {
            spec.limits = self.constraints.limits;
            spec
        };
        let start_spec = with_limits(self.base.spec().clone());
        Manipulator::new(start_spec.clone()).map_err(DesignError::InvalidStart)?;
        let before = self.evaluate(start_spec, &paths);

        let eval = |x: &[f64]| {
            let (clamped, outside) = param.clamp(x);
            let e = match param.candidate(&clamped) {
                Some(spec) => self.evaluate(with_limits(spec), &paths),
                None => {
                    Evaluation::invalid("a link length shorter than its horizontal span".into())
                }
            };
            let mut cost = e.cost(&self.objective);
            if outside > 0.0 {
                cost += objective::INFEASIBLE * (1.0 + outside);
            }
            (clamped, cost, e)
        };
        let lower: Vec<f64> = param.parameters().iter().map(|p| p.lower).collect();
        let upper: Vec<f64> = param.parameters().iter().map(|p| p.upper).collect();
        let (best, used) =
            optimise::search(param.start(), &lower, &upper, optimiser, &eval, progress);
        let mut spec = param
            .candidate(&best.x)
            .map(with_limits)
            .unwrap_or_else(|| with_limits(self.base.spec().clone()));
        spec.name = format!("{}-designed", self.base.name());
        spec.description = self.describe(&param, optimiser, used, &before, &best.evaluation);
        let manipulator = Manipulator::new(spec.clone()).map_err(DesignError::InvalidStart)?;
        Ok(DesignResult {
            spec,
            manipulator,
            before,
            after: best.evaluation,
            parameters: param.parameters().to_vec(),
            start: param.start().to_vec(),
            values: best.x,
            evaluations: used,
        })
    }

    /// A pose the start manipulator cannot reach at all is a region error.
    fn check_reach(&self, paths: &[Vec<[f64; 3]>]) -> Result<(), DesignError> {
        for path in paths {
            let mut ik = crate::ik::PathIk::new(&self.base);
            for &tcp in path {
                if let Err(reason) = ik.solve(tcp) {
                    if reason.status() == "unreachable" {
                        return Err(DesignError::RegionOutsideReach {
                            robot: self.base.name().to_string(),
                            tcp,
                            reason,
                        });
                    }
                }
            }
        }
        Ok(())
    }

    fn describe(
        &self,
        param: &Parametrisation,
        optimiser: &Optimiser,
        used: usize,
        before: &Evaluation,
        after: &Evaluation,
    ) -> String {
        let names: Vec<String> = param
            .parameters()
            .iter()
            .map(|p| p.id.to_string())
            .collect();
        let keep: Vec<&str> = self.keep.iter().map(|k| k.name()).collect();
        let span = |e: &Evaluation| {
            e.figures.map_or("-".to_string(), |f| {
                format!("{:.2}°", f.yaw_span.to_degrees())
            })
        };
        format!(
            "Designed by axisym's design module (`axisym design`) from `{}`: least {} over {}, \
             home fixed, link lengths from home; free: {}; kept: {}; constraints: max condition {}, \
             every pose solved on home's branch; multi-start Nelder–Mead, {} evaluations, {} starts, \
             seed {}. Yaw span {} before, {} after.",
            self.base.name(),
            self.objective,
            self.region,
            names.join(", "),
            if keep.is_empty() {
                "none".to_string()
            } else {
                keep.join(", ")
            },
            self.constraints
                .max_condition
                .map_or("none".to_string(), |c| c.to_string()),
            used,
            optimiser.start_count(),
            optimiser.seed,
            span(before),
            span(after),
        )
    }
}
