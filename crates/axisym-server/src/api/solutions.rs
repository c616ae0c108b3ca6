//! `GET /api/ik/all?x=&y=&z=` (every IK solution: the polynomial solver, as
//! `axisym ik --all`) and `GET /api/fk/all?q1=&q2=&q3=` (every assembly of
//! the platform, as `axisym fk --all`), each with its scene.

use crate::error::ApiError;
use crate::params::Params;
use crate::robot::Robot;
use crate::scene::{scene, Scene};
use axisym::fk;
use axisym::ik::polynomial;
use serde::Serialize;

/// One solution of many.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solution {
    /// TCP (m).
    pub tcp: [f64; 3],
    /// Joint readings (rad).
    pub q: [f64; 3],
    /// Yaw (rad).
    pub phi: f64,
    /// The arms' working modes as letters (`R`, `L`, `M` for mixed).
    pub modes: String,
    /// IK: `home` when on home's branch, else `other`; FK: `home`,
    /// `other` or `singular` (the `assembly` column of `fk --all`).
    pub branch: &'static str,
    /// What to draw.
    pub scene: Scene,
}

/// Every solution, or why there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Solutions {
    /// `ok` when at least one solution exists, else the keyword.
    pub status: &'static str,
    /// Why not `ok`.
    pub reason: Option<String>,
    /// The solutions (at most 8 for the IK).
    pub solutions: Vec<Solution>,
}

impl Solutions {
    /// `ok` with the solutions, or `unreachable` for `none` when there are
    /// none.
    fn found(solutions: Vec<Solution>, none: &str) -> Self {
        let empty = solutions.is_empty();
        Solutions {
            status: if empty { "unreachable" } else { "ok" },
            reason: empty.then(|| none.to_owned()),
            solutions,
        }
    }

    /// No solutions, with the solver's status keyword and message.
    fn failed(status: &'static str, reason: String) -> Self {
        Solutions {
            status,
            reason: Some(reason),
            solutions: Vec::new(),
        }
    }
}

/// `GET /api/ik/all`.
///
/// # Errors
///
/// [`ApiError`] for a bad coordinate.
pub fn ik_all(robot: &Robot, params: &Params) -> Result<Solutions, ApiError> {
    let tcp = params.tcp()?;
    let m = &robot.manipulator;
    Ok(match polynomial::solve_all(m, tcp) {
        Ok(all) => {
            let solutions: Vec<Solution> = all
                .iter()
                .map(|s| Solution {
                    tcp,
                    q: s.q,
                    phi: s.phi,
                    modes: s.mode_letters(),
                    branch: if s.home_branch { "home" } else { "other" },
                    scene: scene(m, s.q, tcp, s.phi),
                })
                .collect();
            Solutions::found(solutions, "no solution in any working mode")
        }
        Err(e) => Solutions::failed(e.status(), e.to_string()),
    })
}

/// `GET /api/fk/all`.
///
/// # Errors
///
/// [`ApiError`] for a bad reading.
pub fn fk_all(robot: &Robot, params: &Params) -> Result<Solutions, ApiError> {
    let q = params.readings()?;
    let m = &robot.manipulator;
    Ok(match fk::solve_all(m, q) {
        Ok(all) => {
            let solutions: Vec<Solution> = all
                .iter()
                .map(|s| Solution {
                    tcp: s.tcp,
                    q,
                    phi: s.phi,
                    modes: s.modes.iter().map(|m| m.letter()).collect(),
                    branch: s.assembly.name(),
                    scene: scene(m, q, s.tcp, s.phi),
                })
                .collect();
            Solutions::found(solutions, "no assembly exists for these joint angles")
        }
        Err(e) => Solutions::failed(e.status(), e.to_string()),
    })
}
