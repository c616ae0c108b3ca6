//! The manipulator model: links, arms, the home configuration, and the
//! validated, immutable [`Manipulator`].
//!
//! A [`ManipulatorSpec`] is plain data (what a robot file says). Building a
//! [`Manipulator`] from it validates the structure (DESIGN §1), finds the
//! vertical parallelograms and the coupled arm, checks that the home
//! configuration closes, and precomputes everything that depends only on the
//! geometry. Solvers take `&Manipulator` and never change it.

use crate::error::{LinkField, ModelError};
use crate::length_equation::LinkConstants;
use crate::structure::{self, Structure};
use serde::{Deserialize, Serialize};

/// One lower-arm link `L_ij` (paper §III, eq. 1–6).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Link {
    /// `a_ij`: perpendicular distance of the upper-arm joint `U_ij` from the
    /// common axis (m).
    pub a: f64,
    /// `h_ij`: height of `U_ij` (m).
    pub h: f64,
    /// `l_ij`: link length, `|P_ij − U_ij|` (m).
    pub l: f64,
    /// `Mp_ij`: the platform joint `P_ij` in the tool frame M (m).
    pub p: [f64; 3],
    /// `θ_ij`: angular offset of `U_ij` around the axis from the arm's
    /// reference line (rad); the paper has 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub theta: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// The working mode of an upper arm (paper Fig. 3, eq. 11).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WorkingMode {
    /// `q + θ = q_m − q_d`: seen from above, the upper arm is clockwise of the
    /// direction to the platform joint.
    Right,
    /// `q + θ = q_m + q_d`.
    Left,
}

impl WorkingMode {
    /// `'R'` or `'L'`.
    ///
    /// ```
    /// assert_eq!(axisym::WorkingMode::Left.letter(), 'L');
    /// ```
    pub fn letter(self) -> char {
        match self {
            WorkingMode::Right => 'R',
            WorkingMode::Left => 'L',
        }
    }
}

impl std::fmt::Display for WorkingMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            WorkingMode::Right => "right",
            WorkingMode::Left => "left",
        })
    }
}

/// One actuated upper arm `A_i` and the links it carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Arm {
    /// The arm's working mode; every link of the arm is in it at home.
    pub mode: WorkingMode,
    /// The links, in any order.
    #[serde(rename = "link")]
    pub links: Vec<Link>,
    /// Encoder offset (rad): the model's arm angle is the reading plus this,
    /// `q_model = q + offset`. Every solver speaks in readings `q`; the
    /// offset is folded into each link's `θ` when the [`Manipulator`] is
    /// built (see [`Manipulator::arms`]). Default 0.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub offset: f64,
}

/// One assembled configuration, in the intended assembly mode.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Home {
    /// TCP position in F (m).
    pub tcp: [f64; 3],
    /// Platform yaw φ there (rad).
    pub yaw: f64,
}

/// Optional physical limits of the workspace, the robot file's `[limits]`
/// table. They do not change the kinematics (IK and FK ignore them); the
/// workspace analysis ([`crate::analysis::workspace`]) counts a pose that
/// violates one as not reachable. `None` is no limit.
///
/// ```
/// let limits = axisym::Limits { column_radius: Some(0.2), joint_cone: None };
/// assert!(!limits.is_unlimited());
/// assert!(axisym::Limits::default().is_unlimited());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Radius (m, ≥ 0) of the base column: a vertical cylinder of unbounded
    /// height around the common axis. A link collides with it when the
    /// segment `U_ij–P_ij` comes closer to the axis than this (paper §VI: the
    /// smallest radius is limited by the links meeting the base column).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub column_radius: Option<f64>,
    /// Half-angle (rad, in (0, π]) of the cone the spherical and universal
    /// joints allow (paper §III-A: ±90°). Both joints of a link have a
    /// vertical neutral axis (the one direction fixed in the upper arm,
    /// which turns about z, and in the platform, which never tilts): at
    /// `U_ij` it points down, at `P_ij` up. A link violates the limit when
    /// the angle between its direction `P_ij − U_ij` and the downward
    /// vertical exceeds this, i.e. when `−(P_z − U_z)/l < cos(joint_cone)`.
    /// With π/2 no platform joint may be above its upper-arm joint.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_cone: Option<f64>,
}

impl Limits {
    /// Whether no limit is set.
    pub fn is_unlimited(&self) -> bool {
        self.column_radius.is_none() && self.joint_cone.is_none()
    }
}

/// A manipulator as described by a robot file: plain data, not yet checked.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ManipulatorSpec {
    /// Name.
    pub name: String,
    /// Free-text description.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// The home configuration.
    pub home: Home,
    /// Exactly three arms; `q1` is the first one's angle.
    #[serde(rename = "arm")]
    pub arms: Vec<Arm>,
    /// Workspace limits (optional `[limits]` table; default: none).
    #[serde(default, skip_serializing_if = "Limits::is_unlimited")]
    pub limits: Limits,
}

/// The home configuration, solved to machine precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HomeConfiguration {
    /// TCP position (m).
    pub tcp: [f64; 3],
    /// Yaw φ (rad).
    pub phi: f64,
    /// Arm angles q1, q2, q3 (rad).
    pub q: [f64; 3],
}

/// A validated, immutable manipulator.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// assert_eq!(m.structure().clustering(), "3/2/1");
/// assert_eq!(m.structure().coupled_arm(), 0); // arms count from 0 in the API
/// ```
#[derive(Debug, Clone)]
pub struct Manipulator {
    spec: ManipulatorSpec,
    /// The arms with each encoder offset folded into the links' θ (offsets 0).
    arms: Vec<Arm>,
    structure: Structure,
    /// Constraints 0 and 1: the coupled arm's two links; 2 and 3: one link of
    /// each other arm.
    pub(crate) constraints: [LinkConstants; 4],
    /// Longest link or upper-arm distance (m): the length scale of every
    /// tolerance.
    pub(crate) scale: f64,
    home: HomeConfiguration,
    /// `φ_m` estimate: home's φ − atan2(y, x) (eq. 13), used for seeds.
    pub(crate) yaw_offset: f64,
    /// Whether df/dφ is positive at home (DESIGN §2): identifies home's yaw branch.
    pub(crate) branch: bool,
    /// Whether det of the forward Jacobian is positive at home: identifies
    /// home's assembly mode.
    pub(crate) assembly: bool,
    /// Configurations on home's branch tabulated over the radial half-plane:
    /// seeds for IK and FK.
    pub(crate) table: crate::seed_table::SeedTable,
    /// Which IK methods apply (found from the geometry at build time).
    applicability: crate::applicability::Applicability,
}

/// Relative tolerance (times the manipulator's scale) for equal geometric
/// parameters when detecting parallelograms.
pub const STRUCTURE_TOLERANCE: f64 = 1e-12;
/// Relative tolerance (times the manipulator's scale) for home's closure.
pub const HOME_TOLERANCE: f64 = 1e-6;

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
        let file = spec;
        // The geometry the solvers see: each arm's encoder offset folded into
        // its links' θ, so that every solver speaks in readings.
        let spec = folded(&file);
        let scale = spec
            .arms
            .iter()
            .flat_map(|arm| arm.links.iter())
            .map(|link| link.l.max(link.a))
            .fold(0.0_f64, f64::max);
        let structure = structure::detect(&spec.arms, STRUCTURE_TOLERANCE * scale)?;
        let constraints = structure.constraints(&spec.arms);
        let home = crate::home::solve(&spec, &constraints, scale)?;
        structure::check_parallelogram_planes(&structure, &spec.arms, &home)?;
        let branch = crate::ik::branch_sign(&constraints, home.tcp, home.phi, home.q)?;
        let yaw_offset = home.phi - home.tcp[1].atan2(home.tcp[0]);
        let applicability = crate::applicability::Applicability::new(&constraints, &home, scale);
        let mut m = Manipulator {
            spec: file,
            arms: spec.arms,
            structure,
            constraints,
            scale,
            home,
            yaw_offset,
            branch,
            assembly: true,
            table: Default::default(),
            applicability,
        };
        let (_, jac) = crate::fk::residuals(&m, home.q, home.tcp, home.phi);
        let det = jac.determinant();
        if !(det.abs() >= crate::fk::DIRECT_SINGULAR) {
            return Err(ModelError::HomeSingular {
                what: format!(
                    "the forward Jacobian loses rank at home (|det| = {:.2e})",
                    det.abs()
                ),
            });
        }
        m.assembly = det > 0.0;
        m.table = crate::seed_table::SeedTable::build(&m);
        Ok(m)
    }

    /// The description it was built from.
    pub fn spec(&self) -> &ManipulatorSpec {
        &self.spec
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.spec.name
    }

    /// The arms as the kinematics sees them: each arm's encoder
    /// [`Arm::offset`] is folded into its links' `θ` (and the offsets are
    /// 0), so that a link's upper-arm joint is at angle `q + θ` for the
    /// reading `q`. [`Manipulator::spec`] keeps the file's values.
    ///
    /// ```
    /// let mut spec = axisym::presets::spec("tau-triangular").unwrap();
    /// spec.arms[1].offset = 0.01;
    /// let m = axisym::Manipulator::new(spec.clone()).unwrap();
    /// assert_eq!(m.spec().arms[1].offset, 0.01);
    /// assert_eq!(m.arms()[1].offset, 0.0);
    /// assert_eq!(m.arms()[1].links[0].theta, spec.arms[1].links[0].theta + 0.01);
    /// ```
    pub fn arms(&self) -> &[Arm] {
        &self.arms
    }

    /// Parallelograms, clustering and the coupled arm.
    pub fn structure(&self) -> &Structure {
        &self.structure
    }

    /// The home configuration, solved to machine precision.
    pub fn home(&self) -> HomeConfiguration {
        self.home
    }

    /// The length scale of every tolerance: the longest link or upper-arm
    /// distance (m).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Which IK methods apply to this manipulator, and why the others do not
    /// (see [`crate::Applicability`]).
    ///
    /// ```
    /// use axisym::ik::Method;
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// assert!(m.applicability().applies(Method::TcpAtJoint).is_ok());
    /// ```
    pub fn applicability(&self) -> &crate::applicability::Applicability {
        &self.applicability
    }

    /// The paper's seed for the yaw at a TCP, `atan2(y, x) + φ_m` (eq. 13),
    /// with `φ_m` taken from home.
    ///
    /// ```
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let h = m.home();
    /// assert!((m.reference_yaw(h.tcp) - h.phi).abs() < 1e-12);
    /// ```
    pub fn reference_yaw(&self, tcp: [f64; 3]) -> f64 {
        crate::arm::wrap(tcp[1].atan2(tcp[0]) + self.yaw_offset)
    }

    /// The length error (m) of every link, `|P_ij − U_ij| − l_ij`, in arm and
    /// link order, at a configuration. All six link equations, parallelogram
    /// partners included.
    ///
    /// ```
    /// let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    /// let h = m.home();
    /// for arm in m.closure(h.q, h.tcp, h.phi) {
    ///     for err in arm { assert!(err.abs() < 1e-12); }
    /// }
    /// ```
    pub fn closure(&self, q: [f64; 3], tcp: [f64; 3], phi: f64) -> Vec<Vec<f64>> {
        closure(&self.arms, q, tcp, phi)
    }

    /// The largest |length error| (m) over all links, see [`Manipulator::closure`].
    pub fn max_closure_error(&self, q: [f64; 3], tcp: [f64; 3], phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        let mut worst = 0.0_f64;
        for (i, arm) in self.arms.iter().enumerate() {
            for link in &arm.links {
                worst = worst.max(link_error(link, q[i], tcp, c, s).abs());
            }
        }
        worst
    }
}

pub(crate) fn link_error(link: &Link, q: f64, tcp: [f64; 3], cos_phi: f64, sin_phi: f64) -> f64 {
    let [mx, my, mz] = link.p;
    let p = [
        tcp[0] + cos_phi * mx - sin_phi * my,
        tcp[1] + sin_phi * mx + cos_phi * my,
        tcp[2] + mz,
    ];
    let psi = q + link.theta;
    let u = [link.a * psi.cos(), link.a * psi.sin(), link.h];
    let d = [p[0] - u[0], p[1] - u[1], p[2] - u[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - link.l
}

pub(crate) fn closure(arms: &[Arm], q: [f64; 3], tcp: [f64; 3], phi: f64) -> Vec<Vec<f64>> {
    let (s, c) = phi.sin_cos();
    arms.iter()
        .enumerate()
        .map(|(i, arm)| {
            arm.links
                .iter()
                .map(|link| link_error(link, q[i], tcp, c, s))
                .collect()
        })
        .collect()
}

/// The description with each arm's encoder offset folded into its links' θ
/// (bit-identical when every offset is 0).
fn folded(spec: &ManipulatorSpec) -> ManipulatorSpec {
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

fn check_values(spec: &ManipulatorSpec) -> Result<(), ModelError> {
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
            for (field, value) in fields {
                if !value.is_finite() {
                    return Err(ModelError::NonFinite {
                        arm: i + 1,
                        link: j + 1,
                        field,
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
    check_limits(&spec.limits)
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
        if !(value > 0.0 && value <= std::f64::consts::PI) {
            return Err(ModelError::InvalidLimit {
                field: "joint_cone",
                value,
                rule: "a half-angle in (0, π] rad",
            });
        }
    }
    Ok(())
}
