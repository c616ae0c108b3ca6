//! Degree 2 (the forward kinematics' level case) in closed form, with a
//! certificate (R4)–(R5): the half-angle quartic factored by Ferrari's
//! method into two real quadratics, each root polished on `P`.

use crate::formulas::quartic;
use crate::formulas::trig_roots::found::{TrigRoots, SIMPLE_MERGE};
use crate::formulas::trig_roots::poly::TrigPoly;
use crate::formulas::trig_roots::tables::{GRID, GRID_POINTS};
use crate::formulas::trig_roots::turn::turned;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// How far above its rounding level `|P|` must be between two roots for
/// the factored degree 2 to report them as distinct without isolating.
const CERTAIN: f64 = 1e4;

impl TrigPoly {
    /// [`Self::roots`] at degree 2 (the forward kinematics' level case) by
    /// factoring, with a certificate; `None` (isolate instead) when the
    /// certificate fails: roots closer than it can tell apart, a touching
    /// root, a minimum of `|P|` near its rounding level.
    ///
    /// With `θ = φ − φ_0`, `t = tan(θ/2)` and `φ_0 + π` the point of largest
    /// `|P|` among eight (so that the leading coefficient is `P(φ_0 + π)`,
    /// as large as it gets), `(1 + t²)² P` is a quartic `Q(t)` (the
    /// half-angle images of `cos kθ`, `sin kθ`), factored by Ferrari
    /// ([`quartic`]) as `Q = lead (Q₁ Q₂ + E)`. Each monic quadratic factor
    /// divided by `1 + t²` is of degree 1 in θ,
    ///
    /// ```text
    /// g_i = (t² + s_i t + u_i)/(1 + t²) = B_i + A_i cos(θ − θ_i),
    /// B_i = (1 + u_i)/2,  A_i = hypot(u_i − 1, s_i)/2,                      (R4)
    /// ```
    ///
    /// so `P/lead = g₁ g₂ + e` with `|e| ≤ η = Σ|E_j| + (rounding of P)/|lead|`
    /// (every `|t^j|/(1 + t²)²` is at most 1) and `|e′| ≤ 4η`. Then (R5):
    ///
    /// * both factors without real roots (`A_i < |B_i|`): `|g_i| ≥ μ_i =
    ///   |B_i| − A_i`, and `μ₁ μ₂ > 2η` proves that `P` has no real root;
    /// * `g₁` with two, `g₂` without: a root of `P` has `|g₁| ≤ δ = 2η/μ₂`,
    ///   two short arcs around the zeros of `g₁` when `δ ≤ (A₁ − |B₁|)/4`;
    ///   on them `|P′/lead| ≥ μ₂ σ − δ A₂ − 4η > 0` with
    ///   `σ = √(A₁² − (|B₁| + δ)²)`, and `P` changes sign across each: exactly
    ///   one root per arc, two in all;
    /// * both with two: four distinct polished roots with `P` changing sign
    ///   between consecutive ones around the circle are all of them (the
    ///   degree allows no more).
    ///
    /// Each root of a factor is polished by Halley's method on `P` itself.
    pub(crate) fn roots_factored(&self) -> Option<TrigRoots> {
        let mut out = TrigRoots::EMPTY;
        let mut size = self.a[0].abs();
        for k in 1..=2 {
            size += self.a[k].abs() + self.b[k].abs();
        }
        let noise = self.noise + 16.0 * f64::EPSILON * size;
        if !(noise.is_finite() && size.is_finite()) {
            return None;
        }
        if size <= noise {
            return Some(out);
        }
        // φ_0 + π: the largest |P| of the eight points kπ/4, from the
        // coefficients (cos, sin of φ and 2φ there are 0, ±1, ±√2/2)
        let (e1, e2) = (self.a[0] + self.a[2], self.a[0] - self.a[2]);
        let half_root = core::f64::consts::FRAC_1_SQRT_2;
        let f1 = half_root * (self.a[1] + self.b[1]);
        let f2 = half_root * (self.b[1] - self.a[1]);
        let (g1, g2) = (self.a[0] + self.b[2], self.a[0] - self.b[2]);
        let values = [
            e1 + self.a[1],
            g1 + f1,
            e2 + self.b[1],
            g2 + f2,
            e1 - self.a[1],
            g1 - f1,
            e2 - self.b[1],
            g2 - f2,
        ];
        let (mut far, mut far_value) = (0, 0.0_f64);
        for (i, &value) in values.iter().enumerate() {
            if value.abs() > far_value.abs() {
                far = i;
                far_value = value;
            }
        }
        let (c_far, s_far) = GRID[far * GRID_POINTS / 8];
        let (c0, s0) = (-c_far, -s_far);
        let phi0 = core::f64::consts::TAU * far as f64 / 8.0 - core::f64::consts::PI;
        // coefficients in θ
        let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
        let (mut ck, mut sk) = (1.0, 0.0);
        for k in 0..=2 {
            a[k] = self.a[k] * ck + self.b[k] * sk;
            b[k] = -self.a[k] * sk + self.b[k] * ck;
            (ck, sk) = (ck * c0 - sk * s0, sk * c0 + ck * s0);
        }
        // Q(t), lowest first: (1 + t²)² = 1 + 2t² + t⁴,
        // (1 + t²)(1 − t²) = 1 − t⁴, (1 + t²) 2t = 2t + 2t³,
        // Re (1 + it)⁴ = 1 − 6t² + t⁴, Im (1 + it)⁴ = 4t − 4t³
        let q = [
            a[0] + a[1] + a[2],
            2.0 * b[1] + 4.0 * b[2],
            2.0 * a[0] - 6.0 * a[2],
            2.0 * b[1] - 4.0 * b[2],
            a[0] - a[1] + a[2],
        ];
        let lead = q[4];
        if !(lead.abs() > noise) {
            return None;
        }
        let monic = [q[0] / lead, q[1] / lead, q[2] / lead, q[3] / lead];
        let factors = quartic::factor(monic[3], monic[2], monic[1], monic[0])?;
        let [f1, f2] = factors;
        let product = [
            f1.u * f2.u,
            f1.s * f2.u + f2.s * f1.u,
            f1.u + f2.u + f1.s * f2.s,
            f1.s + f2.s,
        ];
        let mut eta = noise / lead.abs();
        for j in 0..4 {
            eta += (monic[j] - product[j]).abs() + 8.0 * f64::EPSILON * monic[j].abs();
        }
        eta += 8.0 * f64::EPSILON;
        let shape = |f: &quartic::Quadratic| {
            (
                0.5 * (1.0 + f.u),
                0.5 * ((f.u - 1.0) * (f.u - 1.0) + f.s * f.s).sqrt(),
            )
        };
        let ((b1, a1), (b2, a2)) = (shape(&f1), shape(&f2));
        let (real1, real2) = (a1 > b1.abs(), a2 > b2.abs());
        // the roots in t of the factors with real roots, once certified
        let mut ts = [0.0; 4];
        let count = match (real1, real2) {
            (false, false) => {
                return ((b1.abs() - a1) * (b2.abs() - a2) > 2.0 * eta).then_some(out);
            }
            (true, true) => {
                ts[..2].copy_from_slice(&f1.real_roots()?);
                ts[2..].copy_from_slice(&f2.real_roots()?);
                4
            }
            _ => {
                let (real, (br, ar), (bc, ac)) = if real1 {
                    (f1, (b1, a1), (b2, a2))
                } else {
                    (f2, (b2, a2), (b1, a1))
                };
                let mu = bc.abs() - ac;
                let delta = 2.0 * eta / mu;
                if !(delta <= 0.25 * (ar - br.abs())) {
                    return None;
                }
                let reach = br.abs() + delta;
                let sigma = (ar * ar - reach * reach).sqrt();
                if !(mu * sigma > 2.0 * (delta * ac + 4.0 * eta)) {
                    return None;
                }
                ts[..2].copy_from_slice(&real.real_roots()?);
                2
            }
        };
        let mut phis = [(0.0, (1.0, 0.0)); 4];
        for (slot, &t) in phis.iter_mut().zip(&ts[..count]) {
            let w = 1.0 / (1.0 + t * t);
            let (ct, st) = ((1.0 - t * t) * w, 2.0 * t * w);
            let (c, s) = (c0 * ct - s0 * st, s0 * ct + c0 * st);
            let (phi, cs, residual) = self.polish_root(phi0 + 2.0 * t.atan(), c, s, noise);
            if !(residual <= 4.0 * noise) {
                return None;
            }
            let phi = if phi < 0.0 {
                phi + core::f64::consts::TAU
            } else if phi >= core::f64::consts::TAU {
                phi - core::f64::consts::TAU
            } else {
                phi
            };
            *slot = (phi, cs);
        }
        let roots = &mut phis[..count];
        roots.sort_unstable_by(|x, y| x.0.total_cmp(&y.0));
        // P changes sign between consecutive roots, by a wide margin: its
        // value at the arcs' midpoints alternates in sign and is far above
        // its rounding level (closer, the roots are nearly a touching one,
        // which the isolation decides as it always has)
        let mut signs = [false; 4];
        for i in 0..count {
            let (phi, (c, s)) = roots[i];
            let (next, (cn, sn)) = roots[(i + 1) % count];
            let gap = if i + 1 == count {
                next + core::f64::consts::TAU - phi
            } else {
                next - phi
            };
            if !(gap > 1e-6) {
                return None;
            }
            // the arc's midpoint: the chord's, normalised (the other side
            // for an arc beyond π)
            let (cm, sm) = (c + cn, s + sn);
            let norm = (cm * cm + sm * sm).sqrt();
            let side = if gap < core::f64::consts::PI {
                1.0
            } else {
                -1.0
            };
            let (f, _) = self.eval_cs_n::<2>(side * cm / norm, side * sm / norm);
            if !(f.abs() > CERTAIN * noise) {
                return None;
            }
            signs[i] = f > 0.0;
        }
        if (0..count).any(|i| signs[i] == signs[(i + 1) % count]) {
            return None;
        }
        for &(phi, cs) in roots.iter() {
            out.push(phi, cs, SIMPLE_MERGE);
        }
        (out.len == count).then_some(out)
    }

    /// Halley's method on `P` (degree 2) from a root of one of its factors:
    /// one step, taken without another evaluation, from a start where `|P|`
    /// is within its rounding level `noise`; else at most three, each kept
    /// only if it reduces `|P|`. Returns the root, its `(cos φ, sin φ)` and
    /// `|P|` at the last point evaluated.
    fn polish_root(
        &self,
        mut phi: f64,
        mut c: f64,
        mut s: f64,
        noise: f64,
    ) -> (f64, (f64, f64), f64) {
        let (mut f, mut d, mut d2) = self.eval_cs_n2::<2>(c, s);
        let start = f.abs();
        for iteration in 0..3 {
            let denominator = 2.0 * d * d - f * d2;
            if f == 0.0 || denominator == 0.0 {
                break;
            }
            let next = phi - 2.0 * f * d / denominator;
            if !((next - phi).abs() <= 0.25) {
                break;
            }
            let (cn, sn) = turned(phi, c, s, next);
            if iteration == 0 && start <= noise {
                // at rounding level already: the step refines below it
                return (next, (cn, sn), start);
            }
            let (fn_, dn, d2n) = self.eval_cs_n2::<2>(cn, sn);
            if !(fn_.abs() < f.abs()) {
                break;
            }
            (phi, c, s, f, d, d2) = (next, cn, sn, fn_, dn, d2n);
        }
        (phi, (c, s), f.abs())
    }
}
