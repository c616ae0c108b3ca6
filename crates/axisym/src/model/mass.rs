//! The mass model, the robot file's optional `[mass]` table (SI units,
//! gravity along −z): what the inverse dynamics (`axisym::dynamics`) needs.

use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// Standard gravity (m/s²), the default of [`MassModel::gravity`].
pub const STANDARD_GRAVITY: f64 = 9.81;

fn standard_gravity() -> f64 {
    STANDARD_GRAVITY
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

fn is_zero3(x: &[f64; 3]) -> bool {
    x.iter().all(|v| *v == 0.0)
}

/// The mass model of the robot (`[mass]` in the robot file).
///
/// * each upper arm turns about the column axis with moment of inertia
///   `arm_inertia[k]` (kg·m², rotor and gearbox reflected inertia included);
///   gravity does no work on it;
/// * each link is a uniform slender rod between its two joint centres, mass
///   `link_mass` (one value for all links, or one per link in the file's
///   order): kinetic energy `m/6 (|v_a|² + v_a·v_b + |v_b|²)`, potential
///   `m g (z_a + z_b)/2`, no spin about its own axis;
/// * the platform translates and yaws: `platform_mass` at `platform_com`
///   (tool frame), `platform_inertia_z` about the vertical through its
///   centre of mass; `payload` is a point mass at the TCP.
///
/// Every value is finite and not negative; all zero is allowed (zero
/// torques).
///
/// ```
/// let mass = axisym::MassModel { platform_mass: 2.0, ..Default::default() };
/// assert_eq!(mass.gravity, 9.81);
/// assert_eq!(mass.link_mass_of(4, 6), 0.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassModel {
    /// Gravity (m/s²) along −z.
    #[serde(default = "standard_gravity")]
    pub gravity: f64,
    /// Moment of inertia of each upper arm about the column axis (kg·m²).
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub arm_inertia: [f64; 3],
    /// Mass of each link (kg): one value for all, or one per link in the
    /// file's order (arm 1's links first). Empty: massless links.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub link_mass: Vec<f64>,
    /// Mass of the platform (kg).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub platform_mass: f64,
    /// The platform's centre of mass in the tool frame (m).
    #[serde(default, skip_serializing_if = "is_zero3")]
    pub platform_com: [f64; 3],
    /// The platform's moment of inertia about the vertical through its centre
    /// of mass (kg·m²).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub platform_inertia_z: f64,
    /// A point mass at the TCP (kg).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub payload: f64,
}

impl Default for MassModel {
    fn default() -> Self {
        MassModel {
            gravity: STANDARD_GRAVITY,
            arm_inertia: [0.0; 3],
            link_mass: Vec::new(),
            platform_mass: 0.0,
            platform_com: [0.0; 3],
            platform_inertia_z: 0.0,
            payload: 0.0,
        }
    }
}

impl MassModel {
    /// The mass of link `index` (from 0, the file's order) of `count` links:
    /// the one value for all, the link's own, or 0 when none is given.
    pub fn link_mass_of(&self, index: usize, count: usize) -> f64 {
        match self.link_mass.len() {
            0 => 0.0,
            1 => self.link_mass[0],
            n if n == count => self.link_mass.get(index).copied().unwrap_or(0.0),
            _ => 0.0,
        }
    }
}
