//! The coupled arm's eliminated yaw equation (DESIGN §2, the eliminated form
//! of eq. 14/15), its classification at a root, and Newton on it.
//!
//! The coupled arm carries two independent link constraints `j` and `k`.
//! Both length equations are linear in `(sin q, cos q)` of that arm; Cramer's
//! rule eliminates q and leaves one equation in φ alone.

use crate::formulas::length_equation::{Abc, LinkConstants, LinkEquation};
#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::error::ModelError;
use crate::model::link::WorkingMode;
use crate::model::singularity::YAW_MERGE_SINGULAR;
use alloc::format;

/// Newton steps from the seed before the fallback.
pub const NEWTON_ITERATIONS: usize = 16;
/// Largest Newton step (rad).
pub const MAX_STEP: f64 = 0.5;

/// Smallest ratio of the Cramer numerator `hypot(N_s, N_c)` of the coupled
/// arm's angle to the sum of the magnitudes of its terms at which Cramer's
/// rule alone is trusted (the SIMD lanes accept a pose, the scalar IK skips
/// its Gauss–Newton polish).
///
/// Two nearly parallel links of the coupled arm make the elimination cancel:
/// the arm angle then carries a rounding error of about `ε / ratio`, and
/// such poses run on the scalar path (which is the reference there). At
/// 1e-3 the worst lane seen in a sweep of 1.4 M poses was 3.5e-13 rad off
/// (the coupled arm's angle); at 3e-3, 1.3e-13 rad, for 0.5% more poses on
/// the scalar path.
pub const CRAMER_CONDITIONED: f64 = 3e-3;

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

    /// A bound `Q` on the size of E's terms for every φ:
    /// `N̄_s² + N̄_c² + D̄²`, with each of A, B, C replaced by the sum of its
    /// coefficients' magnitudes (`|X| ≤ |X0| + |X1| + |X2|`) and each
    /// difference of products by the sum. `|E| ≤ Q`, `|dE/dφ| ≤ 4Q`, and
    /// the rounding of a computed E is a few ulps of `Q`.
    pub(crate) fn magnitude(&self) -> f64 {
        let bound = |x: &[f64; 3]| x[0].abs() + x[1].abs() + x[2].abs();
        let (ja, jb, jc) = (bound(&self.j.a), bound(&self.j.b), bound(&self.j.c));
        let (ka, kb, kc) = (bound(&self.k.a), bound(&self.k.b), bound(&self.k.c));
        let ns = ka * jc + ja * kc;
        let nc = ja * kb + ka * jb;
        let d = jb * kc + kb * jc;
        ns * ns + nc * nc + d * d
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

/// Newton on E from `phi0`; `None` if it does not settle.
///
/// (cos φ, sin φ) are carried along and rotated by each small step with a
/// Taylor series instead of calling `sin_cos` again. It stops when a step is
/// at rounding level, or below 1e-8 rad and a thousandth of the step before
/// (the quadratic regime: the next step would be below rounding).
pub(crate) fn newton(coupled: &Coupled, phi0: f64) -> Option<f64> {
    newton_at(coupled, phi0).map(|(phi, _, _)| phi)
}

/// [`newton`], also returning (cos φ, sin φ) at the root (rotated along
/// with the steps, so no further `sin_cos` is needed).
pub(crate) fn newton_at(coupled: &Coupled, phi0: f64) -> Option<(f64, f64, f64)> {
    let mut phi = phi0;
    let mut previous = f64::INFINITY;
    let (mut s, mut c) = phi.sin_cos();
    for _ in 0..NEWTON_ITERATIONS {
        let v = coupled.value(c, s);
        if v.e == 0.0 {
            return Some((phi, c, s));
        }
        if v.de == 0.0 || !v.de.is_finite() {
            return None;
        }
        let step = (-v.e / v.de).clamp(-MAX_STEP, MAX_STEP);
        phi += step;
        if step.abs() < 1e-2 {
            // cos δ, sin δ to 1e-17 for |δ| < 0.01
            let d2 = step * step;
            let cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 / 720.0));
            let sd = step * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 / 5040.0)));
            let (c1, s1) = (c * cd - s * sd, s * cd + c * sd);
            c = c1;
            s = s1;
        } else {
            (s, c) = phi.sin_cos();
        }
        // Stop once the step is at rounding level, or below 1e-8 rad while
        // converging quadratically (a thousandfold drop from the previous
        // step): the next step would be below rounding. Near a double root
        // convergence is only linear, and the iteration goes on.
        if step.abs() <= 1e-14 * (1.0 + phi.abs())
            || (step.abs() <= 1e-8 && step.abs() <= 1e-3 * previous)
        {
            return Some((phi, c, s));
        }
        previous = step.abs();
    }
    // The budget is spent: still a root if the steps had become small (a
    // near-double root, where convergence is linear); the verdict checks it.
    (previous <= 1e-8).then_some((phi, c, s))
}
