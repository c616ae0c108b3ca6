//! The server's robot: the validated manipulator, its robot file's text and
//! what the page needs of it once (φ_m), replaced whole by a valid file and
//! kept when a file or an edit is rejected.

use crate::error::ApiError;
use axisym::analysis::merit::ParasiticYaw;
use axisym::rehome::{self, Keep};
use axisym::{presets, robot_file, Manipulator, ManipulatorSpec, WorkingMode};
use serde::Deserialize;

/// Cells per side of the scan that gives `φ_m` (eq. 13) when a robot is
/// loaded: a few milliseconds.
const PHI_M_RESOLUTION: usize = 60;

/// The longest robot file accepted (bytes).
pub const MAX_ROBOT_FILE: usize = 64 * 1024;

/// A robot the server answers for.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The validated manipulator.
    pub manipulator: Manipulator,
    /// Its robot file (the file as given, or a preset written as one).
    pub text: String,
    /// `φ_m` of eq. (13), for `φ_p`; `None` if no cell of the scan is reachable.
    pub parasitic: Option<ParasiticYaw>,
}

impl Robot {
    /// From a validated manipulator and its file's text.
    pub fn new(manipulator: Manipulator, text: String) -> Self {
        let parasitic = ParasiticYaw::of(&manipulator, PHI_M_RESOLUTION);
        Robot {
            manipulator,
            text,
            parasitic,
        }
    }

    /// From a manipulator alone: its description written as a robot file.
    pub fn from_manipulator(manipulator: Manipulator) -> Self {
        let text = robot_file::to_toml(manipulator.spec());
        Robot::new(manipulator, text)
    }

    /// A built-in robot.
    ///
    /// # Errors
    ///
    /// [`ApiError::UnknownPreset`] for a name that is not a preset.
    pub fn preset(name: &str) -> Result<Self, ApiError> {
        let unknown = || ApiError::UnknownPreset {
            name: crate::params::clip(name),
            presets: presets::names().collect::<Vec<_>>().join(", "),
        };
        let spec = presets::spec(name).ok_or_else(unknown)?;
        let text = robot_file::to_toml(&spec);
        Robot::from_text(&text)
    }

    /// From a robot file's text.
    ///
    /// # Errors
    ///
    /// [`ApiError::RobotFile`] with the file's own error (line, column,
    /// field, what is wrong), or for a text longer than [`MAX_ROBOT_FILE`].
    pub fn from_text(text: &str) -> Result<Self, ApiError> {
        if text.len() > MAX_ROBOT_FILE {
            return Err(ApiError::RobotFile(format!(
                "the robot file has {} bytes: at most {MAX_ROBOT_FILE}",
                text.len()
            )));
        }
        let m = robot_file::parse(text).map_err(|e| ApiError::RobotFile(e.to_string()))?;
        Ok(Robot::new(m, text.to_owned()))
    }

    /// This robot with one value of its description changed, written as a
    /// robot file and read back: the file's own validation decides.
    ///
    /// # Errors
    ///
    /// [`ApiError::BadParameter`] for an arm, link or field that does not
    /// exist; [`ApiError::RobotFile`] when the edited file is rejected (or
    /// home cannot be solved again).
    pub fn edited(&self, edit: &Edit) -> Result<Self, ApiError> {
        let mut spec = self.manipulator.spec().clone();
        edit.apply(&mut spec)?;
        match edit.rehome.as_deref() {
            None | Some("none") => {}
            Some(keep) => {
                let keep = match keep {
                    "tcp" => Keep::Tcp,
                    "readings" => Keep::Readings,
                    other => {
                        return Err(ApiError::parameter(
                            "rehome",
                            format!(
                                "`{}`: one of none, tcp, readings",
                                crate::params::clip(other)
                            ),
                        ))
                    }
                };
                spec = rehome::rehome(&spec, keep).map_err(|e| {
                    ApiError::RobotFile(format!("home cannot be solved again: {e}"))
                })?;
            }
        }
        Robot::from_text(&robot_file::to_toml(&spec))
    }
}

/// A value of an edit: a number, or a word (an arm's working mode).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(untagged)]
pub enum EditValue {
    /// A length (m) or an angle (rad).
    Number(f64),
    /// `right` or `left`.
    Word(String),
}

/// One change of the description: `{"arm": 1, "link": 3, "field": "l",
/// "value": 1.25}`; `link` absent for an arm's `mode` or `offset`, `arm`
/// absent for `home.x`, `home.y`, `home.z`, `home.yaw`. `rehome`: `none`
/// (default), `tcp` or `readings` solves home again (`axisym rehome`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Edit {
    /// The arm, from 1.
    #[serde(default)]
    pub arm: Option<usize>,
    /// The link of the arm, from 1.
    #[serde(default)]
    pub link: Option<usize>,
    /// `a`, `h`, `l`, `theta`, `px`, `py`, `pz`; `mode`, `offset`;
    /// `home.x`, `home.y`, `home.z`, `home.yaw`.
    pub field: String,
    /// The new value.
    pub value: EditValue,
    /// Solve home again after the edit, keeping `tcp` or `readings`.
    #[serde(default)]
    pub rehome: Option<String>,
}

impl Edit {
    fn number(&self) -> Result<f64, ApiError> {
        match self.value {
            EditValue::Number(v) if v.is_finite() && v.abs() <= crate::params::MAX_MAGNITUDE => {
                Ok(v)
            }
            EditValue::Number(v) => Err(ApiError::parameter(
                "value",
                format!("{v} is not a finite number of at most 1e6 in magnitude"),
            )),
            EditValue::Word(ref w) => Err(ApiError::parameter(
                "value",
                format!("`{}` is not a number", crate::params::clip(w)),
            )),
        }
    }

    fn apply(&self, spec: &mut ManipulatorSpec) -> Result<(), ApiError> {
        let field = self.field.as_str();
        if let Some(home) = field.strip_prefix("home.") {
            let v = self.number()?;
            match home {
                "x" => spec.home.tcp[0] = v,
                "y" => spec.home.tcp[1] = v,
                "z" => spec.home.tcp[2] = v,
                "yaw" => spec.home.yaw = v,
                _ => return Err(self.unknown_field()),
            }
            return Ok(());
        }
        let arm_count = spec.arms.len();
        let arm_index = self
            .arm
            .filter(|&a| (1..=arm_count).contains(&a))
            .ok_or_else(|| {
                ApiError::parameter("arm", format!("give an arm from 1 to {arm_count}"))
            })?;
        let arm = &mut spec.arms[arm_index - 1];
        match (field, self.link) {
            ("mode", None) => {
                arm.mode = match &self.value {
                    EditValue::Word(w) if w == "right" => WorkingMode::Right,
                    EditValue::Word(w) if w == "left" => WorkingMode::Left,
                    _ => return Err(ApiError::parameter("value", "a mode is `right` or `left`")),
                };
                return Ok(());
            }
            ("offset", None) => {
                arm.offset = self.number()?;
                return Ok(());
            }
            _ => {}
        }
        let link_count = arm.links.len();
        let link = self
            .link
            .filter(|&l| (1..=link_count).contains(&l))
            .ok_or_else(|| {
                ApiError::parameter(
                    "link",
                    format!("arm {arm_index} has links 1 to {link_count}"),
                )
            })?;
        let v = self.number()?;
        let link = &mut arm.links[link - 1];
        match field {
            "a" => link.a = v,
            "h" => link.h = v,
            "l" => link.l = v,
            "theta" => link.theta = v,
            "px" => link.p[0] = v,
            "py" => link.p[1] = v,
            "pz" => link.p[2] = v,
            _ => return Err(self.unknown_field()),
        }
        Ok(())
    }

    fn unknown_field(&self) -> ApiError {
        ApiError::parameter(
            "field",
            format!(
                "`{}` is not a field: a, h, l, theta, px, py, pz (a link's); mode, offset (an arm's); \
                 home.x, home.y, home.z, home.yaw",
                crate::params::clip(&self.field)
            ),
        )
    }
}
