//! The forward kinematics reduced to one equation in the yaw φ.
//!
//! With the arm angles `q` known, every upper-arm joint
//! `U_k = (a_k cos ψ_k, a_k sin ψ_k, h_k)`, `ψ_k = q + θ_k`, is known. For the
//! four independent constraints `k = 0 … 3` (the coupled arm's two links,
//! then one link of each other arm) and a fixed yaw φ, the length equation
//! `|T + R(φ) Mp_k − U_k| = l_k` says that the TCP `T` lies on a sphere:
//!
//! ```text
//! |T − c_k(φ)|² = l_k²,   c_k(φ) = U_k − R(φ) Mp_k,                      (F1)
//! c_k,z = h_k − Mp_k,z  (a constant: R(φ) turns about z).
//! ```
//!
//! Subtracting sphere 0 from spheres 1, 2, 3 leaves equations linear in `T`:
//!
//! ```text
//! M(φ) T = b(φ),  row k: r_k = c_k − c_0,
//!                 b_k = (|c_k|² − l_k² − |c_0|² + l_0²) / 2,              (F2)
//! ```
//!
//! whose horizontal entries and right-hand side are trigonometric of degree
//! 1 in φ and whose z column `c_k,z − c_0,z` is constant. Cramer's rule by
//! cross products: `D = det M = r_1·(r_2 × r_3)`,
//! `N = adj(M) b = b_1 (r_2 × r_3) + b_2 (r_3 × r_1) + b_3 (r_1 × r_2)`,
//! `T = N / D` (F3). Degrees: the horizontal part of `r_j × r_k` is
//! `(u_j − R w_j) × (u_k − R w_k)` with `u = U_j − U_0`, `w = Mp_j − Mp_0`,
//! and `R w_j × R w_k = w_j × w_k` does not turn, so the z components of the
//! cross products are of degree 1, not 2: `D` has degree 1, `N_x`, `N_y`
//! degree 2, and `N_z = det[r_x, r_y, b]` degree 2 (its degree-3 part is a
//! determinant whose first two columns are `w_k/2` and `i w_k/2`:
//! proportional). Sphere 0, multiplied by `D²`, is then one equation in φ:
//!
//! ```text
//! F(φ) = |N|² − 2 D c_0·N + D² (|c_0|² − l_0²) = 0,                      (F4)
//! ```
//!
//! a trigonometric polynomial of degree 4 (`|N|²` and `D c_0·N` reach degree
//! 4, the last term 3; numerically its degree-4 coefficient does not vanish
//! for general geometry, so the two links on one arm and the rotation about
//! z lower it no further): at most 8 real roots, 8 assemblies. A real root
//! with `D ≠ 0` is one assembly, `T = N/D`.
//!
//! **All four sphere centres at one height** (every `h_k − Mp_k,z` equal,
//! the common case of a design with all upper-arm joints in one plane and
//! all platform joints in another): the z column of `M` is zero for every
//! φ, `D ≡ 0` and (F4) vanishes identically. The three rows are then
//! horizontal, two of them fix `T_xy`, and the third must agree:
//!
//! ```text
//! G(φ) = N_z = det[r_x, r_y, b] = 0,                                      (F5)
//! ```
//!
//! of degree 2 (at most 4 real roots), and sphere 0 gives the height,
//!
//! ```text
//! T_z = c_0,z ± sqrt(l_0² − |T_xy − c_0,xy|²)                             (F6)
//! ```
//!
//! two assemblies per root (platform below or above the joints; one, the
//! links horizontal, when the root is zero): again at most 8. The heights
//! count as one when they differ by at most [`LEVEL_CENTRES`] times the
//! scale; the few 1e-7 of the scale this neglects are removed by the
//! Newton polish that follows (the caller's).
//!
//! **Rank drops at isolated φ** (`D(φ) = 0` at a root of (F4), or the
//! level case): `M` has rank 2; with rows `r_i, r_j` of the largest cross
//! product `n = r_i × r_j / |r_i × r_j|`, `T = T_p + λ n` with
//! `T_p = (b_i (r_j × n) + b_j (n × r_i)) / |r_i × r_j|`, and sphere 0 is a
//! quadratic in λ (F7) — (F6) is its level case with `n = ±e_z`.

use crate::formulas::length_equation::LinkConstants;
use crate::formulas::trig_roots::{TrigPoly, NINTHS};
use crate::manipulator::Manipulator;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Heights of the sphere centres that differ by at most this times the
/// scale are one height: the level case (F5)–(F6).
pub(crate) const LEVEL_CENTRES: f64 = 1e-6;

/// Below this `|D| / (|r_1| |r_2| |r_3|)` the linear system (F2) counts as
/// of rank 2 and `T` comes from (F7).
const RANK_TWO: f64 = 1e-6;

/// Rounding level, in units of the largest term, of a sample of (F4) or
/// (F5).
const SAMPLE_ROUNDING: f64 = 256.0 * f64::EPSILON;

type V3 = [f64; 3];

#[inline]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The four spheres (F1) of one set of arm angles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Spheres {
    /// `U_k`, horizontal part.
    pub u: [[f64; 2]; 4],
    /// `Mp_k`, horizontal part.
    pub p: [[f64; 2]; 4],
    /// `c_k,z = h_k − Mp_k,z`.
    pub z: [f64; 4],
    /// `l_k`.
    pub l: [f64; 4],
    /// Whether all four centres are at one height (F5).
    pub level: bool,
}

/// The linear system (F2) at one φ, with sphere 0.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Linear {
    pub rows: [V3; 3],
    pub b: [f64; 3],
    /// `c_0`.
    pub c0: V3,
    /// `|c_0|² − l_0²`.
    pub w0: f64,
}

impl Linear {
    /// `r_2 × r_3`, `r_3 × r_1`, `r_1 × r_2`.
    #[inline]
    fn crosses(&self) -> [V3; 3] {
        let [r1, r2, r3] = self.rows;
        [cross(r2, r3), cross(r3, r1), cross(r1, r2)]
    }
}

/// The two heights of a root in the exactly level case
/// ([`Spheres::level_pair`]).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LevelPair {
    /// `T_xy`.
    pub txy: [f64; 2],
    /// The centres' height `c_z`.
    pub zc: f64,
    /// `h ≥ 0`: the TCPs are at `c_z ± h` (one when `h = 0`).
    pub h: f64,
    /// The largest |length residual| of the four constraints (m), the same
    /// at both heights.
    pub residual: f64,
    /// The scaled Jacobian rows at `c_z + h`; at `c_z − h` the z column is
    /// negated.
    pub rows_up: [[f64; 4]; 4],
}

/// At most two TCPs at one root.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tcps {
    pub len: usize,
    pub tcp: [V3; 2],
}

impl Spheres {
    /// The spheres of the arm angles `q`, given as their `(sin q, cos q)`.
    pub(crate) fn new(m: &Manipulator, arm: &[(f64, f64); 3]) -> Self {
        Self::of(&m.constraints, m.scale, arm)
    }

    /// [`Self::new`] from the four constraints and the scale alone (home
    /// from readings, before the manipulator exists).
    pub(crate) fn of(constraints: &[LinkConstants; 4], scale: f64, arm: &[(f64, f64); 3]) -> Self {
        let mut spheres = Spheres {
            u: [[0.0; 2]; 4],
            p: [[0.0; 2]; 4],
            z: [0.0; 4],
            l: [0.0; 4],
            level: false,
        };
        for (k, c) in constraints.iter().enumerate() {
            let (sq, cq) = arm[c.arm];
            let (cp, sp) = (
                cq * c.cos_theta - sq * c.sin_theta,
                sq * c.cos_theta + cq * c.sin_theta,
            );
            spheres.u[k] = [c.a * cp, c.a * sp];
            spheres.p[k] = [c.m[0], c.m[1]];
            spheres.z[k] = -c.dz;
            spheres.l[k] = c.l;
        }
        let spread = spheres.z[1..]
            .iter()
            .map(|z| (z - spheres.z[0]).abs())
            .fold(0.0, f64::max);
        spheres.level = spread <= LEVEL_CENTRES * scale;
        spheres
    }

    /// `c_k(φ)` (F1) from `(cos φ, sin φ)`.
    #[inline]
    pub(crate) fn centre(&self, k: usize, c: f64, s: f64) -> V3 {
        let [px, py] = self.p[k];
        [
            self.u[k][0] - (c * px - s * py),
            self.u[k][1] - (s * px + c * py),
            self.z[k],
        ]
    }

    /// The linear system (F2) at `(cos φ, sin φ)`.
    #[inline]
    pub(crate) fn linear(&self, c: f64, s: f64) -> Linear {
        let c0 = self.centre(0, c, s);
        let w0 = dot(c0, c0) - self.l[0] * self.l[0];
        let mut rows = [[0.0; 3]; 3];
        let mut b = [0.0; 3];
        for k in 1..4 {
            let ck = self.centre(k, c, s);
            rows[k - 1] = [ck[0] - c0[0], ck[1] - c0[1], ck[2] - c0[2]];
            b[k - 1] = 0.5 * (dot(ck, ck) - self.l[k] * self.l[k] - w0);
        }
        Linear { rows, b, c0, w0 }
    }

    /// `F(φ)` of (F4) and the magnitude of its largest term.
    #[inline]
    pub(crate) fn general(&self, c: f64, s: f64) -> (f64, f64) {
        let lin = self.linear(c, s);
        let n = lin.crosses();
        let d = dot(lin.rows[0], n[0]);
        let mut nv = [0.0; 3];
        for (i, ni) in nv.iter_mut().enumerate() {
            *ni = lin.b[0] * n[0][i] + lin.b[1] * n[1][i] + lin.b[2] * n[2][i];
        }
        let nn = dot(nv, nv);
        let cn = dot(lin.c0, nv);
        let value = nn - 2.0 * d * cn + d * d * lin.w0;
        let c0c0 = dot(lin.c0, lin.c0);
        let size = nn + 2.0 * d.abs() * (c0c0 * nn).sqrt() + d * d * (c0c0 + self.l[0] * self.l[0]);
        (value, size)
    }

    /// `G(φ)` of (F5) and the magnitude of its largest term, by the
    /// determinant directly (the tests' reference for the closed form).
    #[cfg(test)]
    pub(crate) fn level_equation(&self, c: f64, s: f64) -> (f64, f64) {
        let lin = self.linear(c, s);
        let n = lin.crosses();
        let terms = [lin.b[0] * n[0][2], lin.b[1] * n[1][2], lin.b[2] * n[2][2]];
        (
            terms[0] + terms[1] + terms[2],
            terms[0].abs() + terms[1].abs() + terms[2].abs(),
        )
    }

    /// The eliminated equation as a trigonometric polynomial: (F4) from
    /// nine samples, or in the level case (F5) from its coefficients in
    /// closed form ([`Self::level_polynomial`]).
    pub(crate) fn equation(&self) -> TrigPoly {
        if self.level {
            return self.level_polynomial();
        }
        let mut samples = [0.0; 9];
        let mut size = 0.0_f64;
        for (j, &(c, s)) in NINTHS.iter().enumerate() {
            let (value, magnitude) = self.general(c, s);
            samples[j] = value;
            size = size.max(magnitude);
        }
        TrigPoly::from_samples(&samples, &NINTHS, SAMPLE_ROUNDING * size)
    }

    /// (F5) in closed form. With `U'_k = U_k − U_0`, `W_k = Mp_k − Mp_0`
    /// (horizontal parts), the rows' cross products and the right-hand
    /// sides are of degree 1 in φ:
    ///
    /// ```text
    /// (r_i × r_j)_z = U'_i × U'_j + W_i × W_j + cos φ (U'_j × W_i − U'_i × W_j)
    ///                 + sin φ (U'_j · W_i − U'_i · W_j),
    /// b_k = β_k − cos φ (U_k·Mp_k − U_0·Mp_0) − sin φ (U_k × Mp_k − U_0 × Mp_0)_z',
    /// ```
    ///
    /// (`u × p` written `u_y p_x − u_x p_y` in the second line,
    /// `β_k = (|U_k|² + |Mp_k|² + c_k,z² − l_k² − (the same for 0))/2`), and
    /// `G = Σ b_k n_k,z` (F5) their products, with `cos² = (1 + cos 2φ)/2`,
    /// `sin² = (1 − cos 2φ)/2`, `cos sin = sin 2φ / 2`. Its rounding level is
    /// taken from `Σ_k (Σ|b_k coefficients|)(Σ|n_k coefficients|)`, a bound
    /// on the magnitude of its terms at every φ.
    fn level_polynomial(&self) -> TrigPoly {
        let (u, p) = (&self.u, &self.p);
        let crs = |a: [f64; 2], b: [f64; 2]| a[0] * b[1] - a[1] * b[0];
        let dot2 = |a: [f64; 2], b: [f64; 2]| a[0] * b[0] + a[1] * b[1];
        let sub = |a: [f64; 2], b: [f64; 2]| [a[0] - b[0], a[1] - b[1]];
        let own = |k: usize| {
            (
                dot2(u[k], u[k]) + dot2(p[k], p[k]) + self.z[k] * self.z[k] - self.l[k] * self.l[k],
                dot2(u[k], p[k]),
                u[k][1] * p[k][0] - u[k][0] * p[k][1],
            )
        };
        let (w0, d0, x0) = own(0);
        let mut rhs = [[0.0; 3]; 3];
        for k in 1..4 {
            let (wk, dk, xk) = own(k);
            rhs[k - 1] = [0.5 * (wk - w0), -(dk - d0), -(xk - x0)];
        }
        let uu = [1, 2, 3].map(|k| sub(u[k], u[0]));
        let ww = [1, 2, 3].map(|k| sub(p[k], p[0]));
        let cross_of = |i: usize, j: usize| {
            [
                crs(uu[i], uu[j]) + crs(ww[i], ww[j]),
                crs(uu[j], ww[i]) - crs(uu[i], ww[j]),
                dot2(uu[j], ww[i]) - dot2(uu[i], ww[j]),
            ]
        };
        // n_0 = r_1 × r_2 … in the rows' 0-based numbering: r_2 × r_3,
        // r_3 × r_1, r_1 × r_2
        let n = [cross_of(1, 2), cross_of(2, 0), cross_of(0, 1)];
        let (mut a, mut b) = ([0.0; 5], [0.0; 5]);
        let mut size = 0.0;
        for k in 0..3 {
            let [b0, b1, b2] = rhs[k];
            let [c0, c1, c2] = n[k];
            a[0] += b0 * c0 + 0.5 * (b1 * c1 + b2 * c2);
            a[1] += b0 * c1 + b1 * c0;
            b[1] += b0 * c2 + b2 * c0;
            a[2] += 0.5 * (b1 * c1 - b2 * c2);
            b[2] += 0.5 * (b1 * c2 + b2 * c1);
            size += (b0.abs() + b1.abs() + b2.abs()) * (c0.abs() + c1.abs() + c2.abs());
        }
        TrigPoly {
            degree: 2,
            a,
            b,
            noise: SAMPLE_ROUNDING * size,
        }
    }

    /// Whether every sphere centre is at exactly the same height (the usual
    /// level case: all upper-arm joints in one plane, all platform joints in
    /// another), so that (F6)–(F7) hold in the plane without rounding.
    #[allow(clippy::float_cmp)] // exact equality is the point
    pub(crate) fn exactly_level(&self) -> bool {
        self.level && self.z[1..].iter().all(|&z| z == self.z[0])
    }

    /// The two heights of a root φ (its `(cos φ, sin φ)`) when the centres
    /// are [exactly level](Self::exactly_level): (F7) in the plane, `T_xy`
    /// from the two rows of (F2) with the largest cross product (Cramer),
    /// `T_z = c_z ± h`, `h = √(l_0² − |T_xy − c_0,xy|²)` (F6); with the
    /// length residuals and Jacobian rows of the four constraints, which
    /// the two heights share but for the sign of the z column. `None` where
    /// sphere 0 does not reach the line (`h² < −1e-8 l_0²`) or the rows are
    /// parallel.
    pub(crate) fn level_pair(&self, c: f64, s: f64, scale: f64) -> Option<LevelPair> {
        let centres = [0, 1, 2, 3].map(|k| {
            let [px, py] = self.p[k];
            [
                self.u[k][0] - (c * px - s * py),
                self.u[k][1] - (s * px + c * py),
            ]
        });
        let square = |v: [f64; 2]| v[0] * v[0] + v[1] * v[1];
        let w0 = square(centres[0]) - self.l[0] * self.l[0];
        let mut rows = [[0.0; 2]; 3];
        let mut b = [0.0; 3];
        for k in 1..4 {
            rows[k - 1] = [centres[k][0] - centres[0][0], centres[k][1] - centres[0][1]];
            b[k - 1] = 0.5 * (square(centres[k]) - self.l[k] * self.l[k] - w0);
        }
        let crs = |x: [f64; 2], y: [f64; 2]| x[0] * y[1] - x[1] * y[0];
        // n[k]: the cross product of the two rows other than k, in cyclic order
        let n = [
            crs(rows[1], rows[2]),
            crs(rows[2], rows[0]),
            crs(rows[0], rows[1]),
        ];
        let mut best = 0;
        for k in 1..3 {
            if n[k].abs() > n[best].abs() {
                best = k;
            }
        }
        let nz = n[best];
        if !(nz.abs() > 0.0) {
            return None;
        }
        let (i, j) = ((best + 1) % 3, (best + 2) % 3);
        let txy = [
            (b[i] * rows[j][1] - b[j] * rows[i][1]) / nz,
            (rows[i][0] * b[j] - rows[j][0] * b[i]) / nz,
        ];
        let l0 = self.l[0];
        let d0 = [txy[0] - centres[0][0], txy[1] - centres[0][1]];
        let h2 = l0 * l0 - square(d0);
        if h2 < -1e-8 * l0 * l0 || !h2.is_finite() {
            return None;
        }
        let h = h2.max(0.0).sqrt();
        let mut pair = LevelPair {
            txy,
            zc: self.z[0],
            h,
            residual: 0.0,
            rows_up: [[0.0; 4]; 4],
        };
        for (k, centre) in centres.iter().enumerate() {
            let d = [txy[0] - centre[0], txy[1] - centre[1]];
            let l = self.l[k];
            let inv_l = 1.0 / l;
            let r = (square(d) + h * h - l * l) * 0.5 * inv_l;
            pair.residual = pair.residual.max(r.abs());
            // R(φ) Mp_k and its φ-derivative (−ry, rx), as the polish has them
            let [px, py] = self.p[k];
            let (rx, ry) = (c * px - s * py, s * px + c * py);
            let yaw = (d[1] * rx - d[0] * ry) * inv_l;
            pair.rows_up[k] = [d[0] * inv_l, d[1] * inv_l, h * inv_l, yaw / scale];
        }
        Some(pair)
    }

    /// The TCPs at a root φ of the eliminated equation: `N/D` (F3), or (F7)
    /// where the system has rank 2 (always in the level case).
    pub(crate) fn tcps_at(&self, c: f64, s: f64) -> Tcps {
        let lin = self.linear(c, s);
        let n = lin.crosses();
        let mut out = Tcps {
            len: 0,
            tcp: [[0.0; 3]; 2],
        };
        if !self.level {
            let d = dot(lin.rows[0], n[0]);
            let norm = lin.rows.iter().map(|r| dot(*r, *r).sqrt()).product::<f64>();
            if d.abs() > RANK_TWO * norm {
                let mut t = [0.0; 3];
                for (i, ti) in t.iter_mut().enumerate() {
                    *ti = (lin.b[0] * n[0][i] + lin.b[1] * n[1][i] + lin.b[2] * n[2][i]) / d;
                }
                out.tcp[0] = t;
                out.len = 1;
                return out;
            }
        }
        // (F7): the pair of rows with the largest cross product; n[k] is
        // the cross product of the two rows other than k
        let mut best = 0;
        let mut best_norm = 0.0;
        for (k, nk) in n.iter().enumerate() {
            let norm = dot(*nk, *nk).sqrt();
            if norm > best_norm {
                best = k;
                best_norm = norm;
            }
        }
        if !(best_norm > 0.0) {
            return out;
        }
        let (i, j) = ((best + 1) % 3, (best + 2) % 3);
        let nu = n[best].map(|v| v / best_norm);
        let (ri, rj) = (lin.rows[i], lin.rows[j]);
        let a = cross(rj, nu);
        let bb = cross(nu, ri);
        let tp = [0, 1, 2].map(|k| (lin.b[i] * a[k] + lin.b[j] * bb[k]) / best_norm);
        // sphere 0 along the line: λ² + 2 λ n·d + |d|² − l_0² = 0
        let dv = [tp[0] - lin.c0[0], tp[1] - lin.c0[1], tp[2] - lin.c0[2]];
        let nd = dot(nu, dv);
        let l0 = self.l[0];
        let disc = nd * nd - (dot(dv, dv) - l0 * l0);
        if disc < -1e-8 * l0 * l0 || !disc.is_finite() {
            return out;
        }
        let root = disc.max(0.0).sqrt();
        for lambda in [-nd - root, -nd + root] {
            out.tcp[out.len] = [0, 1, 2].map(|k| tp[k] + lambda * nu[k]);
            out.len += 1;
            if root == 0.0 {
                break;
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spheres(name: &str, q: [f64; 3]) -> (Manipulator, Spheres) {
        let m = crate::presets::get(name).unwrap();
        let s = Spheres::new(&m, &q.map(f64::sin_cos));
        (m, s)
    }

    /// A manipulator whose sphere centres are not level: every upper-arm
    /// joint height changed a little (home re-solved by the model).
    fn tilted() -> Manipulator {
        let mut spec = crate::presets::spec("tau-triangular").unwrap();
        for (i, arm) in spec.arms.iter_mut().enumerate() {
            for link in arm.links.iter_mut() {
                let dh = 0.05 * (i as f64 + 1.0);
                link.h += dh;
                link.p[2] += 0.3 * dh;
            }
        }
        // keep home: re-close it by the link lengths
        let m0 = crate::presets::get("tau-triangular").unwrap();
        let h = m0.home();
        let (s, c) = h.phi.sin_cos();
        for (i, arm) in spec.arms.iter_mut().enumerate() {
            for link in arm.links.iter_mut() {
                link.l += crate::formulas::closure::link_error(link, h.q[i], h.tcp, c, s);
            }
        }
        spec.home.tcp = h.tcp;
        spec.home.yaw = h.phi;
        Manipulator::new(spec).unwrap()
    }

    /// Direct evaluation of (F4): solve (F2) with nalgebra, then sphere 0
    /// times D².
    fn direct_f(s: &Spheres, phi: f64) -> f64 {
        let (sn, cs) = phi.sin_cos();
        let lin = s.linear(cs, sn);
        let mm = nalgebra::Matrix3::from_fn(|r, c| lin.rows[r][c]);
        let d = mm.determinant();
        let t = mm
            .lu()
            .solve(&nalgebra::Vector3::new(lin.b[0], lin.b[1], lin.b[2]))
            .unwrap();
        let c0 = s.centre(0, cs, sn);
        let e = (t[0] - c0[0]).powi(2) + (t[1] - c0[1]).powi(2) + (t[2] - c0[2]).powi(2)
            - s.l[0] * s.l[0];
        d * d * e
    }

    #[test]
    fn the_trigonometric_polynomial_is_the_eliminated_equation() {
        let m = tilted();
        for q in [m.home().q, [0.3, -1.0, 2.0], [1.0, 1.5, -2.5]] {
            let s = Spheres::new(&m, &q.map(f64::sin_cos));
            assert!(!s.level);
            let p = s.equation();
            assert_eq!(p.degree, 4);
            let size = (0..=4).map(|k| p.a[k].abs() + p.b[k].abs()).sum::<f64>();
            for phi in [-3.0, -1.3, 0.2, 0.77, 2.9] {
                let direct = direct_f(&s, phi);
                let (value, _) = p.eval(phi);
                assert!(
                    (value - direct).abs() <= 1e-11 * size,
                    "{value} vs {direct}"
                );
                let (mine, _) = s.general(phi.cos(), phi.sin());
                assert!((mine - direct).abs() <= 1e-11 * size);
            }
            // the degree is 4, not less: sampled at 32 points, no harmonic
            // above 4, and the 4th present
            let mut h = [0.0_f64; 8];
            for (k, hk) in h.iter_mut().enumerate() {
                let (mut re, mut im) = (0.0, 0.0);
                for j in 0..32 {
                    let phi = core::f64::consts::TAU * j as f64 / 32.0;
                    let (v, _) = s.general(phi.cos(), phi.sin());
                    re += v * (k as f64 * phi).cos() / 16.0;
                    im += v * (k as f64 * phi).sin() / 16.0;
                }
                *hk = f64::hypot(re, im);
            }
            assert!(h[5].abs() + h[6].abs() + h[7].abs() < 1e-12 * size);
            assert!(p.a[4].hypot(p.b[4]) > 1e-6 * size);
        }
    }

    #[test]
    fn the_closed_form_level_equation_is_its_sampled_one() {
        use crate::formulas::trig_roots::FIFTHS;
        for (name, q) in [
            ("tau-triangular", [0.4, -0.9, 1.7]),
            ("symmetric-parallel", [1.0, 2.5, -2.0]),
            ("symmetric-quadrilateral", [-0.3, 0.8, 3.0]),
            ("triangular-411-a", [0.2, 2.2, -1.1]),
        ] {
            let (_, s) = spheres(name, q);
            assert!(s.level);
            let mut samples = [0.0; 5];
            let mut size = 0.0_f64;
            for (j, &(c, sn)) in FIFTHS.iter().enumerate() {
                let (v, magnitude) = s.level_equation(c, sn);
                samples[j] = v;
                size = size.max(magnitude);
            }
            let sampled = TrigPoly::from_samples(&samples, &FIFTHS, SAMPLE_ROUNDING * size);
            let closed = s.equation();
            assert_eq!(closed.degree, 2);
            for k in 0..=2 {
                assert!(
                    (closed.a[k] - sampled.a[k]).abs() <= 1e-13 * size,
                    "{name} a{k}"
                );
                assert!(
                    (closed.b[k] - sampled.b[k]).abs() <= 1e-13 * size,
                    "{name} b{k}"
                );
            }
            // the closed form's rounding level bounds the sampled one's
            // within a small factor (same order, never below it)
            assert!(closed.noise >= sampled.noise && closed.noise <= 8.0 * sampled.noise);
        }
    }

    #[test]
    fn level_roots_by_factoring_are_those_of_the_isolation() {
        // the forward kinematics' own equations, for arm angles of reachable
        // poses and uniformly random ones, on every preset
        let (mut certified, mut total) = (0, 0);
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            for q in crate::test_support::arm_readings(&m, 400, 0xfeed) {
                let s = Spheres::new(&m, &q.map(f64::sin_cos));
                let p = s.equation();
                assert_eq!(p.degree, 2);
                let isolated = p.roots_isolated();
                total += 1;
                if let Some(factored) = p.roots_factored() {
                    certified += 1;
                    assert_eq!(factored.len, isolated.len, "{name} {q:?}");
                    for (a, b) in factored.as_slice().iter().zip(isolated.as_slice()) {
                        let d = (a - b).abs();
                        assert!(d.min(core::f64::consts::TAU - d) < 1e-9, "{name} {q:?}");
                    }
                }
            }
        }
        eprintln!("certified {certified} of {total}");
        assert!(certified * 100 >= total * 95, "{certified} of {total}");
    }

    #[test]
    fn level_centres_give_the_degree_two_compatibility_equation() {
        let (_, s) = spheres("tau-triangular", [0.4, -0.9, 1.7]);
        assert!(s.level);
        let p = s.equation();
        assert_eq!(p.degree, 2);
        for phi in [-2.0f64, 0.1, 1.4] {
            let (sn, cs) = phi.sin_cos();
            let lin = s.linear(cs, sn);
            let direct =
                nalgebra::Matrix3::from_fn(|r, c| if c < 2 { lin.rows[r][c] } else { lin.b[r] })
                    .determinant();
            assert!(
                (p.eval(phi).0 - direct).abs() < 1e-12 * (1.0 + direct.abs()),
                "{} vs {direct}",
                p.eval(phi).0
            );
            // D ≡ 0 here, so (F4) degenerates to |N|² = N_z² = G²: its
            // double roots carry no height information
            let (f, size) = s.general(cs, sn);
            assert!((f - direct * direct).abs() <= 1e-12 * size.max(1.0));
        }
    }

    #[test]
    fn home_is_a_root_and_its_tcp_is_recovered() {
        for m in [crate::presets::get("symmetric-parallel").unwrap(), tilted()] {
            let h = m.home();
            let s = Spheres::new(&m, &h.q.map(f64::sin_cos));
            let p = s.equation();
            let roots = p.roots();
            let near = roots
                .as_slice()
                .iter()
                .find(|r| crate::formulas::arm::wrap(**r - h.phi).abs() < 1e-9);
            assert!(near.is_some(), "{:?} vs {}", roots.as_slice(), h.phi);
            let (sn, cs) = h.phi.sin_cos();
            let tcps = s.tcps_at(cs, sn);
            assert!((0..tcps.len).any(|i| {
                let t = tcps.tcp[i];
                (0..3).all(|k| (t[k] - h.tcp[k]).abs() < 1e-9)
            }));
        }
    }
}
