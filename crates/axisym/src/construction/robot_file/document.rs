//! The robot file's tables as serde reads them, each value with its span in
//! the text (for errors that point at it), and the plain description they
//! give.

use crate::model::drives::Drives;
use crate::model::link::{Link, WorkingMode};
use crate::model::mass::{MassModel, STANDARD_GRAVITY};
use crate::model::spec::{Arm, Home, Limits, ManipulatorSpec};
use crate::model::stiffness::{ArmBeam, PerArm, StiffnessModel};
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
    #[serde(default)]
    pub(super) stiffness: Option<Spanned<StiffnessDoc>>,
}

/// A per-arm value: one number for all arms, or an array of three.
#[derive(Clone, Copy)]
pub(super) enum PerArmDoc {
    One(f64),
    Each([f64; 3]),
}

impl<'de> Deserialize<'de> for PerArmDoc {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = PerArmDoc;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str("a number (for all arms) or an array of three numbers (one per arm)")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<PerArmDoc, E> {
                Ok(PerArmDoc::One(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<PerArmDoc, E> {
                Ok(PerArmDoc::One(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<PerArmDoc, E> {
                Ok(PerArmDoc::One(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<PerArmDoc, A::Error> {
                let mut values = [0.0; 3];
                let mut n = 0;
                while let Some(v) = seq.next_element::<f64>()? {
                    if n < 3 {
                        values[n] = v;
                    }
                    n += 1;
                }
                if n == 3 {
                    Ok(PerArmDoc::Each(values))
                } else {
                    Err(serde::de::Error::invalid_length(n, &self))
                }
            }
        }
        d.deserialize_any(Visitor)
    }
}

impl PerArmDoc {
    fn model(self) -> PerArm {
        match self {
            PerArmDoc::One(v) => PerArm::All(v),
            PerArmDoc::Each(v) => PerArm::Each(v),
        }
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StiffnessDoc {
    #[serde(default)]
    pub(super) link_ea: Option<Spanned<PerArmDoc>>,
    #[serde(default)]
    pub(super) drive: Option<Spanned<PerArmDoc>>,
    #[serde(default)]
    pub(super) beam: Option<Spanned<BeamDoc>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BeamDoc {
    pub(super) e: Spanned<PerArmDoc>,
    pub(super) g: Spanned<PerArmDoc>,
    pub(super) area: Spanned<PerArmDoc>,
    pub(super) i: Spanned<PerArmDoc>,
    pub(super) j: Spanned<PerArmDoc>,
    #[serde(default)]
    pub(super) length: Option<Spanned<PerArmDoc>>,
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
    #[serde(default)]
    pub(super) ea: Option<Spanned<f64>>,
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
        stiffness: stiffness(doc),
    }
}

/// The `[stiffness]` table and the links' own `ea`: a model when either is
/// given.
fn stiffness(doc: &FileDoc) -> Option<StiffnessModel> {
    let own: Vec<Option<f64>> = doc
        .arm
        .iter()
        .flat_map(|arm| arm.get_ref().link.iter())
        .map(|link| link.get_ref().ea.as_ref().map(|v| *v.get_ref()))
        .collect();
    let any_own = own.iter().any(Option::is_some);
    if doc.stiffness.is_none() && !any_own {
        return None;
    }
    let get = |v: &Option<Spanned<PerArmDoc>>| v.as_ref().map(|v| v.get_ref().model());
    let table = doc.stiffness.as_ref().map(Spanned::get_ref);
    Some(StiffnessModel {
        link_ea: table.and_then(|t| get(&t.link_ea)),
        link_ea_own: if any_own { own } else { Vec::new() },
        drive: table.and_then(|t| get(&t.drive)),
        beam: table.and_then(|t| t.beam.as_ref()).map(|b| {
            let b = b.get_ref();
            ArmBeam {
                e: b.e.get_ref().model(),
                g: b.g.get_ref().model(),
                area: b.area.get_ref().model(),
                i: b.i.get_ref().model(),
                j: b.j.get_ref().model(),
                length: get(&b.length),
            }
        }),
    })
}
