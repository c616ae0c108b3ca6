//! Assembled configurations on home's branch tabulated over the radial
//! half-plane when the manipulator is built: seeds for the inverse
//! kinematics (the yaw) and the forward kinematics (the whole configuration).
//!
//! The manipulator is axis-symmetric: a configuration rotated about the axis
//! by α (every arm angle and the yaw plus α, the TCP rotated) is again
//! assembled. So one half-plane, y = 0, x > 0, covers the whole workspace.
//! The table is a regular (r, z) grid around home, filled by continuation
//! from home along each row, so every entry is on home's branch.

use crate::ik::{semi_numerical, YawSeed};
use crate::model::Manipulator;

/// An assembled configuration used as a seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchor {
    pub q: [f64; 3],
    pub tcp: [f64; 3],
    pub phi: f64,
}

/// Grid spacing in r, times the manipulator's scale.
const DR: f64 = 0.05;
/// Grid spacing in z, times the scale.
const DZ: f64 = 0.1;
/// Rows above and below home's height.
const Z_ROWS: usize = 4;
/// Cells beyond home's radius.
const R_OUT: usize = 40;

#[derive(Debug, Clone, Default)]
pub(crate) struct SeedTable {
    r0: f64,
    dr: f64,
    z0: f64,
    dz: f64,
    nr: usize,
    cells: Vec<Option<Anchor>>,
}

impl SeedTable {
    /// Continuation from home along each row of the grid.
    pub(crate) fn build(m: &Manipulator) -> Self {
        let home = m.home();
        let r_home = home.tcp[0].hypot(home.tcp[1]);
        let dr = DR * m.scale();
        let dz = DZ * m.scale();
        let k_home = (r_home / dr).floor() as usize;
        let r0 = r_home - k_home as f64 * dr;
        let nr = k_home + R_OUT + 1;
        let nz = 2 * Z_ROWS + 1;
        let z0 = home.tcp[2] - Z_ROWS as f64 * dz;
        let mut cells = vec![None; nr * nz];
        // home rotated into the half-plane y = 0
        let start = home.phi - home.tcp[1].atan2(home.tcp[0]);
        for j in 0..nz {
            let z = z0 + j as f64 * dz;
            let outward = (k_home..nr).collect::<Vec<_>>();
            let inward = (0..k_home).rev().collect::<Vec<_>>();
            for ks in [outward, inward] {
                let mut seed = YawSeed::Near(start);
                for k in ks {
                    let r = r0 + k as f64 * dr;
                    if r <= 0.0 {
                        break;
                    }
                    let tcp = [r, 0.0, z];
                    match semi_numerical::solve(m, tcp, seed) {
                        Ok(sol) => {
                            seed = YawSeed::Near(sol.phi);
                            cells[j * nr + k] = Some(Anchor {
                                q: sol.q,
                                tcp,
                                phi: sol.phi,
                            });
                        }
                        Err(_) => break,
                    }
                }
            }
        }
        SeedTable {
            r0,
            dr,
            z0,
            dz,
            nr,
            cells,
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
        let row = self.cells.get(j * self.nr..(j + 1) * self.nr)?;
        let azimuth = tcp[1].atan2(tcp[0]);
        match (
            row.get(k).copied().flatten(),
            row.get(k + 1).copied().flatten(),
        ) {
            (Some(a), Some(b)) => {
                let t = u - k as f64;
                Some(azimuth + a.phi + t * crate::arm::wrap(b.phi - a.phi))
            }
            (Some(a), None) => Some(azimuth + a.phi),
            (None, Some(b)) => Some(azimuth + b.phi),
            (None, None) => None,
        }
    }

    /// Every tabulated configuration.
    pub(crate) fn anchors(&self) -> impl Iterator<Item = &Anchor> {
        self.cells.iter().flatten()
    }
}
