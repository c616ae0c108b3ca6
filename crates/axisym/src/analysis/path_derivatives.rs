//! The arm angles and the yaw along a TCP path, to second order: `q'(s)`,
//! `φ'(s)`, `q''(s)`, `φ''(s)` from the path's `p'(s)`, `p''(s)`, exactly
//! (implicit differentiation of the length equations, no finite
//! differences). The motion planner (`axisym::motion`) needs them: with a
//! time law `s(t)`, `q̇ = q' ṡ` and `q̈ = q' s̈ + q'' ṡ²`.
//!
//! Row `k` of the four independent length equations (eq. 6) is
//! `r_k = (|d_k|² − l_k²)/(2 l_k) = 0` with
//!
//! ```text
//! d_k = p + Rz(φ)·m_k − [a cos ψ, a sin ψ, −dz],   ψ = q_i + θ_k
//! ```
//!
//! (`m_k` the platform joint in the tool frame, `dz` the height term).
//! Along the path `r_k(s) = 0` for every s, so both of its derivatives vanish:
//!
//! ```text
//! r_k'  = d_k·d_k'/l_k = 0                                           (P1)
//! r_k'' = (|d_k'|² + d_k·d_k'')/l_k = 0                              (P2)
//! d_k'  = p' + ∂_φd φ' + ∂_ψd q_i'
//! d_k'' = p'' + ∂_φd φ'' + ∂_ψd q_i'' + ∂²_φd φ'² + ∂²_ψd q_i'²
//! ∂_φd  = [−r_y, r_x, 0]        ∂²_φd = [−r_x, −r_y, 0]     (r = Rz(φ)·m_k)
//! ∂_ψd  = [a sin ψ, −a cos ψ, 0]  ∂²_ψd = [a cos ψ, a sin ψ, 0]
//! ```
//!
//! (P1) is `C·(q', φ') = −A_xyz·p'` and (P2) is
//! `C·(q'', φ'') = −A_xyz·p'' − w` with the matrices of
//! [`super::jacobian`] (`C = [B | A_φ]`) and
//! `w_k = (|d_k'|² + d_k·(∂²_φd φ'² + ∂²_ψd q_i'²))/l_k`, the part of
//! `r_k''` that does not involve the second derivatives of the unknowns.
//! One LU factorisation of `C` serves both.

use super::configuration::{AnalysisError, Configuration};
use super::differentials::differentials;
use super::jacobian::ik_from;
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::solution::PoseTrig;
use nalgebra::{Matrix3, Matrix4, Vector4};

/// `q`, `φ` and their first two derivatives along a path, at one point.
///
/// ```
/// use axisym::analysis::{path_derivatives, Configuration};
/// let m = axisym::presets::get("tau-quadrilateral").unwrap();
/// // a circle of radius 0.2 m in the plane z = 0, parametrised by arc length
/// let p = |s: f64| [1.2 + 0.2 * (s / 0.2).cos(), 0.2 * (s / 0.2).sin(), 0.0];
/// let (s, h) = (0.3, 1e-4);
/// let tcp = p(s);
/// let c = Configuration::new(tcp, axisym::ik::solve(&m, tcp).unwrap());
/// let dp = [-(s / 0.2).sin(), (s / 0.2).cos(), 0.0];
/// let ddp = [-(s / 0.2).cos() / 0.2, -(s / 0.2).sin() / 0.2, 0.0];
/// let d = path_derivatives(&m, &c, dp, ddp).unwrap();
/// // against central differences of the IK
/// let q = |s: f64| axisym::ik::solve(&m, p(s)).unwrap().q;
/// let (qm, q0, qp) = (q(s - h), q(s), q(s + h));
/// for i in 0..3 {
///     assert!((d.dq[i] - (qp[i] - qm[i]) / (2.0 * h)).abs() < 1e-6);
///     assert!((d.ddq[i] - (qp[i] - 2.0 * q0[i] + qm[i]) / (h * h)).abs() < 1e-3);
/// }
/// # Ok::<(), axisym::analysis::AnalysisError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathDerivatives {
    /// `dq/ds` (rad per unit of s).
    pub dq: [f64; 3],
    /// `dφ/ds`.
    pub dphi: f64,
    /// `d²q/ds²`.
    pub ddq: [f64; 3],
    /// `d²φ/ds²`.
    pub ddphi: f64,
    /// The IK Jacobian `∂q/∂(x, y, z)` there (rad/m).
    pub dq_dx: Matrix3<f64>,
}

impl PathDerivatives {
    /// A cheap upper bound of the condition number of the IK Jacobian:
    /// `‖J‖_F ‖J⁻¹‖_F`, which lies between `κ₂` and `3 κ₂`; infinite when
    /// `J` is not invertible.
    ///
    /// ```
    /// use axisym::analysis::{jacobian, merit::Conditioning, path_derivatives, Configuration};
    /// let m = axisym::presets::get("tau-triangular").unwrap();
    /// let c = Configuration::from(m.home());
    /// let d = path_derivatives(&m, &c, [1.0, 0.0, 0.0], [0.0; 3]).unwrap();
    /// let k2 = Conditioning::of(&jacobian::ik_jacobian(&m, &c).unwrap()).unwrap().condition;
    /// assert!(d.condition_bound() >= k2 && d.condition_bound() <= 3.0 * k2);
    /// ```
    pub fn condition_bound(&self) -> f64 {
        match self.dq_dx.try_inverse() {
            Some(inv) => {
                let k = self.dq_dx.norm() * inv.norm();
                if k.is_finite() {
                    k
                } else {
                    f64::INFINITY
                }
            }
            None => f64::INFINITY,
        }
    }
}

/// `q'`, `φ'`, `q''`, `φ''` at a closed configuration of a path whose TCP
/// has derivatives `dp = p'(s)` and `ddp = p''(s)` there: the four
/// independent length equations `r_k = (|d_k|² − l_k²)/(2 l_k) = 0`
/// differentiated once and twice along the path,
/// `C·(q', φ') = −A_xyz·p'` (P1) and `C·(q'', φ'') = −A_xyz·p'' − w` (P2),
/// with `C = [B | A_φ]` of [`super::jacobian`] and `w_k` the part of `r_k''`
/// without the second derivatives, `(|d_k'|² + d_k·(∂²_φd φ'² +
/// ∂²_ψd q_i'²))/l_k`; one LU factorisation of `C` serves both.
///
/// # Errors
///
/// As [`super::jacobian::ik_jacobian`]: a non-finite input, or an inverse
/// singularity (where `q'` does not exist).
pub fn path_derivatives(
    m: &Manipulator,
    c: &Configuration,
    dp: [f64; 3],
    ddp: [f64; 3],
) -> Result<PathDerivatives, AnalysisError> {
    along(m, c, None, dp, ddp, true)
}

/// Solves `C·u = r` for `C = [B | A_φ]`, given by its rows: `b[row]`, the
/// row's one `B` entry (in its link's arm's column), and `f[row]`, its
/// `A_φ` entry. The rows are the coupled arm's two links, then one link of
/// each other arm, so the first two rows are a 2×2 system in
/// `(u_coupled, φ)`, and each of the other two rows then gives its arm's `u`.
/// Where the rows are not in that order, LU.
enum Solver {
    Structured {
        arms: [usize; 3],
        /// `[b0, f0, b1, f1]` of the coupled rows and `1/det`.
        coupled: [f64; 4],
        inv_det: f64,
        /// `(1/b, f)` of rows 2 and 3.
        single: [(f64, f64); 2],
    },
    Lu(nalgebra::LU<f64, nalgebra::U4, nalgebra::U4>),
}

impl Solver {
    fn new(m: &Manipulator, b: &[f64; 4], f: &[f64; 4]) -> Solver {
        let k = &m.constraints;
        let arms = [k[0].arm, k[2].arm, k[3].arm];
        if k[1].arm == arms[0] && arms[0] != arms[1] && arms[0] != arms[2] && arms[1] != arms[2] {
            Solver::Structured {
                arms,
                coupled: [b[0], f[0], b[1], f[1]],
                inv_det: 1.0 / (b[0] * f[1] - b[1] * f[0]),
                single: [(1.0 / b[2], f[2]), (1.0 / b[3], f[3])],
            }
        } else {
            let mut c = Matrix4::zeros();
            for (row, link) in k.iter().enumerate() {
                c[(row, link.arm)] = b[row];
                c[(row, 3)] = f[row];
            }
            Solver::Lu(c.lu())
        }
    }

    /// `u` (arms in the robot file's order, then φ), or `None` where `C` is
    /// singular.
    #[inline]
    fn solve(&self, r: [f64; 4]) -> Option<[f64; 4]> {
        let u = match self {
            Solver::Structured {
                arms,
                coupled: [b0, f0, b1, f1],
                inv_det,
                single,
            } => {
                let coupled = (r[0] * f1 - r[1] * f0) * inv_det;
                let phi = (b0 * r[1] - b1 * r[0]) * inv_det;
                let mut u = [0.0; 4];
                u[arms[0]] = coupled;
                u[arms[1]] = (r[2] - single[0].1 * phi) * single[0].0;
                u[arms[2]] = (r[3] - single[1].1 * phi) * single[1].0;
                u[3] = phi;
                u
            }
            Solver::Lu(lu) => {
                let u = lu.solve(&Vector4::from(r))?;
                [u[0], u[1], u[2], u[3]]
            }
        };
        u.iter().all(|v| v.is_finite()).then_some(u)
    }
}

/// `−A_xyz·v`, row by row.
#[inline]
fn minus_a_xyz(a_xyz: &[[f64; 3]; 4], v: [f64; 3]) -> [f64; 4] {
    core::array::from_fn(|row| {
        let a = &a_xyz[row];
        -(a[0] * v[0] + a[1] * v[1] + a[2] * v[2])
    })
}

/// [`path_derivatives`], with the IK Jacobian `dq_dx` only when asked for
/// (zero otherwise: the motion planner's samples need no condition bound).
/// One pass over the links gives `C`, `A_xyz` and what (P2) needs of each
/// link, each sine and cosine computed once, or taken from `trig` (the
/// solver's own, for the pose `c`).
pub(crate) fn along(
    m: &Manipulator,
    c: &Configuration,
    trig: Option<&PoseTrig>,
    dp: [f64; 3],
    ddp: [f64; 3],
    with_jacobian: bool,
) -> Result<PathDerivatives, AnalysisError> {
    c.check()?;
    if !dp.iter().chain(ddp.iter()).all(|v| v.is_finite()) {
        return Err(AnalysisError::NonFinite {
            what: "path derivative",
        });
    }
    // The singular case goes through `ik_from` for its diagnosis (which arm,
    // or merging yaw roots); the regular one needs no SVD.
    let singular = || match ik_from(m, c, &differentials(m, c), 0.0) {
        Err(e) => e,
        Ok(_) => AnalysisError::NonFinite {
            what: "path derivative",
        },
    };
    let (s, co) = match trig {
        Some(t) => (t.phi[1], t.phi[0]),
        None => c.phi.sin_cos(),
    };
    // per link: r = Rz(φ)·m (x, y), a sin ψ, a cos ψ, d = P − U; its rows
    // of A_xyz, of A_φ (`f`) and of B (`b`)
    let mut link = [[0.0_f64; 6]; 4];
    let mut a_xyz = [[0.0_f64; 3]; 4];
    let mut f = [0.0_f64; 4];
    let mut b = [0.0_f64; 4];
    let mut inv_ls = [0.0_f64; 4];
    for (row, k) in m.constraints.iter().enumerate() {
        let [mx, my, _] = k.m;
        let rx = co * mx - s * my;
        let ry = s * mx + co * my;
        let (sp, cp) = match trig {
            Some(t) => (t.psi[row][1], t.psi[row][0]),
            None => (c.q[k.arm] + k.theta).sin_cos(),
        };
        let (asp, acp) = (k.a * sp, k.a * cp);
        let d = [c.tcp[0] + rx - acp, c.tcp[1] + ry - asp, c.tcp[2] + k.dz];
        let inv_l = 1.0 / k.l;
        a_xyz[row] = [d[0] * inv_l, d[1] * inv_l, d[2] * inv_l];
        // ∂r/∂φ = d·[−r_y, r_x, 0]/l, ∂r/∂ψ = d·[a sin ψ, −a cos ψ, 0]/l
        f[row] = (d[0] * -ry + d[1] * rx) * inv_l;
        b[row] = (d[0] * asp - d[1] * acp) * inv_l;
        inv_ls[row] = inv_l;
        link[row] = [rx, ry, asp, acp, d[0], d[1]];
    }
    let solver = Solver::new(m, &b, &f);
    let u1 = solver.solve(minus_a_xyz(&a_xyz, dp)).ok_or_else(singular)?;
    let dq = [u1[0], u1[1], u1[2]];
    let dphi = u1[3];
    let dq_dx = if with_jacobian {
        let mut j = Matrix3::zeros();
        for col in 0..3 {
            let rhs = core::array::from_fn(|row| -a_xyz[row][col]);
            let u = solver.solve(rhs).ok_or_else(singular)?;
            for row in 0..3 {
                j[(row, col)] = u[row];
            }
        }
        j
    } else {
        Matrix3::zeros()
    };
    // −A_xyz·p'' − w of (P2), w link by link
    let mut second = minus_a_xyz(&a_xyz, ddp);
    let phi2 = dphi * dphi;
    for (row, k) in m.constraints.iter().enumerate() {
        let [rx, ry, asp, acp, d0, d1] = link[row];
        let qi = dq[k.arm];
        let v = [
            dp[0] - ry * dphi + asp * qi,
            dp[1] + rx * dphi - acp * qi,
            dp[2],
        ];
        let q2 = qi * qi;
        let dd = [-rx * phi2 + acp * q2, -ry * phi2 + asp * q2];
        let norm2 = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
        second[row] -= (norm2 + d0 * dd[0] + d1 * dd[1]) * inv_ls[row];
    }
    let u2 = solver.solve(second).ok_or_else(singular)?;
    let out = PathDerivatives {
        dq,
        dphi,
        ddq: [u2[0], u2[1], u2[2]],
        ddphi: u2[3],
        dq_dx,
    };
    // the solves' results are finite (or they failed); the Jacobian's too
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::Uniform;

    /// With the solver's sines and cosines (the SIMD lanes'), the
    /// derivatives are those computed from the angles, to rounding.
    #[test]
    fn derivatives_from_the_solvers_trig_match() {
        let mut checked = 0;
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let h = m.home();
            let tcps = [h.tcp; 4];
            let dp = [0.6, -0.7, 0.2];
            let ddp = [1.5, 0.4, -2.0];
            for (sol, trig) in crate::ik::lanes::try4_near_with_trig(&m, &tcps, &[h.phi; 4])
                .iter()
                .flatten()
            {
                let c = Configuration::new(h.tcp, *sol);
                let with = along(&m, &c, Some(trig), dp, ddp, true).unwrap();
                let without = along(&m, &c, None, dp, ddp, true).unwrap();
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-11 * (1.0 + b.abs());
                for i in 0..3 {
                    assert!(close(with.dq[i], without.dq[i]), "{name}");
                    assert!(close(with.ddq[i], without.ddq[i]), "{name}");
                }
                assert!(close(with.dphi, without.dphi) && close(with.ddphi, without.ddphi));
                assert!(
                    (with.dq_dx - without.dq_dx).norm() <= 1e-11 * (1.0 + without.dq_dx.norm())
                );
                checked += 1;
            }
        }
        assert!(checked >= 4 * crate::presets::names().count(), "{checked}");
    }

    /// On every preset, along random smooth paths through the workspace box
    /// near home: the derivatives match central differences of the IK.
    #[test]
    fn derivatives_match_finite_differences_of_the_ik_on_every_preset() {
        let mut rng = Uniform::new(7);
        let mut checked = 0;
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let h0 = m.home();
            for _ in 0..20 {
                let c0 = [
                    h0.tcp[0] + 0.1 * (rng.next() - 0.5),
                    h0.tcp[1] + 0.1 * (rng.next() - 0.5),
                    h0.tcp[2] + 0.1 * (rng.next() - 0.5),
                ];
                let v = [rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5];
                let acc = [rng.next() - 0.5, rng.next() - 0.5, rng.next() - 0.5];
                let p = |s: f64| {
                    [
                        c0[0] + v[0] * s + 0.5 * acc[0] * s * s,
                        c0[1] + v[1] * s + 0.5 * acc[1] * s * s,
                        c0[2] + v[2] * s + 0.5 * acc[2] * s * s,
                    ]
                };
                let s = 0.05;
                let tcp = p(s);
                let Ok(sol) = crate::ik::solve(&m, tcp) else {
                    continue;
                };
                let c = Configuration::new(tcp, sol);
                let dp = [v[0] + acc[0] * s, v[1] + acc[1] * s, v[2] + acc[2] * s];
                let Ok(d) = path_derivatives(&m, &c, dp, acc) else {
                    continue;
                };
                let h = 1e-4;
                let mut seed = crate::ik::PathIk::new(&m);
                let solve = |seed: &mut crate::ik::PathIk, s: f64| seed.solve(p(s)).unwrap();
                let _ = seed.solve(tcp);
                let qm = solve(&mut seed, s - h);
                let qp = solve(&mut seed, s + h);
                for i in 0..3 {
                    let fd1 = (qp.q[i] - qm.q[i]) / (2.0 * h);
                    let fd2 = (qp.q[i] - 2.0 * sol.q[i] + qm.q[i]) / (h * h);
                    let scale = 1.0 + d.dq[i].abs();
                    assert!((d.dq[i] - fd1).abs() < 1e-6 * scale, "{name}: dq {i}");
                    let scale2 = 1.0 + d.ddq[i].abs();
                    assert!(
                        (d.ddq[i] - fd2).abs() < 2e-3 * scale2,
                        "{name}: ddq {i} {} {fd2}",
                        d.ddq[i]
                    );
                }
                let fd1 = (qp.phi - qm.phi) / (2.0 * h);
                let fd2 = (qp.phi - 2.0 * sol.phi + qm.phi) / (h * h);
                assert!(
                    (d.dphi - fd1).abs() < 1e-6 * (1.0 + fd1.abs()),
                    "{name}: dphi"
                );
                assert!(
                    (d.ddphi - fd2).abs() < 2e-3 * (1.0 + fd2.abs()),
                    "{name}: ddphi"
                );
                checked += 1;
            }
        }
        assert!(checked > 10 * crate::presets::names().count(), "{checked}");
    }
}
