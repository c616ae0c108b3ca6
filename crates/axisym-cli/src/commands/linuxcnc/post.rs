//! `axisym linuxcnc post`: a G-code program rewritten so that LinuxCNC, with
//! a configuration from `axisym linuxcnc config`, runs it within every
//! joint's limits (`axisym::motion::controller::post`).

use super::ini;
use crate::files::write_whole;
use crate::robot;
use anyhow::{anyhow, bail, Context, Result};
use axisym::motion::controller::{post, ControllerError, Limiter, PostOptions};
use axisym::motion::gcode;
use axisym::{robot_file, Manipulator};
use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

/// The options of `axisym linuxcnc post`.
#[derive(clap::Args)]
pub struct Args {
    /// The configuration's INI, from `axisym linuxcnc config`: its joints'
    /// limits, its trajectory and axis limits are those the program is
    /// made for.
    #[arg(short, long, value_name = "NAME.ini")]
    config: PathBuf,
    /// The robot (default: the configuration's robot file). It must have
    /// the same geometry as the configuration's robot file, which the
    /// kinematics module loads.
    #[arg(short, long, value_name = "R")]
    robot: Option<String>,
    /// The program to post-process.
    #[arg(value_name = "IN.ngc")]
    input: PathBuf,
    /// The program written for the configuration.
    #[arg(short, long, value_name = "OUT.ngc")]
    output: PathBuf,
    /// The report as JSON (per line: programmed and allowed feed, the
    /// limiting joint, the pieces; the estimated time).
    #[arg(long, value_name = "FILE")]
    report: Option<PathBuf>,
    /// A move is split where the feed the joints allow changes by more than
    /// this share along it.
    #[arg(long, value_name = "SHARE", default_value_t = 0.1)]
    split: f64,
    /// The share of each joint's velocity limit the feeds aim at.
    #[arg(long, value_name = "SHARE", default_value_t = 0.99)]
    velocity_margin: f64,
}

/// Runs `axisym linuxcnc post`.
pub fn run(args: &Args) -> Result<ExitCode> {
    let config = ini::read(&args.config)?;
    let m = robot_for(&config, args)?;
    let name = args.input.display().to_string();
    let text = std::fs::read_to_string(&args.input)
        .with_context(|| format!("cannot read G-code program `{name}`"))?;
    let program = gcode::read(&text, m.home().tcp, [0.0; 3]).map_err(|e| anyhow!("{name}, {e}"))?;
    let mut options = PostOptions::new(
        config.velocity,
        config.acceleration,
        config.axis_acceleration,
    );
    options.split = args.split;
    options.velocity_margin = args.velocity_margin;
    options.volume = Some(config.volume);
    let plan = match post(&m, &program, &options) {
        Ok(plan) => plan,
        Err(e) if e.is_path_error() => {
            eprintln!("error: {name}, {e}; nothing written");
            return Ok(ExitCode::from(1));
        }
        Err(e @ ControllerError::InvalidOption { .. }) => bail!("{e}"),
        Err(e) => bail!("{name}, {e}"),
    };
    let unit = config.unit;
    let per_min = |v: f64| v / unit * 60.0;
    let units = if (unit - 1e-3).abs() < 1e-12 {
        "mm"
    } else {
        "inch"
    };
    let mut table = format!(
        "| line | code | programmed {units}/min | allowed {units}/min | limited by | pieces |\n|---|---|---|---|---|---|\n"
    );
    let mut lines = Vec::new();
    let mut changed = 0;
    for mp in &plan.moves {
        let mv = &plan.program.moves[mp.index];
        let (allowed, limiter) = mp.allowed();
        let limited_by = match limiter {
            Limiter::Programmed => serde_json::Value::Null,
            Limiter::Velocity { arm } => serde_json::json!({ "arm": arm, "limit": "velocity" }),
            Limiter::Acceleration { arm } => {
                serde_json::json!({ "arm": arm, "limit": "acceleration" })
            }
        };
        let by = match limiter {
            Limiter::Programmed => "-".to_string(),
            Limiter::Velocity { arm } => format!("joint {} velocity", arm - 1),
            Limiter::Acceleration { arm } => format!("joint {} acceleration", arm - 1),
        };
        if !mp.unchanged() {
            changed += 1;
        }
        table.push_str(&format!(
            "| {} | {} | {:.1} | {:.1} | {} | {} |\n",
            mv.line,
            mv.kind.code(),
            per_min(mp.programmed),
            per_min(allowed.min(mp.programmed)),
            by,
            mp.pieces.len()
        ));
        lines.push(serde_json::json!({
            "line": mv.line,
            "code": mv.kind.code(),
            "programmed_feed": mp.programmed,
            "allowed_feed": allowed.min(mp.programmed),
            "limited_by": limited_by,
            "pieces": mp.pieces.iter().map(|p| serde_json::json!({
                "from": p.t[0], "to": p.t[1], "feed": p.feed,
            })).collect::<Vec<_>>(),
        }));
    }
    let out = plan.write(&text);
    let report = serde_json::json!({
        "program": name,
        "config": args.config.display().to_string(),
        "robot": config.robot.display().to_string(),
        "units": units,
        "moves": plan.moves.len(),
        "moves_changed": changed,
        "estimated_seconds": plan.estimated_time,
        "lines": lines,
    });
    let report_text = serde_json::to_string_pretty(&report).context("the report")?;
    write_whole(&args.output, &out)?;
    if let Some(path) = &args.report {
        write_whole(path, &(report_text + "\n"))?;
    }
    let mut stdout = std::io::stdout().lock();
    let _ = write!(stdout, "{table}");
    let _ = writeln!(
        stdout,
        "post: {} of {} moves slowed or split; LinuxCNC will take about {:.2} s; wrote {}",
        changed,
        plan.moves.len(),
        plan.estimated_time,
        args.output.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// The robot with the configuration's joint limits (those LinuxCNC holds);
/// `--robot` must have the configuration's geometry.
fn robot_for(config: &ini::Config, args: &Args) -> Result<Manipulator> {
    let file = config.robot.display().to_string();
    let text = std::fs::read_to_string(&config.robot).with_context(|| {
        format!(
            "configuration `{}`: cannot read its robot file `{file}`",
            args.config.display()
        )
    })?;
    let theirs = robot_file::parse_spec(&text).map_err(|e| anyhow!("robot file `{file}`, {e}"))?;
    let mut spec = match &args.robot {
        None => theirs,
        Some(r) => {
            let mine = robot::resolve(r)?.spec().clone();
            let (mut a, mut b) = (mine.clone(), theirs);
            a.drives = Default::default();
            b.drives = Default::default();
            a.name.clear();
            b.name.clear();
            a.description.clear();
            b.description.clear();
            if a != b {
                bail!(
                    "robot `{r}` is not the robot of configuration `{}` (`{file}`, which its kinematics module loads): their geometry or home differ",
                    args.config.display()
                );
            }
            mine
        }
    };
    spec.drives.velocity = config.joints.velocity;
    spec.drives.acceleration = config.joints.acceleration;
    spec.drives.position = config.joints.position;
    Manipulator::new(spec).map_err(|e| {
        anyhow!(
            "the robot with the joints' limits of `{}`: {e}",
            args.config.display()
        )
    })
}
