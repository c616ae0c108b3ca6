//! `GET /api/sweep?z=&azimuth=&n=&r0=&r1=`: the yaw, `φ_p` and the
//! condition number along a radial line at height `z` and azimuth
//! `azimuth` (default the paper's sweep: z = 0, azimuth 0, r over the
//! workspace's range), each pose solved as `/api/ik` solves it.

use crate::error::ApiError;
use crate::params::Params;
use crate::robot::Robot;
use axisym::analysis::workspace::Bounds;
use axisym::analysis::{self, Configuration};
use axisym::ik::{self, Method, YawSeed};
use serde::Serialize;

/// The most poses of a sweep.
pub const MAX_SWEEP_POSES: usize = 2000;
/// Poses when `n` is not given.
pub const DEFAULT_SWEEP_POSES: usize = 241;

/// The sweep: one entry per pose in every array.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// Height (m).
    pub z: f64,
    /// Azimuth (rad).
    pub azimuth: f64,
    /// Distance of the TCP from the axis (m).
    pub r: Vec<f64>,
    /// Status per pose (`ok`, `unreachable`, …).
    pub status: Vec<&'static str>,
    /// The yaw φ (rad).
    pub phi: Vec<Option<f64>>,
    /// `φ_p` (rad).
    pub phi_p: Vec<Option<f64>>,
    /// Condition number of the IK Jacobian.
    pub condition: Vec<Option<f64>>,
}

/// `GET /api/sweep`.
///
/// # Errors
///
/// [`ApiError`] for a bad number, `n` out of 2 to [`MAX_SWEEP_POSES`], or
/// `r0 ≥ r1`.
pub fn sweep(robot: &Robot, params: &Params) -> Result<Sweep, ApiError> {
    let m = &robot.manipulator;
    let bounds = Bounds::of(m);
    let z = params.optional_number("z")?.unwrap_or(0.0);
    let azimuth = params.optional_number("azimuth")?.unwrap_or(0.0);
    let r0 = params.optional_number("r0")?.unwrap_or(bounds.r[0]);
    let r1 = params.optional_number("r1")?.unwrap_or(bounds.r[1]);
    if !(r0 < r1) || r0 < 0.0 {
        return Err(ApiError::parameter(
            "r0",
            format!("the range {r0}..{r1} m is empty or below 0"),
        ));
    }
    let n = params.count("n", (2, MAX_SWEEP_POSES), DEFAULT_SWEEP_POSES, "poses")?;
    let method = Method::Auto.resolve(m).unwrap_or(Method::SemiNumerical);
    let (sa, ca) = azimuth.sin_cos();
    let mut out = Sweep {
        z,
        azimuth,
        r: Vec::with_capacity(n),
        status: Vec::with_capacity(n),
        phi: Vec::with_capacity(n),
        phi_p: Vec::with_capacity(n),
        condition: Vec::with_capacity(n),
    };
    for k in 0..n {
        let r = r0 + (r1 - r0) * k as f64 / (n - 1) as f64;
        let tcp = [r * ca, r * sa, z];
        out.r.push(r);
        match ik::solve_with(m, tcp, method, YawSeed::Reference) {
            Ok(sol) => {
                let c = Configuration::new(tcp, sol);
                out.status.push("ok");
                out.phi.push(Some(sol.phi));
                out.phi_p
                    .push(robot.parasitic.map(|p| p.phi_p(tcp, sol.phi)));
                out.condition.push(
                    analysis::analyze_configuration(m, &c)
                        .ok()
                        .map(|a| a.conditioning.condition)
                        .filter(|v| v.is_finite()),
                );
            }
            Err(e) => {
                out.status.push(e.status());
                out.phi.push(None);
                out.phi_p.push(None);
                out.condition.push(None);
            }
        }
    }
    Ok(out)
}
