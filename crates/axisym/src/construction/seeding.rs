//! Filling the seed table ([`SeedTable`]) when a manipulator is built:
//! assembled configurations on home's branch over the radial half-plane, by
//! continuation from home along each row of an (r, z) grid.

use crate::manipulator::seed_table::{Anchor, SeedTable};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::solution::YawSeed;
use crate::solvers::ik::semi_numerical;
use alloc::vec;
use alloc::vec::Vec;

/// Grid spacing in r, times the manipulator's scale.
const DR: f64 = 0.05;
/// Grid spacing in z, times the scale.
const DZ: f64 = 0.1;
/// Rows above and below home's height.
const Z_ROWS: usize = 4;
/// Cells beyond home's radius.
const R_OUT: usize = 40;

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
        SeedTable::new(r0, dr, z0, dz, nr, cells)
    }
}
