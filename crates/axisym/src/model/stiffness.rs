//! The stiffness model, the robot file's optional `[stiffness]` table (SI
//! units): what the elastostatics and the vibration modes
//! (`axisym::stiffness`) need. Plain data; [`crate::Manipulator::new`]
//! validates it.

use alloc::vec::Vec;
use serde::{Deserialize, Serialize};

/// One value for all three arms, or one per arm (in the file's order).
///
/// In the robot file, a number or an array of three.
///
/// ```
/// use axisym::PerArm;
/// assert_eq!(PerArm::All(2.0).of(2), 2.0);
/// assert_eq!(PerArm::Each([1.0, 2.0, 3.0]).of(1), 2.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum PerArm {
    /// The same value for every arm.
    All(f64),
    /// Arm 1's, arm 2's and arm 3's.
    Each([f64; 3]),
}

impl PerArm {
    /// The value of arm `arm` (from 0; arms past the third get the last).
    pub fn of(&self, arm: usize) -> f64 {
        match self {
            PerArm::All(v) => *v,
            PerArm::Each(v) => v[arm.min(2)],
        }
    }

    /// The values of the three arms.
    pub fn values(&self) -> [f64; 3] {
        [0, 1, 2].map(|k| self.of(k))
    }
}

/// Each upper arm as an elastic beam (`[stiffness.beam]`): an Euler–Bernoulli
/// cantilever, clamped at the column and loaded at its tip, to which the
/// arm's upper-arm joints are rigidly attached (see `axisym::stiffness` for
/// where the tip is). Every field is one value for all arms or one per arm.
///
/// The tip's 6×6 compliance follows from these and the free length `L`: axial
/// `L/(EA)`, bending `L³/(3EI)`, `L²/(2EI)`, `L/(EI)` in both planes, torsion
/// `L/(GJ)` (shear deformation left out).
///
/// ```
/// use axisym::{ArmBeam, PerArm};
/// let beam = ArmBeam::uniform(7.0e10, 2.6e10, 8.0e-4, 4.0e-7, 8.0e-7);
/// assert_eq!(beam.j.of(1), 8.0e-7);
/// assert_eq!(beam.length, None);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArmBeam {
    /// Young's modulus `E` (Pa).
    pub e: PerArm,
    /// Shear modulus `G` (Pa).
    pub g: PerArm,
    /// Cross-section area `A` (m²).
    pub area: PerArm,
    /// Second moment of area `I` of the section (m⁴), the same in both
    /// bending planes (a round or square tube).
    pub i: PerArm,
    /// Torsion constant `J` of the section (m⁴).
    pub j: PerArm,
    /// The beam's free length `L` (m), from its clamp at the hub to the tip.
    /// Default: the tip's distance from the axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<PerArm>,
}

impl ArmBeam {
    /// The same material and section on every arm, with the default length.
    pub fn uniform(e: f64, g: f64, area: f64, i: f64, j: f64) -> ArmBeam {
        ArmBeam {
            e: PerArm::All(e),
            g: PerArm::All(g),
            area: PerArm::All(area),
            i: PerArm::All(i),
            j: PerArm::All(j),
            length: None,
        }
    }

    /// The values with their field names, in the file's order (`length`
    /// only when given).
    pub fn fields(&self) -> [(&'static str, Option<PerArm>); 6] {
        [
            ("e", Some(self.e)),
            ("g", Some(self.g)),
            ("area", Some(self.area)),
            ("i", Some(self.i)),
            ("j", Some(self.j)),
            ("length", self.length),
        ]
    }
}

/// The stiffness model of the robot (`[stiffness]` in the robot file).
///
/// * each **link** is an axial spring `k = EA/l`: `link_ea` gives `EA` (N)
///   per arm (one value for all arms or one per arm), and a link's own
///   `ea` in its `[[arm.link]]` table (`link_ea_own`) overrides its arm's;
/// * each **drive** is a torsional spring `drive` (N·m/rad) between the
///   motor, held at its commanded angle, and the upper arm (motor, gearbox,
///   coupling). Without it the drives are rigid;
/// * each **upper arm** may be an elastic beam (`beam`); without it the
///   arms are rigid.
///
/// Every given value is positive and finite; every link has an `EA` from
/// one or the other.
///
/// ```
/// use axisym::{PerArm, StiffnessModel};
/// let s = StiffnessModel {
///     link_ea: Some(PerArm::Each([2.0e7, 2.0e7, 1.5e7])),
///     drive: Some(PerArm::All(2.0e5)),
///     ..Default::default()
/// };
/// assert_eq!(s.link_ea_of(2, 5), Some(1.5e7));
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessModel {
    /// Axial stiffness `EA` (N) of each arm's links.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_ea: Option<PerArm>,
    /// Each link's own `EA` (N), in the file's order of links (arm 1's
    /// first): the `ea` of its `[[arm.link]]` table. Empty, or one entry
    /// per link (`None`: the arm's `link_ea`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub link_ea_own: Vec<Option<f64>>,
    /// Torsional stiffness of each drive (N·m/rad). `None`: rigid drives.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drive: Option<PerArm>,
    /// Each upper arm as an elastic beam. `None`: rigid arms.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beam: Option<ArmBeam>,
}

impl StiffnessModel {
    /// The axial stiffness `EA` (N) of link `index` (from 0, the file's
    /// order over all links) on arm `arm` (from 0): its own, else its
    /// arm's; `None` when neither is given.
    pub fn link_ea_of(&self, arm: usize, index: usize) -> Option<f64> {
        self.link_ea_own
            .get(index)
            .copied()
            .flatten()
            .or_else(|| self.link_ea.map(|v| v.of(arm)))
    }
}
