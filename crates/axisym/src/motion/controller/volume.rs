//! Bounds of the IK's first and second derivatives over a box of TCP
//! positions, and the TCP limits they give.

use super::error::ControllerError;
use crate::analysis::{path_derivatives, Configuration};
use crate::manipulator::Manipulator;
use crate::model::drives::Drives;
use crate::solvers::ik::PathIk;
use alloc::vec::Vec;

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// How much the bounds sampled on the grid are raised, for what lies
/// between its points (the grid is fine enough that the derivatives change
/// by less between neighbours).
pub const SAMPLING_MARGIN: f64 = 0.05;

/// A box of TCP positions in the robot's frame (m): where a program runs.
///
/// ```
/// use axisym::motion::controller::WorkVolume;
/// let v = WorkVolume::new([1.0, -0.2, -0.1], [1.4, 0.2, 0.1])?;
/// assert_eq!(v.grid([3, 3, 2]).count(), 18);
/// assert!(WorkVolume::new([1.0, 0.0, 0.0], [0.5, 1.0, 1.0]).is_err());
/// # Ok::<(), axisym::motion::controller::ControllerError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorkVolume {
    /// The lower corner (m).
    pub min: [f64; 3],
    /// The upper corner (m).
    pub max: [f64; 3],
}

impl WorkVolume {
    /// The box between two corners.
    ///
    /// # Errors
    ///
    /// [`ControllerError::InvalidVolume`] unless every coordinate is finite
    /// and `min < max` on every axis.
    pub fn new(min: [f64; 3], max: [f64; 3]) -> Result<Self, ControllerError> {
        if (0..3).all(|k| min[k].is_finite() && max[k].is_finite() && min[k] < max[k]) {
            Ok(WorkVolume { min, max })
        } else {
            Err(ControllerError::InvalidVolume { min, max })
        }
    }

    /// The points of a grid of `n[k]` (at least 2) points along each axis,
    /// corners included.
    pub fn grid(&self, n: [usize; 3]) -> impl Iterator<Item = [f64; 3]> + '_ {
        let n = n.map(|c| c.max(2));
        let at = move |k: usize, i: usize| {
            self.min[k] + (self.max[k] - self.min[k]) * i as f64 / (n[k] - 1) as f64
        };
        (0..n[2]).flat_map(move |iz| {
            (0..n[1]).flat_map(move |iy| (0..n[0]).map(move |ix| [at(0, ix), at(1, iy), at(2, iz)]))
        })
    }

    /// Whether `p` lies in the box.
    pub fn contains(&self, p: [f64; 3]) -> bool {
        (0..3).all(|k| self.min[k] <= p[k] && p[k] <= self.max[k])
    }
}

/// The IK's rates over a [`WorkVolume`], sampled on a grid: for each arm
/// the largest row norm `‖∂q_k/∂p‖` (rad/m) and the largest Frobenius norm
/// of the Hessian `∂²q_k/∂p²` (rad/m², a bound of its operator norm), each
/// raised by [`SAMPLING_MARGIN`].
#[derive(Debug, Clone, PartialEq)]
pub struct VolumeBounds {
    /// The volume.
    pub volume: WorkVolume,
    /// `max ‖∂q_k/∂p‖` over the volume (rad/m).
    pub jacobian: [f64; 3],
    /// `max ‖∂²q_k/∂p²‖_F` over the volume (rad/m²).
    pub hessian: [f64; 3],
    /// The row norms at each grid point.
    rows: Vec<[f64; 3]>,
}

/// TCP limits for a Cartesian planner (LinuxCNC's `[TRAJ]` and axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TcpLimits {
    /// The TCP speed limit (m/s).
    pub velocity: f64,
    /// The TCP acceleration limit `A` (m/s²): `‖J_k‖ A ≤ (1 − reserve) a_k`
    /// over the volume.
    pub acceleration: f64,
    /// The share of each joint's acceleration limit kept for the
    /// velocity-product term.
    pub reserve: f64,
    /// Whether `velocity` keeps the joints within their limits for any
    /// program in the volume (else only for programs through
    /// [`super::post`]).
    pub any_program: bool,
}

/// The IK's Jacobian rows' norms `‖∂q_k/∂p‖`, the Hessians' Frobenius
/// norms and the readings at `tcp`, the Hessian by polarisation of `uᵀ H u` (the second
/// derivative along a straight line, `p'' = 0`).
pub(super) fn rates_at(
    m: &Manipulator,
    ik: &mut PathIk<'_>,
    tcp: [f64; 3],
) -> Result<([f64; 3], [f64; 3], [f64; 3]), ControllerError> {
    let sol = ik
        .solve(tcp)
        .map_err(|reason| ControllerError::VolumeUnreachable { tcp, reason })?;
    let q = sol.q;
    let c = Configuration::new(tcp, sol);
    let second = |u: [f64; 3]| -> Result<[f64; 3], ControllerError> {
        path_derivatives(m, &c, u, [0.0; 3])
            .map(|d| d.ddq)
            .map_err(|_| ControllerError::VolumeSingular {
                tcp,
                norm: f64::INFINITY,
            })
    };
    let d = path_derivatives(m, &c, [1.0, 0.0, 0.0], [0.0; 3]).map_err(|_| {
        ControllerError::VolumeSingular {
            tcp,
            norm: f64::INFINITY,
        }
    })?;
    let j = d.dq_dx;
    let rows =
        [0, 1, 2].map(|k| (j[(k, 0)].powi(2) + j[(k, 1)].powi(2) + j[(k, 2)].powi(2)).sqrt());
    let e = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let diagonal = [d.ddq, second(e[1])?, second(e[2])?];
    let mut hessian = [0.0; 3];
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        let sum = second([e[a][0] + e[b][0], e[a][1] + e[b][1], e[a][2] + e[b][2]])?;
        for k in 0..3 {
            // H(e_a, e_b) = (H(e_a + e_b) - H(e_a) - H(e_b)) / 2, twice in ‖·‖_F
            let off = 0.5 * (sum[k] - diagonal[a][k] - diagonal[b][k]);
            hessian[k] += 2.0 * off * off;
        }
    }
    for k in 0..3 {
        hessian[k] = (hessian[k] + (0..3).map(|a| diagonal[a][k].powi(2)).sum::<f64>()).sqrt();
    }
    if !rows.iter().chain(&hessian).all(|v| v.is_finite()) {
        return Err(ControllerError::VolumeSingular {
            tcp,
            norm: rows.iter().fold(0.0, |a, b| a.max(*b)),
        });
    }
    Ok((rows, hessian, q))
}

impl VolumeBounds {
    /// Samples the volume on a grid of `n` points per axis: every point must
    /// be reachable, regular, and within the drives' position ranges.
    ///
    /// ```
    /// use axisym::motion::controller::{VolumeBounds, WorkVolume};
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let v = WorkVolume::new([1.1, -0.1, -0.05], [1.3, 0.1, 0.05])?;
    /// let b = VolumeBounds::over(&m, v, [5, 5, 3])?;
    /// assert!(b.jacobian.iter().all(|j| *j > 0.0 && j.is_finite()));
    /// # Ok::<(), axisym::motion::controller::ControllerError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// [`ControllerError::VolumeUnreachable`], [`ControllerError::VolumeSingular`]
    /// or [`ControllerError::VolumeOutsideRange`] naming the first such point.
    pub fn over(
        m: &Manipulator,
        volume: WorkVolume,
        n: [usize; 3],
    ) -> Result<Self, ControllerError> {
        let drives = &m.spec().drives;
        let mut ik = PathIk::new(m);
        let mut jacobian = [0.0_f64; 3];
        let mut hessian = [0.0_f64; 3];
        let mut rows = Vec::new();
        for tcp in volume.grid(n) {
            let (r, h, q) = rates_at(m, &mut ik, tcp)?;
            if let (Some(range), Some(arm)) = (drives.position, drives.outside_position(q)) {
                return Err(ControllerError::VolumeOutsideRange {
                    tcp,
                    arm,
                    q: q[arm - 1],
                    range: range[arm - 1],
                });
            }
            for k in 0..3 {
                jacobian[k] = jacobian[k].max(r[k]);
                hessian[k] = hessian[k].max(h[k]);
            }
            rows.push(r);
        }
        Ok(VolumeBounds {
            volume,
            jacobian: jacobian.map(|v| v * (1.0 + SAMPLING_MARGIN)),
            hessian: hessian.map(|v| v * (1.0 + SAMPLING_MARGIN)),
            rows,
        })
    }

    /// The TCP limits that keep the joints within the drives' velocity and
    /// acceleration limits over the volume. `A = (1 − reserve) min_k a_k /
    /// max‖J_k‖`; the speed is `min_k min(v_k / max‖J_k‖, √(reserve a_k /
    /// max‖H_k‖))` with `any_program`, else the largest over the volume of
    /// `min_k v_k / ‖J_k(p)‖` (the fastest the TCP may go in every direction
    /// somewhere: [`super::post`] lowers each feed to what the joints allow
    /// where it runs).
    ///
    /// # Errors
    ///
    /// [`ControllerError::MissingDrive`] without velocity or acceleration
    /// limits, [`ControllerError::InvalidOption`] for a reserve not in
    /// (0, 1).
    pub fn tcp_limits(
        &self,
        drives: &Drives,
        reserve: f64,
        any_program: bool,
    ) -> Result<TcpLimits, ControllerError> {
        if !(reserve > 0.0 && reserve < 1.0) {
            return Err(ControllerError::InvalidOption {
                option: "reserve",
                value: reserve,
                rule: "between 0 and 1 (a share of each joint's acceleration limit)",
            });
        }
        let v = drives
            .velocity
            .ok_or(ControllerError::MissingDrive { field: "velocity" })?;
        let a = drives.acceleration.ok_or(ControllerError::MissingDrive {
            field: "acceleration",
        })?;
        let acceleration = (0..3)
            .map(|k| (1.0 - reserve) * a[k] / self.jacobian[k])
            .fold(f64::INFINITY, f64::min);
        let everywhere = (0..3)
            .map(|k| (v[k] / self.jacobian[k]).min((reserve * a[k] / self.hessian[k]).sqrt()))
            .fold(f64::INFINITY, f64::min);
        let velocity = if any_program {
            everywhere
        } else {
            self.rows
                .iter()
                .map(|r| {
                    (0..3)
                        .map(|k| v[k] / (r[k] * (1.0 + SAMPLING_MARGIN)))
                        .fold(f64::INFINITY, f64::min)
                })
                .fold(everywhere, f64::max)
        };
        Ok(TcpLimits {
            velocity,
            acceleration,
            reserve,
            any_program,
        })
    }
}
