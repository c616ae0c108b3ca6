//! The `axisym` command: inverse and forward kinematics of axis-symmetric
//! parallel manipulators on CSV paths (DESIGN §4, command line).
//!
//! Exit status: 0 when every row is ok, 1 when some rows are not ok, 2 for bad
//! usage, an unreadable or invalid robot file, or malformed CSV.

mod bounds;
mod commands;
mod csv_io;
mod files;
mod robot;
mod stream;

use clap::{Args, Parser, Subcommand};
use commands::ik::Method;
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

/// Kinematics of 3-DOF axis-symmetric parallel manipulators (SCARA-Tau,
/// Symmetric SCARA, 4/1/1).
#[derive(Parser)]
#[command(name = "axisym", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the built-in manipulators, or print one as a robot file.
    Presets {
        /// Print this preset as a robot file (TOML).
        name: Option<String>,
    },
    /// Inverse kinematics: reads columns x,y,z; writes x,y,z,q1,q2,q3,phi,status.
    Ik {
        #[command(flatten)]
        common: Common,
        /// IK method.
        #[arg(long, value_name = "M", default_value = "auto", value_parser = commands::ik::MethodParser)]
        method: Method,
        /// Every solution of each pose, one row per solution:
        /// x,y,z,solution,q1,q2,q3,phi,modes,status (the polynomial solver).
        #[arg(long, conflicts_with = "method")]
        all: bool,
        /// The rows are independent poses, not a path: each one starts from
        /// the reference seed instead of the previous row's yaw. With the
        /// semi-numerical method (and `--method auto`), blocks of rows run on
        /// all cores, four poses at a time in SIMD lanes
        /// (`axisym::batch::ik`).
        #[arg(long, conflicts_with = "all")]
        independent: bool,
    },
    /// Forward kinematics: reads columns q1,q2,q3; writes q1,q2,q3,x,y,z,phi,status.
    Fk {
        #[command(flatten)]
        common: Common,
        /// Every assembly of the platform for each row, one row per solution:
        /// q1,q2,q3,solution,x,y,z,phi,assembly,status (elimination, no seed).
        #[arg(long)]
        all: bool,
    },
    /// Kinematic analysis per pose: reads x,y,z; writes the IK, the IK
    /// Jacobian j11..j33 (∂q_i/∂(x,y,z)_k), the yaw gradient, the condition
    /// number, the singular values, φ_p and the distance to the nearest
    /// singularity.
    Analyze {
        #[command(flatten)]
        common: Common,
    },
    /// Maps of the reachable workspace over (r, z): reachability, condition
    /// number, parasitic yaw (PNG, SVG), the grid as CSV, and a summary.
    Workspace {
        /// A preset name (see `axisym presets`) or the path of a robot file.
        #[arg(short, long, value_name = "R")]
        robot: String,
        /// Cells per side of the grid.
        #[arg(long, value_name = "N", default_value_t = 200, value_parser = bounds::resolution, allow_hyphen_values = true)]
        resolution: usize,
        /// Directory for the files (created if needed).
        #[arg(long, value_name = "DIR", default_value = ".")]
        out: PathBuf,
        /// Base column radius (m), overriding the robot file's `[limits]`.
        #[arg(long, value_name = "M", value_parser = commands::workspace::parse_radius, allow_hyphen_values = true)]
        column_radius: Option<f64>,
        /// Joint cone half-angle (rad), overriding the robot file's `[limits]`.
        #[arg(long, value_name = "RAD", value_parser = commands::workspace::parse_cone, allow_hyphen_values = true)]
        joint_cone: Option<f64>,
        /// Also map `stiffness` (k_min, with the robot's [stiffness]) or
        /// `frequency` (f1, with [stiffness] and [mass]); repeatable. The
        /// worst cell is marked, the values in NAME-stiffness.csv.
        #[arg(long, value_name = "MAP", value_enum)]
        map: Vec<commands::workspace::ExtraMap>,
    },
    /// A 3D picture of the manipulator at a pose (.svg or .png).
    Draw {
        /// A preset name (see `axisym presets`) or the path of a robot file.
        #[arg(short, long, value_name = "R")]
        robot: String,
        /// The TCP position x,y,z (m); default: home.
        #[arg(long, value_name = "X,Y,Z", value_parser = commands::draw::parse_tcp, allow_hyphen_values = true)]
        tcp: Option<[f64; 3]>,
        /// The picture; the extension chooses the format.
        #[arg(short, long, value_name = "FILE")]
        output: PathBuf,
    },
    /// Calibration: identify the geometry and encoder offsets from measured
    /// TCP positions (q1,q2,q3,x,y,z), or plan the poses to measure (--plan N).
    Calibrate(Box<commands::calibrate::Args>),
    /// Times a TCP path under the drives' limits (time-optimal, TOPP-RA;
    /// jerk-limited with --jerk) and writes its samples at the servo period:
    /// t,x,y,z,phi,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3.
    Trajectory(Box<commands::trajectory::Args>),
    /// LinuxCNC: a configuration for a robot file (`config`), and the
    /// G-code post-processor that keeps every joint within its limits under
    /// it (`post`).
    Linuxcnc {
        /// What to do.
        #[command(subcommand)]
        command: commands::linuxcnc::Command,
    },
    /// Solves an edited robot file's home again (keeping the TCP, or the
    /// arms' readings) and writes the file closed.
    Rehome(commands::rehome::Args),
    /// Chooses the joint layout for least parasitic yaw over a task region; writes the robot file.
    Design(Box<commands::design::Args>),
    /// Motor sizing: each drive's peak and RMS torque, peak speed and power
    /// along a timed trajectory (t,q1,q2,q3[,qd1..qd3,qdd1..qdd3]) with the
    /// robot's [mass] model, the torque–speed plot (--plot DIR); or the
    /// holding torques over the workspace (--static).
    Dynamics(Box<commands::dynamics::Args>),
    /// The TCP's stiffness per pose (x,y,z, or q1,q2,q3 with --joints) with
    /// the robot's [stiffness] model: k_min,k_max (N/m) and the softest
    /// direction, f1 (Hz, with [mass]), the 6×6 matrix (--matrix), the
    /// deflection under a wrench (--load).
    Stiffness(Box<commands::stiffness::Args>),
    /// The robot for simulators: a MuJoCo model (--mjcf FILE) with its mass
    /// model, assembled at home, the closed chains as equality constraints.
    Export(commands::export::Args),
    /// The explorer in the browser: serves a page with the robot in 3D (drag
    /// its TCP, edit its joints, the workspace map and the yaw along the
    /// radial sweep) and its JSON API, on 127.0.0.1 unless --bind says
    /// otherwise.
    Serve(commands::serve::Args),
    /// Reproduces the paper's §VI: the radial sweep of three presets by the
    /// semi-numerical and the analytical method (and numerical, polynomial);
    /// prints the largest differences, writes Fig. 5 (PNG, SVG).
    Verify {
        /// Folder for the plots.
        #[arg(long, value_name = "DIR", default_value = "out/verify")]
        out: PathBuf,
        /// Step of the sweep x = 0.5..2.0 m (m).
        #[arg(
            long,
            value_name = "M",
            default_value_t = 0.001,
            allow_hyphen_values = true
        )]
        step: f64,
    },
}

/// Options shared by `ik`, `fk` and `analyze`.
#[derive(Args)]
struct Common {
    /// A preset name (see `axisym presets`) or the path of a robot file.
    #[arg(short, long, value_name = "R")]
    robot: String,
    /// Input CSV with a header row (default, or "-": standard input).
    #[arg(value_name = "IN")]
    input: Option<PathBuf>,
    /// Output CSV (default, or "-": standard output).
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
    /// Angles in degrees, on input and output alike (default radians).
    #[arg(long)]
    degrees: bool,
    /// Pass the input's other columns (an `id`, a time) through to the
    /// output, after `status`, in their order.
    #[arg(long)]
    keep_columns: bool,
}

impl Common {
    fn io(&self) -> stream::Io<'_> {
        stream::Io {
            input: self.input.as_deref(),
            output: self.output.as_deref(),
            degrees: self.degrees,
            keep_columns: self.keep_columns,
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Presets { name } => commands::presets::run(name.as_deref()),
        Command::Ik {
            common,
            method,
            all,
            independent,
        } => {
            let m = robot::resolve(&common.robot)?;
            if all {
                commands::ik_all::run(&m, common.io())
            } else if independent {
                commands::ik::run_independent(&m, method, common.io())
            } else {
                commands::ik::run(&m, method, common.io())
            }
        }
        Command::Fk { common, all } => {
            let m = robot::resolve(&common.robot)?;
            if all {
                commands::fk_all::run(&m, common.io())
            } else {
                commands::fk::run(&m, common.io())
            }
        }
        Command::Design(args) => commands::design::run(&args),
        Command::Trajectory(args) => commands::trajectory::run(&args),
        Command::Rehome(args) => commands::rehome::run(&args),
        Command::Linuxcnc { command } => commands::linuxcnc::run(&command),
        Command::Dynamics(args) => commands::dynamics::run(&args),
        Command::Export(args) => commands::export::run(&args),
        Command::Stiffness(args) => commands::stiffness::run(&args),
        Command::Serve(args) => commands::serve::run(&args),
        Command::Verify { out, step } => commands::verify::run(&out, step),
        Command::Calibrate(args) => commands::calibrate::run(&args),
        Command::Analyze { common } => {
            let m = robot::resolve(&common.robot)?;
            commands::analyze::run(&m, common.io())
        }
        Command::Workspace {
            robot,
            resolution,
            out,
            column_radius,
            joint_cone,
            map,
        } => {
            let m = robot::resolve(&robot)?;
            let options = commands::workspace::Options {
                resolution,
                out,
                column_radius,
                joint_cone,
                extra: map,
            };
            commands::workspace::run(&m, &options)
        }
        Command::Draw { robot, tcp, output } => {
            let m = robot::resolve(&robot)?;
            commands::draw::run(&m, tcp, &output)
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        // The reader of our output went away (`axisym presets | head -1`): stop quietly.
        Err(e) if csv_io::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(2)
        }
    }
}
