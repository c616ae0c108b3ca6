//! The [`Stiffness`] of a manipulator: its stiffness model checked and laid
//! out once, per link and per arm.

use super::beam::Beam;
use super::beam::MAX_ARM_LINKS;
use super::error::StiffnessError;
use crate::construction::build::check_stiffness;
use crate::manipulator::Manipulator;
use crate::model::stiffness::StiffnessModel;
use alloc::vec::Vec;

/// The elastostatics and vibration of one manipulator with one stiffness
/// model (see the [module docs](super) for the model and the equations).
///
/// Built once ([`Stiffness::new`], [`Stiffness::with_model`]); every call
/// ([`Stiffness::at`], [`Stiffness::at_tcp`], [`Stiffness::joint_matrix`],
/// [`Stiffness::modes`]) takes the manipulator it was built for and a closed
/// [`Configuration`](crate::analysis::Configuration) (or a TCP), and
/// allocates nothing.
///
/// ```
/// use axisym::stiffness::Stiffness;
/// use axisym::{PerArm, StiffnessModel};
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let model = StiffnessModel {
///     link_ea: Some(PerArm::All(2.0e7)),
///     drive: Some(PerArm::All(2.0e5)),
///     ..Default::default()
/// };
/// let s = Stiffness::with_model(&m, &model)?;
/// let k = s.at_tcp(&m, [1.1, 0.2, -0.1])?;
/// let (k_min, k_max) = (k.k_min(), k.k_max()); // N/m
/// assert!(k_min > 0.0 && k_max >= k_min);
/// # Ok::<(), axisym::stiffness::StiffnessError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Stiffness {
    pub(crate) model: StiffnessModel,
    /// Each link's axial stiffness `EA/l` (N/m), arm by arm.
    pub(crate) k: Vec<f64>,
    /// Each arm's first link in `k` and its number of links.
    pub(crate) arms: [(usize, usize); 3],
    /// The drives' torsional stiffness (N·m/rad); `None`: rigid.
    pub(crate) drive: Option<[f64; 3]>,
    /// The arms' beams; `None`: rigid arms.
    pub(crate) beams: Option<[Beam; 3]>,
}

impl Stiffness {
    /// The stiffness with the robot file's model, `m.spec().stiffness`.
    ///
    /// # Errors
    ///
    /// [`StiffnessError::NoStiffnessModel`] when the robot has none, and
    /// those of [`Stiffness::with_model`].
    pub fn new(m: &Manipulator) -> Result<Stiffness, StiffnessError> {
        match &m.spec().stiffness {
            Some(model) => Stiffness::with_model(m, model),
            None => Err(StiffnessError::NoStiffnessModel),
        }
    }

    /// The stiffness with a given model (checked as the robot file's).
    ///
    /// ```
    /// use axisym::{PerArm, StiffnessModel};
    /// let m = axisym::presets::get("symmetric-parallel").unwrap();
    /// let bad = StiffnessModel { link_ea: Some(PerArm::Each([1e7, -1.0, 1e7])), ..Default::default() };
    /// let err = axisym::stiffness::Stiffness::with_model(&m, &bad).unwrap_err();
    /// assert!(err.to_string().contains("link_ea"));
    /// ```
    ///
    /// # Errors
    ///
    /// [`StiffnessError::InvalidModel`] naming the field (a value not
    /// positive and finite, a link without `EA`);
    /// [`StiffnessError::TooManyLinks`] for an arm with more than
    /// [`MAX_ARM_LINKS`] links.
    pub fn with_model(
        m: &Manipulator,
        model: &StiffnessModel,
    ) -> Result<Stiffness, StiffnessError> {
        check_stiffness(model, &m.spec().arms).map_err(StiffnessError::InvalidModel)?;
        let mut k = Vec::with_capacity(m.links.len());
        let mut arms = [(0, 0); 3];
        for (i, arm) in m.arms().iter().enumerate() {
            if arm.links.len() > MAX_ARM_LINKS {
                return Err(StiffnessError::TooManyLinks {
                    arm: i + 1,
                    links: arm.links.len(),
                });
            }
            arms[i] = (k.len(), arm.links.len());
            for link in &arm.links {
                // validated: every link has a positive finite EA
                let ea = model.link_ea_of(i, k.len()).unwrap_or(f64::INFINITY);
                k.push(ea / link.l);
            }
        }
        let beams = model
            .beam
            .as_ref()
            .map(|beam| [0, 1, 2].map(|i| Beam::new(beam, i, &m.arms()[i].links)));
        Ok(Stiffness {
            model: model.clone(),
            k,
            arms,
            drive: model.drive.map(|d| d.values()),
            beams,
        })
    }

    /// The stiffness model.
    pub fn model(&self) -> &StiffnessModel {
        &self.model
    }

    /// Each link's axial stiffness `EA/l` (N/m), arm by arm (the file's
    /// order of links).
    ///
    /// ```
    /// use axisym::{PerArm, StiffnessModel};
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let model = StiffnessModel { link_ea: Some(PerArm::All(1.0e7)), ..Default::default() };
    /// let s = axisym::stiffness::Stiffness::with_model(&m, &model).unwrap();
    /// assert_eq!(s.link_stiffness()[0], 1.0e7 / m.arms()[0].links[0].l);
    /// ```
    pub fn link_stiffness(&self) -> &[f64] {
        &self.k
    }

    pub(crate) fn check(&self, m: &Manipulator) -> Result<(), StiffnessError> {
        if m.links.len() == self.k.len() {
            Ok(())
        } else {
            Err(StiffnessError::OtherManipulator {
                built: self.k.len(),
                given: m.links.len(),
            })
        }
    }
}
