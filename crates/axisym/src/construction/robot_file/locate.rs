//! Where in a robot file a model error points: the span of the value and
//! the field's TOML path (`arm[1].link[2].l`).

use super::document::FileDoc;
use crate::model::error::{LinkField, ModelError};
use core::ops::Range;
use toml::Spanned;

/// Where in the file a model error points, and the field's path.
pub(super) fn locate(doc: &FileDoc, error: &ModelError) -> (Range<usize>, String) {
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
        | ModelError::HomeSlip { arm, link, .. }
        | ModelError::HomeModeMismatch { arm, link, .. } => link_span(*arm, *link, None),
        ModelError::EmptyArm { arm } => arm_span(*arm),
        ModelError::NonFiniteOffset { arm } | ModelError::OffsetOutOfRange { arm, .. } => {
            match doc.arm.get(arm.wrapping_sub(1)) {
                Some(a) => (
                    a.get_ref().offset.as_ref().map_or(a.span(), |o| o.span()),
                    format!("arm[{arm}].offset"),
                ),
                None => (0..0, String::new()),
            }
        }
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
        ModelError::InvalidPositionRange { arm, .. } => {
            let table = doc.drives.as_ref();
            let span = table
                .and_then(|t| t.get_ref().position.as_ref().map(Spanned::span))
                .or_else(|| table.map(Spanned::span))
                .unwrap_or(0..0);
            (span, format!("drives.position[{arm}]"))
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
        ModelError::InvalidStiffness { field, index, .. } => {
            let table = doc.stiffness.as_ref();
            let span = table.and_then(|t| {
                let t = t.get_ref();
                let beam = t.beam.as_ref().map(Spanned::get_ref);
                match *field {
                    "link_ea" => t.link_ea.as_ref().map(Spanned::span),
                    "drive" => t.drive.as_ref().map(Spanned::span),
                    "beam.e" => beam.map(|b| b.e.span()),
                    "beam.g" => beam.map(|b| b.g.span()),
                    "beam.area" => beam.map(|b| b.area.span()),
                    "beam.i" => beam.map(|b| b.i.span()),
                    "beam.j" => beam.map(|b| b.j.span()),
                    _ => beam.and_then(|b| b.length.as_ref().map(Spanned::span)),
                }
                .or(Some(table?.span()))
            });
            let path = match index {
                Some(i) => format!("stiffness.{field}[{i}]"),
                None => format!("stiffness.{field}"),
            };
            (span.unwrap_or(0..0), path)
        }
        ModelError::InvalidLinkStiffness { arm, link, .. } => {
            let (span, path) = link_span(*arm, *link, None);
            let value = doc
                .arm
                .get(arm.wrapping_sub(1))
                .and_then(|a| a.get_ref().link.get(link.wrapping_sub(1)))
                .and_then(|l| l.get_ref().ea.as_ref().map(Spanned::span));
            (value.unwrap_or(span), format!("{path}.ea"))
        }
        ModelError::MissingLinkStiffness { arm, link } => {
            let span = doc
                .stiffness
                .as_ref()
                .map_or_else(|| link_span(*arm, *link, None).0, Spanned::span);
            (span, "stiffness.link_ea".into())
        }
        ModelError::LinkStiffnessCount { .. } => (
            doc.stiffness.as_ref().map_or(0..0, Spanned::span),
            "stiffness".into(),
        ),
        ModelError::ArmCount { .. }
        | ModelError::ConstraintCount { .. }
        | ModelError::TooFewParallelograms { .. } => match doc.arm.first() {
            Some(a) => (a.span(), "arm".into()),
            None => (doc.name.span(), "arm".into()),
        },
    }
}

/// The TOML path of the key whose line holds `offset` (`mass.arm_inertia`,
/// `arm[2].link[1].l`), for an error the reader gives without one (a value
/// of the wrong type or length); empty when that line is not `key = …`.
pub(super) fn field_at(text: &str, offset: usize) -> String {
    let offset = offset.min(text.len());
    let start = text[..offset].rfind('\n').map_or(0, |n| n + 1);
    let line = text[start..]
        .lines()
        .next()
        .unwrap_or_default()
        .trim_start();
    let Some((key, _)) = line.split_once('=') else {
        return String::new();
    };
    let key = key.trim();
    if key.is_empty()
        || !key
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
    {
        return String::new();
    }
    // the table the key is in: the last header above it, arrays of
    // tables counted from 1
    let mut counts: Vec<(String, usize)> = Vec::new();
    let mut table = String::new();
    for header in text[..start].lines().map(str::trim) {
        let (name, array) = if let Some(n) = header.strip_prefix("[[") {
            (n.split("]]").next().unwrap_or_default().trim(), true)
        } else if let Some(n) = header.strip_prefix('[') {
            (n.split(']').next().unwrap_or_default().trim(), false)
        } else {
            continue;
        };
        let mut path = String::new();
        let mut prefix = String::new();
        for (k, part) in name.split('.').enumerate() {
            if k > 0 {
                prefix.push('.');
                path.push('.');
            }
            prefix.push_str(part.trim());
            path.push_str(part.trim());
            let last = k + 1 == name.split('.').count();
            if last && array {
                // a new element: deeper arrays start again
                counts.retain(|(p, _)| !p.starts_with(&format!("{prefix}.")));
                match counts.iter_mut().find(|(p, _)| *p == prefix) {
                    Some(c) => c.1 += 1,
                    None => counts.push((prefix.clone(), 1)),
                }
            }
            if let Some((_, n)) = counts.iter().find(|(p, _)| *p == prefix) {
                path.push_str(&format!("[{n}]"));
            }
        }
        table = path;
    }
    if table.is_empty() {
        key.to_string()
    } else {
        format!("{table}.{key}")
    }
}
