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

use super::draw::{plot_error, render, Picture};
#[cfg(doc)]
use crate::csv_io;
use anyhow::{anyhow, Result};
use axisym::analysis::workspace::{Cell, CellStatus, Summary, Workspace, WorkspaceOptions};
use axisym::stiffness::{stiffness_map, Stiffness, StiffnessMap};
use axisym::{Limits, Manipulator};
use indicatif::{ProgressBar, ProgressStyle};
use plotters::coord::Shift;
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

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum MapKind {
    Reachability,
    Condition,
    ParasiticYaw,
    Stiffness,
    Frequency,
}

/// A continuous map's colour scale: the values at its ends, and the worst
/// cell's centre `(r, z)` to mark.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Scale {
    lo: f64,
    hi: f64,
    worst: Option<(f64, f64)>,
}

impl MapKind {
    fn file(self) -> &'static str {
        match self {
            MapKind::Reachability => "reachability",
            MapKind::Condition => "condition",
            MapKind::ParasiticYaw => "parasitic-yaw",
            MapKind::Stiffness => "stiffness",
            MapKind::Frequency => "frequency",
        }
    }
}

struct Map<'a> {
    w: &'a Workspace,
    kind: MapKind,
    m: &'a Manipulator,
    /// [`Map::color`] of every cell, row-major.
    colors: &'a [Option<RGBColor>],
    /// The colour scale of a stiffness or frequency map.
    scale: Scale,
    /// [`crop`] of the workspace.
    crop: ([usize; 2], [usize; 2]),
}

/// [`Map::color`] of every cell of a map, row-major (rows in parallel),
/// and its scale.
fn cell_colors(
    w: &Workspace,
    smap: Option<&StiffnessMap>,
    kind: MapKind,
) -> (Vec<Option<RGBColor>>, Scale) {
    let n = w.resolution();
    let value = |c: &axisym::stiffness::StiffnessMapCell| log_value(kind, c);
    let scale = smap
        .map(|map| {
            let worst = match kind {
                MapKind::Stiffness => map.softest(),
                _ => map.lowest_frequency(),
            };
            let (lo, hi) = map
                .cells()
                .iter()
                .filter_map(value)
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(v), b.max(v))
                });
            Scale {
                lo,
                hi,
                worst: worst.map(|((i, j), _)| (w.r(i), w.z(j))),
            }
        })
        .unwrap_or_default();
    let map = MapColors {
        w,
        kind,
        smap,
        scale,
    };
    let colors = (0..n)
        .into_par_iter()
        .flat_map_iter(|j| (0..n).map(move |i| (i, j)))
        .map(|(i, j)| map.color(i, j))
        .collect();
    (colors, scale)
}

/// What a stiffness or frequency map colours a cell by: log10 of `k_min`
/// in N/µm, or of `f1` in Hz (both span decades towards a singularity).
fn log_value(kind: MapKind, c: &axisym::stiffness::StiffnessMapCell) -> Option<f64> {
    match kind {
        MapKind::Stiffness => c.k_min.map(|k| (k * 1e-6).log10()),
        MapKind::Frequency => c.f1.filter(|f| *f > 0.0).map(f64::log10),
        _ => None,
    }
}

/// What a cell's colour depends on.
struct MapColors<'a> {
    w: &'a Workspace,
    kind: MapKind,
    smap: Option<&'a StiffnessMap>,
    scale: Scale,
}

/// Colour levels of the continuous maps.
const LEVELS: usize = 24;
/// φ_p colour range (±, degrees).
const PHI_P_RANGE: f64 = 30.0;
/// log10 of the largest condition number on the colour scale.
const COND_RANGE: f64 = 3.0;

fn status_color(s: CellStatus) -> RGBColor {
    match s {
        CellStatus::Reachable => RGBColor(110, 190, 120),
        CellStatus::Unreachable => RGBColor(245, 245, 245),
        CellStatus::Singular => RGBColor(200, 40, 40),
        CellStatus::Collision => RGBColor(240, 160, 60),
        CellStatus::JointLimit => RGBColor(150, 110, 200),
        CellStatus::Disconnected => RGBColor(110, 160, 220),
        _ => RGBColor(0, 0, 0),
    }
}

const ALL_STATUSES: [CellStatus; 6] = [
    CellStatus::Reachable,
    CellStatus::Unreachable,
    CellStatus::Singular,
    CellStatus::Collision,
    CellStatus::JointLimit,
    CellStatus::Disconnected,
];

fn lerp(stops: &[(f64, [u8; 3])], t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    for pair in stops.windows(2) {
        let ((t0, c0), (t1, c1)) = (pair[0], pair[1]);
        if t <= t1 {
            let u = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
            let mix = |a: u8, b: u8| (a as f64 + u * (b as f64 - a as f64)).round() as u8;
            return RGBColor(mix(c0[0], c1[0]), mix(c0[1], c1[1]), mix(c0[2], c1[2]));
        }
    }
    let c = stops[stops.len() - 1].1;
    RGBColor(c[0], c[1], c[2])
}

/// Viridis, approximately.
fn sequential(t: f64) -> RGBColor {
    lerp(
        &[
            (0.0, [68, 1, 84]),
            (0.25, [59, 82, 139]),
            (0.5, [33, 145, 140]),
            (0.75, [94, 201, 98]),
            (1.0, [253, 231, 37]),
        ],
        t,
    )
}

/// Blue, white, red.
fn diverging(t: f64) -> RGBColor {
    lerp(
        &[
            (0.0, [33, 102, 172]),
            (0.25, [146, 197, 222]),
            (0.5, [247, 247, 247]),
            (0.75, [244, 165, 130]),
            (1.0, [178, 24, 43]),
        ],
        t,
    )
}

impl MapColors<'_> {
    /// The quantised colour level (0..LEVELS) of a cell, or its status colour.
    fn color(&self, i: usize, j: usize) -> Option<RGBColor> {
        let cell = self.w.cell(i, j);
        match self.kind {
            MapKind::Reachability => Some(status_color(cell.status)),
            MapKind::Condition | MapKind::ParasiticYaw => {
                if cell.status != CellStatus::Reachable {
                    return (cell.status != CellStatus::Unreachable)
                        .then_some(RGBColor(215, 215, 215))
                        .or(Some(WHITE));
                }
                let f = cell.figures?;
                let t = self.level(match self.kind {
                    MapKind::Condition => f.condition.log10() / COND_RANGE,
                    _ => 0.5 + f.phi_p.to_degrees() / (2.0 * PHI_P_RANGE),
                });
                Some(palette(self.kind, t))
            }
            MapKind::Stiffness | MapKind::Frequency => {
                let c = self.smap?.cell(i, j);
                match log_value(self.kind, c) {
                    Some(v) => {
                        let Scale { lo, hi, .. } = self.scale;
                        let t = if hi > lo { (v - lo) / (hi - lo) } else { 0.5 };
                        Some(palette(self.kind, self.level(t)))
                    }
                    None if c.singular || cell.status != CellStatus::Unreachable => {
                        Some(RGBColor(215, 215, 215))
                    }
                    None => Some(WHITE),
                }
            }
        }
    }

    fn level(&self, t: f64) -> f64 {
        let k = (t.clamp(0.0, 1.0) * LEVELS as f64)
            .floor()
            .min(LEVELS as f64 - 1.0);
        (k + 0.5) / LEVELS as f64
    }
}

/// A map's colour scale at `t` in [0, 1].
fn palette(kind: MapKind, t: f64) -> RGBColor {
    match kind {
        MapKind::ParasiticYaw => diverging(t),
        _ => sequential(t),
    }
}

impl Map<'_> {
    fn title(&self) -> String {
        let what = match self.kind {
            MapKind::Reachability => "reachable workspace",
            MapKind::Condition => "condition number of ∂q/∂(x, y, z)",
            MapKind::ParasiticYaw => "parasitic yaw φ_p",
            MapKind::Stiffness => "smallest translational stiffness k_min (o worst)",
            MapKind::Frequency => "lowest natural frequency f1 (o lowest)",
        };
        format!("{}: {what}", self.m.name())
    }
}

/// The cell range to show: the reachable cells and those excluded by a
/// limit or a singularity, with a margin.
fn crop(w: &Workspace) -> ([usize; 2], [usize; 2]) {
    let n = w.resolution();
    let (mut i0, mut i1, mut j0, mut j1) = (n, 0, n, 0);
    for j in 0..n {
        for i in 0..n {
            let status = w.cell(i, j).status;
            if status != CellStatus::Unreachable && status != CellStatus::Disconnected {
                i0 = i0.min(i);
                i1 = i1.max(i);
                j0 = j0.min(j);
                j1 = j1.max(j);
            }
        }
    }
    if i0 > i1 {
        return ([0, n - 1], [0, n - 1]);
    }
    let pad = n / 40 + 1;
    (
        [0, (i1 + pad).min(n - 1)],
        [j0.saturating_sub(pad), (j1 + pad).min(n - 1)],
    )
}

impl Picture for Map<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let (width, _) = root.dim_in_pixel();
        let (left, right) = root.split_horizontally(width as i32 - 130);
        let w = self.w;
        let ([i0, i1], [j0, j1]) = self.crop;
        let (dr, dz) = (w.dr(), w.dz());
        let n = w.resolution();
        let r_range = (w.r(i0) - dr / 2.0)..(w.r(i1) + dr / 2.0);
        let z_range = (w.z(j0) - dz / 2.0)..(w.z(j1) + dz / 2.0);
        let mut chart = ChartBuilder::on(&left)
            .caption(self.title(), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(52)
            .build_cartesian_2d(r_range, z_range)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("r (m)")
            .y_desc("z (m)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(plot_error)?;
        // runs of equal colour along each row
        let mut rects = Vec::new();
        for j in j0..=j1 {
            let mut i = i0;
            while i <= i1 {
                let color = self.colors[j * n + i];
                let mut k = i + 1;
                while k <= i1 && self.colors[j * n + k] == color {
                    k += 1;
                }
                if let Some(c) = color.filter(|c| *c != WHITE) {
                    let (ra, rb) = (w.r(i) - dr / 2.0, w.r(k - 1) + dr / 2.0);
                    let (za, zb) = (w.z(j) - dz / 2.0, w.z(j) + dz / 2.0);
                    rects.push(Rectangle::new([(ra, za), (rb, zb)], c.filled()));
                }
                i = k;
            }
        }
        chart.draw_series(rects).map_err(plot_error)?;
        let h = self.m.home().tcp;
        chart
            .draw_series(std::iter::once(Cross::new(
                (h[0].hypot(h[1]), h[2]),
                6,
                BLACK.stroke_width(2),
            )))
            .map_err(plot_error)?;
        if let Some(worst) = self.scale.worst {
            chart
                .draw_series(std::iter::once(Circle::new(
                    worst,
                    8,
                    RGBColor(220, 30, 30).stroke_width(3),
                )))
                .map_err(plot_error)?;
        }
        // the key
        match self.kind {
            MapKind::Reachability => {
                let font = ("sans-serif", 13).into_font();
                right
                    .draw(&Text::new("cells", (8, 40), font.clone()))
                    .map_err(plot_error)?;
                for (k, s) in ALL_STATUSES.iter().enumerate() {
                    let y = 64 + 22 * k as i32;
                    right
                        .draw(&Rectangle::new(
                            [(8, y), (24, y + 14)],
                            status_color(*s).filled(),
                        ))
                        .map_err(plot_error)?;
                    right
                        .draw(&Rectangle::new(
                            [(8, y), (24, y + 14)],
                            BLACK.stroke_width(1),
                        ))
                        .map_err(plot_error)?;
                    right
                        .draw(&Text::new(s.name(), (30, y), font.clone()))
                        .map_err(plot_error)?;
                }
                right
                    .draw(&Text::new("× home", (8, 64 + 22 * 7), font))
                    .map_err(plot_error)?;
            }
            MapKind::Condition
            | MapKind::ParasiticYaw
            | MapKind::Stiffness
            | MapKind::Frequency => {
                let (lo, hi, desc) = match self.kind {
                    MapKind::Condition => (0.0, COND_RANGE, "log10(cond)"),
                    MapKind::ParasiticYaw => (-PHI_P_RANGE, PHI_P_RANGE, "φ_p (°)"),
                    MapKind::Stiffness => (self.scale.lo, self.scale.hi, "log10 k_min (N/um)"),
                    MapKind::Frequency | MapKind::Reachability => {
                        (self.scale.lo, self.scale.hi, "log10 f1 (Hz)")
                    }
                };
                // a map with one value (or none) still gets a bar
                let (lo, hi) = if lo.is_finite() && hi > lo {
                    (lo, hi)
                } else if lo.is_finite() {
                    (lo - 0.5, lo + 0.5)
                } else {
                    (0.0, 1.0)
                };
                let mut bar = ChartBuilder::on(&right)
                    .margin_top(50)
                    .margin_bottom(52)
                    .margin_right(56)
                    .y_label_area_size(0)
                    .right_y_label_area_size(40)
                    .caption(desc, ("sans-serif", 13))
                    .build_cartesian_2d(0.0..1.0, lo..hi)
                    .map_err(plot_error)?;
                bar.configure_mesh()
                    .disable_mesh()
                    .disable_x_axis()
                    .label_style(("sans-serif", 12))
                    .draw()
                    .map_err(plot_error)?;
                let step = (hi - lo) / LEVELS as f64;
                bar.draw_series((0..LEVELS).map(|k| {
                    let t = (k as f64 + 0.5) / LEVELS as f64;
                    let a = lo + k as f64 * step;
                    Rectangle::new([(0.0, a), (1.0, a + step)], palette(self.kind, t).filled())
                }))
                .map_err(plot_error)?;
            }
        }
        Ok(())
    }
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
