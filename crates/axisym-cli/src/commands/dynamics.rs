//! `axisym dynamics`: motor sizing from a timed trajectory (peak and RMS
//! torque, peak speed and power of each drive, the torque–speed operating
//! points), or the holding torques over the workspace (`--static`).

use crate::csv_io::{self, find_columns, parse_number, read_error};
use crate::robot;
use anyhow::{anyhow, bail, Context, Result};
use axisym::analysis::workspace::{CellStatus, Workspace, WorkspaceOptions};
use axisym::analysis::Configuration;
use axisym::dynamics::Dynamics;
use axisym::fk::PathFk;
use axisym::Manipulator;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The options of `axisym dynamics`.
#[derive(clap::Args)]
pub struct Args {
    /// A preset name (see `axisym presets`) or the path of a robot file; its
    /// `[mass]` table is the mass model, its `[drives]` the limits.
    #[arg(short, long, value_name = "R")]
    robot: String,
    /// The timed trajectory: CSV with columns t,q1,q2,q3 (s, rad), and
    /// optionally qd1,qd2,qd3 (rad/s) and qdd1,qdd2,qdd3 (rad/s²); without
    /// them, the rates are finite differences on the time grid (default,
    /// or "-": standard input).
    #[arg(value_name = "TRAJ", conflicts_with = "static")]
    input: Option<PathBuf>,
    /// The per-sample CSV (trajectory: pose, rates, torques, powers;
    /// --static: the grid's holding torques). With "-" it goes to standard
    /// output and the summary to standard error.
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Directory for the plots (created if needed): torque–speed.png/.svg
    /// (trajectory) or holding-torque.png/.svg (--static).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// The holding (gravity) torques over the reachable workspace in the
    /// (r, z) half-plane instead of a trajectory (they do not depend on the
    /// azimuth: gravity is along the axis of symmetry).
    #[arg(long = "static")]
    r#static: bool,
    /// Cells per side of the --static grid (2 to 2000, as `workspace`).
    #[arg(long, value_name = "N", default_value_t = 60, requires = "static", value_parser = crate::bounds::resolution, allow_hyphen_values = true)]
    resolution: usize,
    /// The payload at the TCP (kg), overriding the robot file's.
    #[arg(long, value_name = "KG", allow_hyphen_values = true)]
    payload: Option<f64>,
    /// Angles in degrees (and rates in deg/s, deg/s²), on input and output.
    #[arg(long)]
    degrees: bool,
}

/// Runs `axisym dynamics`.
pub fn run(args: &Args) -> Result<ExitCode> {
    let m = robot::resolve(&args.robot)?;
    let Some(mut mass) = m.spec().mass.clone() else {
        bail!(
            "robot `{}` has no [mass] table: the dynamics need its mass model (see docs/guide/dynamics.md)",
            args.robot
        );
    };
    if let Some(p) = args.payload {
        mass.payload = p;
    }
    let d = Dynamics::with_mass(&m, &mass).map_err(|e| match args.payload {
        Some(_) if e.to_string().contains("payload") => anyhow!("--payload: {e}"),
        _ => anyhow!("robot `{}`, [mass]: {e}", args.robot),
    })?;
    if args.r#static {
        run_static(&m, &d, args)
    } else {
        run_trajectory(&m, &d, args)
    }
}

/// One sample of the trajectory, as read.
struct Sample {
    line: u64,
    t: f64,
    q: [f64; 3],
    rates: Option<([f64; 3], [f64; 3])>,
}

fn read_trajectory(args: &Args) -> Result<Vec<Sample>> {
    let path = args.input.as_deref();
    let name = csv_io::input_name(path);
    let mut reader = csv_io::reader(path)?;
    let header = reader
        .byte_headers()
        .map_err(|e| read_error(&name, e))?
        .clone();
    let [ct, c1, c2, c3] = find_columns(&name, &header, ["t", "q1", "q2", "q3"])?;
    let has = |col: &str| header.iter().any(|f| f.trim_ascii() == col.as_bytes());
    let rate_names = ["qd1", "qd2", "qd3", "qdd1", "qdd2", "qdd3"];
    let given = rate_names.iter().filter(|c| has(c)).count();
    let rates = match given {
        0 => None,
        6 => Some(find_columns(&name, &header, rate_names)?),
        _ => bail!(
            "{name}, line 1: give all of qd1,qd2,qd3,qdd1,qdd2,qdd3 or none of them (then they are finite differences)"
        ),
    };
    let unit = if args.degrees { 1f64.to_radians() } else { 1.0 };
    let mut samples: Vec<Sample> = Vec::new();
    let mut record = csv::ByteRecord::new();
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| read_error(&name, e))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let field = |col: usize, what: &str| -> Result<f64> {
            let v = record
                .get(col)
                .and_then(parse_number)
                .ok_or_else(|| anyhow!("{name}, line {line}, field `{what}`: not a number"))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(anyhow!("{name}, line {line}, field `{what}`: not finite"))
            }
        };
        let t = field(ct, "t")?;
        let q = [field(c1, "q1")?, field(c2, "q2")?, field(c3, "q3")?].map(|v| v * unit);
        let rates = match rates {
            Some(cols) => {
                let mut v = [0.0; 6];
                for (k, slot) in v.iter_mut().enumerate() {
                    *slot = field(cols[k], rate_names[k])? * unit;
                }
                Some(([v[0], v[1], v[2]], [v[3], v[4], v[5]]))
            }
            None => None,
        };
        if let Some(prev) = samples.last() {
            if !(t > prev.t) {
                bail!(
                    "{name}, line {line}, field `t`: time {t} does not increase (previous {})",
                    prev.t
                );
            }
        }
        samples.push(Sample { line, t, q, rates });
    }
    if samples.is_empty() {
        bail!("{name}: no samples");
    }
    if rates.is_none() && samples.len() < 3 {
        bail!("{name}: finite differences need at least 3 samples (or give qd1..qdd3)");
    }
    Ok(samples)
}

/// `q̇` and `q̈` of sample `i` by the three-point formulas on a non-uniform
/// grid (second-order central inside, one-sided at the ends).
fn differences(samples: &[Sample], i: usize) -> ([f64; 3], [f64; 3]) {
    let n = samples.len();
    let c = i.clamp(1, n - 2);
    let (a, b, e) = (&samples[c - 1], &samples[c], &samples[c + 1]);
    let (h1, h2) = (b.t - a.t, e.t - b.t);
    let qdd = [0, 1, 2].map(|k| {
        2.0 * (a.q[k] / (h1 * (h1 + h2)) - b.q[k] / (h1 * h2) + e.q[k] / (h2 * (h1 + h2)))
    });
    let qd = [0, 1, 2].map(|k| {
        let (qa, qb, qe) = (a.q[k], b.q[k], e.q[k]);
        if i == 0 {
            -(2.0 * h1 + h2) / (h1 * (h1 + h2)) * qa + (h1 + h2) / (h1 * h2) * qb
                - h1 / (h2 * (h1 + h2)) * qe
        } else if i == n - 1 {
            h2 / (h1 * (h1 + h2)) * qa - (h1 + h2) / (h1 * h2) * qb
                + (2.0 * h2 + h1) / (h2 * (h1 + h2)) * qe
        } else {
            -h2 / (h1 * (h1 + h2)) * qa + (h2 - h1) / (h1 * h2) * qb + h1 / (h2 * (h1 + h2)) * qe
        }
    });
    (qd, qdd)
}

/// Per-drive figures of a trajectory.
#[derive(Default, Clone, Copy)]
struct DriveFigures {
    peak_torque: f64,
    /// ∫ τ² dt (trapezoid).
    torque_squared: f64,
    peak_speed: f64,
    peak_power: f64,
}

fn run_trajectory(m: &Manipulator, d: &Dynamics, args: &Args) -> Result<ExitCode> {
    let samples = read_trajectory(args)?;
    let name = csv_io::input_name(args.input.as_deref());
    let unit = if args.degrees { 1f64.to_degrees() } else { 1.0 };
    let to_stdout = args.output.as_deref().is_some_and(|p| p.as_os_str() == "-");
    let mut out = match &args.output {
        Some(p) => Some(csv_io::writer(Some(p))?),
        None => None,
    };
    if let Some(w) = out.as_mut() {
        let header = "t,q1,q2,q3,x,y,z,phi,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3,power1,power2,power3,status";
        for h in header.split(',') {
            w.text(h)?;
        }
        w.end_row()?;
    }
    let mut path = PathFk::new(m);
    let mut figures = [DriveFigures::default(); 3];
    let mut points: [Vec<(f64, f64)>; 3] = Default::default();
    let mut failed = 0usize;
    let mut first_failure: Option<(u64, &'static str)> = None;
    let mut previous: Option<(f64, [f64; 3])> = None;
    for (i, s) in samples.iter().enumerate() {
        let (qd, qdd) = s.rates.unwrap_or_else(|| differences(&samples, i));
        let result = path.solve(s.q).map_err(|e| e.status()).and_then(|sol| {
            let c = Configuration {
                tcp: sol.tcp,
                phi: sol.phi,
                q: s.q,
            };
            d.inverse(m, &c, qd, qdd)
                .map(|tau| (c, tau))
                .map_err(|e| e.status())
        });
        if let Some(w) = out.as_mut() {
            w.number(s.t)?;
            for v in s.q {
                w.number(v * unit)?;
            }
            match &result {
                Ok((c, tau)) => {
                    for v in c.tcp {
                        w.number(v)?;
                    }
                    w.number(c.phi * unit)?;
                    for v in qd.iter().chain(&qdd) {
                        w.number(v * unit)?;
                    }
                    for v in tau {
                        w.number(*v)?;
                    }
                    for k in 0..3 {
                        w.number(tau[k] * qd[k])?;
                    }
                    w.text("ok")?;
                }
                Err(status) => {
                    for _ in 0..16 {
                        w.maybe(None)?;
                    }
                    w.text(status)?;
                }
            }
            w.end_row()?;
        }
        match result {
            Ok((_, tau)) => {
                for k in 0..3 {
                    let f = &mut figures[k];
                    f.peak_torque = f.peak_torque.max(tau[k].abs());
                    f.peak_speed = f.peak_speed.max(qd[k].abs());
                    f.peak_power = f.peak_power.max((tau[k] * qd[k]).abs());
                    if let Some((t0, tau0)) = previous {
                        f.torque_squared +=
                            0.5 * (s.t - t0) * (tau0[k] * tau0[k] + tau[k] * tau[k]);
                    }
                    points[k].push((qd[k], tau[k]));
                }
                previous = Some((s.t, tau));
            }
            Err(status) => {
                failed += 1;
                first_failure.get_or_insert((s.line, status));
                previous = None;
            }
        }
    }
    if let Some(w) = out.as_mut() {
        w.flush()?;
    }
    let duration = samples[samples.len() - 1].t - samples[0].t;
    let drives = m.spec().drives;
    let torque_limit = drives.torque;
    let speed_limit = drives.velocity;
    let mut within = true;
    let mut summary = Vec::new();
    writeln!(
        summary,
        "drive,peak_torque,rms_torque,peak_speed,peak_power,torque_limit,speed_limit,within_limits"
    )?;
    for k in 0..3 {
        let f = figures[k];
        let rms = if duration > 0.0 {
            (f.torque_squared / duration).sqrt()
        } else {
            f.peak_torque
        };
        let ok_t = torque_limit.is_none_or(|l| f.peak_torque <= l[k]);
        let ok_v = speed_limit.is_none_or(|l| f.peak_speed <= l[k]);
        within &= ok_t && ok_v;
        let limit = |l: Option<[f64; 3]>, scale: f64| {
            l.map_or(String::new(), |l| (l[k] * scale).to_string())
        };
        writeln!(
            summary,
            "{},{},{},{},{},{},{},{}",
            k + 1,
            f.peak_torque,
            rms,
            f.peak_speed * unit,
            f.peak_power,
            limit(torque_limit, 1.0),
            limit(speed_limit, unit),
            if ok_t && ok_v { "yes" } else { "no" }
        )?;
    }
    if to_stdout {
        std::io::stderr().write_all(&summary)?;
    } else {
        std::io::stdout().write_all(&summary)?;
    }
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create `{}`", dir.display()))?;
        for ext in ["png", "svg"] {
            let file = dir.join(format!("torque-speed.{ext}"));
            plot_torque_speed(&file, m.name(), &points, torque_limit, speed_limit, unit)
                .with_context(|| format!("cannot write `{}`", file.display()))?;
        }
    }
    if let Some((line, status)) = first_failure {
        eprintln!(
            "{failed} of {} samples failed ({name}, first at line {line}: {status}); the figures are over the others",
            samples.len()
        );
        return Ok(ExitCode::from(1));
    }
    if !within {
        eprintln!("a drive exceeds its [drives] limits (within_limits = no)");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn run_static(m: &Manipulator, d: &Dynamics, args: &Args) -> Result<ExitCode> {
    let w = Workspace::scan(
        m,
        &WorkspaceOptions {
            resolution: args.resolution,
            ..Default::default()
        },
    );
    let unit = if args.degrees { 1f64.to_degrees() } else { 1.0 };
    let to_stdout = args.output.as_deref().is_some_and(|p| p.as_os_str() == "-");
    let mut out = match &args.output {
        Some(p) => Some(csv_io::writer(Some(p))?),
        None => None,
    };
    if let Some(o) = out.as_mut() {
        for h in "r,z,q1,q2,q3,phi,tau1,tau2,tau3,status".split(',') {
            o.text(h)?;
        }
        o.end_row()?;
    }
    let n = w.resolution();
    let mut grid: Vec<Option<[f64; 3]>> = vec![None; n * n];
    // per drive: the largest |τ| and where
    let mut peak: [Option<(f64, f64, f64)>; 3] = [None; 3];
    let mut reachable = 0usize;
    for i in 0..n {
        for j in 0..n {
            let cell = w.cell(i, j);
            let (r, z) = (w.r(i), w.z(j));
            let figures = match (cell.status, cell.figures) {
                (CellStatus::Reachable, Some(f)) => Some(f),
                _ => None,
            };
            let tau = figures.map(|f| {
                let c = Configuration {
                    tcp: [r, 0.0, z],
                    phi: f.phi,
                    q: f.q,
                };
                (f, d.terms(m, &c, [0.0; 3]).map(|t| t.gravity))
            });
            if let Some((_, Ok(t))) = &tau {
                reachable += 1;
                grid[i * n + j] = Some(*t);
                for k in 0..3 {
                    if peak[k].is_none_or(|(p, _, _)| t[k].abs() > p) {
                        peak[k] = Some((t[k].abs(), r, z));
                    }
                }
            }
            if let Some(o) = out.as_mut() {
                o.number(r)?;
                o.number(z)?;
                match &tau {
                    Some((f, Ok(t))) => {
                        for v in f.q {
                            o.number(v * unit)?;
                        }
                        o.number(f.phi * unit)?;
                        for v in t {
                            o.number(*v)?;
                        }
                        o.text("ok")?;
                    }
                    Some((_, Err(e))) => {
                        for _ in 0..7 {
                            o.maybe(None)?;
                        }
                        o.text(e.status())?;
                    }
                    None => {
                        for _ in 0..7 {
                            o.maybe(None)?;
                        }
                        o.text(cell.status.name())?;
                    }
                }
                o.end_row()?;
            }
        }
    }
    if let Some(o) = out.as_mut() {
        o.flush()?;
    }
    let limit = m.spec().drives.torque;
    let mut summary = Vec::new();
    writeln!(
        summary,
        "drive,peak_holding_torque,at_r,at_z,torque_limit,within_limits"
    )?;
    let mut within = true;
    for (k, p) in peak.iter().enumerate() {
        let (t, r, z) = p.unwrap_or((0.0, f64::NAN, f64::NAN));
        let ok = limit.is_none_or(|l| t <= l[k]);
        within &= ok;
        writeln!(
            summary,
            "{},{t},{},{},{},{}",
            k + 1,
            if r.is_nan() {
                String::new()
            } else {
                r.to_string()
            },
            if z.is_nan() {
                String::new()
            } else {
                z.to_string()
            },
            limit.map_or(String::new(), |l| l[k].to_string()),
            if ok { "yes" } else { "no" }
        )?;
    }
    if to_stdout {
        std::io::stderr().write_all(&summary)?;
    } else {
        std::io::stdout().write_all(&summary)?;
    }
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create `{}`", dir.display()))?;
        for ext in ["png", "svg"] {
            let file = dir.join(format!("holding-torque.{ext}"));
            plot_holding(&file, m.name(), &w, &grid)
                .with_context(|| format!("cannot write `{}`", file.display()))?;
        }
    }
    if reachable == 0 {
        eprintln!("no reachable cell in the grid");
        return Ok(ExitCode::from(1));
    }
    if !within {
        eprintln!("a drive's holding torque exceeds its [drives] torque limit");
        return Ok(ExitCode::from(1));
    }
    Ok(ExitCode::SUCCESS)
}

fn colors() -> [RGBColor; 3] {
    [
        RGBColor(31, 119, 180),
        RGBColor(214, 39, 40),
        RGBColor(44, 160, 44),
    ]
}

/// Draws on a PNG or an SVG by the file's extension.
fn on_file(
    path: &Path,
    size: (u32, u32),
    f: impl Fn(&DrawingArea<BitMapBackend, Shift>) -> Result<()>,
    g: impl Fn(&DrawingArea<SVGBackend, Shift>) -> Result<()>,
) -> Result<()> {
    super::draw::register_font();
    if path.extension().is_some_and(|e| e == "png") {
        let root = BitMapBackend::new(path, size).into_drawing_area();
        f(&root)?;
        root.present().map_err(|e| anyhow!("{e}"))
    } else {
        let root = SVGBackend::new(path, size).into_drawing_area();
        g(&root)?;
        root.present().map_err(|e| anyhow!("{e}"))
    }
}

fn plot_torque_speed(
    path: &Path,
    robot: &str,
    points: &[Vec<(f64, f64)>; 3],
    torque: Option<[f64; 3]>,
    speed: Option<[f64; 3]>,
    unit: f64,
) -> Result<()> {
    on_file(
        path,
        (1500, 520),
        |r| draw_torque_speed(r, robot, points, torque, speed, unit),
        |r| draw_torque_speed(r, robot, points, torque, speed, unit),
    )
}

fn draw_torque_speed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    robot: &str,
    points: &[Vec<(f64, f64)>; 3],
    torque: Option<[f64; 3]>,
    speed: Option<[f64; 3]>,
    unit: f64,
) -> Result<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
    root.fill(&WHITE).map_err(e)?;
    let root = root
        .titled(
            &format!("{robot}: torque–speed operating points"),
            ("sans-serif", 22),
        )
        .map_err(e)?;
    let panels = root.split_evenly((1, 3));
    let speed_unit = if unit > 1.0 { "deg/s" } else { "rad/s" };
    for (k, panel) in panels.iter().enumerate() {
        let pts: Vec<(f64, f64)> = points[k].iter().map(|&(w, t)| (w * unit, t)).collect();
        let mut w_max = pts.iter().fold(0.0_f64, |a, p| a.max(p.0.abs()));
        let mut t_max = pts.iter().fold(0.0_f64, |a, p| a.max(p.1.abs()));
        if let Some(l) = speed {
            w_max = w_max.max(l[k] * unit);
        }
        if let Some(l) = torque {
            t_max = t_max.max(l[k]);
        }
        let w_max = if w_max > 0.0 { 1.1 * w_max } else { 1.0 };
        let t_max = if t_max > 0.0 { 1.1 * t_max } else { 1.0 };
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("drive {}", k + 1), ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(-w_max..w_max, -t_max..t_max)
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(format!("speed ({speed_unit})"))
            .y_desc("torque (N·m)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        let color = colors()[k];
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 2, color.filled())))
            .map_err(e)?;
        // the drive's limits: the rectangle |q̇| ≤ v, |τ| ≤ T
        let (v, t) = (speed.map(|l| l[k] * unit), torque.map(|l| l[k]));
        let limit_style = BLACK.stroke_width(2);
        if let Some(t) = t {
            for y in [-t, t] {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(-w_max, y), (w_max, y)],
                        8,
                        5,
                        limit_style,
                    ))
                    .map_err(e)?;
            }
        }
        if let Some(v) = v {
            for x in [-v, v] {
                chart
                    .draw_series(DashedLineSeries::new(
                        [(x, -t_max), (x, t_max)],
                        8,
                        5,
                        limit_style,
                    ))
                    .map_err(e)?;
            }
        }
    }
    Ok(())
}

fn plot_holding(path: &Path, robot: &str, w: &Workspace, grid: &[Option<[f64; 3]>]) -> Result<()> {
    on_file(
        path,
        (1500, 520),
        |r| draw_holding(r, robot, w, grid),
        |r| draw_holding(r, robot, w, grid),
    )
}

/// Diverging blue–white–red for t in [−1, 1].
fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let mix =
        |a: u8, b: u8, s: f64| (f64::from(a) + (f64::from(b) - f64::from(a)) * s).round() as u8;
    if t < 0.0 {
        let s = -t;
        RGBColor(mix(255, 33, s), mix(255, 102, s), mix(255, 172, s))
    } else {
        RGBColor(mix(255, 178, t), mix(255, 24, t), mix(255, 43, t))
    }
}

fn draw_holding<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    robot: &str,
    w: &Workspace,
    grid: &[Option<[f64; 3]>],
) -> Result<()> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow!("{e}");
    root.fill(&WHITE).map_err(e)?;
    let root = root
        .titled(
            &format!("{robot}: holding torque (N·m) over (r, z)"),
            ("sans-serif", 22),
        )
        .map_err(e)?;
    let panels = root.split_evenly((1, 3));
    let n = w.resolution();
    let b = w.bounds();
    let (dr, dz) = (w.dr(), w.dz());
    for (k, panel) in panels.iter().enumerate() {
        let peak = grid
            .iter()
            .flatten()
            .fold(0.0_f64, |a, t| a.max(t[k].abs()));
        let peak = if peak > 0.0 { peak } else { 1.0 };
        let mut chart = ChartBuilder::on(panel)
            .caption(
                format!("drive {} (±{peak:.3} N·m)", k + 1),
                ("sans-serif", 18),
            )
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(b.r[0]..b.r[1], b.z[0]..b.z[1])
            .map_err(e)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc("r (m)")
            .y_desc("z (m)")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(e)?;
        let cells = (0..n)
            .flat_map(|i| (0..n).map(move |j| (i, j)))
            .filter_map(|(i, j)| {
                grid[i * n + j].map(|t| {
                    let (r, z) = (w.r(i), w.z(j));
                    Rectangle::new(
                        [(r - dr / 2.0, z - dz / 2.0), (r + dr / 2.0, z + dz / 2.0)],
                        diverging(t[k] / peak).filled(),
                    )
                })
            });
        chart.draw_series(cells).map_err(e)?;
    }
    Ok(())
}
