//! Time-optimal timing of a joint path by reachability analysis (TOPP-RA:
//! Pham & Pham, "A new approach to time-optimal path parameterization based
//! on reachability analysis", IEEE T-RO 34(3), 2018).
//!
//! On a grid `s_0 < … < s_N`, the state is `x_i = ṡ²` at each gridpoint and
//! the control `u_i = s̈` on each interval, constant there, so
//! `x_{i+1} = x_i + 2 Δ_i u_i` (exact for constant `s̈`). With the chain rule
//! `q̇ = q' ṡ`, `q̈ = q' s̈ + q'' ṡ²`, every limit is linear in `(u, x)`:
//!
//! ```text
//! velocity      |q'_k| √x ≤ v_k            ⇒  x ≤ v_k²/q'_k²
//! acceleration  |q'_k u + q''_k x| ≤ a_k
//! feed          |p'| √x ≤ F                ⇒  x ≤ F²/|p'|²
//! TCP accel.    |p' u + p'' x| ≤ A         (a 24-gon inside the ellipse)
//! torque        |A_k u + B_k x + G_k| ≤ τ_k
//! ```
//!
//! Each interval's constraints are imposed at both of its ends (toppra's
//! "interpolation" discretisation: at `s_i` on `(u_i, x_i)`, at `s_{i+1}` on
//! `(u_i, x_i + 2Δ_i u_i)`), so the limits hold at both ends of every
//! interval of constant `s̈`, not only at the gridpoints.
//!
//! **Backward pass**: the controllable sets `K_N = {0}` (rest at the end)
//! and `K_i = {x : ∃u, (u, x) feasible on interval i, x + 2Δ_i u ∈ K_{i+1}}`,
//! each the projection of a 2-variable LP ([`super::lp::project_x`]).
//! **Forward pass**: from `x_0 = 0` (rest at the start), the greatest `u_i`
//! with `x_{i+1} ∈ K_{i+1}`. The result is time-optimal on the grid.

use super::binding::Binding;
use super::error::MotionError;
use super::joint_path::GridPoint;
use super::limits::MotionLimits;
use super::lp::{project_x, u_range, Halfplanes, Interval, Line, Row};
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use alloc::vec::Vec;

/// The limits are used times this inside the timing, so that they hold
/// between gridpoints and after rounding.
pub(crate) const MARGIN: f64 = 1.0 - 1e-4;

/// Sides of the polygon inscribed in the TCP-acceleration ellipse.
const SIDES: usize = 24;

/// The torque at a gridpoint as `τ = a u + b x + g` (from the dynamics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TorqueRows {
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub g: [f64; 3],
}

/// Local tightening of the limits at a gridpoint (1 = none): used by the
/// jerk pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Scale {
    pub speed: f64,
    pub acceleration: f64,
}

impl Default for Scale {
    fn default() -> Self {
        Scale {
            speed: 1.0,
            acceleration: 1.0,
        }
    }
}

/// The constraint rows of one gridpoint and its speed bound `x ≤ x_max`.
fn rows_at(
    p: &GridPoint,
    limits: &MotionLimits,
    torque: Option<&TorqueRows>,
    scale: Scale,
    out: &mut Vec<Row>,
) -> (f64, Binding) {
    let mut x_max = f64::INFINITY;
    let mut x_tag = Binding::Braking;
    if let Some(v) = limits.velocity {
        for k in 0..3 {
            let bound = (v[k] * MARGIN * scale.speed / p.dq[k]).powi(2);
            if bound < x_max {
                x_max = bound;
                x_tag = Binding::Velocity(k as u8);
            }
        }
    }
    let speed2 = p.dp.iter().map(|v| v * v).sum::<f64>();
    if let Some(feed) = limits.feed_with(p.feed) {
        let bound = (feed * MARGIN * scale.speed).powi(2) / speed2;
        if bound < x_max {
            x_max = bound;
            x_tag = Binding::Feed;
        }
    }
    if let Some(a) = limits.acceleration {
        for k in 0..3 {
            let limit = a[k] * MARGIN * scale.acceleration;
            let tag = Binding::Acceleration(k as u8);
            for sign in [1.0, -1.0] {
                out.push(Row {
                    alpha: sign * p.dq[k],
                    beta: sign * p.ddq[k],
                    gamma: limit,
                    tag,
                });
            }
        }
    }
    if let Some(limit) = limits.tcp_acceleration {
        // p̈ = p' u + p'' x = (c1 u + c2 x) e1 + c3 x e2
        let c1 = speed2.sqrt();
        let e1 = [p.dp[0] / c1, p.dp[1] / c1, p.dp[2] / c1];
        let c2 = p.ddp[0] * e1[0] + p.ddp[1] * e1[1] + p.ddp[2] * e1[2];
        let rest = [
            p.ddp[0] - c2 * e1[0],
            p.ddp[1] - c2 * e1[1],
            p.ddp[2] - c2 * e1[2],
        ];
        let c3 = (rest[0] * rest[0] + rest[1] * rest[1] + rest[2] * rest[2]).sqrt();
        let inner =
            limit * MARGIN * scale.acceleration * (core::f64::consts::PI / SIDES as f64).cos();
        for j in 0..SIDES {
            let (sin, cos) = (2.0 * core::f64::consts::PI * j as f64 / SIDES as f64).sin_cos();
            out.push(Row {
                alpha: cos * c1,
                beta: cos * c2 + sin * c3,
                gamma: inner,
                tag: Binding::TcpAcceleration,
            });
        }
    }
    if let (Some(limit), Some(t)) = (limits.torque, torque) {
        for k in 0..3 {
            let bound = limit[k] * MARGIN;
            let tag = Binding::Torque(k as u8);
            out.push(Row {
                alpha: t.a[k],
                beta: t.b[k],
                gamma: bound - t.g[k],
                tag,
            });
            out.push(Row {
                alpha: -t.a[k],
                beta: -t.b[k],
                gamma: bound + t.g[k],
                tag,
            });
        }
    }
    (x_max, x_tag)
}

/// The time-optimal profile on a grid: `x_i = ṡ²` at the gridpoints, `u_i`
/// on the intervals, and what binds on each interval.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Profile {
    pub s: Vec<f64>,
    pub x: Vec<f64>,
    pub u: Vec<f64>,
    pub binding: Vec<Binding>,
    /// The speed bound `ṡ² ≤ x_max` of the first-order limits (velocity,
    /// feed) at each gridpoint.
    pub x_max: Vec<f64>,
}

/// The half-planes of each interval (its rows at both ends), laid out flat:
/// interval `i`'s lower lines are `h.lower[lower_at[i]..lower_at[i + 1]]`,
/// the last of them a slot for the next gridpoint's set (written by each
/// pass), and alike for the upper lines and the rows on `x`.
struct Intervals {
    h: Halfplanes,
    lower_at: Vec<usize>,
    upper_at: Vec<usize>,
    on_x_at: Vec<usize>,
    x_max: Vec<(f64, Binding)>,
}

impl Intervals {
    /// Interval `i`'s lower and upper lines and rows on `x`.
    fn of(&self, i: usize) -> (&[Line], &[Line], &[(f64, f64)]) {
        (
            &self.h.lower[self.lower_at[i]..self.lower_at[i + 1]],
            &self.h.upper[self.upper_at[i]..self.upper_at[i + 1]],
            &self.h.on_x[self.on_x_at[i]..self.on_x_at[i + 1]],
        )
    }

    /// Writes interval `i`'s slots: `lo ≤ x + 2Δ u ≤ hi` at the next
    /// gridpoint, as `u ≥ (lo − x)/2Δ` and `u ≤ (hi − x)/2Δ`.
    fn set_next(&mut self, i: usize, delta: f64, lo: f64, hi: f64) {
        let b = -1.0 / (2.0 * delta);
        self.h.lower[self.lower_at[i + 1] - 1] = Line {
            a: -lo * b,
            b,
            tag: Binding::Braking,
        };
        self.h.upper[self.upper_at[i + 1] - 1] = Line {
            a: -hi * b,
            b,
            tag: Binding::Braking,
        };
    }
}

fn intervals(
    points: &[GridPoint],
    limits: &MotionLimits,
    torque: Option<&[TorqueRows]>,
    scales: &[Scale],
) -> Intervals {
    let n = points.len();
    let mut x_max = Vec::with_capacity(n);
    // each interval has the rows of both its ends: those of one point are
    // kept for the next interval
    let mut here: Vec<Row> = Vec::new();
    let mut next: Vec<Row> = Vec::new();
    if let Some(p) = points.first() {
        let t = torque.and_then(|t| t.first());
        x_max.push(rows_at(p, limits, t, scales[0], &mut here));
    }
    let per_interval = 2 * here.len() + 1;
    let mut h = Halfplanes {
        lower: Vec::with_capacity(n * per_interval / 2 + n),
        upper: Vec::with_capacity(n * per_interval / 2 + n),
        on_x: Vec::new(),
    };
    let (mut lower_at, mut upper_at, mut on_x_at) = (
        Vec::with_capacity(n),
        Vec::with_capacity(n),
        Vec::with_capacity(n),
    );
    lower_at.push(0);
    upper_at.push(0);
    on_x_at.push(0);
    let slot = Line {
        a: 0.0,
        b: 0.0,
        tag: Binding::Braking,
    };
    for i in 0..n.saturating_sub(1) {
        let delta = points[i + 1].s - points[i].s;
        next.clear();
        let t = torque.and_then(|t| t.get(i + 1));
        x_max.push(rows_at(&points[i + 1], limits, t, scales[i + 1], &mut next));
        for r in &here {
            h.push(*r);
        }
        for r in &next {
            h.push(Row {
                alpha: r.alpha + 2.0 * delta * r.beta,
                ..*r
            });
        }
        // the next gridpoint's speed bound and `x ≥ 0` there are implied by
        // its set (`0 ≤ lo`, `hi ≤ x_max`), written into the slots
        h.lower.push(slot);
        h.upper.push(slot);
        lower_at.push(h.lower.len());
        upper_at.push(h.upper.len());
        on_x_at.push(h.on_x.len());
        core::mem::swap(&mut here, &mut next);
    }
    Intervals {
        h,
        lower_at,
        upper_at,
        on_x_at,
        x_max,
    }
}

/// TOPP-RA on the grid, rest to rest.
pub(crate) fn time_optimal(
    points: &[GridPoint],
    limits: &MotionLimits,
    torque: Option<&[TorqueRows]>,
    scales: &[Scale],
) -> Result<Profile, MotionError> {
    let n = points.len();
    let mut iv = intervals(points, limits, torque, scales);
    let mut sets = alloc::vec![Interval { lo: 0.0, hi: 0.0, hi_tag: None }; n];
    for i in (0..n - 1).rev() {
        let delta = points[i + 1].s - points[i].s;
        iv.set_next(i, delta, sets[i + 1].lo, sets[i + 1].hi);
        let (lower, upper, on_x) = iv.of(i);
        sets[i] = project_x(lower, upper, on_x, 0.0, iv.x_max[i].0)
            .ok_or(MotionError::Infeasible { s: points[i].s })?;
    }
    if sets[0].lo > 1e-12 * (1.0 + sets[0].hi) {
        return Err(MotionError::Infeasible { s: points[0].s });
    }
    let mut x = alloc::vec![0.0; n];
    let mut u = alloc::vec![0.0; n - 1];
    let mut binding = alloc::vec![Binding::Braking; n - 1];
    for i in 0..n - 1 {
        let delta = points[i + 1].s - points[i].s;
        // braking ahead: `x + 2Δ u ≥ 0`; the next set's top
        iv.set_next(i, delta, 0.0, sets[i + 1].hi);
        let (lower, upper, on_x) = iv.of(i);
        let range = u_range(lower, upper, on_x, x[i], 1e-9 * (1.0 + x[i]))
            .ok_or(MotionError::Infeasible { s: points[i].s })?;
        let next = (x[i] + 2.0 * delta * range.hi).clamp(sets[i + 1].lo.max(0.0), sets[i + 1].hi);
        x[i + 1] = if i + 1 == n - 1 { 0.0 } else { next };
        u[i] = (x[i + 1] - x[i]) / (2.0 * delta);
        binding[i] = match range.hi_tag {
            // the speed bound of the next gridpoint: that limit binds
            Some(tag) => tag,
            None => Binding::Braking,
        };
        if x[i + 1] >= iv.x_max[i + 1].0 * (1.0 - 1e-9) && iv.x_max[i + 1].0.is_finite() {
            binding[i] = iv.x_max[i + 1].1;
        }
    }
    Ok(Profile {
        s: points.iter().map(|p| p.s).collect(),
        x,
        u,
        binding,
        x_max: iv.x_max.iter().map(|(x, _)| *x).collect(),
    })
}
