//! The drawing and its build tolerance as a Gaussian prior on the
//! parameters: a maximum a posteriori fit (Tikhonov regularisation toward
//! the nominal values).
//!
//! With measurement noise `σ` per axis and a tolerance `t_i` per parameter,
//! the fit minimises
//!
//! ```text
//! Σ_rows |fk(q; p) − x|² / σ²  +  Σ_i (p_i − p_i⁰)² / t_i²
//! ```
//!
//! Directions the measurements see well are set by the data (their
//! information `σ⁻² JᵀJ` dwarfs `t⁻²`); directions they hardly see stay
//! near the drawing, within the tolerance, instead of wandering by
//! millimetres to fit the noise. `σ` is estimated from the residuals
//! (starting from [`super::Options::noise`], refitted until it agrees).

use super::error::CalibrationError;
use super::parameters::Kind;

/// The build tolerance of the drawing: one standard deviation of every
/// parameter about its nominal value.
///
/// ```
/// let p = axisym::calibration::Prior::default();
/// assert_eq!(p.length, 0.5e-3);
/// assert_eq!(p.of(axisym::calibration::Kind::L), 0.5e-3);
/// assert!((p.of(axisym::calibration::Kind::Theta) - 0.1_f64.to_radians()).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Prior {
    /// Every length: `a`, `h`, `l`, `p_x`, `p_y`, `p_z` (m). Default 0.5 mm.
    pub length: f64,
    /// Every link angle `θ` (rad). Default 0.1°.
    pub angle: f64,
    /// Every encoder offset (rad): the zero of an encoder is no drawing
    /// dimension, so the default is wide, 1°; the data always see it.
    pub offset: f64,
}

impl Default for Prior {
    fn default() -> Self {
        Prior {
            length: 0.5e-3,
            angle: 0.1_f64.to_radians(),
            offset: 1.0_f64.to_radians(),
        }
    }
}

impl Prior {
    /// The standard deviation of a parameter of this kind.
    pub fn of(&self, kind: Kind) -> f64 {
        match kind {
            Kind::Theta => self.angle,
            Kind::Offset => self.offset,
            _ => self.length,
        }
    }

    pub(crate) fn check(&self) -> Result<(), CalibrationError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if ok(self.length) && ok(self.angle) && ok(self.offset) {
            Ok(())
        } else {
            Err(CalibrationError::InvalidOption {
                option: "prior",
                rule: "positive, finite tolerances (m, rad)",
            })
        }
    }
}
