//! The time law `s(t)` of a timed stretch: from the optimal profile
//! (constant `s̈` on each grid interval, so `s(t)` is piecewise quadratic),
//! optionally smoothed by a moving average of width `w` (so that `s̈` is
//! continuous and `s⃛` bounded), and stretched uniformly in time by `λ ≥ 1`.
//!
//! The moving average is `s̃(t) = (1/w) ∫_{t−w}^{t} s(τ) dτ`, with `s` held
//! at rest before its start and after its end. It is exact in closed form:
//!
//! ```text
//! s̃ = (I(t) − I(t−w))/w,   ṡ̃ = (s(t) − s(t−w))/w,
//! s̈̃ = (ṡ(t) − ṡ(t−w))/w,   s⃛̃ = (s̈(t) − s̈(t−w))/w
//! ```
//!
//! (`I` the integral of `s`), starts and ends at rest with zero `s̈`, and
//! takes `w` longer. The uniform stretch `t → λ t` divides `ṡ` by `λ`, `s̈`
//! by `λ²` and `s⃛` by `λ³`.

use super::error::MotionError;
use super::topp::Profile;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use alloc::vec::Vec;

/// `s` and its time derivatives at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct PathState {
    pub s: f64,
    pub sd: f64,
    pub sdd: f64,
    /// `s⃛` (m/s³): zero on the unsmoothed law, whose `s̈` is piecewise
    /// constant.
    pub sddd: f64,
}

/// The piecewise-quadratic law of a [`Profile`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct TimeLaw {
    s: Vec<f64>,
    sd: Vec<f64>,
    u: Vec<f64>,
    t: Vec<f64>,
    integral: Vec<f64>,
    w: f64,
    stretch: f64,
}

impl TimeLaw {
    pub(crate) fn new(profile: &Profile) -> Result<TimeLaw, MotionError> {
        let n = profile.s.len();
        let sd: Vec<f64> = profile.x.iter().map(|x| x.max(0.0).sqrt()).collect();
        let mut t = Vec::with_capacity(n);
        let mut integral = Vec::with_capacity(n);
        t.push(0.0);
        integral.push(0.0);
        for i in 0..n - 1 {
            let delta = profile.s[i + 1] - profile.s[i];
            let speed = sd[i] + sd[i + 1];
            if !(speed > 0.0) {
                return Err(MotionError::Infeasible { s: profile.s[i] });
            }
            let dt = 2.0 * delta / speed;
            let u = profile.u[i];
            let area = profile.s[i] * dt + sd[i] * dt * dt / 2.0 + u * dt * dt * dt / 6.0;
            t.push(t[i] + dt);
            integral.push(integral[i] + area);
        }
        Ok(TimeLaw {
            s: profile.s.clone(),
            sd,
            u: profile.u.clone(),
            t,
            integral,
            w: 0.0,
            stretch: 1.0,
        })
    }

    /// The same law smoothed by a moving average of width `w` (s).
    pub(crate) fn smoothed(mut self, w: f64) -> TimeLaw {
        self.w = w.max(0.0);
        self
    }

    /// The same law stretched by `λ` (on top of any earlier stretch).
    pub(crate) fn stretched(mut self, lambda: f64) -> TimeLaw {
        self.stretch *= lambda;
        self
    }

    /// The optimal (unsmoothed, unstretched) duration.
    pub(crate) fn optimal_duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// The duration of the law as it is.
    pub(crate) fn duration(&self) -> f64 {
        (self.optimal_duration() + self.w) * self.stretch
    }

    pub(crate) fn stretch(&self) -> f64 {
        self.stretch
    }

    /// The window (s) of the smoothing, 0 for none.
    pub(crate) fn window(&self) -> f64 {
        self.w
    }

    /// `(s, ṡ, s̈, ∫s)` of the unsmoothed law at `t` (held at rest outside).
    fn raw(&self, t: f64) -> (f64, f64, f64, f64) {
        let end = self.optimal_duration();
        let last = self.s.len() - 1;
        if t <= 0.0 {
            return (self.s[0], 0.0, 0.0, self.s[0] * t);
        }
        if t >= end {
            return (
                self.s[last],
                0.0,
                0.0,
                self.integral[last] + self.s[last] * (t - end),
            );
        }
        let i = self
            .t
            .partition_point(|ti| *ti <= t)
            .saturating_sub(1)
            .min(last - 1);
        let tau = t - self.t[i];
        let (v, u) = (self.sd[i], self.u[i]);
        let s = (self.s[i] + v * tau + 0.5 * u * tau * tau).min(self.s[i + 1]);
        let integral =
            self.integral[i] + self.s[i] * tau + v * tau * tau / 2.0 + u * tau * tau * tau / 6.0;
        (s, (v + u * tau).max(0.0), u, integral)
    }

    /// `s`, `ṡ`, `s̈` at time `t` of the law as it is (smoothed, stretched).
    pub(crate) fn at(&self, t: f64) -> PathState {
        let t = t / self.stretch;
        let l = self.stretch;
        if self.w == 0.0 {
            let (s, sd, sdd, _) = self.raw(t);
            return PathState {
                s,
                sd: sd / l,
                sdd: sdd / (l * l),
                sddd: 0.0,
            };
        }
        let w = self.w;
        let (s1, v1, a1, i1) = self.raw(t);
        let (s0, v0, a0, i0) = self.raw(t - w);
        let s = ((i1 - i0) / w).clamp(s0, s1);
        PathState {
            s,
            sd: ((s1 - s0) / w).max(0.0) / l,
            sdd: (v1 - v0) / w / (l * l),
            sddd: (a1 - a0) / w / (l * l * l),
        }
    }

    /// The unsmoothed law's `s` at time `t` (before the stretch): where the
    /// moving average's window reaches.
    pub(crate) fn raw_s(&self, t: f64) -> f64 {
        self.raw(t / self.stretch).0
    }

    /// Index of the grid interval the unsmoothed law is in at `t`.
    pub(crate) fn s_grid(&self) -> &[f64] {
        &self.s
    }
}
