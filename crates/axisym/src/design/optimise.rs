//! The search: multi-start Nelder–Mead (argmin) within the bounds, with a
//! fixed budget of evaluations.
//!
//! The budget is split over a fixed number of starts. Start 0 is the start
//! manipulator itself, so the result is never worse than the input; the
//! others are the start perturbed by a quarter of each bound's width,
//! drawn from a generator seeded with the seed and the start's index. The
//! starts run in parallel (rayon), each on one thread from its own seed, and
//! their results are combined in start order (the lowest cost wins, the
//! earlier start on a tie): the result is the same for a seed whatever the
//! number of threads. When a start's simplex converges before its budget is
//! spent, it restarts from its best point with half the simplex.

use super::objective::Evaluation;
use argmin::core::{CostFunction, Error, Executor};
use argmin::solver::neldermead::NelderMead;
use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;
use std::cell::RefCell;

/// How the search runs.
///
/// ```
/// let o = axisym::design::Optimiser::default();
/// assert_eq!((o.evaluations, o.seed), (2000, 1));
/// assert_eq!(o.start_count(), 8);
/// assert_eq!(axisym::design::Optimiser { evaluations: 100, ..o }.start_count(), 1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Optimiser {
    /// The total number of candidate evaluations (at least 1).
    pub evaluations: usize,
    /// Seed of the start points.
    pub seed: u64,
    /// Number of starts; `None`: one per 200 evaluations, 1 to 8.
    pub starts: Option<usize>,
}

impl Default for Optimiser {
    fn default() -> Self {
        Optimiser {
            evaluations: 2000,
            seed: 1,
            starts: None,
        }
    }
}

impl Optimiser {
    /// The number of starts used.
    pub fn start_count(&self) -> usize {
        self.starts
            .unwrap_or(self.evaluations / 200)
            .clamp(1, 8)
            .min(self.evaluations.max(1))
    }
}

/// Evaluates a point: the values clamped into the bounds, the cost there
/// (plus a penalty when the point was outside), and the evaluation.
pub(crate) type EvalFn<'a> = dyn Fn(&[f64]) -> (Vec<f64>, f64, Evaluation) + Sync + 'a;

/// The best point of a search.
#[derive(Debug, Clone)]
pub(crate) struct Best {
    pub x: Vec<f64>,
    pub cost: f64,
    pub evaluation: Evaluation,
}

/// One start's bookkeeping: the budget and the best point seen.
struct Tracker<'f> {
    count: usize,
    budget: usize,
    best: Option<Best>,
    eval: &'f EvalFn<'f>,
    progress: &'f (dyn Fn() + Sync),
}

/// The cost function argmin sees; errors once the budget is spent, which
/// ends the run (the tracker keeps the best point).
struct Cost<'t, 'f> {
    tracker: &'t RefCell<Tracker<'f>>,
}

#[derive(Debug, thiserror::Error)]
#[error("the evaluation budget is spent")]
struct Spent;

impl CostFunction for Cost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, x: &Self::Param) -> Result<f64, Error> {
        let mut t = self.tracker.borrow_mut();
        if t.count >= t.budget {
            return Err(Error::new(Spent));
        }
        t.count += 1;
        let (clamped, cost_in_bounds, evaluation) = (t.eval)(x);
        (t.progress)();
        if t.best.as_ref().is_none_or(|b| cost_in_bounds < b.cost) {
            t.best = Some(Best {
                x: clamped,
                cost: cost_in_bounds,
                evaluation,
            });
        }
        Ok(cost_in_bounds)
    }
}

/// Runs the search. `eval(x)` returns the values clamped into the bounds,
/// the cost there (plus a penalty when `x` was outside), and the
/// evaluation; `widths` are the bounds' widths, `lower`/`upper` the bounds.
pub(crate) fn search(
    start: &[f64],
    lower: &[f64],
    upper: &[f64],
    optimiser: &Optimiser,
    eval: &EvalFn<'_>,
    progress: &(dyn Fn() + Sync),
) -> (Best, usize) {
    let starts = optimiser.start_count();
    let total = optimiser.evaluations.max(1);
    let results: Vec<(Best, usize)> = (0..starts)
        .into_par_iter()
        .map(|i| {
            let budget = total / starts + usize::from(i < total % starts);
            let x0 = if i == 0 {
                start.to_vec()
            } else {
                let mut rng = Xoshiro256PlusPlus::seed_from_u64(
                    optimiser.seed ^ (i as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15),
                );
                start
                    .iter()
                    .zip(lower.iter().zip(upper))
                    .map(|(&v, (&lo, &hi))| {
                        let w = 0.25 * (hi - lo);
                        (v + rng.random_range(-w..=w)).clamp(lo, hi)
                    })
                    .collect()
            };
            one_start(x0, lower, upper, budget, eval, progress)
        })
        .collect();
    let used = results.iter().map(|(_, n)| n).sum();
    let best = results
        .into_iter()
        .map(|(b, _)| b)
        .reduce(|a, b| if b.cost < a.cost { b } else { a });
    let best = best.unwrap_or_else(|| {
        let (x, cost, evaluation) = eval(start);
        Best {
            x,
            cost,
            evaluation,
        }
    });
    (best, used)
}

/// Nelder–Mead from `x0` until the budget is spent, restarting from the
/// best point with half the simplex whenever it converges.
fn one_start(
    x0: Vec<f64>,
    lower: &[f64],
    upper: &[f64],
    budget: usize,
    eval: &EvalFn<'_>,
    progress: &(dyn Fn() + Sync),
) -> (Best, usize) {
    let n = x0.len();
    let tracker = RefCell::new(Tracker {
        count: 0,
        budget,
        best: None,
        eval,
        progress,
    });
    let mut centre = x0;
    let mut step = 0.1;
    // a simplex needs n + 1 evaluations before the first step
    while budget - tracker.borrow().count > n + 1 && step > 1e-9 {
        let simplex = simplex(&centre, lower, upper, step);
        let Ok(solver) = NelderMead::new(simplex).with_sd_tolerance(1e-12) else {
            break;
        };
        let run = Executor::new(Cost { tracker: &tracker }, solver)
            .configure(|state| state.max_iters(budget as u64))
            .run();
        let finished = run.is_ok();
        match tracker.borrow().best.as_ref() {
            Some(b) => centre.clone_from(&b.x),
            None => break,
        }
        if !finished {
            break;
        }
        step *= 0.5;
    }
    let t = tracker.into_inner();
    let count = t.count;
    let best = t.best.unwrap_or_else(|| {
        let (x, cost, evaluation) = eval(&centre);
        Best {
            x,
            cost,
            evaluation,
        }
    });
    (best, count.max(1))
}

/// `x` and `x + step·width·e_k` for each k, turned inwards at an upper bound.
fn simplex(x: &[f64], lower: &[f64], upper: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut out = vec![x.to_vec()];
    for k in 0..x.len() {
        let mut v = x.to_vec();
        let d = step * (upper[k] - lower[k]);
        v[k] = if x[k] + d <= upper[k] {
            x[k] + d
        } else {
            x[k] - d
        };
        out.push(v);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rosenbrock(x: &[f64]) -> (Vec<f64>, f64, Evaluation) {
        let c = x.iter().map(|v| v.clamp(-2.0, 2.0)).collect::<Vec<_>>();
        let out: f64 = x.iter().zip(&c).map(|(a, b)| (a - b).abs()).sum();
        let f = (1.0 - c[0]).powi(2) + 100.0 * (c[1] - c[0] * c[0]).powi(2);
        let e = Evaluation {
            figures: None,
            violations: vec![],
        };
        (c, f + if out > 0.0 { 1e3 + out } else { 0.0 }, e)
    }

    #[test]
    fn finds_the_rosenbrock_minimum_within_the_budget_deterministically() {
        let o = Optimiser {
            evaluations: 1200,
            seed: 7,
            starts: Some(3),
        };
        let counted = std::sync::atomic::AtomicUsize::new(0);
        let progress = || {
            counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        };
        let run = |threads: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    search(
                        &[-1.2, 1.0],
                        &[-2.0, -2.0],
                        &[2.0, 2.0],
                        &o,
                        &rosenbrock,
                        &progress,
                    )
                })
        };
        let (a, used) = run(1);
        assert!(used <= 1200 && used > 1000, "{used}");
        assert!(a.cost < 1e-8, "{}", a.cost);
        let (b, _) = run(2);
        assert_eq!(a.x, b.x);
        assert_eq!(counted.load(std::sync::atomic::Ordering::Relaxed), 2 * used);
    }
}
