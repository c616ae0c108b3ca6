//! The arm sub-problem (paper §IV): the angle of one upper arm when the
//! platform joint of one of its links is known.
//!
//! Two forms are given, as in the paper: the algebraic one, eq. (7)–(9),
//! and the geometric one, eq. (10)–(12). They give the same two angles; the
//! solvers use the geometric form.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::link::{Link, WorkingMode};

/// Relative rounding allowance on the acos argument of eq. (12): a value
/// outside [−1, 1] by less than this is clamped; anything further out is
/// reported as out of reach.
pub const ACOS_ROUNDING: f64 = 1e-12;

/// The solutions of the arm sub-problem, in the manner of `roots::Roots`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ArmRoots {
    /// The platform joint is out of the link's reach; `shortfall` is by how
    /// much, in metres (> 0).
    None {
        /// Distance (m) by which the joint is out of reach.
        shortfall: f64,
    },
    /// The two working modes. They are equal at an arm–link singularity
    /// (`q_d = 0` or `π`). Angles are wrapped to (−π, π].
    Two {
        /// The right working mode, `q + θ = q_m − q_d` (eq. 11).
        right: f64,
        /// The left working mode, `q + θ = q_m + q_d` (eq. 11).
        left: f64,
    },
    /// The platform joint is on the axis and every arm angle closes the link.
    Any,
}

impl ArmRoots {
    /// The angle of one working mode, if the joint is reachable.
    ///
    /// ```
    /// use axisym::{arm, Link, WorkingMode};
    /// let link = Link { a: 1.0, h: 0.0, l: 1.0, p: [0.0; 3], theta: 0.0 };
    /// let roots = arm::geometric(&link, [1.0, 1.0, 0.0]);
    /// let right = roots.angle(WorkingMode::Right).unwrap();
    /// assert!(right.abs() < 1e-15); // U at (1, 0): 1 m from (1, 1)
    /// ```
    pub fn angle(&self, mode: WorkingMode) -> Option<f64> {
        match *self {
            ArmRoots::Two { right, left } => Some(match mode {
                WorkingMode::Right => right,
                WorkingMode::Left => left,
            }),
            ArmRoots::None { .. } | ArmRoots::Any => None,
        }
    }
}

/// Wraps an angle to (−π, π].
///
/// ```
/// use core::f64::consts::PI;
/// assert!((axisym::arm::wrap(3.0 * PI) - PI).abs() < 1e-12);
/// assert_eq!(axisym::arm::wrap(-PI), PI);
/// ```
pub fn wrap(angle: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    if angle > -PI && angle <= PI {
        return angle;
    }
    let w = angle - TAU * (angle / TAU).round();
    if w <= -PI {
        w + TAU
    } else if w > PI {
        w - TAU
    } else {
        w
    }
}

/// How far (m) a joint at horizontal distance `r` and vertical offset `dz`
/// from the upper-arm joint circle is out of reach of a link, or 0.
fn shortfall(link: &Link, r: f64, dz: f64) -> f64 {
    shortfall_of(link.a, link.l, r, dz)
}

pub(crate) fn shortfall_of(a: f64, l: f64, r: f64, dz: f64) -> f64 {
    let vertical = dz.abs() - l;
    if vertical > 0.0 {
        return vertical;
    }
    let l_proj = (l * l - dz * dz).max(0.0).sqrt();
    let far = l_proj - (r + a);
    let near = (r - a).abs() - l_proj;
    far.max(near).max(0.0)
}

/// Geometric solution, eq. (10)–(12), for the platform joint `p` in F.
///
/// ```
/// use axisym::{arm, Link, WorkingMode};
/// let link = Link { a: 0.8, h: 0.2, l: 1.1, p: [0.0; 3], theta: 0.1 };
/// let roots = arm::geometric(&link, [1.3, 0.2, -0.1]);
/// let q = roots.angle(WorkingMode::Left).unwrap();
/// let psi = q + link.theta;
/// let u = [0.8 * psi.cos(), 0.8 * psi.sin(), 0.2];
/// let d = ((1.3 - u[0]).powi(2) + (0.2 - u[1]).powi(2) + (-0.1 - u[2]).powi(2)).sqrt();
/// assert!((d - 1.1).abs() < 1e-14);
/// ```
pub fn geometric(link: &Link, p: [f64; 3]) -> ArmRoots {
    let dz = p[2] - link.h;
    let r2 = p[0] * p[0] + p[1] * p[1];
    let r = r2.sqrt();
    // c_a of eq. (8) = p_x² + p_y² + a² − l_proj², with l_proj² from eq. (10).
    let c_a = r2 + dz * dz + link.a * link.a - link.l * link.l;
    let scale = link.a.max(link.l);
    if r <= f64::EPSILON * scale {
        return if c_a.abs() <= ACOS_ROUNDING * scale * scale {
            ArmRoots::Any
        } else {
            ArmRoots::None {
                shortfall: shortfall(link, r, dz).max(f64::MIN_POSITIVE),
            }
        };
    }
    let cos_qd = c_a / (2.0 * link.a * r);
    let cos_qd = if cos_qd.abs() <= 1.0 {
        cos_qd
    } else if cos_qd.abs() <= 1.0 + ACOS_ROUNDING {
        cos_qd.signum()
    } else {
        return ArmRoots::None {
            shortfall: shortfall(link, r, dz).max(f64::MIN_POSITIVE),
        };
    };
    let q_m = p[1].atan2(p[0]);
    let q_d = cos_qd.acos();
    ArmRoots::Two {
        right: wrap(q_m - q_d - link.theta),
        left: wrap(q_m + q_d - link.theta),
    }
}

/// Algebraic solution, eq. (7)–(9), including the special case `c_a = c_c`
/// where one solution is 180° (the half-angle quadratic degenerates to a
/// linear equation).
///
/// The quadratic in `t = tan(ψ/2)`, `(c_a − c_c) t² + 2 c_b t + (c_a + c_c) = 0`,
/// is solved in the cancellation-free form; eq. (9)'s `+√` branch is the
/// right working mode.
///
/// ```
/// use axisym::{arm, Link};
/// let link = Link { a: 0.8, h: 0.0, l: 1.0, p: [0.0; 3], theta: 0.0 };
/// let (alg, geo) = (arm::algebraic(&link, [1.2, 0.3, 0.4]), arm::geometric(&link, [1.2, 0.3, 0.4]));
/// if let (arm::ArmRoots::Two { right: r1, left: l1 }, arm::ArmRoots::Two { right: r2, left: l2 }) = (alg, geo) {
///     assert!((r1 - r2).abs() < 1e-14 && (l1 - l2).abs() < 1e-14);
/// } else { panic!("reachable") }
/// ```
pub fn algebraic(link: &Link, p: [f64; 3]) -> ArmRoots {
    let dz = p[2] - link.h;
    let r2 = p[0] * p[0] + p[1] * p[1];
    let scale = link.a.max(link.l);
    // eq. (8)
    let c_a = r2 + dz * dz + link.a * link.a - link.l * link.l;
    let c_b = -2.0 * link.a * p[1];
    let c_c = -2.0 * link.a * p[0];
    let disc = -c_a * c_a + c_b * c_b + c_c * c_c;
    let norm2 = c_b * c_b + c_c * c_c;
    if norm2.sqrt() <= f64::EPSILON * scale * scale {
        return if c_a.abs() <= ACOS_ROUNDING * scale * scale {
            ArmRoots::Any
        } else {
            ArmRoots::None {
                shortfall: shortfall(link, r2.sqrt(), dz).max(f64::MIN_POSITIVE),
            }
        };
    }
    let sqrt_disc = if disc >= 0.0 {
        disc.sqrt()
    } else if -disc <= 2.0 * ACOS_ROUNDING * norm2 {
        0.0
    } else {
        return ArmRoots::None {
            shortfall: shortfall(link, r2.sqrt(), dz).max(f64::MIN_POSITIVE),
        };
    };
    // eq. (9): ψ = −2 atan((c_b ± √disc)/(c_a − c_c)), i.e. t = tan(ψ/2) is a
    // root of (c_a − c_c) t² + 2 c_b t + (c_a + c_c) = 0. Each root has two
    // forms, t = (−c_b ∓ √disc)/(c_a − c_c) = (c_a + c_c)/(−c_b ± √disc); the
    // one without cancellation is used, and 2·atan2 of its numerator and
    // denominator picks the angle. At c_a = c_c (the paper's special case)
    // this gives 180° and the finite root exactly.
    let alpha = c_a - c_c;
    let gamma = c_a + c_c;
    let psi_right = if c_b >= 0.0 {
        2.0 * (-c_b - sqrt_disc).atan2(alpha)
    } else {
        2.0 * gamma.atan2(-c_b + sqrt_disc)
    };
    let psi_left = if c_b <= 0.0 {
        2.0 * (-c_b + sqrt_disc).atan2(alpha)
    } else {
        2.0 * gamma.atan2(-c_b - sqrt_disc)
    };
    ArmRoots::Two {
        right: wrap(psi_right - link.theta),
        left: wrap(psi_left - link.theta),
    }
}

/// The paper's special case of eq. (9), `c_a = c_c`: one angle is 180°, the
/// other `−asin(2 c_a c_b / (c_a² + c_b²))` or `180° + asin(…)`, whichever
/// fulfils eq. (7). Returns `ψ = q + θ` of the non-180° solution. Exposed for
/// the tests that check [`algebraic`] reproduces it.
pub fn algebraic_special_case(c_a: f64, c_b: f64) -> f64 {
    let s = (2.0 * c_a * c_b / (c_a * c_a + c_b * c_b)).clamp(-1.0, 1.0);
    let first = -s.asin();
    let second = core::f64::consts::PI + s.asin();
    // eq. (7) with c_c = c_a
    let residual = |psi: f64| (c_a + c_b * psi.sin() + c_a * psi.cos()).abs();
    if residual(first) <= residual(second) {
        first
    } else {
        wrap(second)
    }
}

/// Whether a link, with its arm at angle `q`, is in the right or left
/// working mode for the platform joint `p`. `None` at an arm–link singularity.
pub(crate) fn mode_of(link: &Link, q: f64, p: [f64; 3]) -> (Option<WorkingMode>, f64) {
    let psi = q + link.theta;
    let (s, c) = psi.sin_cos();
    // cross(û(ψ), P_xy) > 0 ⇔ right (eq. 11: q_m − q_d with q_d in (0, π))
    let cross = c * p[1] - s * p[0];
    let r = p[0].hypot(p[1]);
    let sin_qd = if r > 0.0 { cross / r } else { 0.0 };
    let mode = if sin_qd.abs() < crate::model::singularity::ARM_LINK_SINGULAR {
        None
    } else if sin_qd > 0.0 {
        Some(WorkingMode::Right)
    } else {
        Some(WorkingMode::Left)
    };
    (mode, sin_qd.abs())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use proptest::prelude::*;

    fn close(link: &Link, q: f64, p: [f64; 3]) -> f64 {
        let psi = q + link.theta;
        let u = [link.a * psi.cos(), link.a * psi.sin(), link.h];
        let d = ((p[0] - u[0]).powi(2) + (p[1] - u[1]).powi(2) + (p[2] - u[2]).powi(2)).sqrt();
        d - link.l
    }

    proptest! {
        #[test]
        fn algebraic_and_geometric_agree(
            a in 0.2f64..2.0, l in 0.2f64..2.0, h in -1.0f64..1.0, theta in -3.0f64..3.0,
            px in -3.0f64..3.0, py in -3.0f64..3.0, pz in -1.0f64..1.0,
        ) {
            let link = Link { a, h, l, p: [0.0; 3], theta };
            let p = [px, py, pz];
            let geo = geometric(&link, p);
            let alg = algebraic(&link, p);
            match (geo, alg) {
                (ArmRoots::Two { right: gr, left: gl }, ArmRoots::Two { right: ar, left: al }) => {
                    prop_assert!(wrap(gr - ar).abs() < 1e-9, "right {gr} vs {ar}");
                    prop_assert!(wrap(gl - al).abs() < 1e-9, "left {gl} vs {al}");
                    prop_assert!(close(&link, gr, p).abs() < 1e-12);
                    prop_assert!(close(&link, gl, p).abs() < 1e-12);
                    if wrap(gr - gl).abs() > 1e-6 {
                        prop_assert_eq!(mode_of(&link, gr, p).0, Some(WorkingMode::Right));
                        prop_assert_eq!(mode_of(&link, gl, p).0, Some(WorkingMode::Left));
                    }
                }
                (ArmRoots::None { shortfall: s1 }, ArmRoots::None { shortfall: s2 }) => {
                    prop_assert!(s1 > 0.0);
                    assert_relative_eq!(s1, s2);
                }
                other => prop_assert!(false, "forms disagree: {other:?}"),
            }
        }
    }

    #[test]
    fn special_case_ca_equals_cc() {
        // c_a = c_c: p chosen so that r² + dz² + a² − l² = −2 a p_x.
        let link = Link {
            a: 1.0,
            h: 0.0,
            l: 1.5,
            p: [0.0; 3],
            theta: 0.0,
        };
        // c_a = px² + py² + 1 − 2.25, c_c = −2 px. Take py = 0.7 and solve px.
        let py: f64 = 0.7;
        // px² + 2 px + (py² − 1.25) = 0
        let px = -1.0 + (1.0 - (py * py - 1.25)).sqrt();
        let p = [px, py, 0.0];
        let c_a = px * px + py * py + 1.0 - 2.25;
        let c_b = -2.0 * py;
        assert_relative_eq!(c_a, -2.0 * px, epsilon = 1e-15);
        let ArmRoots::Two { right, left } = algebraic(&link, p) else {
            panic!("reachable")
        };
        let special = algebraic_special_case(c_a, c_b);
        let (pi_root, other) = if (right.abs() - core::f64::consts::PI).abs() < 1e-9 {
            (right, left)
        } else {
            (left, right)
        };
        assert_relative_eq!(pi_root.abs(), core::f64::consts::PI, epsilon = 1e-9);
        assert_relative_eq!(other, special, epsilon = 1e-12);
        let ArmRoots::Two {
            right: gr,
            left: gl,
        } = geometric(&link, p)
        else {
            panic!("reachable")
        };
        assert!(wrap(gr - right).abs() < 1e-9 && wrap(gl - left).abs() < 1e-9);
    }

    #[test]
    fn reach_limit_is_clamped_not_nan() {
        let link = Link {
            a: 1.0,
            h: 0.0,
            l: 1.0,
            p: [0.0; 3],
            theta: 0.0,
        };
        // fully stretched: P at 2 m
        let ArmRoots::Two { right, left } = geometric(&link, [2.0, 0.0, 0.0]) else {
            panic!("on the limit")
        };
        assert!(right.abs() < 1e-15 && left.abs() < 1e-15);
        let ArmRoots::None { shortfall } = geometric(&link, [2.001, 0.0, 0.0]) else {
            panic!("outside")
        };
        assert_relative_eq!(shortfall, 0.001, epsilon = 1e-12);
        assert_eq!(geometric(&link, [0.0, 0.0, 0.0]), ArmRoots::Any);
    }
}
