//! One measurement: joint readings and the TCP measured there.

use super::error::CalibrationError;

/// Joint readings (what the controller reports, rad) and the TCP measured
/// there in the base frame F (m), e.g. by a laser tracker.
///
/// ```
/// let row = axisym::calibration::Measurement { q: [0.1, 0.2, 0.3], tcp: [1.0, 0.2, 0.0] };
/// assert_eq!(row.tcp[0], 1.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Readings q1, q2, q3 (rad).
    pub q: [f64; 3],
    /// Measured TCP x, y, z in F (m).
    pub tcp: [f64; 3],
}

impl Measurement {
    /// Every value finite, or the first that is not (row from 1).
    pub(crate) fn check(&self, row: usize) -> Result<(), CalibrationError> {
        const NAMES: [&str; 6] = ["q1", "q2", "q3", "x", "y", "z"];
        let values = [
            self.q[0],
            self.q[1],
            self.q[2],
            self.tcp[0],
            self.tcp[1],
            self.tcp[2],
        ];
        match values.iter().position(|v| !v.is_finite()) {
            Some(k) => Err(CalibrationError::NonFinite {
                row,
                column: NAMES[k],
            }),
            None => Ok(()),
        }
    }
}
