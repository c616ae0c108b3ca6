//! A real quartic as the product of two real quadratics (Ferrari), for the
//! forward kinematics' level-case equation (`trig_roots`): no iteration
//! beyond two Newton steps on the resolvent cubic.
//!
//! For the monic quartic `t⁴ + a t³ + b t² + c t + d`, with `t = y − a/4`,
//!
//! ```text
//! y⁴ + p y² + q y + r,   p = b − 3a²/8,  q = c − ab/2 + a³/8,
//!                        r = d − ac/4 + a²b/16 − 3a⁴/256,                 (Q1)
//! ```
//!
//! and with `m` the largest real root of the resolvent cubic
//! `m³ + p m² + (p²/4 − r) m − q²/8` (positive when `q ≠ 0`), `σ = √(2m)`:
//!
//! ```text
//! y⁴ + p y² + q y + r = (y² + σ y + ρ₁)(y² − σ y + ρ₂),
//! ρ₁,₂ = p/2 + m ∓ q/(2σ)                                                 (Q2)
//! ```
//!
//! (`q = 0`, `m = 0`: the biquadratic `(y² + α)(y² + β)`, or `ρ₁ = ρ₂ = √r`,
//! `σ = √(2√r − p)` when `α, β` are complex). The caller measures how well
//! the product reproduces the quartic (its backward error): a poor
//! factorization is detected there, not trusted.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// A monic real quadratic `t² + s t + u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Quadratic {
    pub s: f64,
    pub u: f64,
}

impl Quadratic {
    /// Its real roots, ascending, if any (`None` for a complex pair):
    /// without cancellation.
    pub(crate) fn real_roots(&self) -> Option<[f64; 2]> {
        let disc = self.s * self.s - 4.0 * self.u;
        if !(disc >= 0.0) {
            return None;
        }
        let h = -0.5 * (self.s + self.s.signum() * disc.sqrt());
        let (r1, r2) = if h == 0.0 {
            (0.0, 0.0)
        } else {
            (h, self.u / h)
        };
        Some([r1.min(r2), r1.max(r2)])
    }
}

/// The monic quartic `t⁴ + a t³ + b t² + c t + d` as two monic real
/// quadratics (Q1)–(Q2); `None` when the coefficients are not finite.
pub(crate) fn factor(a: f64, b: f64, c: f64, d: f64) -> Option<[Quadratic; 2]> {
    if !(a.is_finite() && b.is_finite() && c.is_finite() && d.is_finite()) {
        return None;
    }
    let a2 = a * a;
    let p = b - 0.375 * a2;
    let q = c - 0.5 * a * b + 0.125 * a2 * a;
    let r = d - 0.25 * a * c + a2 * b / 16.0 - 3.0 * a2 * a2 / 256.0;
    let m = largest_cubic_root(p, 0.25 * p * p - r, -0.125 * q * q);
    let (sigma, rho1, rho2) = if m > 0.0 && q != 0.0 {
        let sigma = (2.0 * m).sqrt();
        let half = q / (2.0 * sigma);
        (sigma, 0.5 * p + m - half, 0.5 * p + m + half)
    } else {
        // q = 0: y⁴ + p y² + r
        let disc = p * p - 4.0 * r;
        if disc >= 0.0 {
            let root = disc.sqrt();
            let alpha = 0.5 * (p - p.signum() * root);
            let beta = if alpha != 0.0 {
                r / alpha
            } else {
                0.5 * (p + p.signum() * root)
            };
            (0.0, alpha, beta)
        } else {
            let rho = r.sqrt();
            ((2.0 * rho - p).max(0.0).sqrt(), rho, rho)
        }
    };
    // back to t = y − a/4: (t + a/4)² ± σ (t + a/4) + ρ
    let shift = 0.25 * a;
    let quadratic = |sign: f64, rho: f64| Quadratic {
        s: 2.0 * shift + sign * sigma,
        u: shift * shift + sign * sigma * shift + rho,
    };
    let out = [quadratic(1.0, rho1), quadratic(-1.0, rho2)];
    out.iter()
        .all(|f| f.s.is_finite() && f.u.is_finite())
        .then_some(out)
}

/// The largest real root of `m³ + e m² + f m + g`: the closed form
/// (Cardano, or the trigonometric form for three real roots), then two
/// Newton steps.
fn largest_cubic_root(e: f64, f: f64, g: f64) -> f64 {
    // m = y − e/3: y³ + P y + R
    let shift = e / 3.0;
    let p = f - e * shift;
    let r = (2.0 * shift * shift - f) * shift + g;
    let half = 0.5 * r;
    let third = p / 3.0;
    let disc = half * half + third * third * third;
    let y = if disc > 0.0 {
        let u = (-half - half.signum() * disc.sqrt()).cbrt();
        if u == 0.0 {
            0.0
        } else {
            u - third / u
        }
    } else if third == 0.0 {
        0.0
    } else {
        // three real roots: the largest is 2 √(−P/3) cos(α/3)
        let rr = (-third).sqrt();
        let cos3 = (-half / (rr * rr * rr)).clamp(-1.0, 1.0);
        2.0 * rr * (cos3.acos() / 3.0).cos()
    };
    let mut m = y - shift;
    for _ in 0..2 {
        let value = ((m + e) * m + f) * m + g;
        let slope = (3.0 * m + 2.0 * e) * m + f;
        if slope != 0.0 && value != 0.0 {
            let next = m - value / slope;
            if next.is_finite() {
                m = next;
            }
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    fn expand(f: &[Quadratic; 2]) -> [f64; 4] {
        let [g, h] = f;
        [
            g.s + h.s,
            g.u + h.u + g.s * h.s,
            g.s * h.u + h.s * g.u,
            g.u * h.u,
        ]
    }

    #[test]
    fn the_product_is_the_quartic() {
        for [a, b, c, d] in [
            [0.3, -2.0, 0.7, 0.4],
            [-1.0, 0.5, 3.0, -2.0],
            [0.0, 2.0, 0.0, 1.0],  // q = 0, complex α, β: (t² + 1)²
            [0.0, -5.0, 0.0, 4.0], // q = 0: (t² − 1)(t² − 4)
            [4.0, 6.0, 4.0, 1.0],  // (t + 1)⁴
            [1e-3, 3.0, -1e-2, 0.5],
        ] {
            let f = factor(a, b, c, d).unwrap();
            let e = expand(&f);
            for (got, want) in e.iter().zip([a, b, c, d]) {
                assert!(
                    (got - want).abs() < 1e-12 * (1.0 + want.abs()),
                    "{e:?} vs {a} {b} {c} {d}"
                );
            }
        }
    }

    #[test]
    fn real_roots_of_the_factors_are_the_quartics() {
        // (t − 1)(t + 2)(t − 0.5)(t − 3)
        let roots = [1.0, -2.0, 0.5, 3.0];
        let mut p = [1.0, 0.0, 0.0, 0.0, 0.0]; // highest first
        for (deg, r) in roots.into_iter().enumerate() {
            let mut q = [0.0; 5];
            for i in 0..=deg {
                q[i] += p[i];
                q[i + 1] -= r * p[i];
            }
            p = q;
        }
        let f = factor(p[1], p[2], p[3], p[4]).unwrap();
        let mut found: Vec<f64> = f.iter().flat_map(|g| g.real_roots().unwrap()).collect();
        found.sort_by(f64::total_cmp);
        for (got, want) in found.iter().zip([-2.0, 0.5, 1.0, 3.0]) {
            assert!((got - want).abs() < 1e-12, "{found:?}");
        }
        assert!(Quadratic { s: 0.0, u: 1.0 }.real_roots().is_none());
    }
}
