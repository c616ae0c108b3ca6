//! The arms' ranges of travel ([`MotionLimits::position`](super::MotionLimits::position)):
//! a path that takes an arm beyond its range is refused, on the grid before
//! the timing and on every sample after it.

use super::error::MotionError;

/// Checks the readings `q` of each `(s, tcp, q)` against the ranges (nothing
/// to check without them).
///
/// # Errors
///
/// [`MotionError::PositionLimit`] at the first point beyond a range.
pub(crate) fn check(
    ranges: Option<[[f64; 2]; 3]>,
    points: impl IntoIterator<Item = (f64, [f64; 3], [f64; 3])>,
) -> Result<(), MotionError> {
    let Some(ranges) = ranges else {
        return Ok(());
    };
    for (s, tcp, q) in points {
        for k in 0..3 {
            let [min, max] = ranges[k];
            if !(min <= q[k] && q[k] <= max) {
                return Err(MotionError::PositionLimit {
                    s,
                    tcp,
                    arm: k + 1,
                    q: q[k],
                    range: [min, max],
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_point_beyond_a_range_is_named() {
        let ranges = Some([[-1.0, 1.0], [-1.0, 1.0], [0.0, 2.0]]);
        let points = [
            (0.0, [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
            (0.1, [1.1, 0.0, 0.0], [0.5, 0.0, 2.5]),
            (0.2, [1.2, 0.0, 0.0], [1.5, 0.0, 2.5]),
        ];
        let err = check(ranges, points).unwrap_err();
        assert!(
            matches!(err, MotionError::PositionLimit { s, arm: 3, range: [0.0, 2.0], .. } if (s - 0.1).abs() < 1e-15),
            "{err:?}"
        );
        assert!(check(None, points).is_ok());
        assert!(check(ranges, points[..1].iter().copied()).is_ok());
    }
}
