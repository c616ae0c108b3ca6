//! A configuration from `axisym linuxcnc config`, read back: the joints'
//! limits, the trajectory's and the axes' limits, the robot file, each
//! checked and named when missing.

use anyhow::{anyhow, bail, Context, Result};
use axisym::motion::controller::WorkVolume;
use axisym::Drives;
use ini::Ini;
use std::path::{Path, PathBuf};

/// The section `axisym linuxcnc config` writes, which marks its INI files.
pub const SECTION: &str = "AXISYM";

/// What the post-processor needs of a configuration, in metres, seconds and
/// radians.
pub struct Config {
    /// The robot file of `[AXISYM] ROBOT` (absolute).
    pub robot: PathBuf,
    /// Metres per machine unit (`[TRAJ] LINEAR_UNITS`).
    pub unit: f64,
    /// `[TRAJ] MAX_LINEAR_VELOCITY` (m/s): a rapid's speed.
    pub velocity: f64,
    /// `[TRAJ] MAX_LINEAR_ACCELERATION` (m/s²).
    pub acceleration: f64,
    /// The smallest `[AXIS_X|Y|Z] MAX_ACCELERATION` (m/s²).
    pub axis_acceleration: f64,
    /// The axes' `MIN_LIMIT`, `MAX_LIMIT` (m).
    pub volume: WorkVolume,
    /// `[JOINT_n]` `MAX_VELOCITY`, `MAX_ACCELERATION`, `MIN_LIMIT`,
    /// `MAX_LIMIT` (rad, rad/s, rad/s²).
    pub joints: Drives,
}

/// Metres per unit of a `LINEAR_UNITS` value.
pub fn metres_per(units: &str) -> Option<f64> {
    match units.trim() {
        "mm" | "metric" => Some(1e-3),
        "inch" | "in" | "imperial" => Some(0.0254),
        _ => None,
    }
}

/// Reads and checks a configuration's INI.
pub fn read(path: &Path) -> Result<Config> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("cannot read configuration `{name}`"))?;
    let ini = Ini::load_from_str(&text).map_err(|e| anyhow!("configuration `{name}`: {e}"))?;
    let ours = ini.section(Some(SECTION)).ok_or_else(|| {
        anyhow!("`{name}` is not a configuration from `axisym linuxcnc config` (it has no [{SECTION}] section); write one with `axisym linuxcnc config --robot R -o DIR`")
    })?;
    let get = |section: &str, key: &str| -> Result<&str> {
        ini.section(Some(section))
            .and_then(|s| s.get(key))
            .ok_or_else(|| anyhow!("configuration `{name}`: [{section}] has no {key}"))
    };
    let number = |section: &str, key: &str| -> Result<f64> {
        let text = get(section, key)?;
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => {
                bail!("configuration `{name}`: [{section}] {key} = `{text}` is not a finite number")
            }
        }
    };
    let positive = |section: &str, key: &str| -> Result<f64> {
        let v = number(section, key)?;
        if v > 0.0 {
            Ok(v)
        } else {
            bail!("configuration `{name}`: [{section}] {key} = {v} must be positive")
        }
    };
    let robot = ours
        .get("ROBOT")
        .ok_or_else(|| anyhow!("configuration `{name}`: [{SECTION}] has no ROBOT"))?;
    let robot = path.parent().unwrap_or(Path::new(".")).join(robot);
    let units = get("TRAJ", "LINEAR_UNITS")?;
    let unit = metres_per(units).ok_or_else(|| {
        anyhow!("configuration `{name}`: [TRAJ] LINEAR_UNITS = `{units}`: mm or inch")
    })?;
    let mut joints = Drives::default();
    let (mut velocity, mut acceleration, mut position) = ([0.0; 3], [0.0; 3], [[0.0; 2]; 3]);
    for k in 0..3 {
        let section = format!("JOINT_{k}");
        let needed = |key: &str| {
            get(&section, key).map_err(|e| {
                anyhow!("{e}: the post-processor needs every joint's MAX_VELOCITY, MAX_ACCELERATION, MIN_LIMIT and MAX_LIMIT (degrees)")
            })
        };
        for key in ["MAX_VELOCITY", "MAX_ACCELERATION", "MIN_LIMIT", "MAX_LIMIT"] {
            needed(key)?;
        }
        velocity[k] = positive(&section, "MAX_VELOCITY")?.to_radians();
        acceleration[k] = positive(&section, "MAX_ACCELERATION")?.to_radians();
        let (min, max) = (
            number(&section, "MIN_LIMIT")?,
            number(&section, "MAX_LIMIT")?,
        );
        if !(min < max) {
            bail!(
                "configuration `{name}`: [{section}] MIN_LIMIT {min} must be below MAX_LIMIT {max}"
            );
        }
        position[k] = [min.to_radians(), max.to_radians()];
    }
    joints.velocity = Some(velocity);
    joints.acceleration = Some(acceleration);
    joints.position = Some(position);
    let (mut min, mut max) = ([0.0; 3], [0.0; 3]);
    let mut axis_acceleration = f64::INFINITY;
    for (k, axis) in ["AXIS_X", "AXIS_Y", "AXIS_Z"].iter().enumerate() {
        min[k] = number(axis, "MIN_LIMIT")? * unit;
        max[k] = number(axis, "MAX_LIMIT")? * unit;
        axis_acceleration = axis_acceleration.min(positive(axis, "MAX_ACCELERATION")? * unit);
    }
    let volume = WorkVolume::new(min, max)
        .map_err(|e| anyhow!("configuration `{name}`: the axes' limits: {e}"))?;
    Ok(Config {
        robot,
        unit,
        velocity: positive("TRAJ", "MAX_LINEAR_VELOCITY")? * unit,
        acceleration: positive("TRAJ", "MAX_LINEAR_ACCELERATION")? * unit,
        axis_acceleration,
        volume,
        joints,
    })
}
