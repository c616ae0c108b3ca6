//! `GET /api/ik?x=&y=&z=` and `GET /api/fk?q1=&q2=&q3=`: one pose, as
//! `axisym ik` and `axisym fk` solve the first row of a CSV, with its
//! analysis and the scene to draw.

use crate::error::ApiError;
use crate::params::Params;
use crate::robot::Robot;
use crate::scene::{scene, Scene};
use axisym::analysis::{self, singularities, Configuration};
use axisym::fk::{self, FkSeed};
use axisym::ik::{self, Method, YawSeed};
use serde::Serialize;

/// How far the pose is from the singularities (scaled, dimensionless, in
/// [0, 1]; 0 at a singularity).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Distances {
    /// `min(inverse, direct)`.
    pub nearest: f64,
    /// To an inverse (Type 1) singularity.
    pub inverse: f64,
    /// To a direct (Type 2) singularity.
    pub direct: f64,
    /// `inverse`, `direct` or `combined` when at one, else absent.
    pub kind: Option<&'static str>,
}

/// The answer for one pose.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Pose {
    /// `ok`, or the command line's keyword (`unreachable`, `singular`,
    /// `invalid`, `other-assembly`, `no-convergence`).
    pub status: &'static str,
    /// Why not `ok` (the library's message).
    pub reason: Option<String>,
    /// The method that solved the IK (`auto` resolved), or `fk`.
    pub method: &'static str,
    /// TCP (m): the one asked for (IK) or found (FK).
    pub tcp: Option<[f64; 3]>,
    /// The joint readings (rad): found (IK) or asked for (FK).
    pub q: Option<[f64; 3]>,
    /// The platform's yaw φ (rad).
    pub phi: Option<f64>,
    /// `φ_p` of eq. (13) (rad), with the robot's `φ_m`.
    pub phi_p: Option<f64>,
    /// Condition number of the IK Jacobian ∂q/∂(x, y, z).
    pub condition: Option<f64>,
    /// Its singular values (rad/m), largest first.
    pub singular_values: Option<[f64; 3]>,
    /// The distances to the singularities.
    pub singularity: Option<Distances>,
    /// What to draw.
    pub scene: Option<Scene>,
}

impl Pose {
    fn failed(status: &'static str, reason: String, method: &'static str) -> Self {
        Pose {
            status,
            reason: Some(reason),
            method,
            tcp: None,
            q: None,
            phi: None,
            phi_p: None,
            condition: None,
            singular_values: None,
            singularity: None,
            scene: None,
        }
    }

    /// A closed configuration, analysed.
    pub fn of(robot: &Robot, c: Configuration, method: &'static str) -> Self {
        let m = &robot.manipulator;
        let (condition, singular_values, report) = match analysis::analyze_configuration(m, &c) {
            Ok(a) => (
                Some(a.conditioning.condition),
                Some(a.conditioning.singular_values),
                Some(a.singularity),
            ),
            Err(_) => (None, None, singularities::report(m, &c).ok()),
        };
        Pose {
            status: "ok",
            reason: None,
            method,
            tcp: Some(c.tcp),
            q: Some(c.q),
            phi: Some(c.phi),
            phi_p: robot.parasitic.map(|p| p.phi_p(c.tcp, c.phi)),
            condition,
            singular_values,
            singularity: report.map(|r| Distances {
                nearest: r.nearest(),
                inverse: r.inverse,
                direct: r.direct,
                kind: r.kind().map(|k| k.name()),
            }),
            scene: Some(scene(m, c.q, c.tcp, c.phi)),
        }
    }
}

/// The IK of a TCP from the reference seed with the `auto` method: what
/// `axisym ik` gives for a one-row CSV.
pub fn inverse(robot: &Robot, tcp: [f64; 3]) -> Pose {
    let m = &robot.manipulator;
    let method = Method::Auto.resolve(m).unwrap_or(Method::SemiNumerical);
    let mut pose = match ik::solve_with(m, tcp, method, YawSeed::Reference) {
        Ok(sol) => Pose::of(robot, Configuration::new(tcp, sol), method.name()),
        Err(e) => Pose::failed(e.status(), e.to_string(), method.name()),
    };
    pose.tcp = Some(tcp);
    pose
}

/// The FK of joint readings from home (no seed): what `axisym fk` gives
/// for a one-row CSV.
pub fn forward(robot: &Robot, q: [f64; 3]) -> Pose {
    let m = &robot.manipulator;
    let mut pose = match fk::solve(m, q, FkSeed::Home) {
        Ok(sol) => Pose::of(
            robot,
            Configuration {
                tcp: sol.tcp,
                phi: sol.phi,
                q,
            },
            "fk",
        ),
        Err(e) => Pose::failed(e.status(), e.to_string(), "fk"),
    };
    pose.q = Some(q);
    pose
}

/// `GET /api/ik`.
///
/// # Errors
///
/// [`ApiError`] for a missing, non-numeric, non-finite or huge coordinate.
pub fn ik_request(robot: &Robot, params: &Params) -> Result<Pose, ApiError> {
    Ok(inverse(robot, params.tcp()?))
}

/// `GET /api/fk`.
///
/// # Errors
///
/// [`ApiError`] for a missing, non-numeric, non-finite or huge reading.
pub fn fk_request(robot: &Robot, params: &Params) -> Result<Pose, ApiError> {
    Ok(forward(robot, params.readings()?))
}
