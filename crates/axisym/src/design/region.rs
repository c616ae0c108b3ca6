//! The task region of a design: a radial sweep, or a box of the radial
//! half-plane (r, z) on a grid. By axis symmetry every half-plane is the
//! same, so the region lies in y = 0, x = r > 0.

use super::error::DesignError;

/// Where the manipulator must work.
///
/// ```
/// use axisym::design::Region;
/// let sweep = Region::sweep(0.6, 1.9, 0.0);
/// assert_eq!(sweep.paths().unwrap().concat().len(), 151);
/// let grid = Region::grid([0.6, 1.9], [-0.2, 0.2], 27, 5);
/// assert_eq!(grid.paths().unwrap().len(), 5);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Region {
    /// The TCP from `r[0]` to `r[1]` along the x axis at height `z` (the
    /// paper's Fig. 5: y = z = 0), `samples` poses including both ends.
    Sweep {
        /// Radii (m), `r[0] < r[1]`.
        r: [f64; 2],
        /// Height (m).
        z: f64,
        /// Number of poses, at least 2.
        samples: usize,
    },
    /// The box `r[0]..r[1]` × `z[0]..z[1]` on an `nr` × `nz` grid; each row
    /// of constant z is one path.
    Grid {
        /// Radii (m), `r[0] < r[1]`.
        r: [f64; 2],
        /// Heights (m), `z[0] < z[1]`.
        z: [f64; 2],
        /// Poses per row, at least 2.
        nr: usize,
        /// Rows, at least 2.
        nz: usize,
    },
}

/// Poses of the default sweep: 151, the paper's 1 cm steps over 1.5 m.
pub const SWEEP_SAMPLES: usize = 151;

impl Region {
    /// A radial sweep of [`SWEEP_SAMPLES`] poses.
    pub fn sweep(r0: f64, r1: f64, z: f64) -> Self {
        Region::Sweep {
            r: [r0, r1],
            z,
            samples: SWEEP_SAMPLES,
        }
    }

    /// A box of the half-plane on a grid.
    pub fn grid(r: [f64; 2], z: [f64; 2], nr: usize, nz: usize) -> Self {
        Region::Grid { r, z, nr, nz }
    }

    /// Whether the region spans heights (a box).
    pub fn spans_heights(&self) -> bool {
        matches!(self, Region::Grid { .. })
    }

    /// The radial range (m).
    pub fn radii(&self) -> [f64; 2] {
        match *self {
            Region::Sweep { r, .. } | Region::Grid { r, .. } => r,
        }
    }

    /// The task poses as paths (rows of constant height, r increasing).
    ///
    /// # Errors
    ///
    /// [`DesignError::EmptyRange`] when a lower end is not below the upper
    /// one, [`DesignError::BadRegion`] for a negative radius, a non-finite
    /// value or fewer than two samples.
    pub fn paths(&self) -> Result<Vec<Vec<[f64; 3]>>, DesignError> {
        let (r, z, nr, nz) = match *self {
            Region::Sweep { r, z, samples } => (r, [z, z], samples, 1),
            Region::Grid { r, z, nr, nz } => {
                check_range("z", z)?;
                if nz < 2 {
                    return Err(DesignError::BadRegion {
                        what: format!("a grid needs at least 2 rows, it has {nz}"),
                    });
                }
                (r, z, nr, nz)
            }
        };
        check_range("r", r)?;
        if !(r[0] >= 0.0) || !z[0].is_finite() || !z[1].is_finite() {
            return Err(DesignError::BadRegion {
                what: format!(
                    "radii must be ≥ 0 and heights finite, got r {}..{}, z {}..{}",
                    r[0], r[1], z[0], z[1]
                ),
            });
        }
        if nr < 2 {
            return Err(DesignError::BadRegion {
                what: format!("a path needs at least 2 poses, it has {nr}"),
            });
        }
        let lerp = |a: [f64; 2], i: usize, n: usize| {
            if n <= 1 {
                a[0]
            } else {
                a[0] + (a[1] - a[0]) * i as f64 / (n - 1) as f64
            }
        };
        Ok((0..nz)
            .map(|j| {
                let zj = lerp(z, j, nz);
                (0..nr).map(|i| [lerp(r, i, nr), 0.0, zj]).collect()
            })
            .collect())
    }
}

fn check_range(what: &'static str, v: [f64; 2]) -> Result<(), DesignError> {
    if v[0].is_finite() && v[1].is_finite() && v[0] < v[1] {
        Ok(())
    } else {
        Err(DesignError::EmptyRange {
            what,
            lower: v[0],
            upper: v[1],
        })
    }
}

impl std::fmt::Display for Region {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Region::Sweep { r, z, samples } => write!(
                f,
                "the radial sweep r = {}..{} m at y = 0, z = {} m ({samples} poses)",
                r[0], r[1], z
            ),
            Region::Grid { r, z, nr, nz } => write!(
                f,
                "the box r = {}..{} m, z = {}..{} m of the half-plane y = 0 ({nr} × {nz} poses)",
                r[0], r[1], z[0], z[1]
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_and_bad_regions_are_errors() {
        assert!(matches!(
            Region::sweep(1.9, 0.6, 0.0).paths(),
            Err(DesignError::EmptyRange { what: "r", .. })
        ));
        assert!(matches!(
            Region::sweep(1.0, 1.0, 0.0).paths(),
            Err(DesignError::EmptyRange { .. })
        ));
        assert!(matches!(
            Region::sweep(-1.0, 1.0, 0.0).paths(),
            Err(DesignError::BadRegion { .. })
        ));
        assert!(matches!(
            Region::grid([0.5, 1.0], [0.2, -0.2], 3, 3).paths(),
            Err(DesignError::EmptyRange { what: "z", .. })
        ));
        assert!(matches!(
            Region::sweep(f64::NAN, 1.0, 0.0).paths(),
            Err(DesignError::EmptyRange { .. })
        ));
    }

    #[test]
    fn sweep_ends_are_exact() {
        let p = Region::sweep(0.6, 1.9, 0.0).paths().unwrap();
        assert!((p[0][0][0] - 0.6).abs() < 1e-15 && p[0][0][1..] == [0.0; 2][..]);
        assert!((p[0][150][0] - 1.9).abs() < 1e-15);
    }
}
