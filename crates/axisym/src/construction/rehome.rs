//! Home from the arm readings, and re-homing an edited description.
//!
//! A robot file's home must close: every link at its length, every arm in
//! its declared working mode. Change one length (to model the robot as
//! built) and the old home no longer closes. This module finds the home
//! again, keeping what the user knows:
//!
//! * [`Keep::Tcp`]: home's TCP stays; the yaw is the root of the coupled
//!   arm's eliminated equation (eq. 14/15) nearest the given one at which
//!   every link closes in its declared mode.
//! * [`Keep::Readings`]: the arms' readings at home stay (the description's
//!   `q`, else the readings of its old pose, each arm from its constraint
//!   link); the pose is the assembly of those readings, by the forward
//!   kinematics by elimination, nearest the old pose.
//!
//! ```
//! use axisym::rehome::{self, Keep};
//! let mut spec = axisym::presets::spec("tau-triangular").unwrap();
//! spec.arms[0].links[2].l += 1e-3; // the coupled arm's third link, 1 mm longer
//! assert!(axisym::Manipulator::new(spec.clone()).is_err());
//! let fixed = rehome::rehome(&spec, Keep::Tcp).unwrap();
//! assert_eq!(fixed.home.tcp, spec.home.tcp);
//! assert!(axisym::Manipulator::new(fixed).is_ok());
//! ```

use super::build::{check_values, folded, scale_of};
use super::home::{arm_angles, readings};
use super::readings::Readings;
use crate::formulas::arm::wrap;
use crate::formulas::coupled::Coupled;
use crate::formulas::length_equation::LinkConstants;
use crate::formulas::structure;
use crate::formulas::yaw_roots;
use crate::manipulator::Manipulator;
use crate::model::error::ModelError;
use crate::model::spec::{Home, ManipulatorSpec, STRUCTURE_TOLERANCE};
use alloc::vec::Vec;

/// What [`rehome`] keeps of the description's home.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Keep {
    /// Home's TCP; the yaw is solved nearest the given one.
    Tcp,
    /// The arms' readings at home; the pose is found by the forward
    /// kinematics, nearest the given one.
    Readings,
}

/// The geometry the solvers see (offsets folded), before home is known.
struct Geometry {
    spec: ManipulatorSpec,
    constraints: [LinkConstants; 4],
    scale: f64,
}

impl Geometry {
    fn new(spec: &ManipulatorSpec) -> Result<Self, ModelError> {
        check_values(spec)?;
        let spec = folded(spec);
        let scale = scale_of(&spec);
        let structure = structure::detect(&spec.arms, STRUCTURE_TOLERANCE * scale)?;
        let constraints = structure.constraints(&spec.arms);
        Ok(Geometry {
            spec,
            constraints,
            scale,
        })
    }

    fn readings(&self) -> Readings<'_> {
        Readings {
            spec: &self.spec,
            constraints: &self.constraints,
            scale: self.scale,
        }
    }
}

/// Every assembly of the arm readings `q` (rad) with each arm in its
/// declared working mode: the candidates for home (`q` set in each). The
/// description's own home is not used.
///
/// ```
/// let spec = axisym::presets::spec("tau-triangular").unwrap();
/// let q = axisym::Manipulator::new(spec.clone()).unwrap().home().q;
/// let homes = axisym::rehome::assemblies(&spec, q).unwrap();
/// assert!(homes.iter().any(|h| (0..3).all(|k| (h.tcp[k] - spec.home.tcp[k]).abs() < 1e-9)));
/// ```
///
/// # Errors
///
/// A [`ModelError`] when the links themselves are invalid (values,
/// structure), or [`ModelError::NonFiniteHome`] for a non-finite reading.
pub fn assemblies(spec: &ManipulatorSpec, q: [f64; 3]) -> Result<Vec<Home>, ModelError> {
    if !q.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFiniteHome { field: "q" });
    }
    Ok(Geometry::new(spec)?.readings().assemblies(q).0)
}

/// Home from the arm readings `q` (rad): the assembly of [`assemblies`]
/// nearest to `tcp` (m) and `yaw` (rad) where given (distance in the scale
/// and radians, summed), or the only one.
///
/// # Errors
///
/// [`ModelError::HomeReadingsDoNotAssemble`] when the readings have no
/// assembly in the declared modes, [`ModelError::HomeAmbiguous`] when they
/// have several and neither hint is given, or the errors of [`assemblies`].
pub fn from_readings(
    spec: &ManipulatorSpec,
    q: [f64; 3],
    tcp: Option<[f64; 3]>,
    yaw: Option<f64>,
) -> Result<Home, ModelError> {
    if !q.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFiniteHome { field: "q" });
    }
    Geometry::new(spec)?.readings().choose(q, tcp, yaw)
}

/// Home's yaw at the description's TCP: the root of the coupled arm's
/// eliminated equation nearest the given yaw at which every link closes in
/// its declared working mode (`q` not set).
///
/// # Errors
///
/// The [`ModelError`] of the nearest root (or of the given yaw, when the
/// equation has no root) when none closes, or of the links themselves.
pub fn keep_tcp(spec: &ManipulatorSpec) -> Result<Home, ModelError> {
    let geometry = Geometry::new(spec)?;
    let tcp = spec.home.tcp;
    let yaw = spec.home.yaw;
    let coupled = Coupled::new(&geometry.constraints, tcp);
    let mut roots: Vec<f64> = yaw_roots::all(&coupled).as_slice().to_vec();
    roots.sort_by(|a, b| wrap(a - yaw).abs().total_cmp(&wrap(b - yaw).abs()));
    let mut first = None;
    for phi in roots {
        match arm_angles(
            &geometry.spec,
            &geometry.constraints,
            tcp,
            phi,
            geometry.scale,
        ) {
            Ok(_) => {
                return Ok(Home {
                    tcp,
                    yaw: wrap(phi),
                    q: None,
                })
            }
            Err(e) => {
                first.get_or_insert(e);
            }
        }
    }
    match first {
        Some(e) => Err(e),
        None => arm_angles(
            &geometry.spec,
            &geometry.constraints,
            tcp,
            yaw,
            geometry.scale,
        )
        .map(|_| Home { tcp, yaw, q: None }),
    }
}

/// Home kept by the readings: the description's `q`, else the readings of
/// its pose (each arm from its constraint link in the declared mode); the
/// pose is the assembly nearest the description's ([`from_readings`]).
///
/// # Errors
///
/// As [`from_readings`]; [`ModelError::HomeDoesNotClose`] when an arm
/// cannot reach its pose to give a reading.
pub fn keep_readings(spec: &ManipulatorSpec) -> Result<Home, ModelError> {
    let q = match spec.home.q {
        Some(q) => q,
        None => {
            let geometry = Geometry::new(spec)?;
            readings(
                &geometry.spec,
                &geometry.constraints,
                spec.home.tcp,
                spec.home.yaw,
            )?
        }
    };
    from_readings(spec, q, Some(spec.home.tcp), Some(spec.home.yaw))
}

/// The description with its home solved again, keeping `keep`
/// ([`keep_tcp`] or [`keep_readings`]), checked to build.
///
/// # Errors
///
/// The [`ModelError`] of the solve, or of [`Manipulator::new`] on the result.
pub fn rehome(spec: &ManipulatorSpec, keep: Keep) -> Result<ManipulatorSpec, ModelError> {
    let home = match keep {
        Keep::Tcp => keep_tcp(spec)?,
        Keep::Readings => keep_readings(spec)?,
    };
    let mut out = spec.clone();
    out.home = home;
    Manipulator::new(out.clone())?;
    Ok(out)
}
