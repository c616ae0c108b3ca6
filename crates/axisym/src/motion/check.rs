//! The checks on the samples: the peak of every limit, and the uniform
//! stretch that brings them all within their limits.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::motion::limits::MotionLimits;
use crate::motion::path::Path;
use crate::motion::trajectory::{Peaks, Sample};

/// How far above a limit a sample may be before the trajectory is stretched
/// (relative): rounding only.
const HOLD: f64 = 1e-6;
/// The same for values from finite differences of the samples.
const HOLD_DIFFERENCES: f64 = 2e-4;
/// The peaks of every limit on the samples, and the uniform stretch `λ ≥ 1`
/// that brings them all within their limits (1 when they already are).
pub(crate) fn check(
    samples: &[Sample],
    statics: &[[f64; 3]],
    limits: &MotionLimits,
    path: &Path,
    period: f64,
) -> (Peaks, f64) {
    let mut peaks = Peaks::default();
    let n = samples.len();
    let mut need = 1.0_f64;
    let mut fold = |value: f64, hold: f64, power: f64| {
        if value > 1.0 + hold {
            need = need.max(value.powf(1.0 / power) * (1.0 + 1e-5));
        }
    };
    for (idx, s) in samples.iter().enumerate() {
        for k in 0..3 {
            if let Some(v) = limits.velocity {
                let r = s.qd[k].abs() / v[k];
                peaks.velocity[k] = peaks.velocity[k].max(r);
                fold(r, HOLD, 1.0);
                if idx > 0 && idx + 1 < n {
                    let fd = (samples[idx + 1].q[k] - samples[idx - 1].q[k]) / (2.0 * period);
                    let r = fd.abs() / v[k];
                    peaks.velocity[k] = peaks.velocity[k].max(r);
                    fold(r, HOLD_DIFFERENCES, 1.0);
                }
            }
            if let Some(a) = limits.acceleration {
                let r = s.qdd[k].abs() / a[k];
                peaks.acceleration[k] = peaks.acceleration[k].max(r);
                fold(r, HOLD, 2.0);
                if idx > 0 && idx + 1 < n {
                    let fd = (samples[idx + 1].q[k] - 2.0 * s.q[k] + samples[idx - 1].q[k])
                        / (period * period);
                    let r = fd.abs() / a[k];
                    peaks.acceleration[k] = peaks.acceleration[k].max(r);
                    fold(r, HOLD_DIFFERENCES, 2.0);
                }
            }
            if let Some(j) = limits.jerk {
                if idx + 1 < n {
                    let fd = (samples[idx + 1].qdd[k] - s.qdd[k]) / period;
                    let r = fd.abs() / j[k];
                    peaks.jerk[k] = peaks.jerk[k].max(r);
                    fold(r, HOLD_DIFFERENCES, 3.0);
                }
            }
            if let (Some(limit), Some(tau)) = (limits.torque, s.tau) {
                let r = tau[k].abs() / limit[k];
                peaks.torque[k] = peaks.torque[k].max(r);
                // a stretch by λ leaves the torque at rest g and divides the
                // rest δ = τ − g by λ²: |g + δ/λ²| ≤ T needs
                // 1/λ² ≤ (T − g)/δ for δ > 0, (T + g)/(−δ) for δ < 0
                if r > 1.0 + HOLD {
                    let g = statics.get(idx).map_or(0.0, |g| g[k]);
                    let delta = tau[k] - g;
                    let room = if delta > 0.0 {
                        limit[k] - g
                    } else {
                        limit[k] + g
                    };
                    if room > 0.0 && delta != 0.0 {
                        let mu = room / delta.abs();
                        fold(1.0 / mu, 0.0, 2.0);
                    }
                }
            }
        }
        let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        if let Some(feed) = limits.feed_with(path.feed_at(s.s)) {
            let r = norm(s.tcp_velocity) / feed;
            peaks.feed = peaks.feed.max(r);
            fold(r, HOLD, 1.0);
        }
        if let Some(limit) = limits.tcp_acceleration {
            let r = norm(s.tcp_acceleration) / limit;
            peaks.tcp_acceleration = peaks.tcp_acceleration.max(r);
            fold(r, HOLD, 2.0);
        }
    }
    (peaks, need)
}
