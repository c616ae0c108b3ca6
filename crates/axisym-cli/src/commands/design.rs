//! `axisym design`: choose the joint layout for least parasitic yaw (or
//! best conditioning) over a task region, with `axisym::design`.
//!
//! Prints the before/after table (every figure and constraint for both),
//! writes the optimised robot file, and with `--plot DIR` the yaw along the
//! region before and after and the two layouts seen from above. Exit status
//! 0 when the result meets every constraint, 1 when no candidate did (the
//! best one is still written, and what it violates is printed), 2 for bad
//! input.

use super::draw::{plot_error, render, Picture};
use anyhow::{anyhow, bail, Context, Result};
use axisym::design::{
    parameters, DesignProblem, DesignResult, Evaluation, Figure, Keep, Objective, Optimiser,
    Outcome, Parameter, ParameterId, Region,
};
use axisym::{ik::PathIk, robot_file, Limits, Manipulator, ManipulatorSpec};
use clap::Args as ClapArgs;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// The options of `axisym design`.
#[derive(ClapArgs)]
pub struct Args {
    /// A preset name (see `axisym presets`) or the path of a robot file: the start layout.
    #[arg(short, long, value_name = "R")]
    robot: String,
    /// The task region: `r0:r1` (the radial sweep at y = z = 0) or
    /// `r0:r1,z0:z1` (a box of the half-plane on a grid), metres.
    #[arg(long, value_name = "R0:R1[,Z0:Z1]", allow_hyphen_values = true)]
    region: String,
    /// What to minimise: yaw-span, yaw-rms, condition, gci (maximised) or
    /// reachable (maximised).
    #[arg(long, value_name = "NAME", default_value = "yaw-span")]
    objective: String,
    /// Largest condition number allowed at any pose of the region.
    #[arg(
        long,
        value_name = "C",
        default_value_t = 100.0,
        allow_hyphen_values = true
    )]
    max_condition: f64,
    /// Base column radius (m) every link must keep clear of (overrides the robot's `[limits]`).
    #[arg(long, value_name = "M", value_parser = super::workspace::parse_radius, allow_hyphen_values = true)]
    column_radius: Option<f64>,
    /// Joint cone half-angle (rad) (overrides the robot's `[limits]`).
    #[arg(long, value_name = "RAD", value_parser = super::workspace::parse_cone, allow_hyphen_values = true)]
    joint_cone: Option<f64>,
    /// Margin the limits must hold by (m for the column, rad for the cone).
    #[arg(
        long,
        value_name = "M",
        default_value_t = 0.0,
        allow_hyphen_values = true
    )]
    limit_margin: f64,
    /// Free parameters, comma-separated: `NAME` or `NAME=LO:HI` (e.g.
    /// `a32`, `px31=-0.2:0.2`; fields a, theta, h, px, py, pz, l, then arm
    /// and link from 1), `default` (the joints of the links in no
    /// parallelogram), `parallelograms` (their joints too), `lengths` (the
    /// lengths of the default links). Default: `default`.
    #[arg(
        long,
        value_name = "LIST",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    free: Vec<String>,
    /// Properties of the coupled arm to keep, comma-separated:
    /// tcp-at-joint, parallel, triangular.
    #[arg(long, value_name = "LIST", value_delimiter = ',')]
    keep: Vec<String>,
    /// Number of candidate evaluations.
    #[arg(long, value_name = "N", default_value_t = 2000, value_parser = crate::bounds::evaluations, allow_hyphen_values = true)]
    evaluations: usize,
    /// Seed of the start points.
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1,
        allow_hyphen_values = true
    )]
    seed: u64,
    /// Number of starts (default: one per 200 evaluations, 1 to 8).
    #[arg(long, value_name = "K", value_parser = crate::bounds::starts, allow_hyphen_values = true)]
    starts: Option<usize>,
    /// Poses along r (the sweep, or each row of a box).
    #[arg(long, value_name = "N", default_value_t = axisym::design::region::SWEEP_SAMPLES, value_parser = crate::bounds::samples, allow_hyphen_values = true)]
    samples: usize,
    /// Rows of a box region.
    #[arg(long, value_name = "N", default_value_t = 5, value_parser = crate::bounds::rows, allow_hyphen_values = true)]
    rows: usize,
    /// Folder for the pictures: the yaw before/after, the layouts from above (PNG, SVG).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
    /// The optimised robot file.
    #[arg(short, long, value_name = "OUT.toml")]
    output: PathBuf,
}

/// Parses `r0:r1` into two numbers.
fn range(s: &str, what: &str) -> Result<[f64; 2]> {
    let (a, b) = s
        .split_once(':')
        .ok_or_else(|| anyhow!("--region: `{s}` is not a range `lo:hi` of {what} (m)"))?;
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| anyhow!("--region: `{t}` in `{s}` is not a number"))
    };
    Ok([num(a)?, num(b)?])
}

/// Parses `--region`.
fn region(s: &str, samples: usize, rows: usize) -> Result<Region> {
    match s.split_once(',') {
        None => {
            let r = range(s, "radii")?;
            Ok(Region::Sweep { r, z: 0.0, samples })
        }
        Some(_) if samples.saturating_mul(rows) > crate::bounds::MAX_REGION_POSES => bail!(
            "--samples {samples} × --rows {rows}: at most {} poses in a box region",
            crate::bounds::MAX_REGION_POSES
        ),
        Some((r, z)) => Ok(Region::Grid {
            r: range(r, "radii")?,
            z: range(z, "heights")?,
            nr: samples,
            nz: rows,
        }),
    }
}

/// Expands `--free` into parameters with bounds.
fn free(m: &Manipulator, items: &[String], keep: &[Keep], heights: bool) -> Result<Vec<Parameter>> {
    let mut out: Vec<Parameter> = Vec::new();
    let push = |p: Parameter, out: &mut Vec<Parameter>| {
        if let Some(old) = out.iter_mut().find(|q| q.id == p.id) {
            *old = p;
        } else {
            out.push(p);
        }
    };
    let items: Vec<&str> = if items.is_empty() {
        vec!["default"]
    } else {
        items.iter().map(|s| s.trim()).collect()
    };
    let defaults = parameters::default_parameters(m, keep, heights);
    for item in items {
        match item {
            "default" => defaults.iter().for_each(|&p| push(p, &mut out)),
            "parallelograms" => {
                for (arm, links) in m.structure().parallelograms() {
                    for field in ["theta", "px", "py", "a"] {
                        let id: ParameterId =
                            format!("{field}{}{}", arm + 1, links[0] + 1).parse()?;
                        if let Some(p) = parameters::default_bounds(m, id) {
                            push(p, &mut out);
                        }
                    }
                }
            }
            "lengths" => {
                for p in &defaults {
                    let id = ParameterId {
                        field: axisym::design::Field::L,
                        ..p.id
                    };
                    if let Some(b) = parameters::default_bounds(m, id) {
                        if !out.iter().any(|q| q.id == id) {
                            push(b, &mut out);
                        }
                    }
                }
            }
            _ => {
                let (name, bounds) = match item.split_once('=') {
                    Some((n, b)) => (n, Some(b)),
                    None => (item, None),
                };
                let id: ParameterId = name.parse()?;
                let p = match bounds {
                    Some(b) => {
                        let [lo, hi] = range(b, "values").map_err(|_| {
                            anyhow!("--free: `{item}`: bounds are written `NAME=LO:HI`")
                        })?;
                        Parameter::new(id, lo, hi)
                    }
                    None => parameters::default_bounds(m, id).ok_or_else(|| {
                        axisym::design::DesignError::NoSuchParameter {
                            id,
                            clustering: m.structure().clustering(),
                            links: m.arms().iter().map(|a| a.links.len()).collect(),
                        }
                    })?,
                };
                push(p, &mut out);
            }
        }
    }
    Ok(out)
}

/// Runs `axisym design`.
pub fn run(args: &Args) -> Result<ExitCode> {
    let m = crate::robot::resolve(&args.robot)?;
    let region = region(&args.region, args.samples, args.rows)?;
    let objective = Objective::Single(args.objective.parse::<Figure>()?);
    let keep = args
        .keep
        .iter()
        .map(|k| k.trim().parse::<Keep>())
        .collect::<Result<Vec<_>, _>>()?;
    let parameters = free(&m, &args.free, &keep, region.spans_heights())?;
    let mut problem = DesignProblem::new(m.clone(), region);
    problem.keep = keep;
    problem.objective = objective;
    problem.parameters = Some(parameters);
    problem.constraints.max_condition = Some(args.max_condition);
    problem.constraints.limit_margin = args.limit_margin;
    let own = m.spec().limits;
    problem.constraints.limits = Limits {
        column_radius: args.column_radius.or(own.column_radius),
        joint_cone: args.joint_cone.or(own.joint_cone),
    };
    let optimiser = Optimiser {
        evaluations: args.evaluations,
        seed: args.seed,
        starts: args.starts,
    };

    let bar =
        ProgressBar::with_draw_target(Some(args.evaluations as u64), ProgressDrawTarget::hidden());
    bar.set_style(
        ProgressStyle::with_template("designing [{bar:40}] {pos}/{len} evaluations, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    let started = Instant::now();
    let shown = std::sync::Once::new();
    let result = problem.solve_with_progress(&optimiser, &|| {
        bar.inc(1);
        if started.elapsed() > Duration::from_secs(1) {
            shown.call_once(|| bar.set_draw_target(ProgressDrawTarget::stderr()));
        }
    });
    bar.finish_and_clear();
    let result = result?;

    let text = robot_file::to_toml(&result.spec);
    std::fs::write(&args.output, &text)
        .with_context(|| format!("cannot write `{}`", args.output.display()))?;
    let mut out = std::io::stdout().lock();
    table(&mut out, &problem, &result)?;
    if result.outcome == Outcome::Insensitive {
        writeln!(
            out,
            "wrote {} (no search, {:.2} s)",
            args.output.display(),
            started.elapsed().as_secs_f64()
        )?;
    } else {
        writeln!(
            out,
            "wrote {} ({} evaluations, {} starts, seed {}, {:.2} s)",
            args.output.display(),
            result.evaluations,
            optimiser.start_count(),
            args.seed,
            started.elapsed().as_secs_f64()
        )?;
    }
    match result.outcome {
        Outcome::Improved => {}
        Outcome::NoImprovement => writeln!(
            out,
            "note: no candidate improved {} on the start layout: the start is kept, unchanged",
            problem.objective
        )?,
        Outcome::Insensitive => {
            let keep = problem.keep.iter().map(|k| k.name()).collect::<Vec<_>>();
            let with = if keep.is_empty() {
                String::new()
            } else {
                format!(" with --keep {}", keep.join(","))
            };
            writeln!(
                out,
                "note: {} does not depend on any free parameter{with}: nothing to optimise, \
                 the start layout is kept, unchanged (no search run)",
                problem.objective
            )?;
        }
        _ => {}
    }
    if let Some(dir) = &args.plot {
        let files = plot(dir, &problem, &m, &result.manipulator)?;
        writeln!(out, "plots: {}", files.join(", "))?;
    }
    out.flush()?;
    if result.feasible() {
        Ok(ExitCode::SUCCESS)
    } else {
        let mut err = std::io::stderr().lock();
        writeln!(
            err,
            "design: no candidate meets the constraints; the best one ({}) violates:",
            args.output.display()
        )?;
        for v in &result.after.violations {
            writeln!(err, "  {v}")?;
        }
        Ok(ExitCode::from(1))
    }
}

/// The before/after table: every figure, every constraint, every parameter.
fn table(out: &mut impl Write, problem: &DesignProblem, r: &DesignResult) -> Result<()> {
    writeln!(
        out,
        "design of `{}`: least {} over {}",
        problem.base.name(),
        problem.objective,
        problem.region
    )?;
    writeln!(
        out,
        "{:<28} {:>12} {:>12}  constraint",
        "", "before", "after"
    )?;
    let (b, a) = (r.before.figures, r.after.figures);
    let row = |out: &mut dyn Write,
               name: &str,
               f: &dyn Fn(&axisym::design::Figures) -> Option<f64>,
               digits: usize,
               constraint: &str|
     -> Result<()> {
        let cell = |x: Option<axisym::design::Figures>| {
            x.and_then(|x| f(&x))
                .map_or("-".to_string(), |v| format!("{v:.digits$}"))
        };
        let line = format!("{name:<28} {:>12} {:>12}  {constraint}", cell(b), cell(a));
        writeln!(out, "{}", line.trim_end())?;
        Ok(())
    };
    let c = &problem.constraints;
    row(
        out,
        "yaw span (deg)",
        &|f| Some(f.yaw_span.to_degrees()),
        3,
        "",
    )?;
    row(
        out,
        "yaw RMS (deg)",
        &|f| Some(f.yaw_rms.to_degrees()),
        3,
        "",
    )?;
    let max = c.max_condition.map_or(String::new(), |m| format!("≤ {m}"));
    row(
        out,
        "worst condition number",
        &|f| Some(f.worst_condition),
        2,
        &max,
    )?;
    row(
        out,
        "best condition number",
        &|f| Some(f.best_condition),
        2,
        "",
    )?;
    row(out, "GCI (mean 1/cond)", &|f| Some(f.gci), 4, "")?;
    row(out, "reachable fraction", &|f| Some(f.reachable), 4, "= 1")?;
    if c.limits.column_radius.is_some() {
        row(
            out,
            "column margin (m)",
            &|f| f.column_margin,
            4,
            &format!("≥ {}", c.limit_margin),
        )?;
    }
    if c.limits.joint_cone.is_some() {
        row(
            out,
            "joint cone margin (rad)",
            &|f| f.cone_margin,
            4,
            &format!("≥ {}", c.limit_margin),
        )?;
    }
    let status = |e: &Evaluation| if e.feasible() { "met" } else { "VIOLATED" };
    writeln!(
        out,
        "{:<28} {:>12} {:>12}",
        "constraints",
        status(&r.before),
        status(&r.after)
    )?;
    for keep in &problem.keep {
        writeln!(
            out,
            "{:<28} {:>12} {:>12}",
            format!("keeps {keep}"),
            "yes",
            if r.manipulator.applicability().applies(keep.method()).is_ok() {
                "yes"
            } else {
                "NO"
            }
        )?;
    }
    writeln!(
        out,
        "{:<28} {:>12} {:>12}",
        "parameter", "start", "designed"
    )?;
    for ((p, s), v) in r.parameters.iter().zip(&r.start).zip(&r.values) {
        writeln!(out, "{:<28} {:>12.6} {:>12.6}", p.id.to_string(), s, v)?;
    }
    Ok(())
}

/// The yaw (φ − atan2(y, x), deg) along each path, solved afresh with the IK.
fn yaw_curves(m: &Manipulator, paths: &[Vec<[f64; 3]>]) -> Vec<Vec<(f64, f64)>> {
    paths
        .iter()
        .map(|path| {
            let mut ik = PathIk::new(m);
            let mut previous: Option<f64> = None;
            path.iter()
                .filter_map(|&tcp| {
                    let sol = ik.solve(tcp).ok()?;
                    let raw = sol.phi - tcp[1].atan2(tcp[0]);
                    let v = previous.map_or(raw, |p| p + axisym::arm::wrap(raw - p));
                    previous = Some(v);
                    Some((tcp[0], v.to_degrees()))
                })
                .collect()
        })
        .collect()
}

struct YawPlot {
    title: String,
    before: Vec<Vec<(f64, f64)>>,
    after: Vec<Vec<(f64, f64)>>,
}

impl Picture for YawPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let all = self.before.iter().chain(&self.after).flatten();
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in all {
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
        if !(x0 < x1) {
            bail!("nothing to plot: no pose of the region is solved");
        }
        let pad = ((y1 - y0) * 0.1).max(1.0);
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("r (m)")
            .y_desc("φ − atan2(y, x) (deg)")
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(plot_error)?;
        let grey = RGBColor(120, 120, 120);
        let green = RGBColor(0, 150, 0);
        for (curves, label, style) in [
            (&self.before, "before", grey.stroke_width(2)),
            (&self.after, "after", green.stroke_width(3)),
        ] {
            for (i, curve) in curves.iter().enumerate() {
                let series = chart
                    .draw_series(LineSeries::new(curve.iter().copied(), style))
                    .map_err(plot_error)?;
                if i == 0 {
                    series
                        .label(label)
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style));
                }
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 16))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        Ok(())
    }
}

/// Two layouts at home, seen from above: upper arms (axis → U), links
/// (U → P), the platform's joints and the TCP.
struct LayoutPlot {
    panels: [Panel; 2],
}

/// One layout: title, description, home TCP, yaw and arm angles.
type Panel = (String, ManipulatorSpec, [f64; 3], f64, [f64; 3]);

impl Picture for LayoutPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let areas = root.split_evenly((1, 2));
        let colours = [
            RGBColor(200, 30, 30),
            RGBColor(30, 90, 200),
            RGBColor(20, 140, 40),
        ];
        // one square extent for both panels, the axis included
        let (mut lo, mut hi) = ([0.0_f64; 2], [0.0_f64; 2]);
        for (_, spec, tcp, phi, q) in &self.panels {
            for (i, arm) in spec.arms.iter().enumerate() {
                for link in &arm.links {
                    let (u, p) = joints(link, q[i], *tcp, *phi);
                    for v in [u, p] {
                        for k in 0..2 {
                            lo[k] = lo[k].min(v[k]);
                            hi[k] = hi[k].max(v[k]);
                        }
                    }
                }
            }
        }
        let half = 0.55 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(0.1);
        let mid = [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])];
        let (xr, yr) = (mid[0] - half..mid[0] + half, mid[1] - half..mid[1] + half);
        for (area, (title, spec, tcp, phi, q)) in areas.iter().zip(&self.panels) {
            let mut chart = ChartBuilder::on(area)
                .caption(title, ("sans-serif", 18))
                .margin(12)
                .x_label_area_size(30)
                .y_label_area_size(40)
                .build_cartesian_2d(xr.clone(), yr.clone())
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc("x (m)")
                .y_desc("y (m)")
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(plot_error)?;
            chart
                .draw_series(std::iter::once(Circle::new((0.0, 0.0), 5, BLACK.filled())))
                .map_err(plot_error)?;
            let mut platform = Vec::new();
            for (i, arm) in spec.arms.iter().enumerate() {
                let colour = colours[i % 3];
                for (j, link) in arm.links.iter().enumerate() {
                    let (u, p) = joints(link, q[i], *tcp, *phi);
                    let series = chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(0.0, 0.0), (u[0], u[1])],
                            colour.stroke_width(4),
                        )))
                        .map_err(plot_error)?;
                    if j == 0 {
                        series
                            .label(format!("arm {} ({}), its links", i + 1, arm.mode))
                            .legend(move |(x, y)| {
                                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(4))
                            });
                    }
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(u[0], u[1]), (p[0], p[1])],
                            colour.stroke_width(1),
                        )))
                        .map_err(plot_error)?;
                    chart
                        .draw_series([
                            Circle::new((u[0], u[1]), 3, colour.filled()),
                            Circle::new((p[0], p[1]), 3, colour.filled()),
                        ])
                        .map_err(plot_error)?;
                    platform.push((p[0], p[1]));
                }
            }
            // the platform: its joints around the TCP, in angular order
            platform.sort_by(|a, b| {
                let angle = |v: &(f64, f64)| (v.1 - tcp[1]).atan2(v.0 - tcp[0]);
                angle(a).total_cmp(&angle(b))
            });
            if let Some(&first) = platform.first() {
                platform.push(first);
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    platform,
                    BLACK.stroke_width(1),
                )))
                .map_err(plot_error)?
                .label("platform joints")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(1))
                });
            chart
                .draw_series(std::iter::once(Cross::new(
                    (tcp[0], tcp[1]),
                    6,
                    BLACK.stroke_width(2),
                )))
                .map_err(plot_error)?
                .label("TCP at home")
                .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(2)));
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .label_font(("sans-serif", 12))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(plot_error)?;
        }
        Ok(())
    }
}

/// `U_ij` and `P_ij` in F.
fn joints(link: &axisym::Link, q: f64, tcp: [f64; 3], phi: f64) -> ([f64; 3], [f64; 3]) {
    (link.upper_joint(q), link.platform_joint(tcp, phi))
}

/// Writes `DIR/NAME-design-yaw` and `DIR/NAME-design-layout` (PNG, SVG).
fn plot(
    dir: &Path,
    problem: &DesignProblem,
    before: &Manipulator,
    after: &Manipulator,
) -> Result<Vec<String>> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create `{}`", dir.display()))?;
    let paths = problem.region.paths()?;
    let yaw = YawPlot {
        title: format!("{}: yaw along the region, before and after", before.name()),
        before: yaw_curves(before, &paths),
        after: yaw_curves(after, &paths),
    };
    let panel = |title: &str, m: &Manipulator| {
        let h = m.home();
        (title.to_string(), m.spec().clone(), h.tcp, h.phi, h.q)
    };
    let layout = LayoutPlot {
        panels: [
            panel(&format!("{} (before)", before.name()), before),
            panel(&format!("{} (after)", after.name()), after),
        ],
    };
    let stem = before
        .name()
        .replace(|c: char| !c.is_ascii_alphanumeric() && c != '-', "_");
    let mut files = Vec::new();
    for ext in ["png", "svg"] {
        let p = dir.join(format!("{stem}-design-yaw.{ext}"));
        render(&p, (800, 500), &yaw)?;
        files.push(p.display().to_string());
        let p = dir.join(format!("{stem}-design-layout.{ext}"));
        render(&p, (1000, 500), &layout)?;
        files.push(p.display().to_string());
    }
    Ok(files)
}
