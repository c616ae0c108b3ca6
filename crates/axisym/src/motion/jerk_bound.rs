//! A lower bound on the jerk-limited (third-order) time-optimal duration:
//! each stretch of the path starts and ends at rest, so each joint must
//! move its net displacement `|Δq_k|` from rest to rest under its own
//! velocity, acceleration and jerk limits, which takes at least the
//! classic 7-segment (S-curve) minimum time of one axis
//! ([`rest_to_rest`]). The third-order optimum of the stretch lasts at
//! least the longest of these and at least its second-order optimum.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::motion::joint_path::{turns_to, GridPoint};
use crate::motion::limits::MotionLimits;

/// What one stretch lasts at least, known from its first (second-order)
/// timing and the limits, before any jerk pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Floor {
    /// The third-order optimum's lower bound: the larger of the
    /// second-order optimum and [`stretch_bound`] (the optimum itself
    /// without jerk limits).
    pub third_order: f64,
    /// What the planner's jerk-limited law lasts at least: the timing it
    /// starts from with its smoothing window (the tightening only
    /// lengthens it), and the joints' rest-to-rest bound.
    pub planned: f64,
    /// The limit (and arm, from 1) that makes `planned` longer than the
    /// second-order optimum, if one does.
    pub cause: Option<(&'static str, usize)>,
}

/// The [`Floor`] of a stretch over `points` whose second-order optimum is
/// `optimum` (s), and whose jerk-limited timing starts from `smoothed`
/// (s): the second-order optimum of its accelerations
/// ([`super::jerk_scale`]) and the smoothing window of the jerk pass.
pub(crate) fn floor(
    points: &[GridPoint],
    optimum: f64,
    smoothed: f64,
    limits: &MotionLimits,
) -> Floor {
    let (Some(jerk), Some(accel)) = (limits.jerk, limits.acceleration) else {
        return Floor {
            third_order: optimum,
            planned: optimum,
            cause: None,
        };
    };
    // the arm whose a/j sets the smoothing window
    let (_, window_arm) = (0..3)
        .map(|k| (accel[k] / jerk[k], k + 1))
        .fold((0.0, 1), |best, c| if c.0 > best.0 { c } else { best });
    let (bound, arm, limit) = stretch_bound(points, limits.velocity, accel, jerk);
    let cause = if bound >= smoothed && bound > optimum {
        Some((limit, arm))
    } else if smoothed > 2.0 * optimum {
        Some(("jerk", window_arm))
    } else {
        None
    };
    Floor {
        third_order: optimum.max(bound),
        planned: smoothed.max(bound),
        cause,
    }
}

/// The jerk-limited lower bound of one stretch (rest to rest over its
/// grid `points`): the longest [`rest_to_rest`] time of the joints' net
/// displacements, with the arm (from 1) that sets it and which of its
/// limits dominates ([`dominant`]). `velocity` may be absent (a feed
/// limit only): then no joint cruises.
pub(crate) fn stretch_bound(
    points: &[GridPoint],
    velocity: Option<[f64; 3]>,
    acceleration: [f64; 3],
    jerk: [f64; 3],
) -> (f64, usize, &'static str) {
    let mut travel = [0.0_f64; 3];
    for pair in points.windows(2) {
        for k in 0..3 {
            let (a, b) = (pair[0].q[k], pair[1].q[k]);
            travel[k] += b + turns_to(a, b) - a;
        }
    }
    let mut best = (0.0, 1, "jerk");
    for k in 0..3 {
        let v = velocity.map_or(f64::INFINITY, |v| v[k]);
        let d = travel[k].abs();
        let t = rest_to_rest(d, v, acceleration[k], jerk[k]);
        if t > best.0 {
            best = (t, k + 1, dominant(d, v, acceleration[k], jerk[k]));
        }
    }
    best
}

/// The minimum time (s) to move a distance `d ≥ 0` on one axis from rest
/// to rest with `|v| ≤ v`, `|a| ≤ a`, `|j| ≤ j` (all positive; `v` may be
/// infinite, none given): the 7-segment jerk-limited profile, in closed
/// form.
///
/// With `T_a(w)` the time to accelerate from rest to the speed `w` (and
/// back: the profile is symmetric), `w/a + a/j` when `w ≥ a²/j` (the
/// acceleration reaches its limit) and `2 √(w/j)` otherwise, the distance
/// of an accelerate-decelerate profile to `w` and back is `w T_a(w)`. If
/// that distance at `w = v` is within `d`, the axis cruises at `v`:
/// `T = 2 T_a(v) + (d − v T_a(v))/v`; otherwise it peaks at the `w` with
/// `w T_a(w) = d`: `T = 2 T_a(w)`, with `w = 2d/(a/j + √((a/j)² + 4d/a))`
/// when `d ≥ 2a³/j²` and `T = 4 (d/(2j))^{1/3}` below.
pub(crate) fn rest_to_rest(d: f64, v: f64, a: f64, j: f64) -> f64 {
    if !(d > 0.0) {
        return 0.0;
    }
    let ratio = a / j;
    // time from rest to the speed w and back down to rest, one way
    let accelerate = |w: f64| {
        if w >= a * ratio {
            w / a + ratio
        } else {
            2.0 * (w / j).sqrt()
        }
    };
    if v.is_finite() {
        let t_v = accelerate(v);
        if v * t_v <= d {
            return 2.0 * t_v + (d - v * t_v) / v;
        }
    }
    // the profile never cruises: it peaks below v
    if d >= 2.0 * a * ratio * ratio {
        let w = 2.0 * d / (ratio + (ratio * ratio + 4.0 * d / a).sqrt());
        2.0 * (w / a + ratio)
    } else {
        4.0 * (d / (2.0 * j)).cbrt()
    }
}

/// Which of an axis's limits sets most of [`rest_to_rest`]'s time: the
/// largest of the velocity-only `d/v`, acceleration-only `2√(d/a)` and
/// jerk-only `(32 d/j)^{1/3}` times. `"velocity"`, `"acceleration"` or
/// `"jerk"`.
pub(crate) fn dominant(d: f64, v: f64, a: f64, j: f64) -> &'static str {
    let by_v = d / v;
    let by_a = 2.0 * (d / a).sqrt();
    let by_j = (32.0 * d / j).cbrt();
    if by_j >= by_a && by_j >= by_v {
        "jerk"
    } else if by_a >= by_v {
        "acceleration"
    } else {
        "velocity"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    #[test]
    fn rest_to_rest_cruising() {
        // v = a = j = 1: to v in 1/1 + 1/1 = 2 s, 2 m there and back; the
        // other 8 m at 1 m/s
        assert!(close(rest_to_rest(10.0, 1.0, 1.0, 1.0), 12.0));
    }

    #[test]
    fn rest_to_rest_acceleration_limited() {
        // no velocity limit, a = j = 1, 6 m: w² + w = 6, w = 2, T = 2 (2 + 1)
        assert!(close(rest_to_rest(6.0, f64::INFINITY, 1.0, 1.0), 6.0));
        // at the switch d = 2a³/j² = 2 both forms agree: T = 4 (2/2)^⅓ = 4
        assert!(close(rest_to_rest(2.0, f64::INFINITY, 1.0, 1.0), 4.0));
    }

    #[test]
    fn rest_to_rest_jerk_limited() {
        // pure jerk: d = j T³/32, so 2 m at j = 1 take 4 s
        assert!(close(rest_to_rest(2.0, 1e9, 1e9, 1.0), 4.0));
        // 16 m at j = 1 (a, v out of reach): 8 s
        assert!(close(rest_to_rest(16.0, f64::INFINITY, 1e9, 1.0), 8.0));
    }

    #[test]
    fn rest_to_rest_limits() {
        assert!(rest_to_rest(0.0, 1.0, 1.0, 1.0).to_bits() == 0.0_f64.to_bits());
        // jerk out of reach: the second-order bang-bang 2√(d/a)
        assert!((rest_to_rest(1.0, f64::INFINITY, 1.0, 1e12) - 2.0).abs() < 1e-5);
        // velocity binding: 100 m at 1 m/s with a = j = 1e6: the ramp to
        // 1 m/s (below a²/j) takes 2 √(1/j) = 2 ms there and back, covering
        // 2 mm, so T = 4 ms + (100 − 0.002) s
        assert!(close(rest_to_rest(100.0, 1.0, 1e6, 1e6), 100.002));
        // extreme limits give a finite time
        for (v, a, j) in [(1e-9, 1e-9, 1e-9), (1e9, 1e9, 1e9), (1e9, 1e-9, 1e9)] {
            let t = rest_to_rest(3.0, v, a, j);
            assert!(t.is_finite() && t > 0.0);
        }
    }

    #[test]
    fn dominant_limit() {
        assert_eq!(dominant(10.0, 1.0, 1e6, 1e6), "velocity");
        assert_eq!(dominant(1.0, 1e9, 1.0, 1e9), "acceleration");
        assert_eq!(dominant(1.0, 1e9, 1e9, 1e-6), "jerk");
    }
}
