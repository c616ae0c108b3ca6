//! Rests on the timeline: the path's dwells ([`Path::dwells`]) between the
//! stretches the planner times, each stretch moving from rest to rest.
//!
//! The timeline is `rest₀, stretch₀, rest₁, stretch₁, …, restₙ`: `rests[0]`
//! before the motion starts, `rests[j + 1]` after stretch `j` ends (at a
//! stop of the path, or after the end). During a rest the robot holds the
//! pose where the stretch before it ended (or where the first begins). The
//! rounding to whole periods and the uniform stretch `λ` apply to the
//! moving parts only: a rest lasts what it was asked to.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::motion::path::Path;
use alloc::vec::Vec;

/// The rest (s) at each boundary of the stretches `bounds` (`(from, to)`
/// in `s`, in order, meeting end to start): one more than the stretches.
/// A dwell at a stop is the rest between the two stretches it separates.
pub(crate) fn rests(path: &Path, bounds: &[(f64, f64)]) -> Vec<f64> {
    let mut rests = alloc::vec![0.0; bounds.len() + 1];
    for &(s, seconds) in path.dwells() {
        // the boundary at s: a stop is exactly a stretch's end (to the bit)
        let at = if s <= 0.0 {
            0
        } else {
            bounds
                .iter()
                .position(|b| b.1.to_bits() == s.to_bits())
                .map_or(bounds.len(), |j| j + 1)
        };
        rests[at] += seconds;
    }
    rests
}

/// When each stretch starts (s), given how long each lasts (`durations`)
/// and the rests between them.
pub(crate) fn starts(durations: impl Iterator<Item = f64>, rests: &[f64]) -> Vec<f64> {
    let mut t = rests.first().copied().unwrap_or(0.0);
    durations
        .enumerate()
        .map(|(j, d)| {
            let start = t;
            t += d + rests.get(j + 1).copied().unwrap_or(0.0);
            start
        })
        .collect()
}

/// The whole number of periods the timeline lasts, rounded up, and the
/// uniform stretch of the moving parts that makes it last exactly that:
/// `(count, rounding)` with `moving · rounding + rest = count · period`.
pub(crate) fn whole_periods(moving: f64, rest: f64, period: f64) -> (f64, f64) {
    let count = ((moving + rest) / period * (1.0 - 1e-12)).ceil().max(1.0);
    let rounding = if moving > 0.0 {
        ((count * period - rest) / moving).max(1.0)
    } else {
        1.0
    };
    (count, rounding)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rests_at_the_boundaries() {
        let w = [[1.0, 0.0, 0.0], [1.1, 0.0, 0.0], [1.1, 0.1, 0.0]];
        let path = Path::blended(&w, 0.0)
            .unwrap()
            .with_dwells(&[(0, 0.25), (1, 0.5), (2, 1.0), (1, 0.5)])
            .unwrap();
        let corner = path.waypoint_s()[1];
        let bounds = [(0.0, corner), (corner, path.length())];
        assert_eq!(rests(&path, &bounds), [0.25, 1.0, 1.0]);
        assert_eq!(
            starts([2.0, 3.0].into_iter(), &[0.25, 1.0, 1.0]),
            [0.25, 3.25]
        );
    }

    #[test]
    fn whole_periods_stretch_the_motion_only() {
        let (count, rounding) = whole_periods(0.9995, 0.5, 1e-3);
        assert_eq!(count.to_bits(), 1500.0_f64.to_bits());
        assert!((0.9995 * rounding + 0.5 - 1.5).abs() < 1e-12);
    }
}
