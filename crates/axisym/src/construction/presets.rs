//! Built-in manipulators: one of every variant the paper shows in Fig. 1.
//!
//! The paper gives no dimensions. These geometries are this project's own,
//! at the paper's scale: upper-arm joints about a metre from the axis, links
//! of about a metre, and a TCP that travels radially from about 0.5 m to about
//! 2 m at y = z = 0 (paper Fig. 5). The TCP sits in the centre of the
//! platform between the four parallelogram joints (paper §VI).
//!
//! The joint positions were chosen by a random search over each variant's
//! free parameters (home arm angles, platform joint positions, upper-arm
//! distances) that maximised the worst of three conditioning measures over
//! the radial sweep 0.45–2.05 m at z = −0.2, 0, 0.2 m (0.6–1.9 m for the
//! Quadrilateral and original SCARA-Tau): the arm–link angle |sin q_d|, the
//! yaw-root slope |df/dφ| and the forward Jacobian's determinant. So no
//! preset meets a singularity on the paper's sweep.
//!
//! The two Quadrilateral presets were then re-derived with
//! [`crate::design`]: from that layout, the joints of the links outside the
//! parallelograms (`symmetric-quadrilateral`: arm 3, keeping the TCP above
//! P31; `tau-quadrilateral`: the third link of arm 1 and the link of arm 3)
//! were moved for the least span of the parasitic yaw on the sweep
//! x = 0.5..2.0 m at y = z = 0, with the condition number at most 80 there.
//! So the presets tell the paper's story (§VI, Fig. 5): the Parallel
//! variants have the largest yaw variation, the Quadrilateral ones the
//! least. `cargo run --release -p axisym --example derive_presets`
//! regenerates those joint lines (rounded to 0.1 mm and 1e-4 rad) and checks
//! the ordering.
//!
//! Each preset is designed from an assembled home configuration: the upper-arm
//! joints (`a`, `h`, `θ`), the platform joints (`Mp`), the home TCP, yaw and
//! arm angles are chosen, and every link length is the distance between its
//! joints there, so home closes exactly and parallelograms have equal lengths
//! by construction.

use alloc::string::ToString;

use crate::manipulator::Manipulator;
use crate::model::link::{Link, WorkingMode};
use crate::model::spec::{Arm, Home, ManipulatorSpec};

const DEG: f64 = core::f64::consts::PI / 180.0;

/// An upper-arm joint and a platform joint; the link length follows from home.
struct Joint {
    a: f64,
    h: f64,
    theta: f64,
    p: [f64; 3],
    /// Make this link parallel to link `n` (from 0) of the same arm: its
    /// platform joint is placed so that the two links are parallel at home
    /// (and therefore everywhere): the original SCARA-Tau and the Parallel
    /// Symmetric SCARA.
    parallel_to: Option<usize>,
}

/// Drop of every link from its upper-arm joint to its platform joint.
const DROP: f64 = 0.6;

/// A link from the upper-arm joint at (a, h) to the platform joint (x, y) at
/// height `h − DROP` in M.
const fn j(a: f64, h: f64, x: f64, y: f64) -> Joint {
    Joint {
        a,
        h,
        theta: 0.0,
        p: [x, y, h - DROP],
        parallel_to: None,
    }
}

/// A link from the upper-arm joint at (a, h, θ) to the platform joint
/// (x, y) at height `h − DROP` in M: the layouts found by the design module.
const fn jt(a: f64, h: f64, theta: f64, x: f64, y: f64) -> Joint {
    Joint {
        a,
        h,
        theta,
        p: [x, y, h - DROP],
        parallel_to: None,
    }
}

/// A link at (a, h) parallel to link `n` of the same arm.
const fn parallel(a: f64, h: f64, n: usize) -> Joint {
    Joint {
        a,
        h,
        theta: 0.0,
        p: [0.0, 0.0, h - DROP],
        parallel_to: Some(n),
    }
}

struct Design {
    name: &'static str,
    description: &'static str,
    tcp: [f64; 3],
    yaw: f64,
    /// Home arm angles (degrees).
    q: [f64; 3],
    arms: [(WorkingMode, &'static [Joint]); 3],
}

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use WorkingMode::{Left, Right};

const HOME: [f64; 3] = [1.2, 0.0, 0.0];

static DESIGNS: &[Design] = &[
    Design {
        name: "tau-triangular",
        description: "Triangular SCARA-Tau (3/2/1, paper Fig. 1a): the upper-arm joints of the cluster \
                      of three are collinear, so the cluster projects to a triangle. Dimensions are \
                      axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-66.8, 81.2, 62.2],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.179), j(1.0, 0.2, 0.0, -0.179), j(1.0, 0.1, -0.083, 0.282)]),
            (Left, &[j(1.0, 0.3, 0.0, 0.179), j(1.0, 0.5, 0.0, 0.179)]),
            (Left, &[j(1.0, 0.6, -0.17, -0.103)]),
        ],
    },
    Design {
        name: "tau-quadrilateral",
        description: "Quadrilateral SCARA-Tau (3/2/1, paper Fig. 1b): the third link of the cluster of \
                      three has its upper-arm joint elsewhere, so the cluster projects to a quadrilateral; \
                      its joints were chosen by axisym's design module for the least yaw span on the \
                      radial sweep 0.5-2.0 m. Dimensions are axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-71.2, 94.3, 68.9],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.123), j(1.0, 0.2, 0.0, -0.123), jt(0.9462, 0.1, -0.0909, -0.2390, 0.1819)]),
            (Left, &[j(1.0, 0.3, 0.0, 0.123), j(1.0, 0.5, 0.0, 0.123)]),
            (Left, &[jt(1.0917, 0.6, -0.2431, -0.3275, 0.0252)]),
        ],
    },
    Design {
        name: "tau-parallel",
        description: "The original SCARA-Tau (3/2/1): the three links of the cluster of three are \
                      parallel. Dimensions are axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-80.2, 60.8, -57.2],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.18), j(1.0, 0.2, 0.0, -0.18), parallel(0.6, 0.1, 0)]),
            (Left, &[j(1.0, 0.3, 0.0, 0.18), j(1.0, 0.5, 0.0, 0.18)]),
            (Right, &[j(1.0, 0.6, -0.14, 0.166)]),
        ],
    },
    Design {
        name: "symmetric-parallel",
        description: "Parallel Symmetric SCARA (2/2/2, paper Fig. 1c): the two links of the arm without \
                      a parallelogram are parallel. Dimensions are axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-67.7, 74.2, 74.7],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.129), j(1.0, 0.2, 0.0, -0.129)]),
            (Left, &[j(1.0, 0.3, 0.0, 0.129), j(1.0, 0.5, 0.0, 0.129)]),
            (Left, &[j(1.0, 0.6, -0.21, -0.216), parallel(0.63, 0.8, 0)]),
        ],
    },
    Design {
        name: "symmetric-quadrilateral",
        description: "Quadrilateral Symmetric SCARA (2/2/2, paper Fig. 1d): the links of the arm without \
                      a parallelogram project to a quadrilateral, and the TCP has the horizontal \
                      position of the joint P31 (paper Fig. 5b); the joints of arm 3 were chosen by axisym's \
                      design module for the least yaw span on the radial sweep 0.5-2.0 m. Dimensions are \
                      axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-74.1, 76.3, -75.3],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.121), j(1.0, 0.2, 0.0, -0.121)]),
            (Left, &[j(1.0, 0.3, 0.0, 0.121), j(1.0, 0.5, 0.0, 0.121)]),
            (Right, &[jt(1.0074, 0.6, 0.2478, 0.0, 0.0), jt(1.2531, 0.8, 0.1197, 0.0682, -0.6163)]),
        ],
    },
    Design {
        name: "symmetric-triangular",
        description: "Triangular Symmetric SCARA (2/2/2): the upper-arm joints of the arm without a \
                      parallelogram are collinear, so its links project to a triangle. Dimensions are \
                      axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-74.1, 76.3, -75.3],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.121), j(1.0, 0.2, 0.0, -0.121)]),
            (Left, &[j(1.0, 0.3, 0.0, 0.121), j(1.0, 0.5, 0.0, 0.121)]),
            (Right, &[j(1.0, 0.6, 0.053, 0.072), j(1.0, 0.8, 0.257, -0.266)]),
        ],
    },
    Design {
        name: "triangular-411-a",
        description: "Triangular 4/1/1 (paper Fig. 1e): the lowest arm carries both parallelograms, \
                      their upper-arm joints collinear. Dimensions are axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [-74.1, 76.3, -75.3],
        arms: [
            (Right, &[j(1.0, 0.0, 0.0, -0.121), j(1.0, 0.2, 0.0, -0.121), j(1.0, 0.1, 0.0, 0.121), j(1.0, 0.3, 0.0, 0.121)]),
            (Left, &[j(1.0, 0.4, 0.053, 0.072)]),
            (Right, &[j(1.0, 0.6, 0.257, -0.266)]),
        ],
    },
    Design {
        name: "triangular-411-b",
        description: "Triangular 4/1/1 (paper Fig. 1f): the middle arm carries both parallelograms, \
                      their upper-arm joints collinear, on a wider platform than triangular-411-a. Dimensions are axisym's own.",
        tcp: HOME,
        yaw: 0.0,
        q: [76.3, -74.1, -75.3],
        arms: [
            (Left, &[j(1.0, 0.4, 0.053, 0.108)]),
            (Right, &[j(1.0, 0.0, 0.0, -0.182), j(1.0, 0.2, 0.0, -0.182), j(1.0, 0.1, 0.0, 0.182), j(1.0, 0.3, 0.0, 0.182)]),
            (Right, &[j(1.0, 0.6, 0.257, -0.398)]),
        ],
    },
];

/// The names of the built-in manipulators.
///
/// ```
/// assert!(axisym::presets::names().any(|n| n == "tau-triangular"));
/// ```
pub fn names() -> impl Iterator<Item = &'static str> {
    DESIGNS.iter().map(|d| d.name)
}

/// The one-line description of a preset.
pub fn description(name: &str) -> Option<&'static str> {
    DESIGNS
        .iter()
        .find(|d| d.name == name)
        .map(|d| d.description)
}

/// A preset's description as plain data (what `axisym presets NAME` prints).
///
/// ```
/// let spec = axisym::presets::spec("tau-triangular").unwrap();
/// assert_eq!(spec.arms.len(), 3);
/// ```
pub fn spec(name: &str) -> Option<ManipulatorSpec> {
    let d = DESIGNS.iter().find(|d| d.name == name)?;
    Some(build(d.name, d.description, d.tcp, d.yaw, d.q, &d.arms))
}

fn build(
    name: &str,
    description: &str,
    tcp: [f64; 3],
    yaw: f64,
    q: [f64; 3],
    design_arms: &[(WorkingMode, &[Joint])],
) -> ManipulatorSpec {
    let (s, c) = yaw.sin_cos();
    let upper = |q: f64, jt: &Joint| {
        let psi = q * DEG + jt.theta;
        [jt.a * psi.cos(), jt.a * psi.sin(), jt.h]
    };
    let arms = design_arms
        .iter()
        .enumerate()
        .map(|(i, (mode, joints))| Arm {
            mode: *mode,
            offset: 0.0,
            links: joints
                .iter()
                .map(|jt| {
                    let mut mp = jt.p;
                    if let Some(n) = jt.parallel_to {
                        // P_this − P_n = U_this − U_n at home, in M.
                        let (un, ut) = (upper(q[i], &joints[n]), upper(q[i], jt));
                        let d = [ut[0] - un[0], ut[1] - un[1]];
                        mp[0] = joints[n].p[0] + c * d[0] + s * d[1];
                        mp[1] = joints[n].p[1] - s * d[0] + c * d[1];
                    }
                    let [mx, my, mz] = mp;
                    let p = [
                        tcp[0] + c * mx - s * my,
                        tcp[1] + s * mx + c * my,
                        tcp[2] + mz,
                    ];
                    let u = upper(q[i], jt);
                    let l = ((p[0] - u[0]).powi(2) + (p[1] - u[1]).powi(2) + (p[2] - u[2]).powi(2))
                        .sqrt();
                    Link {
                        a: jt.a,
                        h: jt.h,
                        l,
                        p: mp,
                        theta: jt.theta,
                    }
                })
                .collect(),
        })
        .collect();
    ManipulatorSpec {
        name: name.to_string(),
        description: description.to_string(),
        home: Home { tcp, yaw, q: None },
        arms,
        limits: Default::default(),
        drives: Default::default(),
        mass: None,
        stiffness: None,
    }
}

/// A built-in manipulator, validated.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// assert_eq!(m.name(), "tau-triangular");
/// assert!(axisym::presets::get("no-such-robot").is_none());
/// ```
pub fn get(name: &str) -> Option<Manipulator> {
    spec(name).and_then(|s| Manipulator::new(s).ok())
}
