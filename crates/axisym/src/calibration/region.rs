//! Where to measure and where to predict: a region of the workspace, and
//! the margin from singularities a configuration must keep.

use super::error::CalibrationError;
use crate::analysis::{singularities, workspace, Configuration};
use crate::Manipulator;

/// The part of the workspace to measure in: TCP radius from the axis, height
/// and azimuth `atan2(y, x)`.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let r = axisym::calibration::Region::of(&m);
/// assert!(r.r[0] < m.home().tcp[0] && m.home().tcp[0] < r.r[1]);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Region {
    /// `[r_min, r_max]` (m).
    pub r: [f64; 2],
    /// `[z_min, z_max]` (m).
    pub z: [f64; 2],
    /// `[min, max]` azimuth (rad).
    pub azimuth: [f64; 2],
}

impl Region {
    /// The default: the box of [`workspace::Bounds::of`] the manipulator
    /// over ±90° of azimuth about home's.
    pub fn of(m: &Manipulator) -> Self {
        let b = workspace::Bounds::of(m);
        let h = m.home().tcp;
        let az = h[1].atan2(h[0]);
        let half = std::f64::consts::FRAC_PI_2;
        Region {
            r: b.r,
            z: b.z,
            azimuth: [az - half, az + half],
        }
    }

    /// The point of the region at unit coordinates `(u, v, w)`: radius²,
    /// azimuth and height linear in them (uniform in volume).
    pub(crate) fn point(&self, u: f64, v: f64, w: f64) -> [f64; 3] {
        let r2 = self.r[0] * self.r[0] + u * (self.r[1] * self.r[1] - self.r[0] * self.r[0]);
        let r = r2.max(0.0).sqrt();
        let az = self.azimuth[0] + v * (self.azimuth[1] - self.azimuth[0]);
        let z = self.z[0] + w * (self.z[1] - self.z[0]);
        [r * az.cos(), r * az.sin(), z]
    }

    pub(crate) fn check(&self) -> Result<(), CalibrationError> {
        let ok = |v: [f64; 2]| v[0].is_finite() && v[1].is_finite() && v[0] <= v[1];
        if !(ok(self.r) && ok(self.z) && ok(self.azimuth) && self.r[0] >= 0.0) {
            return Err(CalibrationError::InvalidOption {
                option: "region",
                rule: "finite ranges [min, max] with min ≤ max and r ≥ 0",
            });
        }
        Ok(())
    }
}

/// The default [`super::PlanOptions::min_singular_distance`], also the margin of
/// the configurations [`super::Calibration::predicted`] is evaluated at.
pub const SINGULAR_MARGIN: f64 = 0.3;

/// The configurations worth measuring or predicting at: within the robot's
/// `[limits]`, not singular, and at least a fraction of home's scaled
/// distance from an inverse and from a direct singularity
/// ([`singularities::SingularityReport`]).
///
/// ```
/// use axisym::analysis::Configuration;
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let margin = axisym::calibration::SingularMargin::of(&m, 0.3);
/// assert!(margin.admits(&m, &Configuration::from(m.home())));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingularMargin {
    /// Smallest scaled distance to an inverse singularity.
    pub inverse: f64,
    /// Smallest scaled distance to a direct singularity.
    pub direct: f64,
}

impl SingularMargin {
    /// `fraction` of home's distances (0 when home's cannot be computed).
    pub fn of(m: &Manipulator, fraction: f64) -> Self {
        match singularities::report(m, &Configuration::from(m.home())) {
            Ok(r) => SingularMargin {
                inverse: fraction * r.inverse,
                direct: fraction * r.direct,
            },
            Err(_) => SingularMargin {
                inverse: 0.0,
                direct: 0.0,
            },
        }
    }

    /// Whether `c` is within `m`'s limits, not singular and at least this
    /// far from both kinds of singularity.
    pub fn admits(&self, m: &Manipulator, c: &Configuration) -> bool {
        if workspace::check_limits(m, c, &m.spec().limits)
            .violated()
            .is_some()
        {
            return false;
        }
        matches!(singularities::report(m, c), Ok(r) if r.kind().is_none()
            && r.inverse >= self.inverse
            && r.direct >= self.direct)
    }
}

/// The radical inverse of `k` in base `b`: the Halton sequence.
pub(crate) fn halton(mut k: usize, b: usize) -> f64 {
    let mut f = 1.0;
    let mut out = 0.0;
    while k > 0 {
        f /= b as f64;
        out += f * (k % b) as f64;
        k /= b;
    }
    out
}
