//! Validation and refinement of the home configuration.

use crate::formulas::arm::{self, ArmRoots};
use crate::formulas::closure::link_error;
use crate::formulas::coupled::{newton, Coupled};
use crate::formulas::length_equation::LinkConstants;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::{HomeSlip, ModelError};
use crate::model::link::WorkingMode;
use crate::model::spec::{HomeConfiguration, ManipulatorSpec, HOME_TOLERANCE};
use alloc::format;

/// Checks that the six link equations close at the given home (to
/// [`HOME_TOLERANCE`] times the scale) with every link in its arm's mode,
/// then solves home's yaw and arm angles to machine precision.
pub(crate) fn solve(
    spec: &ManipulatorSpec,
    constraints: &[LinkConstants; 4],
    scale: f64,
) -> Result<HomeConfiguration, ModelError> {
    let tcp = spec.home.tcp;
    let q = arm_angles(spec, constraints, tcp, spec.home.yaw, scale)
        .map_err(|e| with_slip(spec, constraints, tcp, scale, e))?;
    // Refine the yaw on the eliminated equation, then the angles.
    let coupled = Coupled::new(constraints, tcp);
    let phi = newton(&coupled, spec.home.yaw)
        .filter(|phi| (phi - spec.home.yaw).abs() < 1e-3)
        .unwrap_or(spec.home.yaw);
    let refined = arm_angles(spec, constraints, tcp, phi, scale).unwrap_or(q);
    Ok(HomeConfiguration {
        tcp,
        phi: arm::wrap(phi),
        q: refined,
    })
}

/// [`ModelError::HomeDoesNotClose`] as [`ModelError::HomeSlip`] when one
/// likely slip undone closes home: an arm's other working mode, or the
/// yaw read as degrees (refined as home's yaw is); any other error as is.
fn with_slip(
    spec: &ManipulatorSpec,
    constraints: &[LinkConstants; 4],
    tcp: [f64; 3],
    scale: f64,
    error: ModelError,
) -> ModelError {
    let ModelError::HomeDoesNotClose { arm, link, by } = error else {
        return error;
    };
    let slip = |slip| ModelError::HomeSlip {
        arm,
        link,
        by,
        slip,
    };
    for k in 0..spec.arms.len() {
        let mut flipped = spec.clone();
        let closes = match spec.arms[k].mode {
            WorkingMode::Right => WorkingMode::Left,
            WorkingMode::Left => WorkingMode::Right,
        };
        flipped.arms[k].mode = closes;
        if arm_angles(&flipped, constraints, tcp, spec.home.yaw, scale).is_ok() {
            return slip(HomeSlip::Mode { arm: k + 1, closes });
        }
    }
    let yaw = spec.home.yaw;
    let coupled = Coupled::new(constraints, tcp);
    let phi = newton(&coupled, yaw.to_radians())
        .filter(|phi| (phi - yaw.to_radians()).abs() < 1e-3)
        .unwrap_or(yaw.to_radians());
    if yaw.abs() > 1e-3 && arm_angles(spec, constraints, tcp, phi, scale).is_ok() {
        return slip(HomeSlip::YawInDegrees { yaw });
    }
    error
}

/// The arm angles in the declared working modes at the pose `(tcp, phi)`,
/// each from its arm's constraint link, then checked: every link closes to
/// [`HOME_TOLERANCE`] times the scale and is in its arm's mode.
pub(super) fn arm_angles(
    spec: &ManipulatorSpec,
    constraints: &[LinkConstants; 4],
    tcp: [f64; 3],
    phi: f64,
    scale: f64,
) -> Result<[f64; 3], ModelError> {
    let q = readings(spec, constraints, tcp, phi)?;
    check(spec, q, tcp, phi, scale)?;
    Ok(q)
}

/// The arm angles in the declared working modes at the pose `(tcp, phi)`,
/// each from its arm's constraint link alone (the coupled arm's first), not
/// checked against the other links.
pub(super) fn readings(
    spec: &ManipulatorSpec,
    constraints: &[LinkConstants; 4],
    tcp: [f64; 3],
    phi: f64,
) -> Result<[f64; 3], ModelError> {
    let (s, c) = phi.sin_cos();
    let mut q = [0.0; 3];
    for constraint in [&constraints[0], &constraints[2], &constraints[3]] {
        let arm = &spec.arms[constraint.arm];
        let link = &arm.links[constraint.link];
        let p = constraint.platform_joint(tcp, c, s);
        match arm::geometric(link, p) {
            ArmRoots::Two { right, left } => {
                q[constraint.arm] = match arm.mode {
                    WorkingMode::Right => right,
                    WorkingMode::Left => left,
                }
            }
            ArmRoots::None { shortfall } => {
                return Err(ModelError::HomeDoesNotClose {
                    arm: constraint.arm + 1,
                    link: constraint.link + 1,
                    by: shortfall,
                })
            }
            ArmRoots::Any => {
                return Err(ModelError::HomeSingular {
                    what: format!(
                        "arm {}, link {}: the platform joint is on the axis",
                        constraint.arm + 1,
                        constraint.link + 1
                    ),
                })
            }
        }
    }
    Ok(q)
}

/// Every link closes at `(q, tcp, phi)` and is in its arm's working mode.
fn check(
    spec: &ManipulatorSpec,
    q: [f64; 3],
    tcp: [f64; 3],
    phi: f64,
    scale: f64,
) -> Result<(), ModelError> {
    let (s, c) = phi.sin_cos();
    for (i, arm) in spec.arms.iter().enumerate() {
        for (j, link) in arm.links.iter().enumerate() {
            let by = link_error(link, q[i], tcp, c, s);
            if !(by.abs() <= HOME_TOLERANCE * scale) {
                return Err(ModelError::HomeDoesNotClose {
                    arm: i + 1,
                    link: j + 1,
                    by: by.abs(),
                });
            }
            let [mx, my, mz] = link.p;
            let p = [
                tcp[0] + c * mx - s * my,
                tcp[1] + s * mx + c * my,
                tcp[2] + mz,
            ];
            match arm::mode_of(link, q[i], p) {
                (None, sin_qd) => {
                    return Err(ModelError::HomeSingular {
                        what: format!(
                            "arm {} and link {} are collinear (|sin q_d| = {sin_qd:.2e})",
                            i + 1,
                            j + 1
                        ),
                    })
                }
                (Some(found), _) if found != arm.mode => {
                    return Err(ModelError::HomeModeMismatch {
                        arm: i + 1,
                        link: j + 1,
                        declared: arm.mode,
                        found,
                    })
                }
                _ => {}
            }
        }
    }
    Ok(())
}
