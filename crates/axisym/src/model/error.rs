//! Errors you can match on: the model, the inverse and the forward kinematics.
//!
//! Every variant carries the data a user needs to act on it: which arm, which
//! link (counted from 1, as in the robot file and the paper), which field and
//! by how much.

use alloc::string::String;
use thiserror::Error;

/// The largest length (m) a robot file may give (`a`, `h`, `l`, `p`, home's
/// TCP): beyond it squares overflow and the relative tolerances, taken from
/// the largest length, swamp the other links.
pub const MAX_LENGTH: f64 = 1e6;

/// The largest encoder offset (rad) a robot file may give, the bound the
/// server's API puts on a joint reading: beyond it an angle has lost its
/// meaning to rounding (at 1e9 rad, 1e-7 rad; at 1e16, a turn).
pub const MAX_ANGLE: f64 = 1e6;

/// A likely slip in a robot file's `[home]` or `mode`, found because undoing
/// it closes home ([`ModelError::HomeSlip`]).
///
/// ```
/// use axisym::HomeSlip;
/// let s = HomeSlip::YawInDegrees { yaw: 30.0 };
/// assert!(s.to_string().contains("radians"));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum HomeSlip {
    /// The arm closes home in its other working mode.
    Mode {
        /// The arm (from 1).
        arm: usize,
        /// The mode it closes in.
        closes: crate::model::link::WorkingMode,
    },
    /// Home closes with the yaw read as degrees.
    YawInDegrees {
        /// The yaw as written.
        yaw: f64,
    },
}

impl core::fmt::Display for HomeSlip {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            HomeSlip::Mode { arm, closes } => write!(
                f,
                "it closes with arm {arm} in the other working mode: should the arm say \
                 mode = \"{closes}\"?"
            ),
            HomeSlip::YawInDegrees { yaw } => write!(
                f,
                "it closes with yaw = {yaw} read as degrees: [home] yaw is in radians \
                 (yaw = {:.9})",
                yaw.to_radians()
            ),
        }
    }
}

/// `[x, y, z]` TCPs for messages, millimetre precision.
fn list_tcps(tcps: &[[f64; 3]]) -> String {
    use core::fmt::Write;
    let mut out = String::new();
    for (i, t) in tcps.iter().enumerate() {
        let sep = if i == 0 { "" } else { ", " };
        let _ = write!(out, "{sep}[{:.4}, {:.4}, {:.4}]", t[0], t[1], t[2]);
    }
    out
}

/// A field of a link, named as in the robot file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum LinkField {
    /// `a`: radial distance of the upper-arm joint from the axis.
    A,
    /// `h`: height of the upper-arm joint.
    H,
    /// `l`: link length.
    L,
    /// `p`: platform joint in the tool frame.
    P,
    /// `theta`: angular offset of the upper-arm joint around the axis.
    Theta,
}

impl LinkField {
    /// The field's name in the robot file.
    ///
    /// ```
    /// assert_eq!(axisym::LinkField::Theta.name(), "theta");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            LinkField::A => "a",
            LinkField::H => "h",
            LinkField::L => "l",
            LinkField::P => "p",
            LinkField::Theta => "theta",
        }
    }
}

impl core::fmt::Display for LinkField {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a manipulator description was rejected (see DESIGN §1 and docs/guide/robot-files.md,
/// "Validation"). Arms and links count from 1.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// The manipulator does not have exactly three arms.
    #[error("a manipulator has exactly three arms, this one has {found}")]
    ArmCount {
        /// Number of arms given.
        found: usize,
    },
    /// An arm carries no link.
    #[error("arm {arm} has no link")]
    EmptyArm {
        /// The arm (from 1).
        arm: usize,
    },
    /// A number is NaN or infinite.
    #[error("arm {arm}, link {link}: field `{field}` is not a finite number")]
    NonFinite {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The field.
        field: LinkField,
    },
    /// An arm's encoder offset is NaN or infinite.
    #[error("arm {arm}: `offset` is not a finite number")]
    NonFiniteOffset {
        /// The arm (from 1).
        arm: usize,
    },
    /// An arm's encoder offset is finite but beyond 1e6 rad (`MAX_ANGLE`).
    #[error("arm {arm}: `offset` = {value:e} rad: out of range (|offset| ≤ {MAX_ANGLE:e} rad, as a joint reading)")]
    OffsetOutOfRange {
        /// The arm (from 1).
        arm: usize,
        /// The value given (rad).
        value: f64,
    },
    /// A length that must be positive is not.
    #[error("arm {arm}, link {link}: `{field}` must be positive, it is {value}")]
    NonPositive {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The field (`a` or `l`).
        field: LinkField,
        /// The value given.
        value: f64,
    },
    /// The home configuration has a non-finite number.
    #[error("home: `{field}` is not a finite number")]
    NonFiniteHome {
        /// `tcp`, `yaw` or `q`.
        field: &'static str,
    },
    /// Two links of one arm coincide (same joints on the arm and on the platform).
    #[error(
        "arm {arm}: links {first} and {second} are the same link (no vertical offset between them)"
    )]
    DuplicateLink {
        /// The arm (from 1).
        arm: usize,
        /// The first link (from 1).
        first: usize,
        /// The second link (from 1).
        second: usize,
    },
    /// Two links share their horizontal projection but do not form a vertical
    /// parallelogram: their two length equations contradict each other.
    #[error(
        "arm {arm}: links {first} and {second} have the same horizontal projection but are not a \
         vertical parallelogram: {reason}"
    )]
    NotAParallelogram {
        /// The arm (from 1).
        arm: usize,
        /// The first link (from 1).
        first: usize,
        /// The second link (from 1).
        second: usize,
        /// What differs, with the numbers.
        reason: String,
    },
    /// After collapsing parallelograms the arms do not carry 2, 1 and 1
    /// independent constraints.
    #[error(
        "after collapsing vertical parallelograms the arms carry {counts:?} independent link \
         constraints; a valid manipulator has one coupled arm with 2 and two arms with 1 each"
    )]
    ConstraintCount {
        /// Independent constraints per arm, in arm order.
        counts: [usize; 3],
    },
    /// Fewer than two vertical parallelograms: the platform would not stay level.
    #[error("the manipulator has {found} vertical parallelogram(s); two are needed to keep the platform level")]
    TooFewParallelograms {
        /// How many were found.
        found: usize,
    },
    /// All vertical parallelograms lie in parallel planes at home.
    #[error(
        "the vertical parallelograms lie in parallel planes at home (arm {first_arm} and arm \
         {second_arm}): the platform would not be kept level"
    )]
    ParallelParallelograms {
        /// Arm (from 1) of one parallelogram.
        first_arm: usize,
        /// Arm (from 1) of another.
        second_arm: usize,
    },
    /// A link cannot be closed at home: `by` is the length error in metres.
    #[error("home does not close: arm {arm}, link {link} misses its length by {by:.3e} m")]
    HomeDoesNotClose {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The length error (m).
        by: f64,
    },
    /// Home does not close as written ([`ModelError::HomeDoesNotClose`]),
    /// but does with one likely slip undone: an arm's other working mode,
    /// or the yaw read as degrees.
    #[error(
        "home does not close: arm {arm}, link {link} misses its length by {by:.3e} m; hint: {slip}"
    )]
    HomeSlip {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The length error (m).
        by: f64,
        /// What closes it.
        slip: HomeSlip,
    },
    /// Home is given by the arm readings `q`, but no assembly of them has
    /// every arm in its declared working mode.
    #[error(
        "home: the readings q = [{}, {}, {}] rad have no assembly with every arm in its \
         declared working mode ({others} in other modes)",
        q[0], q[1], q[2]
    )]
    HomeReadingsDoNotAssemble {
        /// The readings (rad).
        q: [f64; 3],
        /// How many assemblies the readings have in other working modes.
        others: usize,
    },
    /// Home is given by the arm readings `q` without a `tcp` to choose
    /// among several assemblies in the declared working modes.
    #[error(
        "home: the readings have {} assemblies with every arm in its declared working mode, \
         at TCP {}: add `tcp` (and `yaw`) to [home] to choose one",
        tcps.len(),
        list_tcps(tcps)
    )]
    HomeAmbiguous {
        /// The TCPs of the assemblies (m).
        tcps: alloc::vec::Vec<[f64; 3]>,
    },
    /// A value is finite but too large for the computations (its square,
    /// or the manipulator's scale, would overflow or swamp the others).
    #[error("arm {arm}, link {link}: `{field}` = {value:e}: out of range (|{field}| ≤ {MAX_LENGTH:e} m)")]
    OutOfRange {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The field.
        field: LinkField,
        /// The value given.
        value: f64,
    },
    /// A link is not in its arm's working mode at home.
    #[error("arm {arm}, link {link} is in the {found} working mode at home, but the arm is declared {declared}")]
    HomeModeMismatch {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The declared mode.
        declared: crate::model::link::WorkingMode,
        /// The mode found at home.
        found: crate::model::link::WorkingMode,
    },
    /// Home is at (or too close to) a singularity, so it cannot define a branch.
    #[error("home is singular: {what}")]
    HomeSingular {
        /// Which singularity, with the numbers.
        what: String,
    },
    /// A value of the `[limits]` table is out of its range.
    #[error("limits: `{field}` must be {rule}, it is {value}")]
    InvalidLimit {
        /// `column_radius` or `joint_cone`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        rule: &'static str,
    },
    /// A drive limit (`[drives]`) is not a positive finite number.
    #[error("drives: `{field}` of arm {arm} must be a positive finite number, it is {value}")]
    InvalidDrive {
        /// `velocity`, `acceleration`, `jerk` or `torque`.
        field: &'static str,
        /// The arm (from 1).
        arm: usize,
        /// The value given.
        value: f64,
    },
    /// A drive's position range (`[drives] position`) is not an interval of
    /// finite readings, min below max.
    #[error("drives: `position` of arm {arm} must be [min, max] with finite min < max (rad, at most {max_size:e} in size), it is [{min}, {max}]")]
    InvalidPositionRange {
        /// The arm (from 1).
        arm: usize,
        /// The lower end given (rad).
        min: f64,
        /// The upper end given (rad).
        max: f64,
        /// The largest size of a reading taken (rad).
        max_size: f64,
    },
    /// A mass-model value (`[mass]`) is negative or not finite.
    #[error("mass: `{field}`{at} must be a finite number ≥ 0, it is {value}", at = match index { Some(i) => alloc::format!("[{i}]"), None => String::new() })]
    InvalidMass {
        /// The field: `gravity`, `arm_inertia`, `link_mass`, `platform_mass`,
        /// `platform_com`, `platform_inertia_z` or `payload`.
        field: &'static str,
        /// The entry of an array field (from 1), if it is one.
        index: Option<usize>,
        /// The value given.
        value: f64,
    },
    /// `[mass] link_mass` has neither one value nor one per link.
    #[error(
        "mass: `link_mass` has {given} values: give one for all links or one per link ({links})"
    )]
    LinkMassCount {
        /// How many values were given.
        given: usize,
        /// How many links the manipulator has.
        links: usize,
    },
    /// A stiffness-model value (`[stiffness]`) is not a positive finite
    /// number.
    #[error("stiffness: `{field}`{at} must be a positive finite number, it is {value}", at = match index { Some(i) => alloc::format!("[{i}]"), None => String::new() })]
    InvalidStiffness {
        /// The field: `link_ea`, `drive`, or `beam.e`, `beam.g`,
        /// `beam.area`, `beam.i`, `beam.j`, `beam.length`.
        field: &'static str,
        /// The arm (from 1) of a per-arm array, if it is one.
        index: Option<usize>,
        /// The value given.
        value: f64,
    },
    /// A link's own axial stiffness (`ea` in its `[[arm.link]]`) is not a
    /// positive finite number.
    #[error("arm {arm}, link {link}: `ea` must be a positive finite number, it is {value}")]
    InvalidLinkStiffness {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// The value given.
        value: f64,
    },
    /// A link has no axial stiffness: neither `[stiffness] link_ea` nor its
    /// own `ea`.
    #[error("arm {arm}, link {link} has no axial stiffness: give `link_ea` in [stiffness] or `ea` in the link")]
    MissingLinkStiffness {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
    },
    /// `link_ea_own` (the links' own `ea`) has neither no entry nor one per
    /// link.
    #[error("stiffness: {given} links' own `ea` entries for {links} links")]
    LinkStiffnessCount {
        /// How many entries were given.
        given: usize,
        /// How many links the manipulator has.
        links: usize,
    },
}

/// Why an inverse-kinematics call gave no solution. Arms and links count from 1.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum IkError {
    /// A coordinate of the TCP is NaN or infinite.
    #[error("TCP coordinate {coordinate} is not a finite number")]
    NonFinite {
        /// `x`, `y` or `z`.
        coordinate: &'static str,
    },
    /// Once the yaw is known, a link cannot reach its platform joint.
    #[error("arm {arm}, link {link} cannot reach its platform joint: short by {shortfall:.3e} m")]
    OutOfReach {
        /// The arm (from 1).
        arm: usize,
        /// The link (from 1).
        link: usize,
        /// How far the joint is out of reach (m).
        shortfall: f64,
    },
    /// No yaw closes the coupled arm's two links in its working mode on the
    /// branch of the home configuration.
    #[error("no yaw closes the coupled arm {arm}'s links in its working mode on home's branch")]
    NoYaw {
        /// The coupled arm (from 1).
        arm: usize,
    },
    /// Every solution in the working modes on home's yaw branch lies across
    /// a direct singularity from home: it belongs to another assembly mode,
    /// which the robot cannot reach without losing control of the platform.
    /// (Where two such roots complete on opposite sides of one, the solvers
    /// return the one in home's assembly, nearest the seed.)
    #[error("the solution lies across a direct singularity from home (another assembly mode)")]
    OtherAssembly,
    /// The pose is at (or within the solver's resolution of) a singularity.
    #[error("singular pose: {0}")]
    Singular(crate::model::singularity::Singularity),
    /// The method does not apply to this manipulator or TCP.
    #[error("the {method} method does not apply: {why}")]
    NotApplicable {
        /// The method's name.
        method: &'static str,
        /// Why not.
        why: crate::model::method::WhyNot,
    },
}

impl IkError {
    /// The status keyword of the command line (DESIGN §4) for this error.
    ///
    /// ```
    /// use axisym::IkError;
    /// assert_eq!(IkError::NoYaw { arm: 1 }.status(), "unreachable");
    /// ```
    pub fn status(&self) -> &'static str {
        match self {
            IkError::NonFinite { .. } => "invalid",
            IkError::OutOfReach { .. } | IkError::NoYaw { .. } | IkError::OtherAssembly => {
                "unreachable"
            }
            IkError::Singular(_) => "singular",
            IkError::NotApplicable { .. } => "invalid",
        }
    }
}

/// Why a forward-kinematics call gave no solution. Arms count from 1.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FkError {
    /// A joint angle is NaN or infinite.
    #[error("joint angle q{arm} is not a finite number")]
    NonFinite {
        /// The arm (from 1).
        arm: usize,
    },
    /// No assembly of the platform on home's branch was found by an
    /// iteration. Not returned by [`crate::fk::solve`] or
    /// [`crate::fk::solve_all`], which decide existence by elimination
    /// ([`FkError::Unreachable`], [`FkError::OtherAssembly`]); kept for
    /// callers that match on it.
    #[error("no assembly on home's branch for these joint angles (largest link-length error {residual:.3e} m)")]
    NoAssembly {
        /// The largest link-length error of the best iterate (m).
        residual: f64,
    },
    /// No assembly exists for these joint angles: the eliminated equation
    /// in the yaw has no real root, or no root at which all links close
    /// (see [`crate::fk::all`]). The links cannot be closed at all.
    #[error("no assembly exists for these joint angles: the links cannot all be closed")]
    Unreachable,
    /// The platform can be assembled, but in no assembly on home's branch:
    /// every solution lies across a singularity from home (another assembly
    /// mode or working mode). [`crate::fk::solve_all`] lists them.
    #[error(
        "{count} assembly mode(s) exist for these joint angles, none of them home's (see fk --all)"
    )]
    OtherAssembly {
        /// How many assemblies exist.
        count: usize,
    },
    /// The solution is at (or too close to) a singularity.
    #[error("singular configuration: {0}")]
    Singular(crate::model::singularity::Singularity),
}

impl FkError {
    /// The status keyword of the command line (DESIGN §4) for this error.
    ///
    /// ```
    /// use axisym::FkError;
    /// assert_eq!(FkError::NonFinite { arm: 2 }.status(), "invalid");
    /// assert_eq!(FkError::Unreachable.status(), "unreachable");
    /// assert_eq!(FkError::OtherAssembly { count: 2 }.status(), "other-assembly");
    /// ```
    pub fn status(&self) -> &'static str {
        match self {
            FkError::NonFinite { .. } => "invalid",
            FkError::NoAssembly { .. } => "no-convergence",
            FkError::Unreachable => "unreachable",
            FkError::OtherAssembly { .. } => "other-assembly",
            FkError::Singular(_) => "singular",
        }
    }
}
