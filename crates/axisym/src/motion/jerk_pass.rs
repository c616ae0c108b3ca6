//! The jerk pass: the smoothed time law sampled at the period with the
//! grid's derivatives, and the limits tightened locally (the TOPP-RA
//! [`Scale`]s of the gridpoints) wherever a sample exceeds one.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::motion::joint_path::GridPoint;
use crate::motion::limits::MotionLimits;
use crate::motion::time_law::TimeLaw;
use crate::motion::topp::Scale;
use alloc::collections::VecDeque;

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
    // this pass's factors, applied at its end (each gridpoint once); each
    // sample's over the reach of its window, in one sweep along the grid
    let mut speed = alloc::vec![1.0; scales.len()];
    let mut acceleration = alloc::vec![1.0; scales.len()];
    let (mut speed_sweep, mut acceleration_sweep) = (Sweep::default(), Sweep::default());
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
            let mut slower = 1.0_f64;
            let mut gentler = 1.0_f64;
            if ratio_v > 1.0 + 1e-4 {
                slower = slower.min(1.0 / ratio_v / 1.01);
            }
            if ratio_j > 1.0 + 1e-4 && from_speed {
                slower = slower.min(1.0 / ratio_j.cbrt() / 1.01);
            } else if ratio_a.max(ratio_j) > 1.0 + 1e-4 {
                gentler = 1.0 / ratio_a.max(ratio_j) / 1.01;
            }
            speed_sweep.push(first, last, slower, &mut speed);
            acceleration_sweep.push(first, last, gentler, &mut acceleration);
        }
    }
    speed_sweep.finish(speed.len(), &mut speed);
    acceleration_sweep.finish(acceleration.len(), &mut acceleration);
    for ((scale, v), a) in scales.iter_mut().zip(&speed).zip(&acceleration) {
        scale.speed *= v;
        scale.acceleration *= a;
    }
    worst
}

/// Range-minimum updates `out[i] = min(out[i], value)` over `first..last`,
/// applied in one sweep when the ranges move forward along the grid (both
/// ends nondecreasing, as a sample's window does along the path): the
/// sliding-window minimum, `O(grid + samples)` however wide the window,
/// where applying each over its range would cost the window's width per
/// sample. A range that does not move forward is applied directly.
#[derive(Default)]
struct Sweep {
    /// The updates in force, `(last, value)`: `last` nondecreasing and
    /// `value` increasing from the front.
    queue: VecDeque<(usize, f64)>,
    /// Gridpoints below this are final.
    done: usize,
}

impl Sweep {
    fn push(&mut self, first: usize, last: usize, value: f64, out: &mut [f64]) {
        let last = last.min(out.len());
        if !(value < 1.0) || first >= last {
            return;
        }
        // the part already final: directly
        for x in &mut out[first.min(self.done)..last.min(self.done)] {
            *x = x.min(value);
        }
        let from = first.max(self.done);
        if from >= last {
            return;
        }
        self.finish(from, out);
        if self.queue.back().is_some_and(|b| b.0 > last) {
            for x in &mut out[from..last] {
                *x = x.min(value);
            }
            return;
        }
        // an update in force no longer, and no smaller, than this one
        // never matters again
        while self.queue.back().is_some_and(|b| b.1 >= value) {
            self.queue.pop_back();
        }
        self.queue.push_back((last, value));
    }

    /// Makes the gridpoints below `upto` final.
    fn finish(&mut self, upto: usize, out: &mut [f64]) {
        for i in self.done..upto.min(out.len()) {
            while self.queue.front().is_some_and(|f| f.0 <= i) {
                self.queue.pop_front();
            }
            if let Some(f) = self.queue.front() {
                out[i] = out[i].min(f.1);
            }
        }
        self.done = self.done.max(upto);
    }
}

#[cfg(test)]
mod tests {
    use super::Sweep;

    #[test]
    fn the_sweep_is_the_direct_range_minimum() {
        // forward ranges, and some that are not
        let updates = [
            (0, 4, 0.9),
            (1, 6, 0.95),
            (2, 6, 0.5),
            (3, 9, 0.7),
            (1, 3, 0.6),
            (5, 7, 0.8),
            (6, 12, 0.99),
            (8, 10, 0.4),
            (9, 9, 0.1),
            (10, 20, 1.0),
        ];
        let n = 14;
        let mut direct = alloc::vec![1.0; n];
        for &(a, b, v) in &updates {
            for x in &mut direct[a..b.min(n)] {
                *x = f64::min(*x, v);
            }
        }
        let mut swept = alloc::vec![1.0; n];
        let mut sweep = Sweep::default();
        for &(a, b, v) in &updates {
            sweep.push(a, b, v, &mut swept);
        }
        sweep.finish(n, &mut swept);
        assert_eq!(swept, direct);
    }
}
