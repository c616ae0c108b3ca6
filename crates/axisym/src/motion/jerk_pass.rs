//! The jerk pass: the smoothed time law sampled at the period with the
//! grid's derivatives, and the limits tightened locally (the TOPP-RA
//! [`Scale`]s of the gridpoints) wherever a sample exceeds one.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::motion::joint_path::GridPoint;
use crate::motion::limits::MotionLimits;
use crate::motion::time_law::TimeLaw;
use crate::motion::topp::Scale;

/// Interpolates `q'`, `q''` of the grid linearly at `s` (for the jerk
/// pass's fast estimate; the output uses exact values).
fn grid_derivatives(points: &[GridPoint], s: f64) -> ([f64; 3], [f64; 3]) {
    let i = points
        .partition_point(|p| p.s <= s)
        .clamp(1, points.len() - 1);
    let (a, b) = (&points[i - 1], &points[i]);
    let f = ((s - a.s) / (b.s - a.s)).clamp(0.0, 1.0);
    let mut dq = [0.0; 3];
    let mut ddq = [0.0; 3];
    for k in 0..3 {
        dq[k] = a.dq[k] + f * (b.dq[k] - a.dq[k]);
        ddq[k] = a.ddq[k] + f * (b.ddq[k] - a.ddq[k]);
    }
    (dq, ddq)
}

/// One jerk pass over a stretch: samples the smoothed law at the period
/// with the grid's derivatives, and tightens the limits around every
/// sample where the velocity, acceleration or jerk exceeds its limit.
/// Returns the largest excess ratio found.
pub(crate) fn tighten(
    law: &TimeLaw,
    points: &[GridPoint],
    limits: &MotionLimits,
    jerk: [f64; 3],
    period: f64,
    scales: &mut [Scale],
) -> f64 {
    let n = (law.duration() / period).ceil() as usize;
    let mut worst = 1.0_f64;
    let mut previous: Option<[f64; 3]> = None;
    let grid_s = law.s_grid();
    // this pass's factors, applied at its end (each gridpoint once)
    let mut factors = alloc::vec![Scale::default(); scales.len()];
    for k in 0..=n {
        let t = k as f64 * period;
        let st = law.at(t);
        let (dq, ddq) = grid_derivatives(points, st.s);
        let mut qdd = [0.0; 3];
        let mut ratio_v = 1.0_f64;
        let mut ratio_a = 1.0_f64;
        let mut ratio_j = 1.0_f64;
        // whether the jerk comes from the path's shape at speed (q'' ṡ s̈,
        // q''' ṡ³: slow down) rather than from the timing's s⃛ (accelerate
        // more gently)
        let mut from_speed = false;
        for i in 0..3 {
            qdd[i] = dq[i] * st.sdd + ddq[i] * st.sd * st.sd;
            if let Some(v) = limits.velocity {
                ratio_v = ratio_v.max((dq[i] * st.sd).abs() / v[i]);
            }
            if let Some(a) = limits.acceleration {
                ratio_a = ratio_a.max(qdd[i].abs() / a[i]);
            }
            if let Some(prev) = previous {
                let total = (qdd[i] - prev[i]) / period;
                let r = total.abs() / jerk[i];
                if r > ratio_j {
                    ratio_j = r;
                    from_speed = (total - dq[i] * st.sddd).abs() > 0.5 * total.abs();
                }
            }
        }
        previous = Some(qdd);
        let ratio = ratio_v.max(ratio_a).max(ratio_j);
        if ratio > 1.0 + 1e-4 {
            worst = worst.max(ratio);
            // the window's reach in s, and a little beyond
            let lo = law.raw_s(t - law.window() * law.stretch() - 2.0 * period);
            let hi = law.raw_s(t + period);
            let first = grid_s.partition_point(|s| *s < lo).saturating_sub(1);
            let last = grid_s.partition_point(|s| *s <= hi).min(grid_s.len());
            for factor in &mut factors[first..last] {
                if ratio_v > 1.0 + 1e-4 {
                    factor.speed = factor.speed.min(1.0 / ratio_v / 1.01);
                }
                if ratio_j > 1.0 + 1e-4 && from_speed {
                    factor.speed = factor.speed.min(1.0 / ratio_j.cbrt() / 1.01);
                } else if ratio_a.max(ratio_j) > 1.0 + 1e-4 {
                    let accel = ratio_a.max(ratio_j);
                    factor.acceleration = factor.acceleration.min(1.0 / accel / 1.01);
                }
            }
        }
    }
    for (scale, factor) in scales.iter_mut().zip(&factors) {
        scale.speed *= factor.speed;
        scale.acceleration *= factor.acceleration;
    }
    worst
}
