//! Home from the arm readings `q`: every assembly of the readings with each
//! arm in its declared working mode, by the forward kinematics by
//! elimination (`solvers/fk/elimination.rs`) on the constraints alone
//! (the manipulator does not exist yet), and the choice among them.

use super::home::arm_angles;
use crate::formulas::arm::wrap;
use crate::formulas::closure::link_error;
use crate::formulas::length_equation::LinkConstants;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::ModelError;
use crate::model::spec::{Home, ManipulatorSpec, HOME_TOLERANCE};
use crate::solvers::fk::all::polish;
use crate::solvers::fk::elimination::Spheres;
use alloc::vec::Vec;

/// Readings this close (rad) to the given ones are the same.
const SAME_READING: f64 = 1e-6;

/// The geometry the solvers see (offsets folded), before home is known.
pub(super) struct Readings<'a> {
    /// The description, offsets folded into θ.
    pub spec: &'a ManipulatorSpec,
    /// The four independent constraints.
    pub constraints: &'a [LinkConstants; 4],
    /// The scale (m).
    pub scale: f64,
}

impl Readings<'_> {
    /// The assemblies of the readings `q` with every arm in its declared
    /// working mode, and how many assemblies are in other modes.
    pub(super) fn assemblies(&self, q: [f64; 3]) -> (Vec<Home>, usize) {
        let mut found: Vec<Home> = Vec::new();
        let mut others = 0;
        let arms = q.map(f64::sin_cos);
        let spheres = Spheres::of(self.constraints, self.scale, &arms);
        let equation = spheres.equation();
        if equation.is_zero() {
            return (found, others);
        }
        let mut seen: Vec<([f64; 3], f64)> = Vec::new();
        for (phi, c, s) in equation.roots().with_cos_sin() {
            let tcps = spheres.tcps_at(c, s);
            for start in &tcps.tcp[..tcps.len] {
                let Some((tcp, phi, (c, s), _)) = polish(self.scale, &spheres, *start, phi, (c, s))
                else {
                    continue;
                };
                if seen.iter().any(|(t, p)| {
                    wrap(p - phi).abs() <= 1e-9
                        && (0..3).all(|k| (t[k] - tcp[k]).abs() <= 1e-7 * self.scale)
                }) {
                    continue;
                }
                seen.push((tcp, phi));
                let closes = self.spec.arms.iter().enumerate().all(|(i, arm)| {
                    arm.links.iter().all(|link| {
                        link_error(link, q[i], tcp, c, s).abs() <= HOME_TOLERANCE * self.scale
                    })
                });
                if !closes {
                    continue;
                }
                let declared = arm_angles(self.spec, self.constraints, tcp, phi, self.scale)
                    .is_ok_and(|at| (0..3).all(|i| wrap(at[i] - q[i]).abs() <= SAME_READING));
                if declared {
                    found.push(Home {
                        tcp,
                        yaw: phi,
                        q: Some(q),
                    });
                } else {
                    others += 1;
                }
            }
        }
        (found, others)
    }

    /// The assembly of the readings `q` nearest to `tcp` and `yaw` where
    /// given (distance in the scale and radians, summed), or the only one.
    pub(super) fn choose(
        &self,
        q: [f64; 3],
        tcp: Option<[f64; 3]>,
        yaw: Option<f64>,
    ) -> Result<Home, ModelError> {
        let (found, others) = self.assemblies(q);
        if found.len() > 1 && tcp.is_none() && yaw.is_none() {
            return Err(ModelError::HomeAmbiguous {
                tcps: found.iter().map(|h| h.tcp).collect(),
            });
        }
        let distance = |h: &Home| {
            let d_tcp = tcp.map_or(0.0, |t| {
                let d = [h.tcp[0] - t[0], h.tcp[1] - t[1], h.tcp[2] - t[2]];
                (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() / self.scale
            });
            let d_yaw = yaw.map_or(0.0, |y| wrap(h.yaw - y).abs());
            d_tcp + d_yaw
        };
        found
            .iter()
            .min_by(|a, b| distance(a).total_cmp(&distance(b)))
            .copied()
            .ok_or(ModelError::HomeReadingsDoNotAssemble { q, others })
    }
}
