//! Bounds of the IK's first and second derivatives over a box of TCP
//! positions, and the TCP limits they give.

use super::error::ControllerError;
use crate::analysis::{path_derivatives, Configuration};
use crate::manipulator::Manipulator;
use crate::model::drives::Drives;
use crate::solvers::ik::PathIk;
use alloc::vec::Vec;
use core::f64::consts::PI;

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
    /// `max ‖∂q_k/∂p‖₁` over the volume (rad/m): the sum of the row's
    /// magnitudes, which bounds `|∂q_k/∂p · p̈|` when each axis's
    /// acceleration is limited on its own, as LinuxCNC limits them.
    pub jacobian_l1: [f64; 3],
    /// The Jacobian `∂q/∂p` (rows per arm) and the Hessians at each grid
    /// point.
    derivatives: Vec<Derivatives>,
}

/// The IK's Jacobian (rows per arm) and Hessians (per arm) at a point.
type Derivatives = ([[f64; 3]; 3], [[[f64; 3]; 3]; 3]);

/// TCP limits for a Cartesian planner (LinuxCNC's `[TRAJ]` and axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TcpLimits {
    /// The TCP speed limit (m/s).
    pub velocity: f64,
    /// Each axis's acceleration limit `a_axis` (m/s²): `‖J_k‖₁ a_axis ≤
    /// (1 − reserve) a_k` over the volume, so that `|J_k p̈| ≤ (1 −
    /// reserve) a_k` whatever the direction, as long as every axis keeps
    /// `|p̈_i| ≤ a_axis`.
    pub axis_acceleration: f64,
    /// The TCP acceleration that those axis limits allow at most, `√3
    /// a_axis` (m/s²): for the `[TRAJ]` limit, which LinuxCNC 2.9 was seen
    /// not to apply to the vector (a diagonal line accelerated at 459 mm/s²
    /// under a 405 mm/s² limit, each axis at its own limit), so that it
    /// never binds before the axes' limits.
    pub acceleration: f64,
    /// The share of each joint's acceleration limit kept for the
    /// velocity-product term.
    pub reserve: f64,
    /// Whether `velocity` keeps the joints within their limits for any
    /// program in the volume (else only for programs through
    /// [`super::post()`]).
    pub any_program: bool,
}

/// What [`rates_at`] finds at a point.
pub(super) struct Rates {
    /// `‖∂q_k/∂p‖` (rad/m).
    pub rows: [f64; 3],
    /// `‖∂²q_k/∂p²‖_F` (rad/m²).
    pub hessian: [f64; 3],
    /// The readings (rad).
    pub q: [f64; 3],
    /// `∂q/∂p`, a row per arm (rad/m).
    pub jacobian: [[f64; 3]; 3],
    /// `∂²q_k/∂p²` per arm (rad/m²).
    pub hessians: [[[f64; 3]; 3]; 3],
}

/// The IK's Jacobian rows' norms `‖∂q_k/∂p‖`, the Hessians' Frobenius
/// norms, the readings and the Jacobian at `tcp`, the Hessian by polarisation of `uᵀ H u` (the second
/// derivative along a straight line, `p'' = 0`).
pub(super) fn rates_at(
    m: &Manipulator,
    ik: &mut PathIk<'_>,
    tcp: [f64; 3],
) -> Result<Rates, ControllerError> {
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
    // H_k, a symmetric matrix per arm
    let mut full = [[[0.0; 3]; 3]; 3];
    for (k, h) in full.iter_mut().enumerate() {
        for a in 0..3 {
            h[a][a] = diagonal[a][k];
        }
    }
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        let sum = second([e[a][0] + e[b][0], e[a][1] + e[b][1], e[a][2] + e[b][2]])?;
        for (k, h) in full.iter_mut().enumerate() {
            // H(e_a, e_b) = (H(e_a + e_b) - H(e_a) - H(e_b)) / 2
            let off = 0.5 * (sum[k] - diagonal[a][k] - diagonal[b][k]);
            h[a][b] = off;
            h[b][a] = off;
        }
    }
    let hessian = full.map(|h| h.iter().flatten().map(|x| x * x).sum::<f64>().sqrt());
    if !rows.iter().chain(&hessian).all(|v| v.is_finite()) {
        return Err(ControllerError::VolumeSingular {
            tcp,
            norm: rows.iter().fold(0.0, |a, b| a.max(*b)),
        });
    }
    let jacobian = [0, 1, 2].map(|k| [j[(k, 0)], j[(k, 1)], j[(k, 2)]]);
    Ok(Rates {
        rows,
        hessian,
        q,
        jacobian,
        hessians: full,
    })
}

/// The grid [`WorkVolume::around`] tries each box on.
const SEARCH_GRID: [usize; 3] = [7, 7, 5];

impl WorkVolume {
    /// The largest box centred on `center`, `2w` wide in x and y and `w`
    /// high, whose every point (on a grid) is reachable, within the drives'
    /// position ranges, and where no arm's rate `‖∂q_k/∂p‖` exceeds
    /// `growth` times its value at the centre (away from singularities);
    /// `w` by bisection up to `max_half_width` (m).
    ///
    /// ```
    /// use axisym::motion::controller::WorkVolume;
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let v = WorkVolume::around(&m, [1.2, 0.0, 0.0], 3.0, 2.0)?;
    /// assert!(v.max[0] - v.min[0] > 0.2);
    /// # Ok::<(), axisym::motion::controller::ControllerError>(())
    /// ```
    ///
    /// # Errors
    ///
    /// As [`VolumeBounds::over`] at `center` itself;
    /// [`ControllerError::InvalidOption`] for a growth not above 1.
    pub fn around(
        m: &Manipulator,
        center: [f64; 3],
        growth: f64,
        max_half_width: f64,
    ) -> Result<WorkVolume, ControllerError> {
        if !(growth > 1.0 && growth.is_finite()) {
            return Err(ControllerError::InvalidOption {
                option: "growth",
                value: growth,
                rule: "a finite number above 1",
            });
        }
        let mut ik = PathIk::new(m);
        let home_rows = rates_at(m, &mut ik, center)?.rows;
        let make = |w: f64| WorkVolume {
            min: [center[0] - w, center[1] - w, center[2] - 0.5 * w],
            max: [center[0] + w, center[1] + w, center[2] + 0.5 * w],
        };
        let fits = |w: f64| match VolumeBounds::over(m, make(w), SEARCH_GRID) {
            Ok(b) => {
                (0..3).all(|k| b.jacobian[k] <= growth * home_rows[k] * (1.0 + SAMPLING_MARGIN))
            }
            Err(_) => false,
        };
        let (mut low, mut high) = (0.0, max_half_width);
        if fits(high) {
            return Ok(make(high));
        }
        for _ in 0..20 {
            let mid = 0.5 * (low + high);
            if fits(mid) {
                low = mid;
            } else {
                high = mid;
            }
        }
        WorkVolume::new(make(low).min, make(low).max)
    }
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
        let mut jacobian_l1 = [0.0_f64; 3];
        let mut derivatives = Vec::new();
        for tcp in volume.grid(n) {
            let rates = rates_at(m, &mut ik, tcp)?;
            let (r, h, q) = (rates.rows, rates.hessian, rates.q);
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
                let l1 = rates.jacobian[k].iter().map(|x| x.abs()).sum::<f64>();
                jacobian_l1[k] = jacobian_l1[k].max(l1);
            }
            derivatives.push((rates.jacobian, rates.hessians));
        }
        Ok(VolumeBounds {
            volume,
            jacobian: jacobian.map(|v| v * (1.0 + SAMPLING_MARGIN)),
            hessian: hessian.map(|v| v * (1.0 + SAMPLING_MARGIN)),
            jacobian_l1: jacobian_l1.map(|v| v * (1.0 + SAMPLING_MARGIN)),
            derivatives,
        })
    }

    /// The TCP limits that keep the joints within the drives' velocity and
    /// acceleration limits over the volume. Each axis's acceleration
    /// `a_axis = (1 − reserve) min_k a_k / max‖J_k‖₁`; the speed is `min_k min(v_k / max‖J_k‖, √(reserve a_k /
    /// max‖H_k‖))` with `any_program`, else the largest over the volume and
    /// over directions `u` (256 on a half sphere) of `min_k v_k / |J_k(p) u|`:
    /// the fastest the joints allow in some direction somewhere, a cap that
    /// no feed of [`super::post()`] exceeds (it lowers each feed to what the
    /// joints allow where and in the direction it runs).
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
        let axis_acceleration = (0..3)
            .map(|k| (1.0 - reserve) * a[k] / self.jacobian_l1[k])
            .fold(f64::INFINITY, f64::min);
        let everywhere = (0..3)
            .map(|k| (v[k] / self.jacobian[k]).min((reserve * a[k] / self.hessian[k]).sqrt()))
            .fold(f64::INFINITY, f64::min);
        let velocity = if any_program {
            everywhere
        } else {
            // the fastest that the joints allow in some direction somewhere,
            // by velocity and by the velocity-product term within the room
            // that A leaves: no feed of `post` is above it, so LinuxCNC's
            // cap never slows one
            let directions = sphere();
            let grow = 1.0 + SAMPLING_MARGIN;
            self.derivatives
                .iter()
                .map(|(j, h)| {
                    let dot = |r: [f64; 3], u: &[f64; 3]| r[0] * u[0] + r[1] * u[1] + r[2] * u[2];
                    directions
                        .iter()
                        .map(|u| {
                            (0..3)
                                .map(|k| {
                                    let l1 = j[k].iter().map(|x| x.abs()).sum::<f64>();
                                    let room = a[k] - axis_acceleration * l1 * grow;
                                    let curve =
                                        dot([dot(h[k][0], u), dot(h[k][1], u), dot(h[k][2], u)], u);
                                    let by_velocity = v[k] / (dot(j[k], u).abs() * grow);
                                    let by_acceleration =
                                        (room.max(0.0) / (curve.abs() * grow)).sqrt();
                                    by_velocity.min(by_acceleration)
                                })
                                .fold(f64::INFINITY, f64::min)
                        })
                        .fold(0.0, f64::max)
                })
                .fold(everywhere, f64::max)
        };
        Ok(TcpLimits {
            velocity,
            axis_acceleration,
            acceleration: 3f64.sqrt() * axis_acceleration,
            reserve,
            any_program,
        })
    }
}

/// Directions spread over a half sphere (a Fibonacci lattice; `u` and `−u`
/// give the same rates).
fn sphere() -> Vec<[f64; 3]> {
    const N: usize = 256;
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..N)
        .map(|i| {
            let z = (i as f64 + 0.5) / N as f64;
            let r = (1.0 - z * z).sqrt();
            let a = golden * i as f64;
            [r * a.cos(), r * a.sin(), z]
        })
        .collect()
}
