//! The robot file's tables as serde reads them, each value with its span in
//! the text (for errors that point at it), and the plain description they
//! give.

use crate::model::drives::Drives;
use crate::model::link::{Link, WorkingMode};
use crate::model::mass::{MassModel, STANDARD_GRAVITY};
use crate::model::spec::{Arm, Home, Limits, ManipulatorSpec};
use serde::Deserialize;
use toml::Spanned;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FileDoc {
    pub(super) name: Spanned<String>,
    #[serde(default)]
    pub(super) description: Option<String>,
    pub(super) home: Spanned<HomeDoc>,
    #[serde(default)]
    pub(super) arm: Vec<Spanned<ArmDoc>>,
    #[serde(default)]
    pub(super) limits: Option<Spanned<LimitsDoc>>,
    #[serde(default)]
    pub(super) drives: Option<Spanned<DrivesDoc>>,
    #[serde(default)]
    pub(super) mass: Option<Spanned<MassDoc>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DrivesDoc {
    #[serde(default)]
    pub(super) velocity: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) acceleration: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) jerk: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) torque: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) position: Option<Spanned<[[f64; 2]; 3]>>,
}

/// `link_mass`: one number for all links, or an array of one per link.
#[derive(Deserialize)]
#[serde(untagged)]
pub(super) enum LinkMassDoc {
    One(f64),
    Each(Vec<f64>),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct MassDoc {
    #[serde(default)]
    pub(super) gravity: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) arm_inertia: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) link_mass: Option<Spanned<LinkMassDoc>>,
    #[serde(default)]
    pub(super) platform_mass: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) platform_com: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) platform_inertia_z: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) payload: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LimitsDoc {
    #[serde(default)]
    pub(super) column_radius: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) joint_cone: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct HomeDoc {
    #[serde(default)]
    pub(super) tcp: Option<Spanned<[f64; 3]>>,
    #[serde(default)]
    pub(super) yaw: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) q: Option<Spanned<[f64; 3]>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ArmDoc {
    pub(super) mode: Spanned<WorkingMode>,
    #[serde(default)]
    pub(super) offset: Option<Spanned<f64>>,
    #[serde(default)]
    pub(super) link: Vec<Spanned<LinkDoc>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LinkDoc {
    pub(super) a: Spanned<f64>,
    pub(super) h: Spanned<f64>,
    pub(super) l: Spanned<f64>,
    pub(super) p: Spanned<[f64; 3]>,
    #[serde(default)]
    pub(super) theta: Option<Spanned<f64>>,
}

/// The plain description the file gives (home as written; see `resolved`).
pub(super) fn to_spec(doc: &FileDoc) -> ManipulatorSpec {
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
                position: d.position.as_ref().map(|v| *v.get_ref()),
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
    }
}
