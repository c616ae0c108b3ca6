//! Robot files: the TOML format of DESIGN §4, read with serde.
//!
//! Parsing text is not I/O: the caller reads the file (the command line
//! does) and passes its text; errors carry the line, column and field, and
//! the caller adds the file name.
//!
//! ```
//! let text = axisym::robot_file::to_toml(&axisym::presets::spec("tau-triangular").unwrap());
//! let m = axisym::robot_file::parse(&text).unwrap();
//! assert_eq!(m.name(), "tau-triangular");
//! ```

use crate::manipulator::Manipulator;
use crate::model::drives::Drives;
use crate::model::error::{LinkField, ModelError};
use crate::model::link::{Link, WorkingMode};
use crate::model::mass::{MassModel, STANDARD_GRAVITY};
use crate::model::spec::{Arm, Home, Limits, ManipulatorSpec};
use core::ops::Range;
use serde::Deserialize;
use toml::Spanned;

/// Why a robot file was rejected, with where.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}, column {column}: {field}{sep}{message}", sep = if field.is_empty() { "" } else { ": " })]
#[non_exhaustive]
pub struct RobotFileError {
    /// Line (from 1).
    pub line: usize,
    /// Column (from 1).
    pub column: usize,
    /// The field, as a TOML path (`arm[1].link[2].l`), or empty when the
    /// error is not about one field.
    pub field: String,
    /// What is wrong.
    pub message: String,
    /// The model error behind it, when the file parsed but the manipulator is
    /// not valid.
    pub model: Option<ModelError>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDoc {
    name: Spanned<String>,
    #[serde(default)]
    description: Option<String>,
    home: Spanned<HomeDoc>,
    #[serde(default)]
    arm: Vec<Spanned<ArmDoc>>,
    #[serde(default)]
    limits: Option<Spanned<LimitsDoc>>,
    #[serde(default)]
    drives: Option<Spanned<DrivesDoc>>,
    #[serde(default)]
    mass: Option<Spanned<MassDoc>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct DrivesDoc {
    #[serde(default)]
    velocity: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    acceleration: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    jerk: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    torque: Option<Spanned<[f64; 3]>>,
}

/// `link_mass`: one number for all links, or an array of one per link.
#[derive(Deserialize)]
#[serde(untagged)]
enum LinkMassDoc {
    One(f64),
    Each(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MassDoc {
    #[serde(default)]
    gravity: Option<Spanned<f64>>,
    #[serde(default)]
    arm_inertia: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    link_mass: Option<Spanned<LinkMassDoc>>,
    #[serde(default)]
    platform_mass: Option<Spanned<f64>>,
    #[serde(default)]
    platform_com: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    platform_inertia_z: Option<Spanned<f64>>,
    #[serde(default)]
    payload: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitsDoc {
    #[serde(default)]
    column_radius: Option<Spanned<f64>>,
    #[serde(default)]
    joint_cone: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HomeDoc {
    #[serde(default)]
    tcp: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    yaw: Option<Spanned<f64>>,
    #[serde(default)]
    q: Option<Spanned<[f64; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmDoc {
    mode: Spanned<WorkingMode>,
    #[serde(default)]
    offset: Option<Spanned<f64>>,
    #[serde(default)]
    link: Vec<Spanned<LinkDoc>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkDoc {
    a: Spanned<f64>,
    h: Spanned<f64>,
    l: Spanned<f64>,
    p: Spanned<[f64; 3]>,
    #[serde(default)]
    theta: Option<Spanned<f64>>,
}

fn position(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |n| before.len() - n - 1)
        + 1;
    (line, column)
}

fn error_at(text: &str, span: Range<usize>, field: String, message: String) -> RobotFileError {
    let (line, column) = position(text, span.start);
    RobotFileError {
        line,
        column,
        field,
        message,
        model: None,
    }
}

/// Parses a robot file's text into a plain description (not yet validated).
///
/// # Errors
///
/// A [`RobotFileError`] for TOML syntax, a missing or unknown field, or a
/// value of the wrong type.
pub fn parse_spec(text: &str) -> Result<ManipulatorSpec, RobotFileError> {
    let doc = parse_doc(text)?;
    resolved(text, &doc)
}

/// The description, with home found from the readings `q` where the file
/// gives them without a full pose (`tcp` or `yaw` missing).
fn resolved(text: &str, doc: &FileDoc) -> Result<ManipulatorSpec, RobotFileError> {
    let mut spec = to_spec(doc);
    let home = doc.home.get_ref();
    let missing = |field: &str| {
        error_at(
            text,
            doc.home.span(),
            "home".into(),
            format!("missing field `{field}` (give `tcp` and `yaw`, or the readings `q`)"),
        )
    };
    match home.q {
        None if home.tcp.is_none() => return Err(missing("tcp")),
        None if home.yaw.is_none() => return Err(missing("yaw")),
        Some(_) if home.tcp.is_none() || home.yaw.is_none() => {
            let q = spec.home.q.unwrap_or_default();
            let tcp = home.tcp.as_ref().map(|t| *t.get_ref());
            let yaw = home.yaw.as_ref().map(|y| *y.get_ref());
            spec.home = crate::rehome::from_readings(&spec, q, tcp, yaw)
                .map_err(|model| model_error(text, doc, model))?;
        }
        _ => {}
    }
    Ok(spec)
}

fn model_error(text: &str, doc: &FileDoc, model: ModelError) -> RobotFileError {
    let (span, field) = locate(doc, &model);
    let mut err = error_at(text, span, field, model.to_string());
    err.model = Some(model);
    err
}

fn parse_doc(text: &str) -> Result<FileDoc, RobotFileError> {
    toml::from_str::<FileDoc>(text).map_err(|e| {
        let span = e.span().unwrap_or(0..0);
        error_at(text, span, String::new(), e.message().trim().to_string())
    })
}

fn to_spec(doc: &FileDoc) -> ManipulatorSpec {
    let home = doc.home.get_ref();
    ManipulatorSpec {
        name: doc.name.get_ref().clone(),
        description: doc.description.clone().unwrap_or_default(),
        home: Home {
            tcp: home.tcp.as_ref().map_or([0.0; 3], |t| *t.get_ref()),
            yaw: home.yaw.as_ref().map_or(0.0, |y| *y.get_ref()),
            q: home.q.as_ref().map(|q| *q.get_ref()),
        },
        arms: doc
            .arm
            .iter()
            .map(|arm| Arm {
                mode: *arm.get_ref().mode.get_ref(),
                links: arm
                    .get_ref()
                    .link
                    .iter()
                    .map(|link| {
                        let l = link.get_ref();
                        Link {
                            a: *l.a.get_ref(),
                            h: *l.h.get_ref(),
                            l: *l.l.get_ref(),
                            p: *l.p.get_ref(),
                            theta: l.theta.as_ref().map_or(0.0, |t| *t.get_ref()),
                        }
                    })
                    .collect(),
                offset: arm.get_ref().offset.as_ref().map_or(0.0, |o| *o.get_ref()),
            })
            .collect(),
        limits: doc.limits.as_ref().map_or(Limits::default(), |l| {
            let l = l.get_ref();
            Limits {
                column_radius: l.column_radius.as_ref().map(|v| *v.get_ref()),
                joint_cone: l.joint_cone.as_ref().map(|v| *v.get_ref()),
            }
        }),
        drives: doc.drives.as_ref().map_or(Drives::default(), |d| {
            let d = d.get_ref();
            let get = |v: &Option<Spanned<[f64; 3]>>| v.as_ref().map(|v| *v.get_ref());
            Drives {
                velocity: get(&d.velocity),
                acceleration: get(&d.acceleration),
                jerk: get(&d.jerk),
                torque: get(&d.torque),
            }
        }),
        mass: doc.mass.as_ref().map(|m| {
            let m = m.get_ref();
            let get = |v: &Option<Spanned<f64>>| v.as_ref().map_or(0.0, |v| *v.get_ref());
            let get3 =
                |v: &Option<Spanned<[f64; 3]>>| v.as_ref().map_or([0.0; 3], |v| *v.get_ref());
            MassModel {
                gravity: m
                    .gravity
                    .as_ref()
                    .map_or(STANDARD_GRAVITY, |v| *v.get_ref()),
                arm_inertia: get3(&m.arm_inertia),
                link_mass: match m.link_mass.as_ref().map(Spanned::get_ref) {
                    None => Vec::new(),
                    Some(LinkMassDoc::One(v)) => alloc::vec![*v],
                    Some(LinkMassDoc::Each(v)) => v.clone(),
                },
                platform_mass: get(&m.platform_mass),
                platform_com: get3(&m.platform_com),
                platform_inertia_z: get(&m.platform_inertia_z),
                payload: get(&m.payload),
            }
        }),
        stiffness: None,
    }
}

/// Parses and validates a robot file.
///
/// ```
/// let bad = axisym::robot_file::to_toml(&axisym::presets::spec("tau-triangular").unwrap())
///     .replacen("l = ", "l = -", 1);
/// let err = axisym::robot_file::parse(&bad).unwrap_err();
/// assert_eq!(err.field, "arm[1].link[1].l");
/// assert!(err.message.contains("must be positive"));
/// ```
///
/// # Errors
///
/// A [`RobotFileError`] naming the line, column and field, with the
/// [`ModelError`] when the file is well-formed but the manipulator invalid.
pub fn parse(text: &str) -> Result<Manipulator, RobotFileError> {
    let doc = parse_doc(text)?;
    let spec = resolved(text, &doc)?;
    Manipulator::new(spec).map_err(|model| model_error(text, &doc, model))
}

/// Where in the file a model error points, and the field's path.
fn locate(doc: &FileDoc, error: &ModelError) -> (Range<usize>, String) {
    let link_span = |arm: usize, link: usize, field: Option<LinkField>| {
        let Some(a) = doc.arm.get(arm.wrapping_sub(1)) else {
            return (0..0, String::new());
        };
        let Some(l) = a.get_ref().link.get(link.wrapping_sub(1)) else {
            return (a.span(), format!("arm[{arm}]"));
        };
        let path = format!("arm[{arm}].link[{link}]");
        let d = l.get_ref();
        match field {
            Some(LinkField::A) => (d.a.span(), format!("{path}.a")),
            Some(LinkField::H) => (d.h.span(), format!("{path}.h")),
            Some(LinkField::L) => (d.l.span(), format!("{path}.l")),
            Some(LinkField::P) => (d.p.span(), format!("{path}.p")),
            Some(LinkField::Theta) => (
                d.theta.as_ref().map_or(l.span(), |t| t.span()),
                format!("{path}.theta"),
            ),
            None => (l.span(), path),
        }
    };
    let arm_span = |arm: usize| match doc.arm.get(arm.wrapping_sub(1)) {
        Some(a) => (a.span(), format!("arm[{arm}]")),
        None => (0..0, String::new()),
    };
    let home = doc.home.get_ref();
    let home_q = || {
        (
            home.q.as_ref().map_or(doc.home.span(), Spanned::span),
            "home.q".to_string(),
        )
    };
    match error {
        ModelError::NonFinite { arm, link, field }
        | ModelError::NonPositive {
            arm, link, field, ..
        } => link_span(*arm, *link, Some(*field)),
        ModelError::DuplicateLink { arm, second, .. }
        | ModelError::NotAParallelogram { arm, second, .. } => link_span(*arm, *second, None),
        ModelError::HomeDoesNotClose { arm, link, .. }
        | ModelError::HomeModeMismatch { arm, link, .. } => link_span(*arm, *link, None),
        ModelError::EmptyArm { arm } => arm_span(*arm),
        ModelError::NonFiniteOffset { arm } => match doc.arm.get(arm.wrapping_sub(1)) {
            Some(a) => (
                a.get_ref().offset.as_ref().map_or(a.span(), |o| o.span()),
                format!("arm[{arm}].offset"),
            ),
            None => (0..0, String::new()),
        },
        ModelError::ParallelParallelograms { second_arm, .. } => arm_span(*second_arm),
        ModelError::NonFiniteHome { field } if *field == "yaw" => (
            home.yaw.as_ref().map_or(doc.home.span(), Spanned::span),
            "home.yaw".into(),
        ),
        ModelError::NonFiniteHome { field } if *field == "q" => home_q(),
        ModelError::NonFiniteHome { .. } => (
            home.tcp.as_ref().map_or(doc.home.span(), Spanned::span),
            "home.tcp".into(),
        ),
        ModelError::HomeReadingsDoNotAssemble { .. } | ModelError::HomeAmbiguous { .. } => home_q(),
        ModelError::OutOfRange {
            arm, link, field, ..
        } => link_span(*arm, *link, Some(*field)),
        ModelError::HomeSingular { .. } => (doc.home.span(), "home".into()),
        ModelError::InvalidLimit { field, .. } => {
            let table = doc.limits.as_ref();
            let value = table.and_then(|t| match *field {
                "column_radius" => t.get_ref().column_radius.as_ref(),
                _ => t.get_ref().joint_cone.as_ref(),
            });
            let span = value
                .map(Spanned::span)
                .or_else(|| table.map(Spanned::span))
                .unwrap_or(0..0);
            (span, format!("limits.{field}"))
        }
        ModelError::InvalidDrive { field, .. } => {
            let table = doc.drives.as_ref();
            let value = table.and_then(|t| {
                let t = t.get_ref();
                match *field {
                    "velocity" => t.velocity.as_ref(),
                    "acceleration" => t.acceleration.as_ref(),
                    "jerk" => t.jerk.as_ref(),
                    _ => t.torque.as_ref(),
                }
            });
            let span = value
                .map(Spanned::span)
                .or_else(|| table.map(Spanned::span))
                .unwrap_or(0..0);
            (span, format!("drives.{field}"))
        }
        ModelError::InvalidMass { field, index, .. } => {
            let table = doc.mass.as_ref();
            let span = table.and_then(|t| {
                let t = t.get_ref();
                let scalar = |v: &Option<Spanned<f64>>| v.as_ref().map(Spanned::span);
                let array = |v: &Option<Spanned<[f64; 3]>>| v.as_ref().map(Spanned::span);
                match *field {
                    "gravity" => scalar(&t.gravity),
                    "platform_mass" => scalar(&t.platform_mass),
                    "platform_inertia_z" => scalar(&t.platform_inertia_z),
                    "payload" => scalar(&t.payload),
                    "arm_inertia" => array(&t.arm_inertia),
                    "platform_com" => array(&t.platform_com),
                    _ => t.link_mass.as_ref().map(Spanned::span),
                }
                .or(Some(table?.span()))
            });
            let path = match index {
                Some(i) => format!("mass.{field}[{i}]"),
                None => format!("mass.{field}"),
            };
            (span.unwrap_or(0..0), path)
        }
        ModelError::LinkMassCount { .. } => {
            let table = doc.mass.as_ref();
            let span = table
                .and_then(|t| t.get_ref().link_mass.as_ref().map(Spanned::span))
                .or_else(|| table.map(Spanned::span))
                .unwrap_or(0..0);
            (span, "mass.link_mass".into())
        }
        ModelError::InvalidStiffness { .. }
        | ModelError::InvalidLinkStiffness { .. }
        | ModelError::MissingLinkStiffness { .. }
        | ModelError::LinkStiffnessCount { .. } => (0..0, "stiffness".into()),
        ModelError::ArmCount { .. }
        | ModelError::ConstraintCount { .. }
        | ModelError::TooFewParallelograms { .. } => match doc.arm.first() {
            Some(a) => (a.span(), "arm".into()),
            None => (doc.name.span(), "arm".into()),
        },
    }
}

/// Writes a description as a robot file (shortest round-trip floats).
///
/// ```
/// let spec = axisym::presets::spec("symmetric-parallel").unwrap();
/// let back = axisym::robot_file::parse_spec(&axisym::robot_file::to_toml(&spec)).unwrap();
/// assert_eq!(back, spec);
/// ```
pub fn to_toml(spec: &ManipulatorSpec) -> String {
    use core::fmt::Write;
    let mut out = String::new();
    let f = |v: f64| {
        let mut s = format!("{v:?}");
        if !s.contains('.') && !s.contains('e') && !s.contains("inf") && !s.contains("NaN") {
            s.push_str(".0");
        }
        s
    };
    let v3 = |v: [f64; 3]| format!("[{}, {}, {}]", f(v[0]), f(v[1]), f(v[2]));
    let _ = writeln!(out, "name = {}", toml_string(&spec.name));
    if !spec.description.is_empty() {
        let _ = writeln!(out, "description = {}", toml_string(&spec.description));
    }
    let _ = writeln!(
        out,
        "\n[home]\ntcp = {}\nyaw = {}",
        v3(spec.home.tcp),
        f(spec.home.yaw)
    );
    if let Some(q) = spec.home.q {
        let _ = writeln!(out, "q = {}", v3(q));
    }
    if !spec.limits.is_unlimited() {
        let _ = writeln!(out, "\n[limits]");
        if let Some(r) = spec.limits.column_radius {
            let _ = writeln!(out, "column_radius = {}", f(r));
        }
        if let Some(c) = spec.limits.joint_cone {
            let _ = writeln!(out, "joint_cone = {}", f(c));
        }
    }
    if !spec.drives.is_empty() {
        let _ = writeln!(out, "\n[drives]");
        for (field, values) in spec.drives.fields() {
            if let Some(v) = values {
                let _ = writeln!(out, "{field} = {}", v3(v));
            }
        }
    }
    if let Some(mass) = &spec.mass {
        let _ = writeln!(out, "\n[mass]\ngravity = {}", f(mass.gravity));
        let _ = writeln!(out, "arm_inertia = {}", v3(mass.arm_inertia));
        if !mass.link_mass.is_empty() {
            let values: Vec<String> = mass.link_mass.iter().map(|v| f(*v)).collect();
            let _ = writeln!(out, "link_mass = [{}]", values.join(", "));
        }
        let _ = writeln!(out, "platform_mass = {}", f(mass.platform_mass));
        let _ = writeln!(out, "platform_com = {}", v3(mass.platform_com));
        let _ = writeln!(out, "platform_inertia_z = {}", f(mass.platform_inertia_z));
        let _ = writeln!(out, "payload = {}", f(mass.payload));
    }
    for arm in &spec.arms {
        let _ = writeln!(out, "\n[[arm]]\nmode = \"{}\"", arm.mode);
        if arm.offset != 0.0 {
            let _ = writeln!(out, "offset = {}", f(arm.offset));
        }
        for link in &arm.links {
            let _ = writeln!(
                out,
                "[[arm.link]]\na = {}\nh = {}\nl = {}\np = {}",
                f(link.a),
                f(link.h),
                f(link.l),
                v3(link.p)
            );
            if link.theta != 0.0 {
                let _ = writeln!(out, "theta = {}", f(link.theta));
            }
        }
    }
    out
}

fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn preset_text() -> String {
        to_toml(&crate::presets::spec("tau-triangular").unwrap())
    }

    #[test]
    fn missing_field_names_line_and_field() {
        let text = preset_text().replacen("h = 0.0\n", "", 1);
        let err = parse(&text).unwrap_err();
        assert!(err.message.contains("missing field `h`"), "{err}");
        assert!(err.line > 1);
    }

    #[test]
    fn negative_length_points_at_the_field() {
        let text = preset_text();
        let bad = text.replacen("l = ", "l = -", 1);
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "arm[1].link[1].l");
        let line_of_l = text.lines().position(|l| l.starts_with("l = ")).unwrap() + 1;
        assert_eq!(err.line, line_of_l);
        assert!(matches!(
            err.model,
            Some(ModelError::NonPositive {
                arm: 1,
                link: 1,
                ..
            })
        ));
    }

    #[test]
    fn four_arms_rejected() {
        let mut spec = crate::presets::spec("tau-triangular").unwrap();
        spec.arms.push(spec.arms[2].clone());
        let err = parse(&to_toml(&spec)).unwrap_err();
        assert!(
            matches!(err.model, Some(ModelError::ArmCount { found: 4 })),
            "{err}"
        );
    }

    #[test]
    fn no_parallelogram_rejected() {
        let mut spec = crate::presets::spec("symmetric-parallel").unwrap();
        // break both parallelograms: shift one platform joint of each sideways
        spec.arms[0].links[1].p[0] += 0.05;
        spec.arms[1].links[1].p[0] += 0.05;
        let err = parse(&to_toml(&spec)).unwrap_err();
        assert!(
            matches!(err.model, Some(ModelError::ConstraintCount { .. })),
            "{err}"
        );
    }

    #[test]
    fn home_that_does_not_close_says_by_how_much() {
        // The arms adapt their angles to (tcp, yaw); only the coupled arm's
        // second link can fail to close.
        let mut spec = crate::presets::spec("tau-triangular").unwrap();
        spec.arms[0].links[2].l += 0.01;
        let err = parse(&to_toml(&spec)).unwrap_err();
        match &err.model {
            Some(ModelError::HomeDoesNotClose {
                arm: 1,
                link: 3,
                by,
            }) => {
                assert!((by - 0.01).abs() < 1e-9, "{by}")
            }
            other => panic!("{other:?} {err}"),
        }
        assert_eq!(err.field, "arm[1].link[3]");
    }

    #[test]
    fn unknown_field_rejected() {
        let text = preset_text().replacen("h = 0.0\n", "h = 0.0\nheight = 1.0\n", 1);
        let err = parse(&text).unwrap_err();
        assert!(err.message.contains("unknown field `height`"), "{err}");
    }

    #[test]
    #[allow(clippy::float_cmp)] // the values round-trip exactly
    fn drives_and_mass_round_trip_and_bad_entries_point_at_the_field() {
        let mut spec = crate::presets::spec("tau-triangular").unwrap();
        spec.drives = Drives {
            velocity: Some([3.0, 3.5, 4.0]),
            acceleration: Some([30.0, 30.0, 30.0]),
            jerk: None,
            torque: Some([40.0, 40.0, 40.0]),
        };
        spec.mass = Some(MassModel {
            arm_inertia: [0.1, 0.2, 0.3],
            link_mass: alloc::vec![0.4],
            platform_mass: 2.0,
            platform_com: [0.0, 0.01, -0.02],
            platform_inertia_z: 0.01,
            payload: 0.5,
            ..MassModel::default()
        });
        let text = to_toml(&spec);
        assert!(
            text.contains("[drives]\nvelocity = [3.0, 3.5, 4.0]\n"),
            "{text}"
        );
        assert_eq!(parse_spec(&text).unwrap(), spec);
        let m = parse(&text).unwrap();
        assert_eq!(m.spec().drives, spec.drives);
        assert_eq!(m.spec().mass, spec.mass);

        let line_of =
            |text: &str, start: &str| text.lines().position(|l| l.starts_with(start)).unwrap() + 1;
        let bad = text.replace("torque = [40.0, 40.0, 40.0]", "torque = [40.0, -1.0, 40.0]");
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "drives.torque");
        assert_eq!(err.line, line_of(&bad, "torque"));
        assert!(err.message.contains("arm 2"), "{err}");
        let bad = text.replace("velocity = [3.0, 3.5, 4.0]", "velocity = [nan, 3.5, 4.0]");
        assert_eq!(parse(&bad).unwrap_err().field, "drives.velocity");
        let bad = text.replace("velocity = [3.0, 3.5, 4.0]", "velocity = [3.0, 3.5]");
        assert!(parse(&bad).is_err());

        let bad = text.replace("payload = 0.5", "payload = -0.5");
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "mass.payload");
        assert_eq!(err.line, line_of(&bad, "payload"));
        let bad = text.replace(
            "arm_inertia = [0.1, 0.2, 0.3]",
            "arm_inertia = [0.1, inf, 0.3]",
        );
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "mass.arm_inertia[2]");
        let bad = text.replace("link_mass = [0.4]", "link_mass = [0.4, 0.4]");
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "mass.link_mass");
        assert!(err.message.contains("one per link (6)"), "{err}");
        // one number for all links is accepted as written
        let one = text.replace("link_mass = [0.4]", "link_mass = 0.4");
        assert_eq!(parse_spec(&one).unwrap().mass, spec.mass);
        let six = text.replace("link_mass = [0.4]", "link_mass = [1, 2, 3, 4, 5, 6]");
        let sixth = parse(&six)
            .unwrap()
            .spec()
            .mass
            .as_ref()
            .unwrap()
            .link_mass_of(5, 6);
        assert!((sixth - 6.0).abs() < 1e-15, "{sixth}");
        let unknown = text.replace("payload = 0.5", "payload_mass = 0.5");
        assert!(parse(&unknown)
            .unwrap_err()
            .message
            .contains("unknown field"));
    }

    #[test]
    fn limits_round_trip_and_bad_limits_point_at_the_field() {
        let mut spec = crate::presets::spec("tau-triangular").unwrap();
        spec.limits = Limits {
            column_radius: Some(0.25),
            joint_cone: Some(1.5),
        };
        let text = to_toml(&spec);
        assert!(text.contains("[limits]\ncolumn_radius = 0.25\njoint_cone = 1.5\n"));
        assert_eq!(parse_spec(&text).unwrap(), spec);
        assert_eq!(parse(&text).unwrap().spec().limits, spec.limits);

        let bad = text.replace("joint_cone = 1.5", "joint_cone = -1.5");
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "limits.joint_cone");
        let line = bad
            .lines()
            .position(|l| l.starts_with("joint_cone"))
            .unwrap()
            + 1;
        assert_eq!(err.line, line);
        assert!(err.message.contains("(0, π]"), "{err}");

        let bad = text.replace("column_radius = 0.25", "column_radius = -0.1");
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "limits.column_radius");

        let unknown = text.replace("joint_cone = 1.5", "cone = 1.5");
        let err = parse(&unknown).unwrap_err();
        assert!(err.message.contains("unknown field `cone`"), "{err}");
    }

    #[test]
    #[allow(clippy::float_cmp)]
    fn offsets_round_trip_and_a_bad_offset_points_at_the_field() {
        let mut spec = crate::presets::spec("tau-triangular").unwrap();
        spec.arms[1].offset = 0.0125;
        let text = to_toml(&spec);
        assert!(text.contains("offset = 0.0125\n"));
        assert_eq!(parse_spec(&text).unwrap(), spec);
        assert_eq!(parse(&text).unwrap().spec().arms[1].offset, 0.0125);
        // zero offsets are not written
        assert!(!preset_text().contains("offset"));

        let bad = text.replace("offset = 0.0125", "offset = nan");
        let err = parse(&bad).unwrap_err();
        assert_eq!(err.field, "arm[2].offset");
        let line = bad.lines().position(|l| l.starts_with("offset")).unwrap() + 1;
        assert_eq!(err.line, line);
        assert!(matches!(
            err.model,
            Some(ModelError::NonFiniteOffset { arm: 2 })
        ));
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn an_offset_shifts_the_readings_and_nothing_else() {
        // model angle = reading + offset: the same TCP is reached with
        // readings smaller by the offset, at the same yaw.
        let spec = crate::presets::spec("tau-triangular").unwrap();
        let nominal = Manipulator::new(spec.clone()).unwrap();
        let mut shifted = spec;
        let offsets = [0.01, -0.02, 0.003];
        for (arm, o) in shifted.arms.iter_mut().zip(offsets) {
            arm.offset = o;
        }
        let m = Manipulator::new(shifted).unwrap();
        let tcp = [1.2, 0.3, 0.1];
        let a = crate::ik::solve(&nominal, tcp).unwrap();
        let b = crate::ik::solve(&m, tcp).unwrap();
        for i in 0..3 {
            assert!((b.q[i] - (a.q[i] - offsets[i])).abs() < 1e-12);
        }
        assert!((a.phi - b.phi).abs() < 1e-12);
        let back = crate::fk::solve(&m, b.q, crate::fk::FkSeed::Home).unwrap();
        for k in 0..3 {
            assert!((back.tcp[k] - tcp[k]).abs() < 1e-9);
        }
        for i in 0..3 {
            assert!((m.home().q[i] - (nominal.home().q[i] - offsets[i])).abs() < 1e-12);
        }
    }

    #[test]
    fn integers_are_accepted_as_numbers() {
        let text = preset_text().replacen("h = 0.0\n", "h = 0\n", 1);
        parse(&text).unwrap();
    }
}
