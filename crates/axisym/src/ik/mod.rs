//! Inverse kinematics: the TCP position (x, y, z) gives the arm angles
//! q1, q2, q3 and the parasitic yaw φ.
//!
//! Once φ is known every arm is an [arm sub-problem](crate::arm). The
//! methods differ in how they find φ; each lives in its own module.
//! [`semi_numerical`] always applies (paper §V-B).

mod method;
pub mod numerical;
pub mod parallel;
pub mod polynomial;
pub mod semi_numerical;
pub mod tcp_at_joint;
pub mod triangular;

pub use method::{solve_with, Method, UnknownMethod};

use crate::arm;
use crate::error::{IkError, ModelError};
use crate::length_equation::{Abc, LinkConstants, LinkEquation};
use crate::model::{Manipulator, WorkingMode};
use crate::singularity::{Singularity, ARM_LINK_SINGULAR, YAW_MERGE_SINGULAR};

/// One solution of the inverse kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkSolution {
    /// Arm angles q1, q2, q3 (rad, wrapped to (−π, π]), in the robot file's arm order.
    pub q: [f64; 3],
    /// Platform yaw φ (rad, wrapped to (−π, π]).
    pub phi: f64,
}

/// Where the yaw search starts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum YawSeed {
    /// Home's branch: the yaw tabulated over the workspace by continuation
    /// from home when the manipulator was built, at the TCP's radius, height
    /// and azimuth; where the table has no entry, the paper's seed
    /// `atan2(y, x) + φ_m` (eq. 13, `φ_m` from home).
    #[default]
    Reference,
    /// A known nearby yaw, e.g. the previous pose's on a path.
    Near(f64),
}

impl YawSeed {
    pub(crate) fn value(self, m: &Manipulator, tcp: [f64; 3]) -> f64 {
        match self {
            YawSeed::Reference => m.table.yaw(tcp).unwrap_or_else(|| m.reference_yaw(tcp)),
            YawSeed::Near(phi) if phi.is_finite() => phi,
            YawSeed::Near(_) => m.reference_yaw(tcp),
        }
    }
}

/// Checks that a TCP is finite.
pub(crate) fn check_finite(tcp: [f64; 3]) -> Result<(), IkError> {
    for (v, coordinate) in tcp.iter().zip(["x", "y", "z"]) {
        if !v.is_finite() {
            return Err(IkError::NonFinite { coordinate });
        }
    }
    Ok(())
}

/// Checks that a TCP is finite and within the crude reach of every
/// independent link: `|P_xy| ≤ a + l` with `|P_xy − TCP_xy| = |Mp_xy|`,
/// and `|p_z − h| ≤ l`. Poses far outside (1e300, say) are out of reach at
/// once, before any formula could overflow.
pub(crate) fn check_tcp(m: &Manipulator, tcp: [f64; 3]) -> Result<(), IkError> {
    check_finite(tcp)?;
    let r = (tcp[0] * tcp[0] + tcp[1] * tcp[1]).sqrt();
    for c in &m.constraints {
        let horizontal = r - c.reach;
        let vertical = (tcp[2] + c.dz).abs() - c.l;
        let shortfall = horizontal.max(vertical);
        if shortfall > 0.0 {
            return Err(IkError::OutOfReach {
                arm: c.arm + 1,
                link: c.link + 1,
                shortfall,
            });
        }
    }
    Ok(())
}

/// The coupled arm's two length equations at one TCP, and the quantities of
/// DESIGN §2 derived from them.
///
/// With `g_j = A_j + B_j sin q + C_j cos q` and `g_k` alike, Cramer's rule
/// gives `sin q = N_s / D`, `cos q = N_c / D`, and `sin² + cos² = 1` the
/// eliminated equation `E(φ) = N_s² + N_c² − D² = 0`: a trigonometric
/// polynomial of degree 4 whose roots are those of eq. (14)/(15) for every
/// combination of working modes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Coupled {
    pub j: LinkEquation,
    pub k: LinkEquation,
}

/// E, dE/dφ and the Cramer quantities at one φ.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CoupledValue {
    pub e: f64,
    pub de: f64,
    pub ns: f64,
    pub nc: f64,
    pub d: f64,
    /// The two links' A, B, C and their φ-derivatives.
    pub j: Abc,
    pub k: Abc,
    pub dj: Abc,
    pub dk: Abc,
}

impl Coupled {
    pub(crate) fn new(constraints: &[LinkConstants; 4], tcp: [f64; 3]) -> Self {
        Coupled {
            j: constraints[0].equation(tcp),
            k: constraints[1].equation(tcp),
        }
    }

    #[inline]
    pub(crate) fn value(&self, cos_phi: f64, sin_phi: f64) -> CoupledValue {
        let j = self.j.at(cos_phi, sin_phi);
        let k = self.k.at(cos_phi, sin_phi);
        let dj = self.j.derivative_at(cos_phi, sin_phi);
        let dk = self.k.derivative_at(cos_phi, sin_phi);
        let ns = k.a * j.c - j.a * k.c;
        let nc = j.a * k.b - k.a * j.b;
        let d = j.b * k.c - k.b * j.c;
        let dns = dk.a * j.c + k.a * dj.c - dj.a * k.c - j.a * dk.c;
        let dnc = dj.a * k.b + j.a * dk.b - dk.a * j.b - k.a * dj.b;
        let dd = dj.b * k.c + j.b * dk.c - dk.b * j.c - k.b * dj.c;
        CoupledValue {
            e: ns * ns + nc * nc - d * d,
            de: 2.0 * (ns * dns + nc * dnc - d * dd),
            ns,
            nc,
            d,
            j,
            k,
            dj,
            dk,
        }
    }

    /// E alone (no derivative), for sampling.
    #[inline]
    pub(crate) fn e(&self, cos_phi: f64, sin_phi: f64) -> f64 {
        let j = self.j.at(cos_phi, sin_phi);
        let k = self.k.at(cos_phi, sin_phi);
        let ns = k.a * j.c - j.a * k.c;
        let nc = j.a * k.b - k.a * j.b;
        let d = j.b * k.c - k.b * j.c;
        ns * ns + nc * nc - d * d
    }

    /// The coupled arm's angle at a root φ: (sin q, cos q) from Cramer's rule,
    /// normalised.
    #[inline]
    pub(crate) fn arm_angle(&self, v: &CoupledValue) -> Option<(f64, f64)> {
        // sqrt rather than hypot: the terms are far from overflow for any
        // finite manipulator, and an infinite TCP fails the closure check.
        let n = (v.ns * v.ns + v.nc * v.nc).sqrt();
        if !(n > 0.0) || v.d == 0.0 {
            return None;
        }
        let sign = v.d.signum();
        Some((sign * v.ns / n, sign * v.nc / n))
    }

    /// Classifies a root: the modes of both links, df/dφ, and the links'
    /// |sin q_d|.
    pub(crate) fn classify(&self, cos_phi: f64, sin_phi: f64, sin_q: f64, cos_q: f64) -> Root {
        classify_abc(
            self.j.at(cos_phi, sin_phi),
            self.k.at(cos_phi, sin_phi),
            self.j.derivative_at(cos_phi, sin_phi),
            self.k.derivative_at(cos_phi, sin_phi),
            sin_q,
            cos_q,
        )
    }
}

/// [`Coupled::classify`] from values already at hand.
#[inline]
pub(crate) fn classify_abc(j: Abc, k: Abc, dj: Abc, dk: Abc, sin_q: f64, cos_q: f64) -> Root {
    let gq_j = j.g_q(sin_q, cos_q);
    let gq_k = k.g_q(sin_q, cos_q);
    let gphi_j = dj.g(sin_q, cos_q);
    let gphi_k = dk.g(sin_q, cos_q);
    // f = q_j − q_k, dq/dφ = −g_φ/g_q (implicit differentiation)
    let slope = -gphi_j / gq_j + gphi_k / gq_k;
    Root {
        modes: [mode_from_gq(gq_j), mode_from_gq(gq_k)],
        sin_qd: [sin_qd(&j, gq_j), sin_qd(&k, gq_k)],
        slope,
    }
}

fn sin_qd(abc: &Abc, g_q: f64) -> f64 {
    let n = abc.two_a_r();
    if n > 0.0 {
        (g_q / n).abs()
    } else {
        0.0
    }
}

fn mode_from_gq(g_q: f64) -> WorkingMode {
    if g_q < 0.0 {
        WorkingMode::Right
    } else {
        WorkingMode::Left
    }
}

/// A root of the coupled arm's equation, classified.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Root {
    pub modes: [WorkingMode; 2],
    pub sin_qd: [f64; 2],
    pub slope: f64,
}

/// The sign of df/dφ at a configuration: home's yaw branch (DESIGN §2).
pub(crate) fn branch_sign(
    constraints: &[LinkConstants; 4],
    tcp: [f64; 3],
    phi: f64,
    q: [f64; 3],
) -> Result<bool, ModelError> {
    let coupled = Coupled::new(constraints, tcp);
    let (s, c) = phi.sin_cos();
    let arm = constraints[0].arm;
    let (sq, cq) = q[arm].sin_cos();
    let root = coupled.classify(c, s, sq, cq);
    if !(root.slope.abs() >= YAW_MERGE_SINGULAR) {
        return Err(ModelError::HomeSingular {
            what: format!(
                "two yaw solutions merge at home (|df/dphi| = {:.2e})",
                root.slope.abs()
            ),
        });
    }
    Ok(root.slope > 0.0)
}

/// How a root of the coupled equation relates to the arm's declared mode and
/// home's branch.
pub(crate) enum Verdict {
    /// On home's branch, in the arm's mode, regular.
    Valid,
    /// On home's branch and in mode, but singular.
    Singular(Singularity),
    /// Another branch or mode.
    Other,
}

pub(crate) fn judge(m: &Manipulator, root: &Root) -> Verdict {
    let mode = m.constraints[0].mode;
    if root.modes != [mode, mode] && root.sin_qd.iter().all(|&s| s >= ARM_LINK_SINGULAR) {
        return Verdict::Other;
    }
    for (n, &s) in root.sin_qd.iter().enumerate() {
        if s < ARM_LINK_SINGULAR {
            let c = &m.constraints[n];
            return Verdict::Singular(Singularity::ArmLinkCollinear {
                arm: c.arm + 1,
                link: c.link + 1,
                sin_qd: s,
            });
        }
    }
    if root.slope.abs() < YAW_MERGE_SINGULAR {
        return Verdict::Singular(Singularity::YawRootsMerge {
            slope: root.slope.abs(),
        });
    }
    if (root.slope > 0.0) == m.branch {
        Verdict::Valid
    } else {
        Verdict::Other
    }
}

/// The arm direction `(cos ψ, sin ψ)`, `ψ = q + θ`, of a link's working mode
/// for its platform joint `p`: eq. (10)–(12) in vector form, without
/// trigonometric calls (`q_m` and `q_d` enter only through their cosines
/// and sines).
#[inline]
pub(crate) fn arm_direction(
    constraint: &LinkConstants,
    p: [f64; 3],
    vertical: f64,
    scale: f64,
) -> Result<(f64, f64), IkError> {
    let r2 = p[0] * p[0] + p[1] * p[1];
    let r = r2.sqrt();
    let (a, l) = (constraint.a, constraint.l);
    let error = |sin_qd: f64| {
        IkError::Singular(Singularity::ArmLinkCollinear {
            arm: constraint.arm + 1,
            link: constraint.link + 1,
            sin_qd,
        })
    };
    if !(r > f64::EPSILON * scale) {
        let c_a = r2 + vertical * vertical + a * a - l * l;
        return Err(if c_a.abs() <= arm::ACOS_ROUNDING * scale * scale {
            error(0.0)
        } else {
            IkError::OutOfReach {
                arm: constraint.arm + 1,
                link: constraint.link + 1,
                shortfall: arm::shortfall_of(a, l, r, vertical).max(f64::MIN_POSITIVE),
            }
        });
    }
    // eq. (12): cos q_d = (r² + a² − l_proj²) / (2 a r), l_proj² from eq. (10)
    let cos_qd = (r2 + vertical * vertical + a * a - l * l) / (2.0 * a * r);
    let cos_qd = if cos_qd.abs() <= 1.0 {
        cos_qd
    } else if cos_qd.abs() <= 1.0 + arm::ACOS_ROUNDING {
        cos_qd.signum()
    } else {
        return Err(IkError::OutOfReach {
            arm: constraint.arm + 1,
            link: constraint.link + 1,
            shortfall: arm::shortfall_of(a, l, r, vertical).max(f64::MIN_POSITIVE),
        });
    };
    let sin_qd = (1.0 - cos_qd * cos_qd).max(0.0).sqrt();
    if sin_qd < ARM_LINK_SINGULAR {
        return Err(error(sin_qd));
    }
    let (cm, sm) = (p[0] / r, p[1] / r);
    // eq. (11): right ψ = q_m − q_d, left ψ = q_m + q_d
    Ok(match constraint.mode {
        WorkingMode::Right => (cm * cos_qd + sm * sin_qd, sm * cos_qd - cm * sin_qd),
        WorkingMode::Left => (cm * cos_qd - sm * sin_qd, sm * cos_qd + cm * sin_qd),
    })
}

/// With φ and the coupled arm's angle known (with their cosines and sines),
/// solves the two other arms (geometric sub-problem, eq. 10–12, in vector
/// form: [`arm_direction`]) in their working modes and checks the assembly
/// (the forward Jacobian's sign, DESIGN §3).
pub(crate) fn complete_at(
    m: &Manipulator,
    tcp: [f64; 3],
    phi: f64,
    cos_phi: f64,
    sin_phi: f64,
    cos_q: f64,
    sin_q: f64,
) -> Result<IkSolution, IkError> {
    // Rows of the forward Jacobian (fk::residuals), from the joints.
    let mut rows = [[0.0; 4]; 4];
    let mut q = [0.0; 3];
    for (row, constraint) in m.constraints.iter().enumerate() {
        let p = constraint.platform_joint(tcp, cos_phi, sin_phi);
        let vertical = tcp[2] + constraint.dz;
        let (cp, sp) = if row < 2 {
            let (ct, st) = (constraint.cos_theta, constraint.sin_theta);
            (cos_q * ct - sin_q * st, sin_q * ct + cos_q * st)
        } else {
            let (cp, sp) = arm_direction(constraint, p, vertical, m.scale)?;
            let (ct, st) = (constraint.cos_theta, constraint.sin_theta);
            // q = ψ − θ
            q[constraint.arm] = arm::wrap((sp * ct - cp * st).atan2(cp * ct + sp * st));
            (cp, sp)
        };
        let d = [p[0] - constraint.a * cp, p[1] - constraint.a * sp, vertical];
        let (rx, ry) = (p[0] - tcp[0], p[1] - tcp[1]);
        let inv_l = 1.0 / constraint.l;
        rows[row] = [
            d[0] * inv_l,
            d[1] * inv_l,
            d[2] * inv_l,
            (d[1] * rx - d[0] * ry) * inv_l / m.scale,
        ];
    }
    q[m.constraints[0].arm] = arm::wrap(sin_q.atan2(cos_q));
    let det = det4(&rows);
    if !(det.abs() >= crate::fk::DIRECT_SINGULAR) {
        return Err(IkError::Singular(Singularity::Direct { det: det.abs() }));
    }
    if (det > 0.0) != m.assembly {
        return Err(IkError::OtherAssembly);
    }
    Ok(IkSolution {
        q,
        phi: arm::wrap(phi),
    })
}

/// Determinant of a 4×4 matrix by 2×2 minors of its first two and last
/// two columns.
#[inline]
pub(crate) fn det4(a: &[[f64; 4]; 4]) -> f64 {
    let s0 = a[0][0] * a[1][1] - a[1][0] * a[0][1];
    let s1 = a[0][0] * a[2][1] - a[2][0] * a[0][1];
    let s2 = a[0][0] * a[3][1] - a[3][0] * a[0][1];
    let s3 = a[1][0] * a[2][1] - a[2][0] * a[1][1];
    let s4 = a[1][0] * a[3][1] - a[3][0] * a[1][1];
    let s5 = a[2][0] * a[3][1] - a[3][0] * a[2][1];
    let c5 = a[2][2] * a[3][3] - a[3][2] * a[2][3];
    let c4 = a[1][2] * a[3][3] - a[3][2] * a[1][3];
    let c3 = a[1][2] * a[2][3] - a[2][2] * a[1][3];
    let c2 = a[0][2] * a[3][3] - a[3][2] * a[0][3];
    let c1 = a[0][2] * a[2][3] - a[2][2] * a[0][3];
    let c0 = a[0][2] * a[1][3] - a[1][2] * a[0][3];
    s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0
}

/// Solves the inverse kinematics of one pose with the semi-numerical method
/// from the reference seed. See [`semi_numerical::solve`] for seeds.
///
/// ```
/// let m = axisym::presets::get("tau-triangular").unwrap();
/// let sol = axisym::ik::solve(&m, [1.0, 0.2, 0.1]).unwrap();
/// assert!(m.max_closure_error(sol.q, [1.0, 0.2, 0.1], sol.phi) < 1e-12);
/// ```
///
/// # Errors
///
/// [`IkError`]: out of reach, singular, or a non-finite input.
pub fn solve(m: &Manipulator, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
    semi_numerical::solve(m, tcp, YawSeed::Reference)
}

/// Inverse kinematics along a path: each pose is seeded with the previous
/// pose's yaw (continuation); after a failed pose the next one starts again
/// from the reference seed. The tracker is the per-call state; the
/// manipulator stays untouched.
///
/// ```
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let mut path = axisym::ik::PathIk::new(&m);
/// for i in 0..10 {
///     let tcp = [0.8 + 0.1 * i as f64, 0.0, 0.0];
///     let sol = path.solve(tcp).unwrap();
///     assert!(m.max_closure_error(sol.q, tcp, sol.phi) < 1e-12);
/// }
/// ```
#[derive(Debug, Clone)]
pub struct PathIk<'m> {
    manipulator: &'m Manipulator,
    previous: Option<f64>,
}

impl<'m> PathIk<'m> {
    /// A tracker that starts from the reference seed.
    pub fn new(manipulator: &'m Manipulator) -> Self {
        PathIk {
            manipulator,
            previous: None,
        }
    }

    /// Solves the next pose of the path.
    ///
    /// # Errors
    ///
    /// As [`solve`]; the next call then restarts from the reference seed.
    pub fn solve(&mut self, tcp: [f64; 3]) -> Result<IkSolution, IkError> {
        let seed = self.previous.map_or(YawSeed::Reference, YawSeed::Near);
        let result = semi_numerical::solve(self.manipulator, tcp, seed);
        self.previous = result.as_ref().ok().map(|s| s.phi);
        result
    }

    /// Forgets the previous pose.
    pub fn reset(&mut self) {
        self.previous = None;
    }
}

/// Test support shared by the methods' unit tests.
#[cfg(test)]
pub(crate) mod test_support {
    use super::{semi_numerical, IkError, IkSolution, YawSeed};
    use crate::arm::wrap;
    use crate::model::Manipulator;

    /// Asserts that `solve` agrees with the semi-numerical method to 1e-12
    /// rad on each preset along the line `start + i · step`, i = 0..=n.
    pub(crate) fn agrees_with_semi_numerical(
        names: &[&str],
        start: [f64; 3],
        step: f64,
        n: usize,
        solve: impl Fn(&Manipulator, [f64; 3], YawSeed) -> Result<IkSolution, IkError>,
    ) {
        for name in names {
            let m = crate::presets::get(name).unwrap();
            for i in 0..=n {
                let tcp = [start[0] + step * i as f64, start[1], start[2]];
                let a = solve(&m, tcp, YawSeed::Reference).unwrap();
                let b = semi_numerical::solve(&m, tcp, YawSeed::Reference).unwrap();
                assert!(wrap(a.phi - b.phi).abs() < 1e-12, "{name} {tcp:?}");
                for k in 0..3 {
                    assert!(wrap(a.q[k] - b.q[k]).abs() < 1e-12, "{name} {tcp:?}");
                }
            }
        }
    }
}
