//! Random manipulators for the property tests: every clustering, random
//! dimensions, random arm and link order, random θ, built from a random
//! assembled home configuration.

#![allow(dead_code)]

use axisym::{Arm, Home, Link, Manipulator, ManipulatorSpec, WorkingMode};
use std::f64::consts::PI;

/// splitmix64: a small deterministic generator seeded by proptest.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
    pub fn shuffle<T>(&mut self, v: &mut [T]) {
        for i in (1..v.len()).rev() {
            let j = self.below(i + 1);
            v.swap(i, j);
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Clustering {
    /// SCARA-Tau
    C321,
    /// Symmetric SCARA
    C222,
    /// 4/1/1
    C411,
}

pub const CLUSTERINGS: [Clustering; 3] = [Clustering::C321, Clustering::C222, Clustering::C411];

/// A generated manipulator with the configuration it was built from.
pub struct Generated {
    pub manipulator: Manipulator,
    pub q: [f64; 3],
    pub tcp: [f64; 3],
    pub phi: f64,
    pub scale: f64,
}

struct Role {
    mode: WorkingMode,
    /// Number of independent link classes and whether each is a parallelogram.
    classes: Vec<bool>,
}

/// Builds a random manipulator of a clustering at a size `scale` (metres per
/// "unit"), or `None` if the draw is degenerate (a link near an arm–link
/// singularity at home, links of one arm in different modes, or a structure
/// the model rejects).
pub fn random_manipulator(seed: u64, clustering: Clustering, scale: f64) -> Option<Generated> {
    let mut rng = Rng(seed);
    let s = scale;
    let azimuth = rng.range(-PI, PI);
    let radius = rng.range(1.0, 1.4) * s;
    let tcp = [
        radius * azimuth.cos(),
        radius * azimuth.sin(),
        rng.range(-0.3, 0.3) * s,
    ];
    let phi = rng.range(-PI, PI);
    let (sp, cp) = phi.sin_cos();
    let mut roles = match clustering {
        Clustering::C321 => vec![
            Role {
                mode: WorkingMode::Right,
                classes: vec![true, false],
            },
            Role {
                mode: WorkingMode::Left,
                classes: vec![true],
            },
            Role {
                mode: WorkingMode::Right,
                classes: vec![false],
            },
        ],
        Clustering::C222 => vec![
            Role {
                mode: WorkingMode::Left,
                classes: vec![false, false],
            },
            Role {
                mode: WorkingMode::Right,
                classes: vec![true],
            },
            Role {
                mode: WorkingMode::Left,
                classes: vec![true],
            },
        ],
        Clustering::C411 => vec![
            Role {
                mode: WorkingMode::Right,
                classes: vec![true, true],
            },
            Role {
                mode: WorkingMode::Left,
                classes: vec![false],
            },
            Role {
                mode: WorkingMode::Right,
                classes: vec![false],
            },
        ],
    };
    for role in roles.iter_mut() {
        if rng.unit() < 0.5 {
            role.mode = match role.mode {
                WorkingMode::Right => WorkingMode::Left,
                WorkingMode::Left => WorkingMode::Right,
            };
        }
    }
    rng.shuffle(&mut roles);
    let mut arms = Vec::new();
    let mut q = [0.0; 3];
    for (i, role) in roles.iter().enumerate() {
        let sign = if role.mode == WorkingMode::Right {
            1.0
        } else {
            -1.0
        };
        q[i] = azimuth - sign * rng.range(0.7, 1.4);
        let mut links = Vec::new();
        for &parallelogram in &role.classes {
            let a = rng.range(0.7, 1.2) * s;
            let theta = rng.range(-0.3, 0.3);
            let h = rng.range(-0.5, 1.0) * s;
            let r = rng.range(0.08, 0.3) * s;
            let angle = rng.range(-PI, PI);
            let drop = rng.range(0.2, 0.8) * s;
            let p = [r * angle.cos(), r * angle.sin(), h - drop - tcp[2]];
            let mut make = |h: f64, pz: f64| {
                let pf = [
                    tcp[0] + cp * p[0] - sp * p[1],
                    tcp[1] + sp * p[0] + cp * p[1],
                    tcp[2] + pz,
                ];
                let psi = q[i] + theta;
                let u = [a * psi.cos(), a * psi.sin(), h];
                let l = ((pf[0] - u[0]).powi(2) + (pf[1] - u[1]).powi(2) + (pf[2] - u[2]).powi(2))
                    .sqrt();
                // the link's mode at home: right ⇔ cross(U_xy, P_xy) > 0
                let cross = (psi.cos() * pf[1] - psi.sin() * pf[0]) / pf[0].hypot(pf[1]);
                links.push((
                    Link {
                        a,
                        h,
                        l,
                        p: [p[0], p[1], pz],
                        theta,
                    },
                    cross,
                ));
            };
            make(h, p[2]);
            if parallelogram {
                let d = rng.range(0.15, 0.4) * s * if rng.unit() < 0.5 { 1.0 } else { -1.0 };
                make(h + d, p[2] + d);
            }
        }
        for (_, cross) in &links {
            if (*cross > 0.0) != (role.mode == WorkingMode::Right) || cross.abs() < 0.2 {
                return None;
            }
        }
        let mut links: Vec<Link> = links.into_iter().map(|(l, _)| l).collect();
        rng.shuffle(&mut links);
        arms.push(Arm {
            mode: role.mode,
            links,
            offset: 0.0,
        });
    }
    let spec = ManipulatorSpec {
        name: format!("random-{seed:x}"),
        description: String::new(),
        home: Home {
            tcp,
            yaw: phi,
            q: None,
        },
        arms,
        limits: Default::default(),
        drives: Default::default(),
        mass: None,
        stiffness: None,
    };
    let manipulator = Manipulator::new(spec).ok()?;
    Some(Generated {
        manipulator,
        q,
        tcp,
        phi,
        scale: s,
    })
}

pub fn angle_diff(a: f64, b: f64) -> f64 {
    axisym::arm::wrap(a - b).abs()
}

/// Largest |Δ| over the arm angles and the yaw (rad).
pub fn config_diff(q: [f64; 3], phi: f64, q2: [f64; 3], phi2: f64) -> f64 {
    (0..3)
        .map(|i| angle_diff(q[i], q2[i]))
        .fold(angle_diff(phi, phi2), f64::max)
}

/// Whether `tcp` is reached from home along a straight line of solvable
/// poses (32 steps, path continuation): the pose is in home's connected
/// region of the workspace, where the branch invariants identify home's
/// branch.
pub fn connected(m: &Manipulator, tcp: [f64; 3]) -> bool {
    let home = m.home().tcp;
    let mut path = axisym::ik::PathIk::new(m);
    (0..=32).all(|k| {
        let t = k as f64 / 32.0;
        let p = [
            home[0] + t * (tcp[0] - home[0]),
            home[1] + t * (tcp[1] - home[1]),
            home[2] + t * (tcp[2] - home[2]),
        ];
        path.solve(p).is_ok()
    })
}

/// The special geometries of the paper's analytical IK methods (§V-C, §V-D).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Special {
    /// The TCP has the horizontal position of a coupled-arm platform joint.
    TcpAtJoint,
    /// The coupled arm's two independent links are parallel.
    Parallel,
    /// The coupled arm's two upper-arm joints share their horizontal position.
    Triangular,
}

pub const SPECIALS: [Special; 3] = [Special::TcpAtJoint, Special::Parallel, Special::Triangular];

/// A random manipulator of a clustering with a special geometry: one drawn
/// by [`random_manipulator`], whose coupled arm is then reshaped at its home
/// configuration (the links' lengths recomputed so that home still closes):
///
/// * `TcpAtJoint`: the first independent link's platform joint (its whole
///   class, parallelogram partner included) moved to `Mp_xy = 0`;
/// * `Parallel`: the second link's class made parallel to the first: same
///   drop `Mp_z − h`, platform joint offset equal to the upper-arm joints'
///   offset turned into the platform frame at home;
/// * `Triangular`: the second link's class given the first's `a` and `θ`.
///
/// `None` if the draw is degenerate or the reshaped manipulator is rejected
/// (e.g. a link no longer in its arm's mode at home).
pub fn random_special(
    seed: u64,
    clustering: Clustering,
    special: Special,
    scale: f64,
) -> Option<Generated> {
    let g = random_manipulator(seed, clustering, scale)?;
    let m = &g.manipulator;
    let arm = m.structure().coupled_arm();
    let [j, k] = m.structure().coupled_links();
    let class_of = |link: usize| -> Vec<usize> {
        m.structure()
            .parallelograms()
            .into_iter()
            .find(|(a, links)| *a == arm && links.contains(&link))
            .map_or(vec![link], |(_, links)| links)
    };
    let mut spec = m.spec().clone();
    spec.name = format!("{}-{special:?}", spec.name);
    let links = &mut spec.arms[arm].links;
    let first = links[j];
    let q = g.q[arm];
    let (sp, cp) = g.phi.sin_cos();
    match special {
        Special::TcpAtJoint => {
            for n in class_of(j) {
                links[n].p[0] = 0.0;
                links[n].p[1] = 0.0;
            }
        }
        Special::Parallel => {
            // R(φ)·(Mp_k − Mp_j) = R(q)·(u_k − u_j) at home
            let upper = |l: &Link| [l.a * l.theta.cos(), l.a * l.theta.sin()];
            let uj = upper(&first);
            let drop = first.p[2] - first.h;
            let (sd, cd) = (q - g.phi).sin_cos();
            for n in class_of(k) {
                let uk = upper(&links[n]);
                let du = [uk[0] - uj[0], uk[1] - uj[1]];
                links[n].p[0] = first.p[0] + cd * du[0] - sd * du[1];
                links[n].p[1] = first.p[1] + sd * du[0] + cd * du[1];
                links[n].p[2] = links[n].h + drop;
            }
        }
        Special::Triangular => {
            for n in class_of(k) {
                links[n].a = first.a;
                links[n].theta = first.theta;
            }
        }
    }
    // every link of the coupled arm closes at home again
    for link in links.iter_mut() {
        let [mx, my, mz] = link.p;
        let p = [
            g.tcp[0] + cp * mx - sp * my,
            g.tcp[1] + sp * mx + cp * my,
            g.tcp[2] + mz,
        ];
        let psi = q + link.theta;
        let u = [link.a * psi.cos(), link.a * psi.sin(), link.h];
        link.l = ((p[0] - u[0]).powi(2) + (p[1] - u[1]).powi(2) + (p[2] - u[2]).powi(2)).sqrt();
        // well away from an arm–link singularity at home, as random_manipulator
        let cross = (psi.cos() * p[1] - psi.sin() * p[0]) / p[0].hypot(p[1]);
        if cross.abs() < 0.2 {
            return None;
        }
    }
    if special == Special::Parallel {
        let (a, b) = (&links[j], &links[k]);
        let du = (a.a * a.theta.cos() - b.a * b.theta.cos())
            .hypot(a.a * a.theta.sin() - b.a * b.theta.sin());
        if du < 0.1 * scale {
            return None;
        }
    }
    let manipulator = Manipulator::new(spec).ok()?;
    Some(Generated { manipulator, ..g })
}

/// The platform joint of `link` in F at a TCP and yaw, eq. (3).
pub fn platform_joint(link: &Link, tcp: [f64; 3], phi: f64) -> [f64; 3] {
    let (sp, cp) = phi.sin_cos();
    [
        tcp[0] + cp * link.p[0] - sp * link.p[1],
        tcp[1] + sp * link.p[0] + cp * link.p[1],
        tcp[2] + link.p[2],
    ]
}

/// The paper's `f(φ) = q_j(φ) − q_k(φ)` of eq. (14)/(15) for the coupled
/// arm's two independent links in the given working modes, from the
/// geometric sub-problem (eq. 11–12): an independent reference for the
/// solvers. `None` where a link cannot reach.
pub fn paper_f_in(
    m: &Manipulator,
    tcp: [f64; 3],
    phi: f64,
    modes: [WorkingMode; 2],
) -> Option<f64> {
    let s = m.structure();
    let arm = &m.arms()[s.coupled_arm()];
    let [j, k] = s.coupled_links();
    let q_of = |link: &Link, mode| {
        axisym::arm::geometric(link, platform_joint(link, tcp, phi)).angle(mode)
    };
    Some(axisym::arm::wrap(
        q_of(&arm.links[j], modes[0])? - q_of(&arm.links[k], modes[1])?,
    ))
}

/// [`paper_f_in`] in the coupled arm's declared working mode.
pub fn paper_f(m: &Manipulator, tcp: [f64; 3], phi: f64) -> Option<f64> {
    let mode = m.arms()[m.structure().coupled_arm()].mode;
    paper_f_in(m, tcp, phi, [mode, mode])
}
