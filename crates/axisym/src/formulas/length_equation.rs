//! The squared length equation of one link, eq. (6)–(8), written for the
//! solvers: affine in (cos φ, sin φ) and linear in (sin q, cos q).
//!
//! For link `L_ij` with the TCP at (x, y, z), eq. (6) expands to
//!
//! ```text
//! g(q, φ) = A(φ) + B(φ)·sin q + C(φ)·cos q = 0
//! ```
//!
//! which is eq. (7) with `ψ = q + θ` rotated back to the arm angle `q`; `A`,
//! `B` and `C` are each `X0 + X1·cos φ + X2·sin φ`. `A = c_a` of eq. (8) and
//! `(B, C)` is `(c_b, c_c)` rotated by `−θ`. Everything that depends only on
//! the geometry is precomputed in [`LinkConstants`] when the manipulator is
//! built.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::link::{Link, WorkingMode};

/// Per-link constants of the length equation, precomputed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkConstants {
    /// Arm index (from 0).
    pub arm: usize,
    /// Link index in the arm (from 0).
    pub link: usize,
    /// The arm's working mode.
    pub mode: WorkingMode,
    /// `a`.
    pub a: f64,
    /// `l`.
    pub l: f64,
    /// `Mp` in the tool frame.
    pub m: [f64; 3],
    /// `cos θ`, `sin θ`.
    pub cos_theta: f64,
    /// `sin θ`.
    pub sin_theta: f64,
    /// `theta`.
    pub theta: f64,
    /// `Mp_z − h`.
    pub dz: f64,
    /// `R(−θ)·Mp_xy`.
    pub m_rot: [f64; 2],
    /// `a² − l² + Mp_x² + Mp_y²`.
    pub k0: f64,
    /// `a + l + |Mp_xy|`: no TCP farther from the axis can close the link.
    pub reach: f64,
}

impl LinkConstants {
    pub(crate) fn new(arm: usize, link_index: usize, mode: WorkingMode, link: &Link) -> Self {
        let (sin_theta, cos_theta) = link.theta.sin_cos();
        let [mx, my, mz] = link.p;
        LinkConstants {
            arm,
            link: link_index,
            mode,
            a: link.a,
            l: link.l,
            m: link.p,
            cos_theta,
            sin_theta,
            theta: link.theta,
            dz: mz - link.h,
            m_rot: [
                cos_theta * mx + sin_theta * my,
                -sin_theta * mx + cos_theta * my,
            ],
            k0: link.a * link.a - link.l * link.l + mx * mx + my * my,
            reach: link.a + link.l + mx.hypot(my),
        }
    }

    /// The coefficients of `g(q, φ)` for a TCP at `tcp`.
    #[inline]
    pub(crate) fn equation(&self, tcp: [f64; 3]) -> LinkEquation {
        let [x, y, z] = tcp;
        let [mx, my, _] = self.m;
        let vz = z + self.dz;
        let two_a = 2.0 * self.a;
        let tx = self.cos_theta * x + self.sin_theta * y;
        let ty = -self.sin_theta * x + self.cos_theta * y;
        let [mrx, mry] = self.m_rot;
        LinkEquation {
            a: [
                self.k0 + x * x + y * y + vz * vz,
                2.0 * (x * mx + y * my),
                2.0 * (y * mx - x * my),
            ],
            b: [-two_a * ty, -two_a * mry, -two_a * mrx],
            c: [-two_a * tx, -two_a * mrx, two_a * mry],
        }
    }

    /// `∂g/∂q` at a TCP, yaw `(cos φ, sin φ)` and arm angle `(sin q, cos q)`:
    /// [`LinkEquation::at`] and [`Abc::g_q`] in one, computing only the `B`
    /// and `C` it needs, `B = −2a (t_y + m_y′ cos φ + m_x′ sin φ)`,
    /// `C = −2a (t_x + m_x′ cos φ − m_y′ sin φ)` with `t = R(−θ) T_xy`,
    /// `m′ = R(−θ) Mp_xy`. Its sign is the link's working mode.
    #[inline]
    pub(crate) fn g_q_at(
        &self,
        tcp: [f64; 3],
        cos_phi: f64,
        sin_phi: f64,
        sin_q: f64,
        cos_q: f64,
    ) -> f64 {
        let [x, y, _] = tcp;
        let tx = self.cos_theta * x + self.sin_theta * y;
        let ty = -self.sin_theta * x + self.cos_theta * y;
        let [mrx, mry] = self.m_rot;
        let b = ty + mry * cos_phi + mrx * sin_phi;
        let c = tx + mrx * cos_phi - mry * sin_phi;
        -2.0 * self.a * (b * cos_q - c * sin_q)
    }

    /// The platform joint `P_ij` in F, eq. (3).
    #[inline]
    pub(crate) fn platform_joint(&self, tcp: [f64; 3], cos_phi: f64, sin_phi: f64) -> [f64; 3] {
        let [mx, my, mz] = self.m;
        [
            tcp[0] + cos_phi * mx - sin_phi * my,
            tcp[1] + sin_phi * mx + cos_phi * my,
            tcp[2] + mz,
        ]
    }
}

/// `g(q, φ) = A + B sin q + C cos q` with `X = X0 + X1 cos φ + X2 sin φ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LinkEquation {
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub c: [f64; 3],
}

/// Values of A, B, C (or of their φ-derivatives) at one φ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Abc {
    pub a: f64,
    pub b: f64,
    pub c: f64,
}

#[inline]
fn affine(x: &[f64; 3], cos_phi: f64, sin_phi: f64) -> f64 {
    x[0] + x[1] * cos_phi + x[2] * sin_phi
}

#[inline]
fn affine_derivative(x: &[f64; 3], cos_phi: f64, sin_phi: f64) -> f64 {
    -x[1] * sin_phi + x[2] * cos_phi
}

impl LinkEquation {
    #[inline]
    pub(crate) fn at(&self, cos_phi: f64, sin_phi: f64) -> Abc {
        Abc {
            a: affine(&self.a, cos_phi, sin_phi),
            b: affine(&self.b, cos_phi, sin_phi),
            c: affine(&self.c, cos_phi, sin_phi),
        }
    }

    #[inline]
    pub(crate) fn derivative_at(&self, cos_phi: f64, sin_phi: f64) -> Abc {
        Abc {
            a: affine_derivative(&self.a, cos_phi, sin_phi),
            b: affine_derivative(&self.b, cos_phi, sin_phi),
            c: affine_derivative(&self.c, cos_phi, sin_phi),
        }
    }
}

impl Abc {
    /// `g` at (sin q, cos q).
    #[inline]
    pub(crate) fn g(&self, sin_q: f64, cos_q: f64) -> f64 {
        self.a + self.b * sin_q + self.c * cos_q
    }

    /// `∂g/∂q` at (sin q, cos q). Negative in the right working mode,
    /// positive in the left one (its magnitude is `2 a r sin q_d`).
    #[inline]
    pub(crate) fn g_q(&self, sin_q: f64, cos_q: f64) -> f64 {
        self.b * cos_q - self.c * sin_q
    }

    /// `r = |P_xy|`, with `2 a r = hypot(B, C)`.
    #[inline]
    pub(crate) fn two_a_r(&self) -> f64 {
        (self.b * self.b + self.c * self.c).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn g_q_at_is_the_equation_s_g_q() {
        let link = Link {
            a: 0.8,
            l: 1.1,
            h: 0.2,
            theta: 0.7,
            p: [0.15, -0.05, 0.1],
        };
        let c = LinkConstants::new(0, 0, WorkingMode::Right, &link);
        for (tcp, phi, q) in [
            ([1.2, 0.3, -0.1], 0.4, 0.9),
            ([-0.4, 1.0, 0.3], -2.0, 2.5),
            ([0.1, -1.5, 0.0], 3.0, -1.2),
        ] {
            let (sp, cp) = f64::sin_cos(phi);
            let (sq, cq) = f64::sin_cos(q);
            let full = c.equation(tcp).at(cp, sp).g_q(sq, cq);
            let direct = c.g_q_at(tcp, cp, sp, sq, cq);
            assert!(
                (full - direct).abs() <= 1e-14 * (1.0 + full.abs()),
                "{full} vs {direct}"
            );
        }
    }
}
