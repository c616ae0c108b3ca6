//! What the page draws of a configuration: the base column, each arm's
//! upper-arm segments (from the axis to every upper-arm joint `U_ij`), the
//! links (`U_ij`–`P_ij`) and the platform (its joints, the TCP, the yaw).

use axisym::Manipulator;
use serde::Serialize;

/// The base column: a vertical cylinder on the common axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Column {
    /// Radius (m): the robot file's `column_radius`, or a tenth of the
    /// smallest upper-arm distance.
    pub radius: f64,
    /// Height of its foot (m).
    pub bottom: f64,
    /// Height of its top (m).
    pub top: f64,
}

/// One link and the upper arm that carries it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinkEnds {
    /// The point of the axis at the joint's height `h` (where the upper arm starts).
    pub axis: [f64; 3],
    /// The upper-arm joint `U_ij` (the elbow).
    pub elbow: [f64; 3],
    /// The platform joint `P_ij`.
    pub platform: [f64; 3],
}

/// The platform.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Platform {
    /// The TCP (m).
    pub tcp: [f64; 3],
    /// The yaw φ (rad).
    pub phi: f64,
    /// Every platform joint `P_ij`, arm by arm, link by link.
    pub joints: Vec<[f64; 3]>,
}

/// Everything drawn of one configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    /// The base column.
    pub column: Column,
    /// Per arm (in the robot file's order), its links.
    pub arms: Vec<Vec<LinkEnds>>,
    /// The platform.
    pub platform: Platform,
}

/// The scene of a configuration (readings `q`, TCP and yaw).
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let h = m.home();
/// let s = axisym_server::scene::scene(&m, h.q, h.tcp, h.phi);
/// assert_eq!(s.arms.iter().map(Vec::len).sum::<usize>(), 6);
/// ```
pub fn scene(m: &Manipulator, q: [f64; 3], tcp: [f64; 3], phi: f64) -> Scene {
    let mut joints = Vec::new();
    let mut smallest_a = f64::INFINITY;
    let (mut low, mut high) = (f64::INFINITY, -f64::INFINITY);
    let arms = m
        .arms()
        .iter()
        .zip(q)
        .map(|(arm, q)| {
            arm.links
                .iter()
                .map(|link| {
                    let elbow = link.upper_joint(q);
                    let platform = link.platform_joint(tcp, phi);
                    joints.push(platform);
                    smallest_a = smallest_a.min(link.a);
                    low = low.min(link.h);
                    high = high.max(link.h);
                    LinkEnds {
                        axis: [0.0, 0.0, link.h],
                        elbow,
                        platform,
                    }
                })
                .collect()
        })
        .collect();
    let scale = m.scale();
    let radius = m
        .spec()
        .limits
        .column_radius
        .filter(|r| *r > 0.0)
        .unwrap_or(0.1 * smallest_a);
    Scene {
        column: Column {
            radius,
            bottom: low.min(tcp[2]) - 0.3 * scale,
            top: high + 0.05 * scale,
        },
        arms,
        platform: Platform { tcp, phi, joints },
    }
}
