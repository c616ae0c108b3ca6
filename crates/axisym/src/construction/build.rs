//! Building the validated [`Manipulator`]: value checks, structure
//! detection (DESIGN §1), home, home's branch and assembly, applicability of
//! the IK methods, and the seed table. Everything that depends only on the
//! geometry is computed here, once.

use super::home;
use super::readings::Readings;
use crate::formulas::applicability::Applicability;
use crate::formulas::coupled::branch_sign;
use crate::formulas::length_equation::LinkConstants;
use crate::formulas::structure;
use crate::manipulator::seed_table::SeedTable;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::drives::Drives;
use crate::model::error::{LinkField, ModelError, MAX_ANGLE, MAX_LENGTH};
use crate::model::mass::MassModel;
use crate::model::singularity::DIRECT_SINGULAR;
use crate::model::spec::{Arm, Limits, ManipulatorSpec, STRUCTURE_TOLERANCE};
use crate::model::stiffness::{PerArm, StiffnessModel};
use crate::solvers::residuals::residuals;
use alloc::format;

impl Manipulator {
    /// Validates a description and builds the model.
    ///
    /// ```
    /// let spec = axisym::presets::spec("symmetric-parallel").unwrap();
    /// let m = axisym::Manipulator::new(spec).unwrap();
    /// assert_eq!(m.structure().clustering(), "2/2/2");
    /// ```
    ///
    /// # Errors
    ///
    /// A [`ModelError`] naming the arm, link and rule that fails.
    pub fn new(spec: ManipulatorSpec) -> Result<Self, ModelError> {
        check_values(&spec)?;
        // The geometry the solvers see: each arm's encoder offset folded into
        // its links' θ, so that every solver speaks in readings.
        let mut file = spec;
        let mut spec = folded(&file);
        let scale = scale_of(&spec);
        let structure = structure::detect(&spec.arms, STRUCTURE_TOLERANCE * scale)?;
        let constraints = structure.constraints(&spec.arms);
        if let Some(q) = file.home.q {
            // home by the readings: the assembly nearest the pose given
            let readings = Readings {
                spec: &spec,
                constraints: &constraints,
                scale,
            };
            let chosen = readings.choose(q, Some(file.home.tcp), Some(file.home.yaw))?;
            for home in [&mut file.home, &mut spec.home] {
                home.tcp = chosen.tcp;
                home.yaw = chosen.yaw;
            }
        }
        let home = home::solve(&spec, &constraints, scale)?;
        structure::check_parallelogram_planes(&structure, &spec.arms, &home)?;
        let branch = branch_sign(&constraints, home.tcp, home.phi, home.q)?;
        let yaw_offset = home.phi - home.tcp[1].atan2(home.tcp[0]);
        let applicability = Applicability::new(&constraints, &home, scale);
        let links = spec
            .arms
            .iter()
            .enumerate()
            .flat_map(|(i, arm)| {
                arm.links
                    .iter()
                    .enumerate()
                    .map(move |(j, link)| LinkConstants::new(i, j, arm.mode, link))
            })
            .collect();
        let mut m = Manipulator {
            spec: file,
            arms: spec.arms,
            structure,
            constraints,
            links,
            scale,
            home,
            yaw_offset,
            branch,
            assembly: true,
            table: Default::default(),
            applicability,
        };
        let (_, jac) = residuals(&m, home.q, home.tcp, home.phi);
        let det = jac.determinant();
        if !(det.abs() >= DIRECT_SINGULAR) {
            return Err(ModelError::HomeSingular {
                what: format!(
                    "the forward Jacobian loses rank at home (|det| = {:.2e})",
                    det.abs()
                ),
            });
        }
        m.assembly = det > 0.0;
        m.table = SeedTable::build(&m);
        Ok(m)
    }
}

/// The manipulator's scale: its longest `l` or `a` (m).
pub(super) fn scale_of(spec: &ManipulatorSpec) -> f64 {
    spec.arms
        .iter()
        .flat_map(|arm| arm.links.iter())
        .map(|link| link.l.max(link.a))
        .fold(0.0_f64, f64::max)
}

/// The description with each arm's encoder offset folded into its links' θ
/// (bit-identical when every offset is 0).
pub(super) fn folded(spec: &ManipulatorSpec) -> ManipulatorSpec {
    let mut out = spec.clone();
    for arm in &mut out.arms {
        if arm.offset != 0.0 {
            for link in &mut arm.links {
                link.theta += arm.offset;
            }
            arm.offset = 0.0;
        }
    }
    out
}

pub(super) fn check_values(spec: &ManipulatorSpec) -> Result<(), ModelError> {
    if spec.arms.len() != 3 {
        return Err(ModelError::ArmCount {
            found: spec.arms.len(),
        });
    }
    for (i, arm) in spec.arms.iter().enumerate() {
        if arm.links.is_empty() {
            return Err(ModelError::EmptyArm { arm: i + 1 });
        }
        if !arm.offset.is_finite() {
            return Err(ModelError::NonFiniteOffset { arm: i + 1 });
        }
        if arm.offset.abs() > MAX_ANGLE {
            return Err(ModelError::OffsetOutOfRange {
                arm: i + 1,
                value: arm.offset,
            });
        }
        for (j, link) in arm.links.iter().enumerate() {
            let fields = [
                (LinkField::A, link.a),
                (LinkField::H, link.h),
                (LinkField::L, link.l),
                (LinkField::P, link.p[0]),
                (LinkField::P, link.p[1]),
                (LinkField::P, link.p[2]),
                (LinkField::Theta, link.theta),
            ];
            for (field, value) in &fields {
                let (field, value) = (*field, *value);
                if !value.is_finite() {
                    return Err(ModelError::NonFinite {
                        arm: i + 1,
                        link: j + 1,
                        field,
                    });
                }
            }
            for (field, value) in &fields[..6] {
                if value.abs() > MAX_LENGTH {
                    return Err(ModelError::OutOfRange {
                        arm: i + 1,
                        link: j + 1,
                        field: *field,
                        value: *value,
                    });
                }
            }
            for (field, value) in [(LinkField::A, link.a), (LinkField::L, link.l)] {
                if value <= 0.0 {
                    return Err(ModelError::NonPositive {
                        arm: i + 1,
                        link: j + 1,
                        field,
                        value,
                    });
                }
            }
        }
    }
    if !spec.home.tcp.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFiniteHome { field: "tcp" });
    }
    if !spec.home.yaw.is_finite() {
        return Err(ModelError::NonFiniteHome { field: "yaw" });
    }
    if !spec.home.q.is_none_or(|q| q.iter().all(|v| v.is_finite())) {
        return Err(ModelError::NonFiniteHome { field: "q" });
    }
    check_limits(&spec.limits)?;
    check_drives(&spec.drives)?;
    if let Some(mass) = &spec.mass {
        let links = spec.arms.iter().map(|arm| arm.links.len()).sum();
        check_mass(mass, links)?;
    }
    match &spec.stiffness {
        Some(stiffness) => check_stiffness(stiffness, &spec.arms),
        None => Ok(()),
    }
}

/// Every given drive limit is a positive finite number.
fn check_drives(drives: &Drives) -> Result<(), ModelError> {
    for (field, values) in drives.fields() {
        for (arm, value) in values.iter().flatten().enumerate() {
            if !(value.is_finite() && *value > 0.0) {
                return Err(ModelError::InvalidDrive {
                    field,
                    arm: arm + 1,
                    value: *value,
                });
            }
        }
    }
    for (k, [min, max]) in drives.position.iter().flatten().enumerate() {
        let finite = |v: f64| v.is_finite() && v.abs() <= MAX_READING;
        if !(finite(*min) && finite(*max) && min < max) {
            return Err(ModelError::InvalidPositionRange {
                arm: k + 1,
                min: *min,
                max: *max,
                max_size: MAX_READING,
            });
        }
    }
    Ok(())
}

/// The largest size of a joint reading a robot file may give (rad), as the
/// solvers take (`|q| ≤ 1e6`).
const MAX_READING: f64 = 1e6;

/// Every mass-model value is finite and not negative; `link_mass` has one
/// value or one per link.
pub(crate) fn check_mass(mass: &MassModel, links: usize) -> Result<(), ModelError> {
    let scalars = [
        ("gravity", mass.gravity),
        ("platform_mass", mass.platform_mass),
        ("platform_inertia_z", mass.platform_inertia_z),
        ("payload", mass.payload),
    ];
    for (field, value) in scalars {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ModelError::InvalidMass {
                field,
                index: None,
                value,
            });
        }
    }
    let arrays: [(&'static str, &[f64]); 2] = [
        ("arm_inertia", &mass.arm_inertia),
        ("link_mass", &mass.link_mass),
    ];
    for (field, values) in arrays {
        for (i, value) in values.iter().enumerate() {
            if !(value.is_finite() && *value >= 0.0) {
                return Err(ModelError::InvalidMass {
                    field,
                    index: Some(i + 1),
                    value: *value,
                });
            }
        }
    }
    for (i, value) in mass.platform_com.iter().enumerate() {
        if !value.is_finite() {
            return Err(ModelError::InvalidMass {
                field: "platform_com",
                index: Some(i + 1),
                value: *value,
            });
        }
    }
    let given = mass.link_mass.len();
    if given > 1 && given != links {
        return Err(ModelError::LinkMassCount { given, links });
    }
    Ok(())
}

/// Every stiffness-model value is positive and finite; the links' own `EA`
/// are none or one per link; every link has an `EA`.
pub(crate) fn check_stiffness(model: &StiffnessModel, arms: &[Arm]) -> Result<(), ModelError> {
    let positive = |field: &'static str, values: Option<PerArm>| -> Result<(), ModelError> {
        let bad = |value: f64| !(value.is_finite() && value > 0.0);
        match values {
            Some(PerArm::All(value)) if bad(value) => Err(ModelError::InvalidStiffness {
                field,
                index: None,
                value,
            }),
            Some(PerArm::Each(values)) => match values.iter().position(|v| bad(*v)) {
                Some(i) => Err(ModelError::InvalidStiffness {
                    field,
                    index: Some(i + 1),
                    value: values[i],
                }),
                None => Ok(()),
            },
            _ => Ok(()),
        }
    };
    positive("link_ea", model.link_ea)?;
    positive("drive", model.drive)?;
    if let Some(beam) = &model.beam {
        for (field, values) in beam.fields() {
            let field = match field {
                "e" => "beam.e",
                "g" => "beam.g",
                "area" => "beam.area",
                "i" => "beam.i",
                "j" => "beam.j",
                _ => "beam.length",
            };
            positive(field, values)?;
        }
    }
    let links: usize = arms.iter().map(|arm| arm.links.len()).sum();
    let given = model.link_ea_own.len();
    if given != 0 && given != links {
        return Err(ModelError::LinkStiffnessCount { given, links });
    }
    let mut index = 0;
    for (i, arm) in arms.iter().enumerate() {
        for j in 0..arm.links.len() {
            if let Some(Some(value)) = model.link_ea_own.get(index) {
                if !(value.is_finite() && *value > 0.0) {
                    return Err(ModelError::InvalidLinkStiffness {
                        arm: i + 1,
                        link: j + 1,
                        value: *value,
                    });
                }
            }
            if model.link_ea_of(i, index).is_none() {
                return Err(ModelError::MissingLinkStiffness {
                    arm: i + 1,
                    link: j + 1,
                });
            }
            index += 1;
        }
    }
    Ok(())
}

fn check_limits(limits: &Limits) -> Result<(), ModelError> {
    if let Some(value) = limits.column_radius {
        if !(value.is_finite() && value >= 0.0) {
            return Err(ModelError::InvalidLimit {
                field: "column_radius",
                value,
                rule: "a finite radius ≥ 0 m",
            });
        }
    }
    if let Some(value) = limits.joint_cone {
        if !(value > 0.0 && value <= core::f64::consts::PI) {
            return Err(ModelError::InvalidLimit {
                field: "joint_cone",
                value,
                rule: "a half-angle in (0, π] rad",
            });
        }
    }
    Ok(())
}
