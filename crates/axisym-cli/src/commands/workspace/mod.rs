//! `axisym workspace`: maps of the reachable workspace over the radial
//! half-plane (r, z): reachability, condition number of the IK Jacobian and
//! parasitic yaw φ_p, as PNG and SVG, the grid as CSV, and a summary on
//! standard output.
//!
//! Files in `--out DIR`, named after the robot: `NAME-reachability.{png,svg}`,
//! `NAME-condition.{png,svg}`, `NAME-parasitic-yaw.{png,svg}`,
//! `NAME-workspace.csv`. The maps show the part of the grid around the
//! reachable cells; colour scales are fixed (condition number 1…1000 on a log scale,
//! φ_p ±30°, saturated beyond) so that maps of different robots compare.
//!
//! With `--map stiffness` (the robot's `[stiffness]`, issue 30), also
//! `NAME-stiffness.{png,svg}`: `k_min` (N/µm) over the grid, and with `--map
//! frequency` (and `[mass]`) `NAME-frequency.{png,svg}`: the lowest natural
//! frequency `f1` (Hz); their colour scales run over the map's own range
//! on a log scale (the structure's stiffness has no natural fixed scale, and
//! it spans decades towards a singularity), the worst cell is
//! marked with a circle, and `NAME-stiffness.csv` holds `r,z,k_min,f1,status`
//! per cell (`status` as the workspace CSV's, or `singular` where the
//! structure has no finite stiffness).
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | the scan, the CSV files, the summary |
//! | `pictures` | each map's colours and scale, the palettes, the crop, the drawing |

mod pictures;

use super::draw::render;
#[cfg(doc)]
use crate::csv_io;
use anyhow::{anyhow, Result};
use axisym::analysis::workspace::{Cell, CellStatus, Summary, Workspace, WorkspaceOptions};
use axisym::stiffness::{stiffness_map, Stiffness, StiffnessMap};
use axisym::{Limits, Manipulator};
use indicatif::{ProgressBar, ProgressStyle};
use pictures::{cell_colors, crop, Map, MapKind, Scale};
use plotters::prelude::*;
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// What to scan and where to write.
pub struct Options {
    /// Cells per side.
    pub resolution: usize,
    /// Output directory.
    pub out: PathBuf,
    /// Limits overriding the robot's own (each field separately).
    pub column_radius: Option<f64>,
    /// Joint cone half-angle (rad) overriding the robot's.
    pub joint_cone: Option<f64>,
    /// The extra maps asked for with `--map`.
    pub extra: Vec<ExtraMap>,
}

/// A map beyond the three the command always draws (`--map`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExtraMap {
    /// `k_min`, the smallest translational stiffness (the robot's `[stiffness]`).
    Stiffness,
    /// `f1`, the lowest natural frequency (`[stiffness]` and `[mass]`).
    Frequency,
}

/// The stiffness model and masses the extra maps need, checked before
/// anything is scanned or written.
fn stiffness_for(m: &Manipulator, extra: &[ExtraMap]) -> Result<Option<Stiffness>> {
    if extra.is_empty() {
        return Ok(None);
    }
    let s = match &m.spec().stiffness {
        Some(model) => Stiffness::with_model(m, model)
            .map_err(|e| anyhow!("robot `{}`, [stiffness]: {e}", m.name()))?,
        None => anyhow::bail!(
            "--map {}: robot `{}` has no [stiffness] table (see docs/guide/stiffness.md)",
            if extra.contains(&ExtraMap::Stiffness) {
                "stiffness"
            } else {
                "frequency"
            },
            m.name()
        ),
    };
    if extra.contains(&ExtraMap::Frequency) && m.spec().mass.is_none() {
        anyhow::bail!(
            "--map frequency: robot `{}` has no [mass] table (see docs/guide/dynamics.md)",
            m.name()
        );
    }
    Ok(Some(s))
}

/// Runs `axisym workspace`.
pub fn run(m: &Manipulator, options: &Options) -> Result<ExitCode> {
    let stiffness = stiffness_for(m, &options.extra)?;
    let own = m.spec().limits;
    let limits = Limits {
        column_radius: options.column_radius.or(own.column_radius),
        joint_cone: options.joint_cone.or(own.joint_cone),
    };
    std::fs::create_dir_all(&options.out)
        .map_err(|e| anyhow!("cannot create `{}`: {e}", options.out.display()))?;
    let n = options.resolution.max(2);
    let bar = ProgressBar::new(n as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} rows, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(format!("scanning {}", m.name()));
    let start = Instant::now();
    let w = Workspace::scan_with_progress(
        m,
        &WorkspaceOptions {
            resolution: n,
            bounds: None,
            limits: Some(limits),
        },
        |rows| bar.set_position(rows as u64),
    );
    let frequency = options.extra.contains(&ExtraMap::Frequency);
    let smap = stiffness.as_ref().map(|s| {
        let mass = m.spec().mass.as_ref().filter(|_| frequency);
        stiffness_map(m, s, mass, &w)
    });
    let scan_time = start.elapsed();
    bar.finish_and_clear();

    let stem = file_stem(m.name());
    let path = |suffix: &str| options.out.join(format!("{stem}-{suffix}"));
    let csv = path("workspace.csv");
    let mut files = vec![csv.clone()];
    let stiffness_csv = smap.as_ref().map(|_| path("stiffness.csv"));
    files.extend(stiffness_csv.clone());
    let mut kinds = vec![
        MapKind::Reachability,
        MapKind::Condition,
        MapKind::ParasiticYaw,
    ];
    for extra in [ExtraMap::Stiffness, ExtraMap::Frequency] {
        if options.extra.contains(&extra) {
            kinds.push(match extra {
                ExtraMap::Stiffness => MapKind::Stiffness,
                ExtraMap::Frequency => MapKind::Frequency,
            });
        }
    }
    let mut maps = Vec::new();
    for (n, kind) in kinds.iter().enumerate() {
        for ext in ["png", "svg"] {
            let file = path(&format!("{}.{ext}", kind.file()));
            maps.push((*kind, n, file.clone()));
            files.push(file);
        }
    }
    // The CSV (itself formatted in parallel) and the pictures at once: each
    // map's cell colours and the shown range once for both formats, then
    // the six pictures. The first error in the order of `files` is reported.
    let (csv_result, map_results) = rayon::join(
        || {
            write_csv(&w, &csv)?;
            match (&smap, &stiffness_csv) {
                (Some(map), Some(file)) => write_stiffness_csv(&w, map, frequency, file),
                _ => Ok(()),
            }
        },
        || {
            let crop = crop(&w);
            let colors: Vec<(Vec<Option<RGBColor>>, Scale)> = kinds
                .par_iter()
                .map(|&kind| cell_colors(&w, smap.as_ref(), kind))
                .collect();
            maps.par_iter()
                .map(|(kind, n, file)| {
                    let map = Map {
                        w: &w,
                        kind: *kind,
                        m,
                        colors: &colors[*n].0,
                        scale: colors[*n].1,
                        crop,
                    };
                    render(file, (760, 640), &map)
                })
                .collect::<Vec<_>>()
        },
    );
    csv_result?;
    for r in map_results {
        r?;
    }
    let s = w.summary();
    print_summary(
        m,
        &w,
        &s,
        &limits,
        smap.as_ref(),
        scan_time.as_secs_f64(),
        &files,
    )?;
    Ok(if s.reachable > 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

pub(super) const ALL_STATUSES: [CellStatus; 6] = [
    CellStatus::Reachable,
    CellStatus::Unreachable,
    CellStatus::Singular,
    CellStatus::Collision,
    CellStatus::JointLimit,
    CellStatus::Disconnected,
];

fn file_stem(name: &str) -> String {
    let s: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '-'
            }
        })
        .collect();
    if s.is_empty() {
        "robot".into()
    } else {
        s
    }
}

/// Rows of the grid formatted per parallel task.
const CSV_ROWS_PER_CHUNK: usize = 8;
/// Rows formatted while the previous batch is written.
const CSV_ROWS_PER_BATCH: usize = 64;

fn write_csv(w: &Workspace, path: &Path) -> Result<()> {
    let name = path.display().to_string();
    let err = |e: std::io::Error| anyhow!("cannot write `{name}`: {e}");
    let mut out =
        std::fs::File::create(path).map_err(|e| anyhow!("cannot create output `{name}`: {e}"))?;
    let n = w.resolution();
    // every column's r, formatted once
    let mut ryu = ryu::Buffer::new();
    let r: Vec<String> = (0..n).map(|i| ryu.format(w.r(i)).to_string()).collect();
    let header = "r,z,status,q1,q2,q3,phi,phi_p,cond,sv1,sv2,sv3,singularity\n";
    out.write_all(header.as_bytes()).map_err(err)?;
    let format = |rows: &[usize]| {
        let mut buf = Vec::with_capacity(rows.len() * n * 160);
        let mut ryu = ryu::Buffer::new();
        for &j in rows {
            let z = ryu.format(w.z(j)).to_string();
            for (i, r) in r.iter().enumerate() {
                csv_row(&mut buf, &mut ryu, r, &z, w.cell(i, j));
            }
        }
        buf
    };
    // In batches: each batch is formatted in parallel while the previous
    // one is written, so the writing is not a serial tail.
    let rows: Vec<usize> = (0..n).collect();
    let mut pending: Vec<Vec<u8>> = Vec::new();
    for batch in rows.chunks(CSV_ROWS_PER_BATCH) {
        let (written, formatted) = rayon::join(
            || pending.iter().try_for_each(|chunk| out.write_all(chunk)),
            || {
                batch
                    .par_chunks(CSV_ROWS_PER_CHUNK)
                    .map(format)
                    .collect::<Vec<_>>()
            },
        );
        written.map_err(err)?;
        pending = formatted;
    }
    for chunk in &pending {
        out.write_all(chunk).map_err(err)?;
    }
    out.flush().map_err(err)
}

/// `NAME-stiffness.csv`: `r,z,k_min,f1,status` per cell, row-major as
/// the workspace CSV; `f1` only with `--map frequency`.
fn write_stiffness_csv(
    w: &Workspace,
    map: &StiffnessMap,
    frequency: bool,
    path: &Path,
) -> Result<()> {
    let name = path.display();
    let file =
        std::fs::File::create(path).map_err(|e| anyhow!("cannot create output `{name}`: {e}"))?;
    let mut out = std::io::BufWriter::new(file);
    let err = |e: std::io::Error| anyhow!("cannot write `{name}`: {e}");
    let mut ryu = ryu::Buffer::new();
    let mut text = String::from(if frequency {
        "r,z,k_min,f1,status\n"
    } else {
        "r,z,k_min,status\n"
    });
    let n = w.resolution();
    for j in 0..n {
        for i in 0..n {
            let c = map.cell(i, j);
            text.push_str(ryu.format(w.r(i)));
            text.push(',');
            text.push_str(ryu.format(w.z(j)));
            text.push(',');
            if let Some(k) = c.k_min {
                text.push_str(ryu.format(k));
            }
            text.push(',');
            if frequency {
                if let Some(f) = c.f1 {
                    text.push_str(ryu.format(f));
                }
                text.push(',');
            }
            text.push_str(if c.singular {
                "singular"
            } else {
                w.cell(i, j).status.name()
            });
            text.push('\n');
        }
        if text.len() > 1 << 16 {
            out.write_all(text.as_bytes()).map_err(err)?;
            text.clear();
        }
    }
    out.write_all(text.as_bytes()).map_err(err)?;
    out.flush().map_err(err)
}

/// One row of the CSV, as [`csv_io::RowWriter`] writes it: numbers
/// shortest round-trip, ten empty fields for a cell without figures.
fn csv_row(buf: &mut Vec<u8>, ryu: &mut ryu::Buffer, r: &str, z: &str, cell: &Cell) {
    buf.extend_from_slice(r.as_bytes());
    buf.push(b',');
    buf.extend_from_slice(z.as_bytes());
    buf.push(b',');
    buf.extend_from_slice(cell.status.name().as_bytes());
    match cell.figures {
        Some(f) => {
            let [q1, q2, q3] = f.q;
            let [s1, s2, s3] = f.singular_values;
            for v in [
                q1,
                q2,
                q3,
                f.phi,
                f.phi_p,
                f.condition,
                s1,
                s2,
                s3,
                f.singularity,
            ] {
                buf.push(b',');
                buf.extend_from_slice(ryu.format(v).as_bytes());
            }
        }
        None => buf.extend_from_slice(b",,,,,,,,,,"),
    }
    buf.push(b'\n');
}

fn print_summary(
    m: &Manipulator,
    w: &Workspace,
    s: &Summary,
    limits: &Limits,
    smap: Option<&StiffnessMap>,
    seconds: f64,
    files: &[PathBuf],
) -> Result<()> {
    let mut out = std::io::stdout().lock();
    let b = w.bounds();
    let n = w.resolution();
    let limit_text = match (limits.column_radius, limits.joint_cone) {
        (None, None) => "none".to_string(),
        (c, j) => [
            c.map(|r| format!("column radius {r} m")),
            j.map(|a| format!("joint cone {:.1}°", a.to_degrees())),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(", "),
    };
    writeln!(out, "robot: {} ({})", m.name(), m.structure().clustering())?;
    writeln!(
        out,
        "grid: {n} x {n} cells over r {:.3}..{:.3} m, z {:.3}..{:.3} m; limits: {limit_text}",
        b.r[0], b.r[1], b.z[0], b.z[1]
    )?;
    writeln!(
        out,
        "reachable: {} of {} cells, area {:.4} m^2 of the half-plane (r, z)",
        s.reachable, s.cells, s.area
    )?;
    // counted per status, then keyed by name as before
    let mut per_status = [0usize; ALL_STATUSES.len()];
    let mut counts = std::collections::BTreeMap::new();
    for c in w.cells() {
        match ALL_STATUSES.iter().position(|s| *s == c.status) {
            Some(k) => per_status[k] += 1,
            None => *counts.entry(c.status.name()).or_insert(0usize) += 1,
        }
    }
    for (s, count) in ALL_STATUSES.iter().zip(per_status) {
        if count > 0 {
            counts.insert(s.name(), count);
        }
    }
    let others = counts
        .iter()
        .filter(|(k, _)| **k != "reachable")
        .map(|(k, v)| format!("{v} {k}"))
        .collect::<Vec<_>>()
        .join(", ");
    writeln!(out, "other cells: {others}")?;
    if let Some(phi_m) = s.phi_m {
        writeln!(out, "phi_m: {phi_m:.6} rad ({:.3} deg)", phi_m.to_degrees())?;
    }
    if let Some(r) = s.condition {
        writeln!(out, "condition number: min {:.4}, max {:.4e}", r.min, r.max)?;
    }
    if let Some(r) = s.phi_p {
        writeln!(
            out,
            "phi_p: min {:.6} rad ({:.3} deg), max {:.6} rad ({:.3} deg)",
            r.min,
            r.min.to_degrees(),
            r.max,
            r.max.to_degrees()
        )?;
    }
    if let Some(r) = s.singularity {
        writeln!(
            out,
            "distance to the nearest singularity: min {:.3e}, max {:.3e}",
            r.min, r.max
        )?;
    }
    if let Some(map) = smap {
        let singular = map.cells().iter().filter(|c| c.singular).count();
        let at = |(i, j): (usize, usize)| format!("r {:.4} m, z {:.4} m", w.r(i), w.z(j));
        match map.softest() {
            Some((cell, k)) => {
                let most = map
                    .cells()
                    .iter()
                    .filter_map(|c| c.k_min)
                    .fold(f64::NEG_INFINITY, f64::max);
                writeln!(
                    out,
                    "k_min: worst {:.4e} N/um at {}, best {:.4e} N/um; {singular} reachable cells with no finite stiffness",
                    k * 1e-6,
                    at(cell),
                    most * 1e-6
                )?;
            }
            None => writeln!(out, "k_min: no cell with a finite stiffness")?,
        }
        if let Some((cell, f)) = map.lowest_frequency() {
            writeln!(out, "f1: lowest {f:.4e} Hz at {}", at(cell))?;
        }
    }
    writeln!(out, "scan: {seconds:.3} s")?;
    for f in files {
        writeln!(out, "wrote {}", f.display())?;
    }
    out.flush()?;
    Ok(())
}

/// Parses `--column-radius` (m, finite, ≥ 0).
pub fn parse_radius(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "`{s}`: the column radius is a finite number ≥ 0 (metres)"
        )),
    }
}

/// Parses `--joint-cone` (rad, in (0, π]).
pub fn parse_cone(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v <= std::f64::consts::PI => Ok(v),
        _ => Err(format!(
            "`{s}`: the joint cone half-angle is in (0, π] (radians)"
        )),
    }
}
