//! `axisym trajectory`: times a TCP path (waypoints, or a G-code program)
//! under the drives' limits and writes the samples at the servo period.
//!
//! Exit status: 0 with the trajectory written, 1 for a path the robot
//! cannot follow (out of reach, a singularity, a change of assembly, a limit
//! not met even at rest: nothing is written), 2 for bad input.

use super::draw::{plot_error, render, Picture};
use crate::csv_io;
use anyhow::{anyhow, bail, Context, Result};
use axisym::motion::gcode::{self, GcodePath};
use axisym::motion::{self, MotionError, MotionLimits, Path, PlanOptions, Trajectory};
use axisym::Manipulator;
use indicatif::{ProgressBar, ProgressStyle};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::io::Write;
use std::path::{Path as FsPath, PathBuf};
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The options of `axisym trajectory`.
#[derive(clap::Args)]
pub struct Args {
    /// A preset name (see `axisym presets`) or the path of a robot file; its
    /// `[drives]` table gives the limits the flags do not.
    #[arg(short, long, value_name = "R")]
    pub robot: String,
    /// Waypoints: CSV with columns x,y,z (m), in the order of the path
    /// (default, or "-": standard input).
    #[arg(value_name = "WAYPOINTS", conflicts_with = "gcode")]
    pub input: Option<PathBuf>,
    /// Output CSV: t,x,y,z,phi,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3 (and
    /// tau1,tau2,tau3 with a mass model), default standard output.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<PathBuf>,
    /// A G-code program (LinuxCNC dialect: G0/G1, G2/G3 in G17, F,
    /// G20/G21, G90/G91) as the path, instead of waypoints: its programmed
    /// feeds are the TCP speed limits, and a report per line says what feed
    /// the joints allow there.
    #[arg(long, value_name = "PROGRAM.ngc")]
    pub gcode: Option<PathBuf>,
    /// With --gcode: where the program's zero is in the robot's frame (m).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_triple, allow_hyphen_values = true, requires = "gcode")]
    pub origin: Option<[f64; 3]>,
    /// With --gcode: where the robot starts (m, robot frame; default home).
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_triple, allow_hyphen_values = true, requires = "gcode")]
    pub start: Option<[f64; 3]>,
    /// A polyline through the waypoints with every corner rounded by a blend
    /// that passes within this distance of it (m); 0 stops at each corner.
    /// Without it, the natural cubic spline through the waypoints (with
    /// --gcode: 0.5e-3).
    #[arg(long, value_name = "M")]
    pub blend: Option<f64>,
    /// Joint velocity limits v1,v2,v3 (rad/s, or deg/s with --degrees).
    #[arg(long, value_name = "V1,V2,V3", value_parser = parse_triple, allow_hyphen_values = true)]
    pub velocity: Option<[f64; 3]>,
    /// Joint acceleration limits (rad/s², or deg/s² with --degrees).
    #[arg(long, value_name = "A1,A2,A3", value_parser = parse_triple, allow_hyphen_values = true)]
    pub acceleration: Option<[f64; 3]>,
    /// Joint jerk limits (rad/s³, or deg/s³ with --degrees).
    #[arg(long, value_name = "J1,J2,J3", value_parser = parse_triple, allow_hyphen_values = true)]
    pub jerk: Option<[f64; 3]>,
    /// Drive torque limits (N·m; needs the robot file's [mass]).
    #[arg(long, value_name = "T1,T2,T3", value_parser = parse_triple, allow_hyphen_values = true)]
    pub torque: Option<[f64; 3]>,
    /// TCP speed limit (m/s).
    #[arg(long, value_name = "M/S")]
    pub feed: Option<f64>,
    /// TCP acceleration limit (m/s²).
    #[arg(long, value_name = "M/S2")]
    pub tcp_acceleration: Option<f64>,
    /// The servo period (s).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 1e-3,
        allow_hyphen_values = true
    )]
    pub period: f64,
    /// Gridpoints of the timing over the whole path (default: chosen from
    /// the path's and the joint path's curvature).
    #[arg(long, value_name = "N")]
    pub grid: Option<usize>,
    /// Refuse the path where the IK Jacobian's condition number (bound)
    /// exceeds this.
    #[arg(long, value_name = "K", default_value_t = 1e3)]
    pub max_condition: f64,
    /// Joint readings and limits in degrees (default radians).
    #[arg(long)]
    pub degrees: bool,
    /// Write the summary as JSON.
    #[arg(long, value_name = "REPORT.json")]
    pub report: Option<PathBuf>,
    /// Folder for the plots (PNG and SVG): the path speed against its limit,
    /// each joint's velocity, acceleration and jerk against its limit.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
}

/// Parses `a,b,c`.
pub fn parse_triple(s: &str) -> Result<[f64; 3], String> {
    let v: Vec<&str> = s.split(',').collect();
    if v.len() != 3 {
        return Err(format!("`{s}`: three numbers a,b,c, one per arm"));
    }
    let mut out = [0.0; 3];
    for (o, t) in out.iter_mut().zip(&v) {
        *o = t
            .trim()
            .parse()
            .map_err(|_| format!("`{t}` is not a number"))?;
    }
    Ok(out)
}

/// Reads the waypoints (x,y,z columns), naming the line and column of a
/// bad cell.
pub fn read_waypoints(input: Option<&FsPath>) -> Result<Vec<[f64; 3]>> {
    let name = csv_io::input_name(input);
    let mut reader = csv_io::reader(input)?;
    let header = reader
        .byte_headers()
        .map_err(|e| csv_io::read_error(&name, e))?
        .clone();
    let cols = csv_io::find_columns(&name, &header, ["x", "y", "z"])?;
    let mut out = Vec::new();
    let mut record = csv::ByteRecord::new();
    while reader
        .read_byte_record(&mut record)
        .map_err(|e| csv_io::read_error(&name, e))?
    {
        let line = record.position().map_or(0, csv::Position::line);
        let mut p = [0.0; 3];
        for (k, (v, col)) in p.iter_mut().zip(cols).enumerate() {
            let field = record.get(col).unwrap_or_default();
            *v = csv_io::parse_number(field).ok_or_else(|| {
                anyhow!(
                    "{name}, line {line}, column {}: `{}` is not a number ({})",
                    col + 1,
                    String::from_utf8_lossy(field),
                    ["x", "y", "z"][k]
                )
            })?;
            if !v.is_finite() {
                bail!("{name}, line {line}: {} is not finite", ["x", "y", "z"][k]);
            }
        }
        out.push(p);
    }
    Ok(out)
}

/// The limits: the robot file's `[drives]`, overridden by the flags.
fn limits(m: &Manipulator, args: &Args) -> MotionLimits {
    let unit = if args.degrees {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let convert = |v: Option<[f64; 3]>| v.map(|v| [v[0] * unit, v[1] * unit, v[2] * unit]);
    let flags = MotionLimits {
        velocity: convert(args.velocity),
        acceleration: convert(args.acceleration),
        jerk: convert(args.jerk),
        torque: args.torque,
        feed: args.feed,
        tcp_acceleration: args.tcp_acceleration,
        position: None,
    };
    flags.or(&MotionLimits::from_drives(&m.spec().drives))
}

/// Runs the command.
pub fn run(args: &Args) -> Result<ExitCode> {
    let m = crate::robot::resolve(&args.robot)?;
    if let Some(program) = &args.gcode {
        return run_gcode(&m, program, args);
    }
    let name = csv_io::input_name(args.input.as_deref());
    let waypoints = read_waypoints(args.input.as_deref())?;
    let path = match args.blend {
        None => Path::spline(&waypoints),
        Some(tolerance) => Path::blended(&waypoints, tolerance),
    }
    .map_err(|e| anyhow!("{name}: {e}"))?;
    time_and_write(&m, &path, args, None)
}

/// `--gcode`: the program read and turned into a path by the library
/// (`axisym::motion::gcode`), each segment's feed its line's F (rapids: the
/// joints alone); a report per line of the feed the joints allow.
fn run_gcode(m: &Manipulator, program: &FsPath, args: &Args) -> Result<ExitCode> {
    let name = program.display().to_string();
    let text = std::fs::read_to_string(program)
        .with_context(|| format!("cannot read G-code program `{name}`"))?;
    let start = args.start.unwrap_or(m.home().tcp);
    let prog = gcode::read(&text, start, args.origin.unwrap_or([0.0; 3]))
        .map_err(|e| anyhow!("{name}, {e}"))?;
    let path = GcodePath::new(&prog, args.blend.unwrap_or(gcode::DEFAULT_BLEND))
        .map_err(|e| anyhow!("{name}: {e}"))?;
    let lines = feed_report(m, &path, &prog, args);
    let report = serde_json::json!({ "gcode": lines });
    time_and_write(m, &path.path, args, Some(report))
}

/// Per G-code line: the programmed feed and the largest TCP speed the
/// joints' velocity limits allow anywhere on its path, and which arm sets
/// it ([`GcodePath::line_feeds`]); printed for the lines the joints slow
/// down.
fn feed_report(
    m: &Manipulator,
    path: &GcodePath,
    prog: &gcode::Program,
    args: &Args,
) -> Vec<serde_json::Value> {
    let feeds = path.line_feeds(m, prog, limits(m, args).velocity);
    let mut slowed = Vec::new();
    for f in &feeds {
        if let (Some(programmed), Some(allowed)) = (f.programmed, f.allowed) {
            if allowed < programmed {
                slowed.push(format!(
                    "  line {}: {} programmed {:.0} mm/min, the joints allow {:.0} (arm {})",
                    f.line,
                    f.code,
                    programmed * 60e3,
                    allowed * 60e3,
                    f.limiting_arm.unwrap_or(0)
                ));
            }
        }
    }
    let mut text = format!(
        "gcode: {} moves, {:.4} m of path\n",
        prog.moves.len(),
        prog.length()
    );
    if slowed.is_empty() {
        text.push_str("gcode: the joints allow every programmed feed\n");
    } else {
        text.push_str(&format!(
            "gcode: {} line(s) where the joints' velocity limits allow less than the programmed feed:\n",
            slowed.len()
        ));
        for l in &slowed {
            text.push_str(l);
            text.push('\n');
        }
    }
    let _ = std::io::stderr().write_all(text.as_bytes());
    feeds
        .iter()
        .map(|f| {
            serde_json::json!({
                "line": f.line,
                "code": f.code,
                "programmed_feed": f.programmed,
                "allowed_feed": f.allowed,
                "limited_by_arm": f.limiting_arm,
                "from": f.from,
                "to": f.to,
                "dwell": f.dwell,
                "exact_stop": f.exact_stop,
            })
        })
        .collect()
}

/// Positions of the progress bar (per mille of each step).
const PROGRESS_STEPS: u64 = 1000;

/// Times a path and writes the trajectory, the summary, report and plots.
pub fn time_and_write(
    m: &Manipulator,
    path: &Path,
    args: &Args,
    extra_report: Option<serde_json::Value>,
) -> Result<ExitCode> {
    let limits = limits(m, args);
    let options = PlanOptions {
        grid: args.grid,
        period: args.period,
        max_condition: args.max_condition,
        ..PlanOptions::default()
    };
    // one bar for each step: the timing along the path, then the samples
    let bar = ProgressBar::new(PROGRESS_STEPS).with_message("timing the path");
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent}%, {elapsed}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.enable_steady_tick(Duration::from_millis(120));
    // the step and its furthest position (chunks report from both threads)
    let step = Mutex::new((None::<usize>, 0_u64));
    let report = |p: motion::Progress| {
        let position = (p.fraction() * PROGRESS_STEPS as f64) as u64;
        let Ok(mut step) = step.lock() else { return };
        if let motion::Progress::Sampling { total, attempt, .. } = p {
            if step.0 != Some(attempt) {
                *step = (Some(attempt), 0);
                bar.set_position(0);
                bar.set_message(match attempt {
                    0 => format!("solving {total} samples"),
                    _ => format!("solving {total} samples again, stretched"),
                });
            }
        }
        if position > step.1 {
            step.1 = position;
            bar.set_position(position);
        }
    };
    let started = Instant::now();
    // with a mass model: torque columns, and torque limits if given
    let dynamics = match m.spec().mass {
        Some(_) => Some(axisym::dynamics::Dynamics::new(m).map_err(|e| anyhow!("{e}"))?),
        None => None,
    };
    let inverse = dynamics.as_ref().map(|d| d as &dyn motion::InverseDynamics);
    let result = motion::plan_with_progress(m, path, &limits, &options, inverse, &report);
    bar.finish_and_clear();
    let traj = match result {
        Ok(t) => t,
        Err(e) if e.is_path_error() => {
            let _ = writeln!(std::io::stderr(), "error: {e}; nothing written");
            return Ok(ExitCode::from(1));
        }
        Err(e @ MotionError::MissingLimit { .. }) => {
            bail!("{e}: give --velocity/--feed and --acceleration, or a [drives] table")
        }
        Err(e) => bail!("{e}"),
    };
    let elapsed = started.elapsed();
    write_csv(&traj, args)?;
    print_summary(&traj, &limits, elapsed, args.degrees);
    let mut report = report_json(&traj, &limits, args);
    if let (Some(extra), Some(obj)) = (extra_report, report.as_object_mut()) {
        if let Some(extra) = extra.as_object() {
            obj.extend(extra.clone());
        }
    }
    if let Some(path) = &args.report {
        let text = serde_json::to_string_pretty(&report)?;
        std::fs::write(path, text + "\n")
            .with_context(|| format!("cannot write report `{}`", path.display()))?;
    }
    if let Some(dir) = &args.plot {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("cannot create folder `{}`", dir.display()))?;
        for ext in ["png", "svg"] {
            render(
                &dir.join(format!("speed.{ext}")),
                (900, 450),
                &SpeedPlot(&traj),
            )?;
            render(
                &dir.join(format!("joints.{ext}")),
                (900, 900),
                &JointPlot {
                    traj: &traj,
                    limits: &limits,
                    period: args.period,
                },
            )?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// Writes the samples: to a temporary file renamed into place, so that no
/// partial file is ever left under the output's name.
fn write_csv(traj: &Trajectory, args: &Args) -> Result<()> {
    let to_out = |v: f64| if args.degrees { v.to_degrees() } else { v };
    let torques = traj.samples.iter().any(|s| s.tau.is_some());
    let target = args.output.as_deref().filter(|p| p.as_os_str() != "-");
    // a device such as /dev/null is written in place, not renamed over
    let (target, direct) = match target {
        Some(p) if crate::files::is_stream(p) => (None, Some(p)),
        t => (t, None),
    };
    let temporary = target.map(crate::files::partial);
    let mut w = csv_io::writer(temporary.as_deref().or(direct))?;
    let mut header = vec![
        "t", "x", "y", "z", "phi", "q1", "q2", "q3", "qd1", "qd2", "qd3", "qdd1", "qdd2", "qdd3",
    ];
    if torques {
        header.extend(["tau1", "tau2", "tau3"]);
    }
    for h in header {
        w.text(h)?;
    }
    w.end_row()?;
    for s in &traj.samples {
        w.number(s.t)?;
        for v in s.tcp {
            w.number(v)?;
        }
        w.number(to_out(s.phi))?;
        for v in s.q.iter().chain(&s.qd).chain(&s.qdd) {
            w.number(to_out(*v))?;
        }
        if torques {
            for k in 0..3 {
                w.maybe(s.tau.map(|t| t[k]))?;
            }
        }
        w.end_row()?;
    }
    w.flush()?;
    drop(w);
    if let (Some(tmp), Some(target)) = (temporary, target) {
        std::fs::rename(&tmp, target)
            .with_context(|| format!("cannot write output `{}`", target.display()))?;
    }
    Ok(())
}

fn arms(v: [f64; 3]) -> String {
    format!(
        "{:.1} / {:.1} / {:.1} %",
        100.0 * v[0],
        100.0 * v[1],
        100.0 * v[2]
    )
}

fn print_summary(traj: &Trajectory, limits: &MotionLimits, elapsed: Duration, _degrees: bool) {
    let s = &traj.summary;
    let mut out = String::new();
    use std::fmt::Write as _;
    let _ = writeln!(
        out,
        "trajectory: {:.4} s over {:.4} m, {} samples ({:.1} ms to plan)",
        s.duration,
        s.length,
        traj.samples.len(),
        elapsed.as_secs_f64() * 1e3
    );
    let _ = writeln!(
        out,
        "  time-optimal under velocity/acceleration{}: {:.4} s on {} gridpoints{}",
        if limits.torque.is_some() {
            "/torque"
        } else {
            ""
        },
        s.second_order_optimum,
        s.grid_points,
        if s.dwell_time > 0.0 {
            format!(" (with {:.4} s of dwells)", s.dwell_time)
        } else {
            String::new()
        }
    );
    if let (Some(cost), Some(bound)) = (s.jerk_cost, s.third_order_lower_bound) {
        let _ = writeln!(
            out,
            "  jerk-limited: {:.4} s, {:+.1} % (window {:.4} s, {} passes); the jerk-limited optimum takes at least {:.4} s",
            s.duration,
            100.0 * cost,
            s.jerk_window,
            s.jerk_passes,
            bound
        );
    }
    let p = &s.peaks;
    if limits.velocity.is_some() {
        let _ = writeln!(out, "  peak velocity:     {}", arms(p.velocity));
    }
    if limits.acceleration.is_some() {
        let _ = writeln!(out, "  peak acceleration: {}", arms(p.acceleration));
    }
    if limits.jerk.is_some() {
        let _ = writeln!(out, "  peak jerk:         {}", arms(p.jerk));
    }
    if limits.torque.is_some() {
        let _ = writeln!(out, "  peak torque:       {}", arms(p.torque));
    }
    if limits.feed.is_some() {
        let _ = writeln!(
            out,
            "  peak TCP speed:    {:.1} % of the feed",
            100.0 * p.feed
        );
    }
    if limits.tcp_acceleration.is_some() {
        let _ = writeln!(
            out,
            "  peak TCP acceleration: {:.1} %",
            100.0 * p.tcp_acceleration
        );
    }
    // the binding limits by share of the path
    let mut shares: Vec<(String, f64)> = Vec::new();
    for run in &s.binding {
        let label = run.binding.to_string();
        match shares.iter_mut().find(|(l, _)| *l == label) {
            Some((_, len)) => *len += run.to - run.from,
            None => shares.push((label, run.to - run.from)),
        }
    }
    shares.sort_by(|a, b| b.1.total_cmp(&a.1));
    let list: Vec<String> = shares
        .iter()
        .map(|(l, len)| format!("{l} {:.0} %", 100.0 * len / s.length.max(f64::MIN_POSITIVE)))
        .collect();
    let _ = writeln!(out, "  binding along the path: {}", list.join(", "));
    let _ = std::io::stderr().write_all(out.as_bytes());
}

fn report_json(traj: &Trajectory, limits: &MotionLimits, args: &Args) -> serde_json::Value {
    let s = &traj.summary;
    let runs: Vec<serde_json::Value> = s
        .binding
        .iter()
        .map(|r| serde_json::json!({"from": r.from, "to": r.to, "binding": r.binding.to_string()}))
        .collect();
    serde_json::json!({
        "duration": s.duration,
        "optimal_duration": s.optimal_duration,
        "second_order_optimum": s.second_order_optimum,
        "jerk_cost": s.jerk_cost,
        "third_order_lower_bound": s.third_order_lower_bound,
        "dwell_time": s.dwell_time,
        "length": s.length,
        "samples": traj.samples.len(),
        "period": args.period,
        "grid_points": s.grid_points,
        "jerk_window": s.jerk_window,
        "jerk_passes": s.jerk_passes,
        "time_stretch": s.time_stretch,
        "limits": {
            "velocity": limits.velocity,
            "acceleration": limits.acceleration,
            "jerk": limits.jerk,
            "torque": limits.torque,
            "feed": limits.feed,
            "tcp_acceleration": limits.tcp_acceleration,
        },
        "peaks": {
            "velocity": s.peaks.velocity,
            "acceleration": s.peaks.acceleration,
            "jerk": s.peaks.jerk,
            "torque": s.peaks.torque,
            "feed": s.peaks.feed,
            "tcp_acceleration": s.peaks.tcp_acceleration,
        },
        "binding": runs,
    })
}

/// The path speed against its limit curve, over s.
struct SpeedPlot<'a>(&'a Trajectory);

impl Picture for SpeedPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        let traj = self.0;
        root.fill(&WHITE).map_err(plot_error)?;
        let actual: Vec<(f64, f64)> = traj.samples.iter().map(|s| (s.s, s.sd)).collect();
        let curve = &traj.summary.speed_curve;
        let top = actual
            .iter()
            .map(|p| p.1)
            .chain(curve.iter().map(|c| c[2]))
            .fold(0.0_f64, f64::max)
            .max(1e-9)
            * 1.3;
        let length = traj.summary.length.max(1e-9);
        let mut chart = ChartBuilder::on(root)
            .caption("Path speed against its limits", ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..length, 0.0..top)
            .map_err(plot_error)?;
        chart
            .configure_mesh()
            .x_desc("s (m along the path)")
            .y_desc("path speed ds/dt (m/s)")
            .label_style(("sans-serif", 15))
            .draw()
            .map_err(plot_error)?;
        let limit: Vec<(f64, f64)> = curve
            .iter()
            .map(|c| (c[0], if c[1].is_finite() { c[1].min(top) } else { top }))
            .collect();
        let optimal: Vec<(f64, f64)> = curve.iter().map(|c| (c[0], c[2])).collect();
        let series = [
            (limit, "velocity/feed bound", RED),
            (optimal, "time-optimal (velocity, acceleration)", GREEN),
            (actual, "trajectory", BLUE),
        ];
        for (points, label, color) in series {
            chart
                .draw_series(LineSeries::new(points, color.stroke_width(2)))
                .map_err(plot_error)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 15))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(plot_error)?;
        Ok(())
    }
}

/// One panel of [`JointPlot`]: what, its limits, the value of sample i, arm k.
type Panel<'a> = (
    &'a str,
    Option<[f64; 3]>,
    Box<dyn Fn(usize, usize) -> f64 + 'a>,
);

/// Each joint's velocity, acceleration and jerk as a fraction of its limit,
/// over time.
struct JointPlot<'a> {
    traj: &'a Trajectory,
    limits: &'a MotionLimits,
    period: f64,
}

impl Picture for JointPlot<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<()> {
        root.fill(&WHITE).map_err(plot_error)?;
        let panels = root.split_evenly((3, 1));
        let samples = &self.traj.samples;
        let duration = self.traj.summary.duration.max(1e-9);
        let colors = [RED, GREEN, BLUE];
        let jerk: Vec<[f64; 3]> = samples
            .windows(2)
            .map(|w| std::array::from_fn(|k| (w[1].qdd[k] - w[0].qdd[k]) / self.period))
            .collect();
        let rows: [Panel; 3] = [
            (
                "velocity",
                self.limits.velocity,
                Box::new(|i, k| samples[i].qd[k]),
            ),
            (
                "acceleration",
                self.limits.acceleration,
                Box::new(|i, k| samples[i].qdd[k]),
            ),
            (
                "jerk",
                self.limits.jerk,
                Box::new(|i, k| jerk.get(i).map_or(0.0, |j| j[k])),
            ),
        ];
        for (panel, (what, limit, value)) in panels.iter().zip(rows) {
            let mut chart = ChartBuilder::on(panel)
                .caption(format!("joint {what} / its limit"), ("sans-serif", 18))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(56)
                .build_cartesian_2d(0.0..duration, -1.1..1.1)
                .map_err(plot_error)?;
            chart
                .configure_mesh()
                .x_desc("t (s)")
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(plot_error)?;
            let Some(limit) = limit else {
                panel
                    .draw(&Text::new(
                        format!("no {what} limit"),
                        (80, 40),
                        ("sans-serif", 16).into_font(),
                    ))
                    .map_err(plot_error)?;
                continue;
            };
            for k in 0..3 {
                let color = colors[k];
                let points: Vec<(f64, f64)> = (0..samples.len())
                    .map(|i| (samples[i].t, value(i, k) / limit[k]))
                    .collect();
                chart
                    .draw_series(LineSeries::new(points, color.stroke_width(1)))
                    .map_err(plot_error)?
                    .label(format!("arm {}", k + 1))
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                    });
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::LowerRight)
                .label_font(("sans-serif", 13))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(plot_error)?;
        }
        Ok(())
    }
}
