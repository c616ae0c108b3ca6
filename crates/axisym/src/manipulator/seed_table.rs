//! Assembled configurations on home's branch tabulated over the radial
//! half-plane when the manipulator is built: seeds for the inverse
//! kinematics (the yaw) and the forward kinematics (the whole configuration).
//!
//! The manipulator is axis-symmetric: a configuration rotated about the axis
//! by α (every arm angle and the yaw plus α, the TCP rotated) is again
//! assembled. So one half-plane, y = 0, x > 0, covers the whole workspace.
//! The table is a regular (r, z) grid around home, filled by continuation
//! from home along each row, so every entry is on home's branch.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use alloc::vec::Vec;

/// An assembled configuration used as a seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchor {
    pub q: [f64; 3],
    pub tcp: [f64; 3],
    pub phi: f64,
}

#[derive(Debug, Clone, Default)]
pub(crate) struct SeedTable {
    pub(crate) r0: f64,
    pub(crate) dr: f64,
    pub(crate) z0: f64,
    pub(crate) dz: f64,
    pub(crate) nr: usize,
    pub(crate) cells: Vec<Option<Anchor>>,
    /// Per cell, the yaw seed's line in the radial fraction `t` of the cell:
    /// `[base, slope]`, the seed being `azimuth + base + t · slope`; NaN
    /// where the cell and its outer neighbour have no entry. Derived from
    /// `cells` by [`SeedTable::new`].
    pub(crate) lines: Vec<[f64; 2]>,
}

impl SeedTable {
    /// The table of `cells` (`nr` per row, rows from `z0` in steps of `dz`,
    /// cells from `r0` in steps of `dr`), with its [`lines`](Self::lines).
    pub(crate) fn new(
        r0: f64,
        dr: f64,
        z0: f64,
        dz: f64,
        nr: usize,
        cells: Vec<Option<Anchor>>,
    ) -> Self {
        let lines = cells
            .iter()
            .enumerate()
            .map(|(i, a)| {
                // the outer neighbour in the same row
                let b = if (i + 1) % nr.max(1) == 0 {
                    None
                } else {
                    cells.get(i + 1).copied().flatten()
                };
                match (a, b) {
                    (Some(a), Some(b)) => [a.phi, crate::formulas::arm::wrap(b.phi - a.phi)],
                    (Some(a), None) => [a.phi, 0.0],
                    (None, Some(b)) => [b.phi, 0.0],
                    (None, None) => [f64::NAN, 0.0],
                }
            })
            .collect();
        SeedTable {
            r0,
            dr,
            z0,
            dz,
            nr,
            cells,
            lines,
        }
    }

    /// Home's branch yaw near a TCP: linear in r between the two nearest
    /// cells of the nearest row, rotated to the TCP's azimuth.
    #[inline]
    pub(crate) fn yaw(&self, tcp: [f64; 3]) -> Option<f64> {
        if self.nr == 0 {
            return None;
        }
        let r = tcp[0].hypot(tcp[1]);
        let u = (r - self.r0) / self.dr;
        let v = ((tcp[2] - self.z0) / self.dz).round();
        // beyond the table (or NaN): no entry; checked before the casts so
        // that a huge TCP cannot overflow the indices
        let rows = self.cells.len() / self.nr;
        if !(u >= 0.0 && v >= 0.0 && u < self.nr as f64 && v < rows as f64) {
            return None;
        }
        let (k, j) = (u.floor() as usize, v as usize);
        let [base, slope] = *self.lines.get(j * self.nr + k)?;
        if base.is_nan() {
            return None;
        }
        let azimuth = tcp[1].atan2(tcp[0]);
        Some(azimuth + base + (u - k as f64) * slope)
    }

    /// Every tabulated configuration.
    pub(crate) fn anchors(&self) -> impl Iterator<Item = &Anchor> {
        self.cells.iter().flatten()
    }
}
