//! The accelerations the jerk-limited timing starts from.
//!
//! The jerk pass smooths the second-order optimum by a moving average of
//! width `max_k a_k/j_k` ([`super::time_law`]), which costs that width.
//! With the accelerations scaled by `α ≤ 1`, the second-order optimum
//! `T₂(α)` is longer but the window needed is `α max_k a_k/j_k`: on a
//! short move with a low jerk limit the window, not the path, would be the
//! cost (a 0.1 m line at 20 rad/s² and 1 rad/s³ would take a 20 s
//! window), and a small `α` wins it back. One joint's rest-to-rest move
//! shows the trade: `T₂(α) = 2√(d/(αa))` and the window `αa/j` give
//! `3 (d/j)^⅓` at their best, within 6 % of the 7-segment optimum
//! `(32 d/j)^⅓` before the jerk passes.
//!
//! [`choose`] minimises the planned duration `T₂(α) + α w` over `α`, each
//! `T₂(α)` a TOPP-RA with the accelerations scaled, by a walk in `log α`
//! from the minimiser of an estimate in which only the time bound by the
//! accelerations lengthens, as `1/√α` (exact where no velocity limit
//! binds: scaling time by `c` scales every acceleration term, `q' s̈` and
//! `q'' ṡ²`, by `1/c²`), then one parabolic step through the best three.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Ratio between the walk's steps in `α`.
const STEP: f64 = 0.7;
/// The walk's steps at most, each one second-order timing.
const MAX_STEPS: usize = 16;
/// The smallest `α` tried: below it a plan would not fit in any sample
/// count anyway (`T₂(α) ≥ T₂(1)/√α` when no velocity limit binds only;
/// this is a floor for the arithmetic, not a bound of the method).
const MIN_SCALE: f64 = 1e-12;

/// The scale chosen, its second-order duration and what the timing gave.
#[derive(Debug)]
pub(crate) struct Choice<T> {
    /// `α`, in `(0, 1]`.
    pub scale: f64,
    /// `T₂(α)` (s).
    pub duration: f64,
    /// The timing at `α`.
    pub timed: T,
}

/// The `α ∈ (0, 1]` that minimises `T₂(α) + α window`, given
/// `T₂(1) = optimum` with its timing `at_one`, of which `accelerating`
/// (s) is bound by the accelerations, and `second_order(α)` the
/// second-order optimum and timing with the accelerations scaled by `α`.
///
/// Only the accelerating part lengthens with `α`, at most as `1/√α`: the
/// walk starts from the minimiser of `optimum + accelerating (1/√α − 1) +
/// α window`, and where that is `α = 1` no other timing is tried (a high
/// jerk limit costs no search).
pub(crate) fn choose<T, E>(
    optimum: f64,
    accelerating: f64,
    window: f64,
    at_one: T,
    second_order: impl FnMut(f64) -> Result<(f64, T), E>,
) -> Result<Choice<T>, E> {
    let mut search = Search {
        window,
        second_order,
        best: Choice {
            scale: 1.0,
            duration: optimum,
            timed: at_one,
        },
        one: optimum + window,
    };
    if !(window > 0.0) || !(optimum > 0.0) || !search.one.is_finite() {
        return Ok(search.best);
    }
    // the minimiser of the estimate T₂(1) + t_a (1/√α − 1) + α w
    let start = (accelerating.clamp(0.0, optimum) / (2.0 * window))
        .powf(2.0 / 3.0)
        .clamp(MIN_SCALE, 1.0)
        .ln();
    if start >= 0.0 {
        return Ok(search.best);
    }
    let here = (start, search.planned(start)?);
    let down = (step(start, -1.0), search.planned(step(start, -1.0))?);
    let (before, low, after) = if down.1 < here.1 {
        search.walk(here, down, -1.0)?
    } else {
        let up = (step(start, 1.0), search.planned(step(start, 1.0))?);
        if up.1 < here.1 {
            search.walk(here, up, 1.0)?
        } else {
            (Some(down), here, Some(up))
        }
    };
    // one parabolic step in log α through the bracket
    if let (Some(a), Some(c)) = (before, after) {
        if let Some(x) = parabola_minimum([a, low, c]) {
            if (x - low.0).abs() > 1e-3 {
                search.planned(x)?;
            }
        }
    }
    Ok(search.best)
}

/// The scale whose smoothing window spans the whole second-order timing,
/// from the scale `alpha` that [`choose`] found, if it is below 1: where
/// the accelerating and braking of a move abut, the moving average of
/// [`choose`]'s window ramps `s̈` from `+αa` to `−αa` in one window
/// (twice the jerk, which the jerk passes then take back), and a window as
/// long as the timing ramps every step in `s̈` at `αa/w` instead. For one
/// joint from rest to rest that is the 7-segment optimum itself: the
/// moving average of width `T₂` of the bang-bang law of half-length `T₂/2`
/// has the jerk `±j` in four phases of `T₂/2`. Under the upper bound
/// `T₂(α) = T₂(1)/√α` the window `αw` equals `T₂(α)` at `2^⅔` times
/// [`choose`]'s minimiser.
pub(crate) fn spanning(alpha: f64) -> Option<f64> {
    (alpha < 1.0).then(|| (alpha * 2.0_f64.powf(2.0 / 3.0)).min(1.0))
}

/// `log α` one step up (`+1`) or down (`-1`), within `[MIN_SCALE, 1]`.
fn step(x: f64, direction: f64) -> f64 {
    (x - direction * STEP.ln()).clamp(MIN_SCALE.ln(), 0.0)
}

/// The search's state: the best timing so far.
struct Search<T, F> {
    window: f64,
    second_order: F,
    best: Choice<T>,
    /// The planned duration at `α = 1`, known.
    one: f64,
}

impl<T, E, F: FnMut(f64) -> Result<(f64, T), E>> Search<T, F> {
    /// The planned duration `T₂(α) + α w` at `log α = x`, keeping the best.
    fn planned(&mut self, x: f64) -> Result<f64, E> {
        if x >= 0.0 {
            return Ok(self.one);
        }
        let alpha = x.exp();
        let (duration, timed) = (self.second_order)(alpha)?;
        let value = duration + alpha * self.window;
        if value < self.best.duration + self.best.scale * self.window {
            self.best = Choice {
                scale: alpha,
                duration,
                timed,
            };
        }
        Ok(value)
    }

    /// From `from` through the better `next`, onward in `direction` while
    /// the planned duration falls: the point before the lowest, the
    /// lowest, and the one after it (none at an end of the range).
    #[allow(clippy::type_complexity)]
    fn walk(
        &mut self,
        from: (f64, f64),
        next: (f64, f64),
        direction: f64,
    ) -> Result<(Option<(f64, f64)>, (f64, f64), Option<(f64, f64)>), E> {
        let (mut before, mut low) = (from, next);
        for _ in 0..MAX_STEPS {
            let x = step(low.0, direction);
            // at an end of the range: nothing further that way
            if (x - low.0).abs() < 1e-12 {
                break;
            }
            let point = (x, self.planned(x)?);
            if point.1 >= low.1 {
                return Ok((Some(before), low, Some(point)));
            }
            (before, low) = (low, point);
        }
        Ok((Some(before), low, None))
    }
}

/// The vertex of the parabola through three points, if it opens upward,
/// within their range.
fn parabola_minimum(p: [(f64, f64); 3]) -> Option<f64> {
    let [(x0, y0), (x1, y1), (x2, y2)] = p;
    let d01 = (y1 - y0) / (x1 - x0);
    let d12 = (y2 - y1) / (x2 - x1);
    let curvature = (d12 - d01) / (x2 - x0);
    if !(curvature > 0.0) {
        return None;
    }
    // y = y0 + d01 (x − x0) + curvature (x − x0)(x − x1)
    let x = 0.5 * (x0 + x1) - d01 / (2.0 * curvature);
    let (lo, hi) = (x0.min(x1).min(x2), x0.max(x1).max(x2));
    x.is_finite().then(|| x.clamp(lo, hi))
}

#[cfg(test)]
#[allow(clippy::float_cmp)] // exact values are what these tests check
mod tests {
    use super::choose;

    /// One joint from rest to rest over `d` under the acceleration `a`:
    /// `T₂(α) = 2√(d/(αa))`.
    fn triangle(d: f64, a: f64) -> impl Fn(f64) -> f64 {
        move |alpha| 2.0 * (d / (alpha * a)).sqrt()
    }

    #[test]
    fn a_low_jerk_limit_scales_the_acceleration_to_the_move() {
        // 0.1 rad, a = 20, j = 1: the window a/j is 20 s, the move's best
        // 3 (d/j)^⅓ = 1.392 s
        let t2 = triangle(0.1, 20.0);
        let mut calls = 0;
        let c = choose(t2(1.0), t2(1.0), 20.0, (), |alpha| {
            calls += 1;
            Ok::<_, ()>((t2(alpha), ()))
        })
        .unwrap();
        let best = 3.0 * 0.1_f64.cbrt();
        let got = c.duration + c.scale * 20.0;
        assert!(got < best * 1.001, "{got} against {best}");
        assert!(calls <= 4, "{calls} timings");
        assert_eq!(c.duration, t2(c.scale));
    }

    #[test]
    fn a_high_jerk_limit_keeps_the_given_accelerations() {
        // the window 30/600 against a 0.63 s move: α = 1, no timing tried
        let t2 = triangle(1.0, 10.0);
        let mut calls = 0;
        let c = choose(t2(1.0), t2(1.0), 0.05, (), |alpha| {
            calls += 1;
            Ok::<_, ()>((t2(alpha), ()))
        })
        .unwrap();
        assert_eq!(c.scale, 1.0);
        assert_eq!(calls, 0);
    }

    #[test]
    fn a_velocity_bound_move_walks_down_to_its_best() {
        // cruising at the velocity limit most of the way: T₂ flatter than
        // 1/√α, so the best α lies below the upper bound's minimiser
        let (d, v, a, w) = (2.0, 1.0, 10.0, 1.0);
        let t2 = move |alpha: f64| d / v + v / (alpha * a);
        // of the 2.1 s, 0.1 s accelerating and braking
        let c = choose(t2(1.0), v / a, w, (), |alpha| Ok::<_, ()>((t2(alpha), ()))).unwrap();
        // exact: d/v + v/(αa) + αw is least at α = √(v/(a w))
        let exact = (v / (a * w)).sqrt();
        let best = t2(exact) + exact * w;
        let got = c.duration + c.scale * w;
        assert!(
            got < best * 1.002,
            "{got} at {} against {best} at {exact}",
            c.scale
        );
    }

    #[test]
    fn errors_of_the_timing_pass_through() {
        let r = choose(1.0, 1.0, 10.0, (), |_| Err::<(f64, ()), _>("infeasible"));
        assert_eq!(r.unwrap_err(), "infeasible");
    }

    #[test]
    fn no_window_no_search() {
        let c = choose(1.0, 1.0, 0.0, 7, |_| -> Result<(f64, i32), ()> {
            unreachable!()
        })
        .unwrap();
        assert_eq!((c.scale, c.timed), (1.0, 7));
    }
}
