//! What a design minimises and what it must satisfy, and the evaluation of
//! a candidate over the task region.
//!
//! A candidate is evaluated the way the robot moves: each path of the
//! region is solved by continuation ([`crate::ik::PathIk`], semi-numerical
//! on home's branch), and every pose is analysed
//! ([`crate::analysis::analyze_configuration`]) for the condition number of
//! the IK Jacobian and checked against the `[limits]`.
//!
//! The parasitic yaw is `φ_p = φ − atan2(y, x) − φ_m` (eq. 13). Its span
//! (max − min) does not depend on `φ_m`; for its RMS `φ_m` is taken as the
//! mean of `φ − atan2(y, x)` over the region, so the RMS measures the
//! variation over the task, not an offset.

use crate::analysis::{self, workspace::check_limits, Configuration};
use crate::ik::PathIk;
use crate::{Limits, Manipulator};
use std::fmt;

/// One figure of a candidate over the region.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Figure {
    /// Span of `φ_p`, max − min (rad): minimised.
    YawSpan,
    /// RMS of `φ_p` about its mean over the region (rad): minimised.
    YawRms,
    /// Worst condition number of `∂q/∂(x, y, z)`: minimised.
    Condition,
    /// Global conditioning index, the mean of 1/cond over the region
    /// (Gosselin & Angeles), in (0, 1]: maximised.
    Gci,
    /// Fraction of the region's poses solved on home's branch: maximised.
    Reachable,
}

impl Figure {
    /// The command line's name: `yaw-span`, `yaw-rms`, `condition`, `gci`,
    /// `reachable`.
    ///
    /// ```
    /// use axisym::design::Figure;
    /// assert_eq!("gci".parse::<Figure>().unwrap(), Figure::Gci);
    /// assert_eq!(Figure::YawSpan.name(), "yaw-span");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Figure::YawSpan => "yaw-span",
            Figure::YawRms => "yaw-rms",
            Figure::Condition => "condition",
            Figure::Gci => "gci",
            Figure::Reachable => "reachable",
        }
    }

    /// Every figure.
    pub const ALL: [Figure; 5] = [
        Figure::YawSpan,
        Figure::YawRms,
        Figure::Condition,
        Figure::Gci,
        Figure::Reachable,
    ];

    /// The term this figure adds to a cost that is minimised: the value, or
    /// 1 − value for the figures that are maximised.
    pub fn cost(self, f: &Figures) -> f64 {
        match self {
            Figure::YawSpan => f.yaw_span,
            Figure::YawRms => f.yaw_rms,
            Figure::Condition => f.worst_condition,
            Figure::Gci => 1.0 - f.gci,
            Figure::Reachable => 1.0 - f.reachable,
        }
    }
}

impl std::str::FromStr for Figure {
    type Err = super::error::DesignError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Figure::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| super::error::DesignError::BadObjective {
                name: s.to_string(),
            })
    }
}

impl fmt::Display for Figure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What is minimised: one figure (the others constrained by
/// [`Constraints`]), or a weighted sum of the figures' cost terms
/// ([`Figure::cost`]).
///
/// ```
/// use axisym::design::{Figure, Objective};
/// let o = Objective::Weighted(vec![(Figure::YawSpan, 1.0), (Figure::Gci, 0.5)]);
/// assert_eq!(o.to_string(), "1·yaw-span + 0.5·gci");
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Objective {
    /// One figure.
    Single(Figure),
    /// `Σ w · cost term`.
    Weighted(Vec<(Figure, f64)>),
}

impl Default for Objective {
    fn default() -> Self {
        Objective::Single(Figure::YawSpan)
    }
}

impl Objective {
    /// The value minimised for a candidate's figures.
    pub fn cost(&self, f: &Figures) -> f64 {
        match self {
            Objective::Single(figure) => figure.cost(f),
            Objective::Weighted(terms) => terms.iter().map(|(fig, w)| w * fig.cost(f)).sum(),
        }
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Objective::Single(figure) => write!(f, "{figure}"),
            Objective::Weighted(terms) => {
                let parts: Vec<String> =
                    terms.iter().map(|(fig, w)| format!("{w}·{fig}")).collect();
                f.write_str(&parts.join(" + "))
            }
        }
    }
}

/// What every accepted candidate must satisfy, besides being a valid
/// manipulator that solves every pose of the region on home's branch.
///
/// ```
/// let c = axisym::design::Constraints::default();
/// assert_eq!(c.max_condition, Some(100.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraints {
    /// Largest allowed condition number at any pose (default 100).
    pub max_condition: Option<f64>,
    /// The limits to respect at every pose (default: the start robot's
    /// `[limits]`; written into the result).
    pub limits: Limits,
    /// The margin the limits must hold by: metres for the column, the same
    /// number in radians for the joint cone (default 0).
    pub limit_margin: f64,
}

impl Default for Constraints {
    fn default() -> Self {
        Constraints {
            max_condition: Some(100.0),
            limits: Limits::default(),
            limit_margin: 0.0,
        }
    }
}

/// The figures of a candidate over the region (over the poses it solves).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// Span of `φ_p` (rad).
    pub yaw_span: f64,
    /// RMS of `φ_p` about its mean (rad).
    pub yaw_rms: f64,
    /// Worst condition number.
    pub worst_condition: f64,
    /// Best condition number.
    pub best_condition: f64,
    /// Mean of 1/cond.
    pub gci: f64,
    /// Fraction of poses solved.
    pub reachable: f64,
    /// Smallest column margin (m), when a column is set.
    pub column_margin: Option<f64>,
    /// Smallest joint-cone margin (rad), when a cone is set.
    pub cone_margin: Option<f64>,
}

impl Figures {
    /// The value of one figure.
    pub fn get(&self, figure: Figure) -> f64 {
        match figure {
            Figure::YawSpan => self.yaw_span,
            Figure::YawRms => self.yaw_rms,
            Figure::Condition => self.worst_condition,
            Figure::Gci => self.gci,
            Figure::Reachable => self.reachable,
        }
    }
}

/// A constraint a candidate violates.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Violation {
    /// The description is not a valid manipulator.
    Invalid {
        /// The model's error message.
        reason: String,
    },
    /// Poses of the region are not solved on home's branch.
    Unsolved {
        /// How many.
        count: usize,
        /// Of how many.
        of: usize,
        /// The first one.
        tcp: [f64; 3],
        /// Its status (`unreachable`, `singular`, …).
        status: &'static str,
    },
    /// The condition number exceeds the maximum.
    Condition {
        /// The worst one.
        worst: f64,
        /// The maximum.
        max: f64,
        /// Where.
        tcp: [f64; 3],
    },
    /// A link comes closer to the base column than the margin allows.
    Column {
        /// Smallest margin (m), negative inside the column.
        margin: f64,
        /// Required margin (m).
        required: f64,
    },
    /// A link leaves its joint cone (less the margin).
    JointCone {
        /// Smallest margin (rad).
        margin: f64,
        /// Required margin (rad).
        required: f64,
    },
}

impl Violation {
    /// How badly, dimensionless, > 0: what an infeasible candidate's cost
    /// grows with, so the search moves towards feasibility.
    fn amount(&self) -> f64 {
        match self {
            Violation::Invalid { .. } => 10.0,
            Violation::Unsolved { count, of, .. } => 1.0 + *count as f64 / (*of).max(1) as f64,
            Violation::Condition { worst, max, .. } => (worst / max - 1.0).clamp(0.0, 1e3) / 1e3,
            Violation::Column { margin, required } | Violation::JointCone { margin, required } => {
                (required - margin).clamp(0.0, 1e3)
            }
        }
    }
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Violation::Invalid { reason } => write!(f, "not a valid manipulator: {reason}"),
            Violation::Unsolved {
                count,
                of,
                tcp,
                status,
            } => write!(
                f,
                "{count} of {of} poses not solved on home's branch, the first at r = {:.4} m, z = {:.4} m ({status})",
                tcp[0], tcp[2]
            ),
            Violation::Condition { worst, max, tcp } => write!(
                f,
                "condition number {worst:.4} above the maximum {max} at r = {:.4} m, z = {:.4} m",
                tcp[0], tcp[2]
            ),
            Violation::Column { margin, required } => write!(
                f,
                "a link comes within {margin:.4} m of the base column, margin required {required} m"
            ),
            Violation::JointCone { margin, required } => write!(
                f,
                "a link is within {margin:.4} rad of its joint cone's edge, margin required {required} rad"
            ),
        }
    }
}

/// A candidate's figures and violated constraints.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    /// The figures over the poses solved (`None` for an invalid manipulator
    /// or when no pose is solved).
    pub figures: Option<Figures>,
    /// What it violates; empty when feasible.
    pub violations: Vec<Violation>,
}

/// Added to the cost of every infeasible candidate: any feasible one is
/// better.
pub const INFEASIBLE: f64 = 1e9;

impl Evaluation {
    /// An invalid description.
    pub fn invalid(reason: String) -> Self {
        Evaluation {
            figures: None,
            violations: vec![Violation::Invalid { reason }],
        }
    }

    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty() && self.figures.is_some()
    }

    /// The cost minimised: the objective for a feasible candidate (capped
    /// below [`INFEASIBLE`]), else [`INFEASIBLE`] plus the violations'
    /// amounts. Always finite.
    pub fn cost(&self, objective: &Objective) -> f64 {
        let value = self.figures.map(|f| objective.cost(&f));
        match value {
            Some(v) if self.violations.is_empty() && v.is_finite() => v.min(0.5 * INFEASIBLE),
            _ => {
                let amount: f64 = self.violations.iter().map(Violation::amount).sum();
                INFEASIBLE * (1.0 + amount.min(1e3))
            }
        }
    }
}

/// Evaluates a manipulator over the region's paths.
///
/// ```
/// use axisym::design::{objective::evaluate, Constraints, Region};
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let paths = Region::sweep(0.6, 1.9, 0.0).paths().unwrap();
/// let e = evaluate(&m, &paths, &Constraints::default());
/// let f = e.figures.unwrap();
/// assert!(e.feasible() && f.reachable == 1.0 && f.yaw_span > 0.1);
/// ```
pub fn evaluate(m: &Manipulator, paths: &[Vec<[f64; 3]>], constraints: &Constraints) -> Evaluation {
    let home = m.home();
    let offset = home.phi - home.tcp[1].atan2(home.tcp[0]);
    let (mut n, mut solved) = (0usize, 0usize);
    let mut unsolved: Option<([f64; 3], &'static str)> = None;
    let mut unsolved_count = 0usize;
    let (mut lo, mut hi, mut sum, mut sum2) = (f64::INFINITY, f64::NEG_INFINITY, 0.0, 0.0);
    let (mut worst, mut best, mut inv) = (0.0_f64, f64::INFINITY, 0.0);
    let mut worst_at = [0.0; 3];
    let (mut column, mut cone): (Option<f64>, Option<f64>) = (None, None);
    for path in paths {
        let mut ik = PathIk::new(m);
        let mut previous: Option<f64> = None;
        for &tcp in path {
            n += 1;
            let analysed = ik
                .solve(tcp)
                .map_err(|e| e.status())
                .and_then(|sol| {
                    analysis::analyze_configuration(m, &Configuration::new(tcp, sol))
                        .map_err(|e| e.status())
                })
                .and_then(|a| {
                    if a.conditioning.condition.is_finite() {
                        Ok(a)
                    } else {
                        Err("singular")
                    }
                });
            let a = match analysed {
                Ok(a) => a,
                Err(status) => {
                    unsolved_count += 1;
                    unsolved.get_or_insert((tcp, status));
                    previous = None;
                    ik.reset();
                    continue;
                }
            };
            let c = a.configuration;
            solved += 1;
            // φ − atan2(y, x), continued along the path from home's offset
            let raw = c.phi - tcp[1].atan2(tcp[0]);
            let psi = match previous {
                Some(p) => p + crate::arm::wrap(raw - p),
                None => offset + crate::arm::wrap(raw - offset),
            };
            previous = Some(psi);
            lo = lo.min(psi);
            hi = hi.max(psi);
            sum += psi;
            sum2 += psi * psi;
            let cond = a.conditioning.condition;
            if cond > worst {
                worst = cond;
                worst_at = tcp;
            }
            best = best.min(cond);
            inv += 1.0 / cond;
            if !constraints.limits.is_unlimited() {
                let check = check_limits(m, &c, &constraints.limits);
                if let Some(margin) = check.column {
                    column = Some(column.map_or(margin.margin, |v| v.min(margin.margin)));
                }
                if let Some(margin) = check.joint_cone {
                    cone = Some(cone.map_or(margin.margin, |v| v.min(margin.margin)));
                }
            }
        }
    }
    let mut violations = Vec::new();
    if let Some((tcp, status)) = unsolved {
        violations.push(Violation::Unsolved {
            count: unsolved_count,
            of: n,
            tcp,
            status,
        });
    }
    if solved == 0 {
        return Evaluation {
            figures: None,
            violations,
        };
    }
    let k = solved as f64;
    let mean = sum / k;
    let figures = Figures {
        yaw_span: hi - lo,
        yaw_rms: (sum2 / k - mean * mean).max(0.0).sqrt(),
        worst_condition: worst,
        best_condition: best,
        gci: inv / k,
        reachable: k / n as f64,
        column_margin: column,
        cone_margin: cone,
    };
    if let Some(max) = constraints.max_condition {
        if !(worst <= max) {
            violations.push(Violation::Condition {
                worst,
                max,
                tcp: worst_at,
            });
        }
    }
    let required = constraints.limit_margin;
    if let Some(margin) = column.filter(|&m| !(m >= required)) {
        violations.push(Violation::Column { margin, required });
    }
    if let Some(margin) = cone.filter(|&m| !(m >= required)) {
        violations.push(Violation::JointCone { margin, required });
    }
    Evaluation {
        figures: Some(figures),
        violations,
    }
}
