//! The error model: which parameters a calibration may change, their names,
//! and how a parameter vector becomes a robot description.

use super::error::CalibrationError;
use crate::{Manipulator, ManipulatorSpec};

/// What a parameter is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Kind {
    /// `a`: distance of the upper-arm joint from the axis (m).
    A,
    /// `θ`: angular position of the upper-arm joint on its arm (rad).
    Theta,
    /// `h`: height of the upper-arm joint (m).
    H,
    /// `l`: link length (m).
    L,
    /// `p_x`: platform joint in the tool frame M (m).
    Px,
    /// `p_y` (m).
    Py,
    /// `p_z` (m).
    Pz,
    /// The arm's encoder offset (rad).
    Offset,
}

impl Kind {
    /// The kinds of one distinct link, in the order of the parameter vector.
    pub const LINK: [Kind; 7] = [
        Kind::A,
        Kind::Theta,
        Kind::H,
        Kind::L,
        Kind::Px,
        Kind::Py,
        Kind::Pz,
    ];

    /// The suffix of its name: `a`, `theta`, `h`, `l`, `p_x`, `p_y`, `p_z`,
    /// `offset`.
    ///
    /// ```
    /// assert_eq!(axisym::calibration::Kind::Px.suffix(), "p_x");
    /// ```
    pub fn suffix(self) -> &'static str {
        match self {
            Kind::A => "a",
            Kind::Theta => "theta",
            Kind::H => "h",
            Kind::L => "l",
            Kind::Px => "p_x",
            Kind::Py => "p_y",
            Kind::Pz => "p_z",
            Kind::Offset => "offset",
        }
    }

    /// Whether it is an angle (rad); otherwise a length (m).
    pub fn is_angle(self) -> bool {
        matches!(self, Kind::Theta | Kind::Offset)
    }
}

/// One parameter of the error model.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its name: `arm1.link2.a`, `arm2.offset` (arms and links from 1; a
    /// parallelogram is named by its first link in the robot file).
    pub name: String,
    /// The arm (from 0).
    pub arm: usize,
    /// The links it applies to (from 0): one, or both links of a
    /// parallelogram; empty for an offset.
    pub links: Vec<usize>,
    /// What it is.
    pub kind: Kind,
}

/// One distinct link: a representative and its parallelogram partners.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Class {
    pub arm: usize,
    /// Representative first.
    pub links: Vec<usize>,
}

/// The parameters of a manipulator that a calibration may change: seven per
/// distinct link (`a`, `θ`, `h`, `l`, `p_x`, `p_y`, `p_z`; the links of a
/// parallelogram share them) and one encoder offset per arm, in that order.
/// Every manipulator has four distinct links (two on the coupled arm), so
/// 31 parameters.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let model = axisym::calibration::ErrorModel::new(&m);
/// assert_eq!(model.len(), 31);
/// assert!(model.index("arm2.offset").is_some());
/// let values = model.values(m.spec());
/// let same = model.apply(&m, &values).unwrap();
/// assert_eq!(same.arms, m.spec().arms);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ErrorModel {
    pub(crate) classes: Vec<Class>,
    parameters: Vec<Parameter>,
}

impl ErrorModel {
    /// The error model of a manipulator, from its structure.
    pub fn new(m: &Manipulator) -> Self {
        let s = m.structure();
        let parallelograms = s.parallelograms();
        let coupled = s.coupled_arm();
        let [j, k] = s.coupled_links();
        let mut reps = vec![(coupled, j), (coupled, k)];
        reps.extend(s.single_arms());
        reps.sort_unstable();
        let classes: Vec<Class> = reps
            .into_iter()
            .map(|(arm, rep)| {
                let mut links = vec![rep];
                if let Some((_, members)) = parallelograms
                    .iter()
                    .find(|(a, members)| *a == arm && members.contains(&rep))
                {
                    links.extend(members.iter().copied().filter(|&l| l != rep));
                }
                Class { arm, links }
            })
            .collect();
        let mut parameters = Vec::with_capacity(7 * classes.len() + 3);
        for class in &classes {
            let first = class.links.iter().copied().min().unwrap_or(0);
            for kind in Kind::LINK {
                parameters.push(Parameter {
                    name: format!("arm{}.link{}.{}", class.arm + 1, first + 1, kind.suffix()),
                    arm: class.arm,
                    links: class.links.clone(),
                    kind,
                });
            }
        }
        for arm in 0..3 {
            parameters.push(Parameter {
                name: format!("arm{}.offset", arm + 1),
                arm,
                links: Vec::new(),
                kind: Kind::Offset,
            });
        }
        ErrorModel {
            classes,
            parameters,
        }
    }

    /// The number of parameters.
    pub fn len(&self) -> usize {
        self.parameters.len()
    }

    /// Whether there are none (never for a valid manipulator).
    pub fn is_empty(&self) -> bool {
        self.parameters.is_empty()
    }

    /// The parameters, in the order of the parameter vector.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }

    /// The index of a parameter by name (`arm1.link2.a`, `arm2.offset`).
    pub fn index(&self, name: &str) -> Option<usize> {
        self.parameters.iter().position(|p| p.name == name)
    }

    /// The indices of parameters by name; a name may also be a prefix
    /// ending in `*`, e.g. `arm3.*` or `arm1.link2.*`.
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let model = axisym::calibration::ErrorModel::new(&m);
    /// assert_eq!(model.select(&["arm1.offset".into()]).unwrap().len(), 1);
    /// assert_eq!(model.select(&["arm3.*".into()]).unwrap().len(), 8);
    /// assert!(model.select(&["arm9.a".into()]).is_err());
    /// ```
    ///
    /// # Errors
    ///
    /// [`CalibrationError::UnknownParameter`] for a name that matches none.
    pub fn select(&self, names: &[String]) -> Result<Vec<usize>, CalibrationError> {
        let mut out = Vec::new();
        for name in names {
            let name = name.trim();
            let found: Vec<usize> = match name.strip_suffix('*') {
                Some(prefix) => (0..self.len())
                    .filter(|&i| self.parameters[i].name.starts_with(prefix))
                    .collect(),
                None => self.index(name).into_iter().collect(),
            };
            if found.is_empty() {
                return Err(CalibrationError::UnknownParameter {
                    name: name.to_string(),
                    example: self.parameters[0].name.clone(),
                });
            }
            for i in found {
                if !out.contains(&i) {
                    out.push(i);
                }
            }
        }
        Ok(out)
    }

    /// The parameter vector of a description (its file values: `θ` without
    /// the offset).
    pub fn values(&self, spec: &ManipulatorSpec) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.len());
        for class in &self.classes {
            let link = &spec.arms[class.arm].links[class.links[0]];
            v.extend_from_slice(&[
                link.a, link.theta, link.h, link.l, link.p[0], link.p[1], link.p[2],
            ]);
        }
        v.extend(spec.arms.iter().map(|arm| arm.offset));
        v
    }

    /// The directions that no TCP measurement can see, as vectors over the
    /// parameters (not normalised), with a name and an explanation: for
    /// every distinct link, `h` and `p_z` together (only `p_z − h` enters
    /// its length equation; summed over the links, the common shift of
    /// every upper-arm and platform joint height); for every arm, its offset
    /// against the `θ` of its links (only `q + offset + θ` enters); and the
    /// rotation of the platform frame about the vertical through the TCP
    /// (the yaw is not measured). `values` gives the point where the
    /// rotation is taken.
    pub(crate) fn gauge_templates(&self, values: &[f64]) -> Vec<(String, String, Vec<f64>)> {
        let n = self.len();
        let mut out = Vec::new();
        let offset0 = 7 * self.classes.len();
        for (c, _) in self.classes.iter().enumerate() {
            let mut t = vec![0.0; n];
            t[7 * c + 2] = 1.0;
            t[7 * c + 6] = 1.0;
            let name = &self.parameters[7 * c].name;
            let stem = name.strip_suffix(".a").unwrap_or(name);
            out.push((
                format!("{stem}.h + {stem}.p_z"),
                format!(
                    "raising the upper-arm joint and the platform joint of {stem} together \
                     (only p_z − h is seen); with the other links: a common shift of every \
                     U and P height"
                ),
                t,
            ));
        }
        for arm in 0..3 {
            let mut t = vec![0.0; n];
            t[offset0 + arm] = 1.0;
            let mut names = Vec::new();
            for (c, class) in self.classes.iter().enumerate() {
                if class.arm == arm {
                    t[7 * c + 1] = -1.0;
                    names.push(self.parameters[7 * c + 1].name.clone());
                }
            }
            out.push((
                format!("arm{}.offset − {}", arm + 1, names.join(" − ")),
                format!(
                    "the encoder offset of arm {} against the θ of its links (only q + offset + θ \
                     is seen)",
                    arm + 1
                ),
                t,
            ));
        }
        let mut t = vec![0.0; n];
        for c in 0..self.classes.len() {
            t[7 * c + 4] = -values[7 * c + 5];
            t[7 * c + 5] = values[7 * c + 4];
        }
        out.push((
            "platform rotation".into(),
            "rotating the platform frame M about the vertical through the TCP (every p_x, p_y; \
             the yaw is not measured)"
                .into(),
            t,
        ));
        out
    }
}
