//! The [`Dynamics`] of a manipulator: its mass model checked and laid out
//! once, per link of the manipulator.

use super::error::DynamicsError;
use crate::construction::build::check_mass;
use crate::manipulator::Manipulator;
use crate::model::mass::MassModel;
use alloc::vec::Vec;

/// The inverse dynamics of one manipulator with one mass model (see the
/// [module docs](super) for the model and the equations).
///
/// Built once ([`Dynamics::new`], [`Dynamics::with_mass`]); every call
/// ([`Dynamics::inverse`], [`Dynamics::terms`], [`Dynamics::energy`]) takes
/// the manipulator it was built for and a closed
/// [`Configuration`](crate::analysis::Configuration), and allocates nothing.
///
/// ```
/// use axisym::analysis::Configuration;
/// use axisym::dynamics::Dynamics;
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let mass = axisym::MassModel { platform_mass: 2.0, ..Default::default() };
/// let dynamics = Dynamics::with_mass(&m, &mass).unwrap();
/// let c = Configuration::from(m.home());
/// // at rest, the torques hold the platform's weight
/// let tau = dynamics.inverse(&m, &c, [0.0; 3], [0.0; 3]).unwrap();
/// let terms = dynamics.terms(&m, &c, [0.0; 3]).unwrap();
/// assert_eq!(tau, terms.gravity);
/// assert!(tau.iter().any(|t| t.abs() > 1e-3));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Dynamics {
    pub(crate) mass: MassModel,
    /// The mass of each of the manipulator's links, arm by arm (its order of
    /// links, which is the file's).
    pub(crate) link_mass: Vec<f64>,
}

impl Dynamics {
    /// The dynamics with the robot file's mass model, `m.spec().mass`.
    ///
    /// # Errors
    ///
    /// [`DynamicsError::NoMassModel`] when the robot has none.
    pub fn new(m: &Manipulator) -> Result<Dynamics, DynamicsError> {
        match &m.spec().mass {
            Some(mass) => Dynamics::with_mass(m, mass),
            None => Err(DynamicsError::NoMassModel),
        }
    }

    /// The dynamics with a given mass model (checked as the robot file's).
    ///
    /// ```
    /// let m = axisym::presets::get("symmetric-parallel").unwrap();
    /// let bad = axisym::MassModel { payload: -1.0, ..Default::default() };
    /// let err = axisym::dynamics::Dynamics::with_mass(&m, &bad).unwrap_err();
    /// assert!(err.to_string().contains("payload"));
    /// ```
    ///
    /// # Errors
    ///
    /// [`DynamicsError::InvalidMass`] naming the field: a negative or
    /// non-finite value, or a `link_mass` with neither one value nor one per
    /// link.
    pub fn with_mass(m: &Manipulator, mass: &MassModel) -> Result<Dynamics, DynamicsError> {
        let count = m.links.len();
        check_mass(mass, count).map_err(DynamicsError::InvalidMass)?;
        let link_mass = (0..count).map(|i| mass.link_mass_of(i, count)).collect();
        Ok(Dynamics {
            mass: mass.clone(),
            link_mass,
        })
    }

    /// The mass model.
    pub fn mass(&self) -> &MassModel {
        &self.mass
    }

    /// The total moving mass (kg): links, platform and payload (the arms
    /// are given by their inertia only).
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let mass = axisym::MassModel { link_mass: vec![0.5], payload: 1.0, ..Default::default() };
    /// let d = axisym::dynamics::Dynamics::with_mass(&m, &mass).unwrap();
    /// assert_eq!(d.moving_mass(), 6.0 * 0.5 + 1.0);
    /// ```
    pub fn moving_mass(&self) -> f64 {
        self.link_mass.iter().sum::<f64>() + self.mass.platform_mass + self.mass.payload
    }

    pub(crate) fn check(&self, m: &Manipulator) -> Result<(), DynamicsError> {
        if m.links.len() == self.link_mass.len() {
            Ok(())
        } else {
            Err(DynamicsError::OtherManipulator {
                built: self.link_mass.len(),
                given: m.links.len(),
            })
        }
    }
}
