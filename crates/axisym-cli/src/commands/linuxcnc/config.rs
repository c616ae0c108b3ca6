//! `axisym linuxcnc config`: a LinuxCNC 2.9 configuration for a robot file.
//!
//! The joints' limits are the robot's `[drives]`, in degrees. The axes' and
//! the trajectory's limits are derived by `axisym::motion::controller` over
//! the work volume (the axes' position box): the TCP acceleration `A` with
//! `max‖J_k‖ A ≤ (1 − reserve) a_k` for every arm, each axis at `A/√3` so
//! that the vector of three axis accelerations stays within `A`, and a TCP
//! speed for post-processed programs (or, with `--any-program`, for every
//! program).

use super::ini::{metres_per, SECTION};
use crate::files::write_whole;
use crate::robot;
use anyhow::{anyhow, bail, Context, Result};
use axisym::motion::controller::{TcpLimits, VolumeBounds, WorkVolume, SAMPLING_MARGIN};
use axisym::{robot_file, Manipulator};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// The grid the volume's bounds are sampled on (points per axis).
const GRID: [usize; 3] = [13, 13, 7];
/// The servo period written (ns).
const SERVO_PERIOD: u64 = 1_000_000;

/// The options of `axisym linuxcnc config`.
#[derive(clap::Args)]
pub struct Args {
    /// A robot file (or preset) whose [drives] give every arm's velocity,
    /// acceleration and position limits.
    #[arg(short, long, value_name = "R")]
    robot: String,
    /// The configuration's folder: created, or one that `axisym linuxcnc
    /// config` wrote before (its files are replaced).
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// The files' name: NAME.ini, NAME.hal, NAME.tbl (default: the robot's
    /// name).
    #[arg(long, value_name = "NAME")]
    name: Option<String>,
    /// The machine's linear units.
    #[arg(long, value_enum, default_value = "mm")]
    units: Units,
    /// The work volume, the axes' position box, in the robot's frame (m):
    /// xmin,ymin,zmin,xmax,ymax,zmax. Default: the largest box about home,
    /// twice as wide as it is high, where every point is reachable within
    /// the drives' ranges and no arm's rate exceeds --growth times its rate
    /// at home.
    #[arg(long, value_name = "X0,Y0,Z0,X1,Y1,Z1", value_parser = parse_volume, allow_hyphen_values = true)]
    volume: Option<[f64; 6]>,
    /// With the default volume: how much faster than at home an arm may
    /// turn per unit of TCP speed anywhere in it.
    #[arg(
        long,
        value_name = "G",
        default_value_t = 2.0,
        conflicts_with = "volume"
    )]
    growth: f64,
    /// The share of each joint's acceleration limit kept for the
    /// velocity-product term of q̈ = J p̈ + ṗᵀ H ṗ.
    #[arg(long, value_name = "SHARE", default_value_t = 0.2)]
    reserve: f64,
    /// A TCP speed at which every program keeps the joints within their
    /// velocity limits, post-processed or not (much slower: the least the
    /// joints allow anywhere in the volume, in any direction).
    #[arg(long)]
    any_program: bool,
    /// A template for real drives instead of a simulated machine: the HAL
    /// names the drives' pins by placeholders to replace.
    #[arg(long)]
    hardware: bool,
}

/// The machine's linear units.
#[derive(Clone, Copy, clap::ValueEnum)]
enum Units {
    /// Millimetres.
    Mm,
    /// Inches.
    Inch,
}

impl Units {
    fn name(self) -> &'static str {
        match self {
            Units::Mm => "mm",
            Units::Inch => "inch",
        }
    }
}

fn parse_volume(s: &str) -> Result<[f64; 6], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("`{s}`: {e}"))?;
    let v: [f64; 6] = v
        .try_into()
        .map_err(|v: Vec<f64>| format!("`{s}`: six numbers, not {}", v.len()))?;
    if v.iter().any(|x| !x.is_finite()) {
        return Err(format!("`{s}`: the numbers must be finite"));
    }
    Ok(v)
}

/// What the configuration is derived from, and what was derived.
struct Derived {
    volume: WorkVolume,
    bounds: VolumeBounds,
    limits: TcpLimits,
}

/// Runs `axisym linuxcnc config`.
pub fn run(args: &Args) -> Result<ExitCode> {
    let m = robot::resolve(&args.robot)?;
    let name = args.name.clone().unwrap_or_else(|| m.name().to_string());
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
    {
        bail!("--name `{name}`: letters, digits, `-`, `_` and `.` only (it names the files)");
    }
    check_drives(&m, &args.robot)?;
    check_folder(&args.output)?;
    let folder = std::path::absolute(&args.output)
        .with_context(|| format!("cannot resolve `{}`", args.output.display()))?;
    let robot_path = folder.join("robot.toml");
    if robot_path
        .to_string_lossy()
        .chars()
        .any(char::is_whitespace)
    {
        bail!(
            "`{}`: LinuxCNC's [KINS] KINEMATICS line takes the robot file's path as one word: give a folder whose path has no spaces",
            folder.display()
        );
    }
    let derived = derive(&m, args)?;
    std::fs::create_dir_all(&folder)
        .with_context(|| format!("cannot create `{}`", folder.display()))?;
    let files = [
        (
            folder.join(format!("{name}.ini")),
            ini_text(&m, args, &name, &robot_path, &derived),
        ),
        (
            folder.join(format!("{name}.hal")),
            hal_text(&name, args.hardware),
        ),
        (
            folder.join(format!("{name}.tbl")),
            "T1 P1 Z0 D0 ;no tool\n".to_string(),
        ),
        (robot_path.clone(), robot_file::to_toml(m.spec())),
    ];
    for (path, text) in &files {
        write_whole(path, text)?;
    }
    let u = metres_per(args.units.name()).unwrap_or(1e-3);
    let v = &derived.volume;
    eprintln!(
        "linuxcnc config: {} ({}), volume [{:.4}, {:.4}] x [{:.4}, {:.4}] x [{:.4}, {:.4}] m",
        files[0].0.display(),
        if args.hardware {
            "a template for real drives"
        } else {
            "a simulated machine"
        },
        v.min[0],
        v.max[0],
        v.min[1],
        v.max[1],
        v.min[2],
        v.max[2]
    );
    eprintln!(
        "linuxcnc config: TCP speed {:.3} {u}/s, each axis's acceleration {:.3} {u}/s^2 (max |dq/dp| {:.3} {:.3} {:.3} rad/m)",
        derived.limits.velocity / u,
        derived.limits.axis_acceleration / u,
        derived.bounds.jacobian[0],
        derived.bounds.jacobian[1],
        derived.bounds.jacobian[2],
        u = args.units.name(),
    );
    if !args.any_program {
        eprintln!(
            "linuxcnc config: run programs through `axisym linuxcnc post --config {}` (LinuxCNC does not hold the joints' limits in world mode)",
            files[0].0.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The robot must give the limits that LinuxCNC's joints take, and home
/// must be within the ranges.
fn check_drives(m: &Manipulator, robot: &str) -> Result<()> {
    let d = &m.spec().drives;
    let mut missing = Vec::new();
    if d.velocity.is_none() {
        missing.push("velocity");
    }
    if d.acceleration.is_none() {
        missing.push("acceleration");
    }
    if d.position.is_none() {
        missing.push("position");
    }
    if !missing.is_empty() {
        bail!(
            "robot `{robot}`: [drives] has no {}: a LinuxCNC configuration needs each arm's velocity (rad/s), acceleration (rad/s^2) and position range ([[min, max], ...] rad) for its joints' limits",
            missing.join(", ")
        );
    }
    let q = m.home().q;
    if let (Some(arm), Some(range)) = (d.outside_position(q), d.position) {
        let k = arm - 1;
        bail!(
            "robot `{robot}`: home puts arm {arm} at {:.4} deg, outside its [drives] position range [{:.4}, {:.4}] deg: LinuxCNC homes there",
            q[k].to_degrees(),
            range[k][0].to_degrees(),
            range[k][1].to_degrees()
        );
    }
    Ok(())
}

/// The folder must be new, empty, or one this command wrote.
fn check_folder(dir: &Path) -> Result<()> {
    if !dir.exists() {
        return Ok(());
    }
    if !dir.is_dir() {
        bail!("`{}` is not a folder", dir.display());
    }
    let entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .with_context(|| format!("cannot read `{}`", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    if entries.is_empty() {
        return Ok(());
    }
    let ours = entries.iter().any(|p| {
        p.extension().is_some_and(|e| e == "ini")
            && std::fs::read_to_string(p)
                .map(|t| t.lines().any(|l| l.trim() == format!("[{SECTION}]")))
                .unwrap_or(false)
    });
    if !ours {
        bail!(
            "`{}` is not empty and holds no configuration from `axisym linuxcnc config` (no INI with an [{SECTION}] section): give a new or empty folder",
            dir.display()
        );
    }
    Ok(())
}

/// The volume and the limits over it.
fn derive(m: &Manipulator, args: &Args) -> Result<Derived> {
    let volume = match args.volume {
        Some(v) => WorkVolume::new([v[0], v[1], v[2]], [v[3], v[4], v[5]])
            .map_err(|e| anyhow!("--volume: {e}"))?,
        None => WorkVolume::around(m, m.home().tcp, args.growth, m.scale())
            .map_err(|e| anyhow!("the work volume about home: {e}"))?,
    };
    let bounds = VolumeBounds::over(m, volume, GRID).map_err(|e| {
        anyhow!("the work volume: {e} (give a --volume that the robot reaches within its [drives] position ranges, away from singularities)")
    })?;
    let limits = bounds
        .tcp_limits(&m.spec().drives, args.reserve, args.any_program)
        .map_err(|e| anyhow!("--reserve: {e}"))?;
    Ok(Derived {
        volume,
        bounds,
        limits,
    })
}

/// A number for the INI, to 9 significant digits.
fn num(v: f64) -> String {
    let s = format!("{v:.9e}");
    let v: f64 = s.parse().unwrap_or(v);
    let mut s = format!("{v}");
    if !s.contains('.') && !s.contains('e') {
        s.push_str(".0");
    }
    s
}

/// The INI file.
fn ini_text(m: &Manipulator, args: &Args, name: &str, robot: &Path, d: &Derived) -> String {
    let units = args.units.name();
    let u = metres_per(units).unwrap_or(1e-3);
    let drives = &m.spec().drives;
    let (v, a, p) = (
        drives.velocity.unwrap_or_default(),
        drives.acceleration.unwrap_or_default(),
        drives.position.unwrap_or_default(),
    );
    let tcp_v = d.limits.velocity / u;
    let tcp_a = d.limits.acceleration / u;
    let axis_a = d.limits.axis_acceleration / u;
    let home = m.home();
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# LinuxCNC 2.9 configuration written by `axisym linuxcnc config` (axisym {}) for the robot `{}`.",
        env!("CARGO_PKG_VERSION"),
        m.name()
    );
    let _ = writeln!(
        s,
        "# {}. Start it with: linuxcnc {name}.ini",
        if args.hardware {
            "A template for real drives: replace the placeholders in the HAL file"
        } else {
            "A simulated machine: each joint's command is its feedback"
        }
    );
    let _ = writeln!(s, "#");
    let _ = writeln!(
        s,
        "# LinuxCNC plans in world space and does not hold the joints' limits there."
    );
    let _ = writeln!(
        s,
        "# The limits below are derived so that the joints keep theirs inside the work"
    );
    let _ = writeln!(
        s,
        "# volume (the axes' MIN_LIMIT/MAX_LIMIT), for programs written by"
    );
    let _ = writeln!(s, "# `axisym linuxcnc post --config {name}.ini`:");
    let _ = writeln!(
        s,
        "# * over the volume (a {}x{}x{} grid, +{} %), max |dq_k/dp| = {} {} {} rad/m and",
        GRID[0],
        GRID[1],
        GRID[2],
        SAMPLING_MARGIN * 100.0,
        num(d.bounds.jacobian[0]),
        num(d.bounds.jacobian[1]),
        num(d.bounds.jacobian[2])
    );
    let _ = writeln!(
        s,
        "#   max |d2q_k/dp2| = {} {} {} rad/m^2;",
        num(d.bounds.hessian[0]),
        num(d.bounds.hessian[1]),
        num(d.bounds.hessian[2])
    );
    let _ = writeln!(
        s,
        "#   max sum_i |dq_k/dp_i| = {} {} {} rad/m;",
        num(d.bounds.jacobian_l1[0]),
        num(d.bounds.jacobian_l1[1]),
        num(d.bounds.jacobian_l1[2])
    );
    let _ = writeln!(
        s,
        "# * each axis's MAX_ACCELERATION a = min_k (1 - {r}) a_k / max sum_i |dq_k/dp_i|: LinuxCNC",
        r = d.limits.reserve
    );
    let _ = writeln!(
        s,
        "#   limits each axis on its own, so |J_k p''| <= sum_i |J_ki| a; a share {} of each",
        d.limits.reserve
    );
    let _ = writeln!(
        s,
        "#   joint's acceleration is kept for the velocity-product term p'^T H_k p';"
    );
    let _ = writeln!(
        s,
        "#   [TRAJ] MAX_LINEAR_ACCELERATION = sqrt(3) a, the most those allow together;"
    );
    if d.limits.any_program {
        let _ = writeln!(s, "# * MAX_LINEAR_VELOCITY: min_k min(v_k / max|dq_k/dp|, sqrt(reserve a_k / max|d2q_k/dp2|)),");
        let _ = writeln!(s, "#   which every program keeps, anywhere in the volume;");
    } else {
        let _ = writeln!(
            s,
            "# * MAX_LINEAR_VELOCITY: the fastest the joints allow in every direction somewhere in"
        );
        let _ = writeln!(
            s,
            "#   the volume; elsewhere `post` lowers each feed to what they allow there;"
        );
    }
    let _ = writeln!(
        s,
        "# * MAX_FEED_OVERRIDE = 1: an override above 100 % would take the joints past them."
    );
    let _ = writeln!(s);
    let _ = writeln!(
        s,
        "[EMC]\nVERSION = 1.1\nMACHINE = {name} (axisymkins, {})",
        m.name()
    );
    let _ = writeln!(s, "\n[DISPLAY]\nDISPLAY = axis\nCYCLE_TIME = 0.100\nPOSITION_OFFSET = RELATIVE\nPOSITION_FEEDBACK = ACTUAL\nMAX_FEED_OVERRIDE = 1.0\nGEOMETRY = XYZC");
    let _ = writeln!(s, "MAX_LINEAR_VELOCITY = {}", num(tcp_v));
    let _ = writeln!(s, "\n[RS274NGC]\nPARAMETER_FILE = {name}.var");
    let _ = writeln!(
        s,
        "# G21: a program without G20/G21 is in mm, as `axisym linuxcnc post` reads it"
    );
    let _ = writeln!(s, "RS274NGC_STARTUP_CODE = G21 G17 G90 G94 G40 G49 G80");
    let _ = writeln!(
        s,
        "\n[EMCMOT]\nEMCMOT = motmod\nCOMM_TIMEOUT = 1.0\nSERVO_PERIOD = {SERVO_PERIOD}"
    );
    let _ = writeln!(s, "\n[TASK]\nTASK = milltask\nCYCLE_TIME = 0.010");
    let _ = writeln!(s, "\n[HAL]\nHALFILE = {name}.hal");
    let _ = writeln!(s, "\n[KINS]\nJOINTS = 3");
    let _ = writeln!(
        s,
        "KINEMATICS = axisymkins robot={} units={units}",
        robot.display()
    );
    let _ = writeln!(
        s,
        "\n[TRAJ]\n# X, Y, Z: the TCP; C: the parasitic yaw (degrees), reported, never commanded"
    );
    let _ = writeln!(
        s,
        "COORDINATES = XYZC\nLINEAR_UNITS = {units}\nANGULAR_UNITS = degree"
    );
    let _ = writeln!(s, "DEFAULT_LINEAR_VELOCITY = {}", num(tcp_v / 4.0));
    let _ = writeln!(s, "MAX_LINEAR_VELOCITY = {}", num(tcp_v));
    let _ = writeln!(s, "DEFAULT_LINEAR_ACCELERATION = {}", num(tcp_a));
    let _ = writeln!(s, "MAX_LINEAR_ACCELERATION = {}", num(tcp_a));
    if !args.hardware {
        let _ = writeln!(s, "NO_FORCE_HOMING = 1");
    }
    let _ = writeln!(
        s,
        "\n[EMCIO]\n# iocontrol: without it the machine cannot leave E-stop"
    );
    let _ = writeln!(s, "EMCIO = io\nCYCLE_TIME = 0.100\nTOOL_TABLE = {name}.tbl");
    for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
        let _ = writeln!(s, "\n[AXIS_{axis}]");
        let _ = writeln!(s, "MIN_LIMIT = {}", num(d.volume.min[k] / u));
        let _ = writeln!(s, "MAX_LIMIT = {}", num(d.volume.max[k] / u));
        let _ = writeln!(s, "MAX_VELOCITY = {}", num(tcp_v));
        let _ = writeln!(s, "MAX_ACCELERATION = {}", num(axis_a));
    }
    let _ = writeln!(s, "\n[AXIS_C]\nMIN_LIMIT = -360.0\nMAX_LIMIT = 360.0\nMAX_VELOCITY = 360.0\nMAX_ACCELERATION = 3600.0");
    let _ = writeln!(
        s,
        "\n# The joints: the robot's [drives] in degrees. Home is the robot's [home] (TCP {:.4} {:.4} {:.4} m).",
        home.tcp[0], home.tcp[1], home.tcp[2]
    );
    if args.hardware {
        let _ = writeln!(s, "# HOME_SEARCH_VEL = 0 homes in place (absolute encoders, or a joint set at home by hand):");
        let _ = writeln!(
            s,
            "# give switches and search velocities for incremental encoders."
        );
    } else {
        let _ = writeln!(
            s,
            "# HOME_SEARCH_VEL = 0 homes in place: the simulation starts at home."
        );
    }
    for k in 0..3 {
        let q = home.q[k].to_degrees();
        let _ = writeln!(s, "\n[JOINT_{k}]\nTYPE = ANGULAR");
        let _ = writeln!(s, "HOME = {}\nHOME_OFFSET = {}", num(q), num(q));
        let _ = writeln!(
            s,
            "HOME_SEARCH_VEL = 0.0\nHOME_LATCH_VEL = 0.0\nHOME_SEQUENCE = 0"
        );
        let _ = writeln!(s, "MIN_LIMIT = {}", num(p[k][0].to_degrees()));
        let _ = writeln!(s, "MAX_LIMIT = {}", num(p[k][1].to_degrees()));
        let _ = writeln!(s, "MAX_VELOCITY = {}", num(v[k].to_degrees()));
        let _ = writeln!(s, "MAX_ACCELERATION = {}", num(a[k].to_degrees()));
        let _ = writeln!(s, "FERROR = 1.0\nMIN_FERROR = 0.5");
    }
    let _ = writeln!(
        s,
        "\n# What `axisym linuxcnc post` reads besides the limits above."
    );
    let _ = writeln!(s, "[{SECTION}]\nROBOT = robot.toml");
    let _ = writeln!(
        s,
        "VOLUME = {} {} {} {} {} {}",
        num(d.volume.min[0]),
        num(d.volume.min[1]),
        num(d.volume.min[2]),
        num(d.volume.max[0]),
        num(d.volume.max[1]),
        num(d.volume.max[2])
    );
    let _ = writeln!(s, "RESERVE = {}", num(d.limits.reserve));
    let _ = writeln!(s, "ANY_PROGRAM = {}", u8::from(d.limits.any_program));
    s
}

/// The HAL file.
fn hal_text(name: &str, hardware: bool) -> String {
    let mut s = format!(
        "# HAL of {name}.ini, written by `axisym linuxcnc config`: the kinematics, the motion\n# controller and the joints.\n"
    );
    s.push_str("loadrt [KINS]KINEMATICS\n");
    s.push_str(
        "loadrt [EMCMOT]EMCMOT servo_period_nsec=[EMCMOT]SERVO_PERIOD num_joints=[KINS]JOINTS\n\n",
    );
    if hardware {
        s.push_str("# Real drives: load your interface's driver here (for example hm2_eth or a\n");
        s.push_str("# Mesa card's), add its read and write functions to the servo thread around\n");
        s.push_str("# motion's, and replace each DRIVE-... placeholder below by its pin. halcmd\n");
        s.push_str("# stops at the first placeholder left: `pin 'DRIVE-...' does not exist`.\n");
        s.push_str("# loadrt hostmot2\n# loadrt hm2_eth board_ip=10.10.10.10\n");
        s.push_str("# addf hm2_7i96.0.read servo-thread\n");
        s.push_str(
            "addf motion-command-handler servo-thread\naddf motion-controller servo-thread\n",
        );
        s.push_str("# addf hm2_7i96.0.write servo-thread\n\n");
        s.push_str("# joint.N is arm N+1, in degrees of the arm's reading (the robot file's q).\n");
        for k in 0..3 {
            let _ = writeln!(
                s,
                "net q{}-cmd joint.{k}.motor-pos-cmd => DRIVE-{k}-POSITION-COMMAND",
                k + 1
            );
            let _ = writeln!(
                s,
                "net q{}-fb DRIVE-{k}-POSITION-FEEDBACK => joint.{k}.motor-pos-fb",
                k + 1
            );
            let _ = writeln!(
                s,
                "net q{}-enable joint.{k}.amp-enable-out => DRIVE-{k}-ENABLE",
                k + 1
            );
        }
        s.push_str("\n# the E-stop chain: your E-stop input to iocontrol\n");
        s.push_str("net estop-out iocontrol.0.user-enable-out => DRIVE-ESTOP-RELAY\n");
        s.push_str("net estop-in DRIVE-ESTOP-OK => iocontrol.0.emc-enable-in\n");
    } else {
        s.push_str(
            "addf motion-command-handler servo-thread\naddf motion-controller servo-thread\n\n",
        );
        s.push_str("# simulated joints: the position command is the feedback\n");
        for k in 0..3 {
            let _ = writeln!(
                s,
                "net q{} joint.{k}.motor-pos-cmd => joint.{k}.motor-pos-fb",
                k + 1
            );
        }
        s.push_str("\n# no E-stop chain in the simulation\n");
        s.push_str("net estop-loop iocontrol.0.user-enable-out => iocontrol.0.emc-enable-in\n");
    }
    s.push_str("\n# no tool changer\n");
    s.push_str("net tool-prepare iocontrol.0.tool-prepare => iocontrol.0.tool-prepared\n");
    s.push_str("net tool-change iocontrol.0.tool-change => iocontrol.0.tool-changed\n");
    s
}
