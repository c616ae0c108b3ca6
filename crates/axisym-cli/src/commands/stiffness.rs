//! `axisym stiffness`: the TCP's stiffness per pose (issue 30), with the
//! robot's `[stiffness]` model (and `[mass]` for the lowest natural
//! frequency).
//!
//! Reads `x,y,z` (or `q1,q2,q3` with `--joints`; a path: each pose seeds
//! the next) and writes, after the input's three columns,
//!
//! * `k_min,k_max` (N/m): the translational stiffness under a force at the
//!   TCP, smallest and largest, and `k_min_dir_x,k_min_dir_y,k_min_dir_z`,
//!   the softest direction (unit);
//! * `f1` (Hz), the lowest natural frequency, when the robot has `[mass]`;
//! * with `--matrix`, `K11`…`K66`, the 6×6 stiffness row-major, rows and
//!   columns `x, y, z, rx, ry, rz` (N/m, N/rad, N·m/rad);
//! * with `--load fx,fy,fz[,mx,my,mz]` (N, N·m), the deflection
//!   `dx,dy,dz` (m) and `drx,dry,drz` (rad, or ° with `--degrees`);
//! * `status`: `ok`, `unreachable`, `singular` (no finite stiffness: its
//!   fields are empty), … as `ik` and `fk`.
//!
//! Exit status as `ik`: 0 every row ok, 1 some not, 2 bad input.

use crate::robot;
use crate::stream::{self, Io};
use anyhow::{anyhow, bail, Result};
use axisym::analysis::Configuration;
use axisym::fk::PathFk;
use axisym::ik::PathIk;
use axisym::stiffness::{CartesianStiffness, Stiffness};
use axisym::{PerArm, StiffnessModel};
use std::path::PathBuf;
use std::process::ExitCode;

/// The options of `axisym stiffness`.
#[derive(clap::Args)]
pub struct Args {
    /// A preset name (see `axisym presets`) or the path of a robot file; its
    /// `[stiffness]` table is the stiffness model, its `[mass]` the masses.
    #[arg(short, long, value_name = "R")]
    robot: String,
    /// The poses: CSV with columns x,y,z (m), or q1,q2,q3 with --joints
    /// (default, or "-": standard input).
    #[arg(value_name = "POSES")]
    input: Option<PathBuf>,
    /// Output CSV (default, or "-": standard output).
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Read the arms' readings q1,q2,q3 instead of the TCP (the forward
    /// kinematics along the rows).
    #[arg(long)]
    joints: bool,
    /// Also write the 6×6 stiffness, K11…K66 (row-major; x, y, z, rx, ry, rz).
    #[arg(long)]
    matrix: bool,
    /// A wrench at the TCP, fx,fy,fz[,mx,my,mz] (N, N·m): also write the
    /// deflection dx,dy,dz,drx,dry,drz.
    #[arg(long, value_name = "FX,FY,FZ[,MX,MY,MZ]", value_parser = parse_load, allow_hyphen_values = true)]
    load: Option<[f64; 6]>,
    /// The links' axial stiffness EA (N), one number or three (per arm),
    /// overriding the robot file's `link_ea`.
    #[arg(long, value_name = "EA", value_parser = parse_per_arm)]
    link_ea: Option<PerArm>,
    /// The drives' torsional stiffness (N·m/rad), one number or three,
    /// overriding the robot file's `drive`.
    #[arg(long, value_name = "K", value_parser = parse_per_arm)]
    drive: Option<PerArm>,
    /// Angles in degrees: the readings on input, the deflection's rotations
    /// on output.
    #[arg(long)]
    degrees: bool,
    /// Pass the input's other columns through to the output, after `status`.
    #[arg(long)]
    keep_columns: bool,
}

/// The robot's stiffness model with the command line's overrides.
pub fn model(
    robot: &str,
    m: &axisym::Manipulator,
    link_ea: Option<PerArm>,
    drive: Option<PerArm>,
) -> Result<Stiffness> {
    let mut model = match (&m.spec().stiffness, link_ea) {
        (Some(s), _) => s.clone(),
        (None, Some(_)) => StiffnessModel::default(),
        (None, None) => bail!(
            "robot `{robot}` has no [stiffness] table: give one (see docs/guide/stiffness.md) or --link-ea"
        ),
    };
    if link_ea.is_some() {
        model.link_ea = link_ea;
    }
    if drive.is_some() {
        model.drive = drive;
    }
    Stiffness::with_model(m, &model).map_err(|e| {
        let text = e.to_string();
        match (link_ea, drive) {
            (Some(_), _) if text.contains("link_ea") => anyhow!("--link-ea: {e}"),
            (_, Some(_)) if text.contains("drive") => anyhow!("--drive: {e}"),
            _ => anyhow!("robot `{robot}`, [stiffness]: {e}"),
        }
    })
}

/// The matrix's column names, K11…K66.
fn matrix_columns() -> Vec<String> {
    (1..=6)
        .flat_map(|i| (1..=6).map(move |j| format!("K{i}{j}")))
        .collect()
}

/// Runs `axisym stiffness`.
pub fn run(args: &Args) -> Result<ExitCode> {
    let m = robot::resolve(&args.robot)?;
    let s = model(&args.robot, &m, args.link_ea, args.drive)?;
    let mass = m.spec().mass.clone();
    let input = if args.joints {
        ["q1", "q2", "q3"]
    } else {
        ["x", "y", "z"]
    };
    let mut header: Vec<String> = input.iter().map(|c| c.to_string()).collect();
    header.extend(
        [
            "k_min",
            "k_max",
            "k_min_dir_x",
            "k_min_dir_y",
            "k_min_dir_z",
        ]
        .map(String::from),
    );
    if mass.is_some() {
        header.push("f1".into());
    }
    if args.matrix {
        header.extend(matrix_columns());
    }
    if args.load.is_some() {
        header.extend(["dx", "dy", "dz", "drx", "dry", "drz"].map(String::from));
    }
    header.push("status".into());
    let fields_after = header.len() - 4;
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let angle = if args.degrees { 1f64.to_radians() } else { 1.0 };
    let io = Io {
        input: args.input.as_deref(),
        output: args.output.as_deref(),
        degrees: args.degrees,
        keep_columns: args.keep_columns,
    };
    let mut ik = PathIk::new(&m);
    let mut fk = PathFk::new(&m);
    stream::run_rows(&io, input, &header, |fields, values, out| {
        for v in fields {
            out.maybe(v)?;
        }
        let conf: Result<Configuration, &'static str> = if args.joints {
            let q = values.map(|v| v * angle);
            fk.solve(q)
                .map(|sol| Configuration {
                    tcp: sol.tcp,
                    phi: sol.phi,
                    q,
                })
                .map_err(|e| e.status())
        } else {
            ik.solve(values)
                .map(|sol| Configuration::new(values, sol))
                .map_err(|e| e.status())
        };
        let result = conf.and_then(|c| {
            let k = s.at(&m, &c).map_err(|e| e.status())?;
            let f1 = match &mass {
                Some(mass) => Some(s.modes(&m, &c, mass).map_err(|e| e.status())?.lowest()),
                None => None,
            };
            Ok((k, f1))
        });
        match result {
            Ok((k, f1)) => {
                write_figures(out, &k, f1, args, angle)?;
                out.text("ok")?;
                out.end_row()?;
                Ok(Ok(()))
            }
            Err(status) => {
                for _ in 0..fields_after {
                    out.maybe(None)?;
                }
                out.text(status)?;
                out.end_row()?;
                Ok(Err(status))
            }
        }
    })
}

fn write_figures(
    out: &mut crate::csv_io::RowWriter,
    k: &CartesianStiffness,
    f1: Option<Option<f64>>,
    args: &Args,
    angle: f64,
) -> std::io::Result<()> {
    out.number(k.k_min())?;
    out.number(k.k_max())?;
    for v in k.k_min_direction() {
        out.number(v)?;
    }
    if let Some(f1) = f1 {
        out.maybe(f1)?;
    }
    if args.matrix {
        for i in 0..6 {
            for j in 0..6 {
                out.number(k.matrix[(i, j)])?;
            }
        }
    }
    if let Some(load) = args.load {
        // the wrench was checked finite when parsed
        let u = k.deflection(load).map_err(std::io::Error::other)?;
        for v in u.translation {
            out.number(v)?;
        }
        for v in u.rotation {
            out.number(v / angle)?;
        }
    }
    Ok(())
}

/// Parses `--load`: three or six finite numbers.
pub fn parse_load(s: &str) -> Result<[f64; 6], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 && parts.len() != 6 {
        return Err(format!(
            "`{s}`: give the wrench as fx,fy,fz or fx,fy,fz,mx,my,mz (N, N·m)"
        ));
    }
    let mut out = [0.0; 6];
    for (o, p) in out.iter_mut().zip(&parts) {
        *o = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("`{p}` is not a finite number"))?;
    }
    Ok(out)
}

/// Parses a per-arm value: one positive finite number, or three.
pub fn parse_per_arm(s: &str) -> Result<PerArm, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let values = parts
        .iter()
        .map(|p| {
            p.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| format!("`{p}` is not a positive finite number"))
        })
        .collect::<Result<Vec<f64>, String>>()?;
    match values[..] {
        [v] => Ok(PerArm::All(v)),
        [a, b, c] => Ok(PerArm::Each([a, b, c])),
        _ => Err(format!("`{s}`: give one number for all arms or three")),
    }
}
