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

/// An improvement of the objective smaller than this times its value (or
/// than this, near 0) is none: the start is kept.
pub const IMPROVEMENT: f64 = 1e-6;

/// A change of the objective at most this times its value (or this, near
/// 0) when a free parameter moves by a hundredth of its range is no
/// dependence on it.
pub const INSENSITIVE: f64 = 1e-9;

/// What a design run did with the start layout.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Outcome {
    /// The best candidate improves the objective (by more than
    /// [`IMPROVEMENT`]): it is the result.
    Improved,
    /// No candidate improves the objective on the start: the start layout
    /// is the result, unchanged.
    NoImprovement,
    /// The objective does not depend on any free parameter (with the kept
    /// properties): moving them could only change other figures, so the
    /// start layout is the result and no search is run.
    Insensitive,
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
    /// Whether the result improves on the start, and if not, why.
    pub outcome: Outcome,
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
        let start_cost = before.cost(&self.objective);
        let insensitive = self.insensitive(&before, param.start(), &lower, &upper, &eval);
        let (best, used, outcome) = if insensitive {
            let best = optimise::Best {
                x: param.start().to_vec(),
                cost: start_cost,
                evaluation: before.clone(),
            };
            (best, 0, Outcome::Insensitive)
        } else {
            let (best, used) =
                optimise::search(param.start(), &lower, &upper, optimiser, &eval, progress);
            let margin = IMPROVEMENT * start_cost.abs().max(1.0);
            if best.cost < start_cost - margin {
                (best, used, Outcome::Improved)
            } else {
                let best = optimise::Best {
                    x: param.start().to_vec(),
                    cost: start_cost,
                    evaluation: before.clone(),
                };
                (best, used, Outcome::NoImprovement)
            }
        };
        let mut spec = match outcome {
            Outcome::Improved => param.candidate(&best.x).map(with_limits),
            _ => None,
        }
        .unwrap_or_else(|| with_limits(self.base.spec().clone()));
        spec.name = format!("{}-designed", self.base.name());
        spec.description = self.describe(&param, optimiser, used, &before, &best.evaluation);
        match outcome {
            Outcome::Improved => {}
            Outcome::NoImprovement => spec.description.push_str(
                " No candidate improved the objective: this is the start layout, unchanged.",
            ),
            Outcome::Insensitive => spec.description.push_str(
                " The objective does not depend on any free parameter: this is the start \
                 layout, unchanged, and no search was run.",
            ),
        }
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
            outcome,
        })
    }

    /// Whether the objective is independent of every free parameter: each
    /// moved by a hundredth of its range either way (inside its bounds)
    /// changes the objective by at most [`INSENSITIVE`] times its value, at
    /// every probe that evaluates (2 evaluations per parameter, not counted
    /// in the budget).
    fn insensitive<F>(
        &self,
        before: &Evaluation,
        start: &[f64],
        lower: &[f64],
        upper: &[f64],
        eval: &F,
    ) -> bool
    where
        F: Fn(&[f64]) -> (Vec<f64>, f64, Evaluation) + Sync,
    {
        let Some(f0) = before.figures else {
            return false;
        };
        let v0 = self.objective.cost(&f0);
        let tol = INSENSITIVE * v0.abs().max(1.0);
        let mut probed = 0;
        for i in 0..start.len() {
            let h = 0.01 * (upper[i] - lower[i]);
            if !(h > 0.0) {
                continue;
            }
            for x_i in [start[i] - h, start[i] + h] {
                if !(x_i >= lower[i] && x_i <= upper[i]) {
                    continue;
                }
                let mut x = start.to_vec();
                x[i] = x_i;
                let (_, _, e) = eval(&x);
                let Some(f) = e.figures else {
                    continue;
                };
                probed += 1;
                if !((self.objective.cost(&f) - v0).abs() <= tol) {
                    return false;
                }
            }
        }
        probed > 0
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
