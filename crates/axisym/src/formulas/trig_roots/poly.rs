//! The trigonometric polynomial (R1): its coefficients from samples, and
//! its value and derivatives from `(cos φ, sin φ)`.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Highest degree handled.
pub(crate) const MAX_DEGREE: usize = 4;

/// A trigonometric polynomial (R1) of degree ≤ [`MAX_DEGREE`], with the
/// absolute rounding level of the values it was built from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct TrigPoly {
    /// The degree `n` (coefficients above it are zero).
    pub degree: usize,
    /// `a_0 … a_n`.
    pub a: [f64; MAX_DEGREE + 1],
    /// `b_0 (= 0) … b_n`.
    pub b: [f64; MAX_DEGREE + 1],
    /// Absolute rounding level of a value of `P`.
    pub noise: f64,
}

impl TrigPoly {
    /// The polynomial of degree `n` through `2n + 1` samples at
    /// `φ_j = 2πj/(2n + 1)`, with the `(cos, sin)` of those angles in
    /// `table`, and `noise` the rounding level of a sample.
    pub(crate) fn from_samples(samples: &[f64], table: &[(f64, f64)], noise: f64) -> Self {
        let count = samples.len();
        let degree = ((count - 1) / 2).min(MAX_DEGREE);
        let mut a = [0.0; MAX_DEGREE + 1];
        let mut b = [0.0; MAX_DEGREE + 1];
        for k in 0..=degree {
            let (mut sa, mut sb) = (0.0, 0.0);
            for (j, e) in samples.iter().enumerate() {
                let (c, s) = table[(k * j) % count];
                sa += e * c;
                sb += e * s;
            }
            let w = if k == 0 { 1.0 } else { 2.0 } / count as f64;
            a[k] = w * sa;
            b[k] = w * sb;
        }
        TrigPoly {
            degree,
            a,
            b,
            noise,
        }
    }

    /// Whether `P` vanishes identically, to its rounding level (or is not
    /// finite): then it has no isolated root.
    pub(crate) fn is_zero(&self) -> bool {
        let mut size = self.a[0].abs();
        for k in 1..=self.degree {
            size += self.a[k].hypot(self.b[k]);
        }
        !(size > self.noise + 16.0 * f64::EPSILON * size)
    }

    /// `P(φ)` and `P′(φ)` from `(cos φ, sin φ)`.
    #[cfg(test)]
    pub(crate) fn eval_cs(&self, c: f64, s: f64) -> (f64, f64) {
        match self.degree {
            0 => (self.a[0], 0.0),
            1 => self.eval_cs_n::<1>(c, s),
            2 => self.eval_cs_n::<2>(c, s),
            3 => self.eval_cs_n::<3>(c, s),
            _ => self.eval_cs_n::<4>(c, s),
        }
    }

    /// `P`, `P′` and `P″` from `(cos φ, sin φ)`, for degree `N` (≥ the
    /// polynomial's).
    #[inline(always)]
    pub(super) fn eval_cs_n2<const N: usize>(&self, c: f64, s: f64) -> (f64, f64, f64) {
        let (mut ck, mut sk) = (1.0, 0.0);
        let (mut value, mut slope, mut curvature) = (self.a[0], 0.0, 0.0);
        for k in 1..=N {
            let next = (ck * c - sk * s, sk * c + ck * s);
            ck = next.0;
            sk = next.1;
            let kf = k as f64;
            let even = self.a[k] * ck + self.b[k] * sk;
            value += even;
            slope += kf * (self.b[k] * ck - self.a[k] * sk);
            curvature -= kf * kf * even;
        }
        (value, slope, curvature)
    }

    /// `eval_cs` (the tests' reference evaluation) for degree `N` (≥ the polynomial's): the loop
    /// unrolled.
    #[inline(always)]
    pub(super) fn eval_cs_n<const N: usize>(&self, c: f64, s: f64) -> (f64, f64) {
        let (mut ck, mut sk) = (1.0, 0.0);
        let (mut value, mut slope) = (self.a[0], 0.0);
        for k in 1..=N {
            let next = (ck * c - sk * s, sk * c + ck * s);
            ck = next.0;
            sk = next.1;
            value += self.a[k] * ck + self.b[k] * sk;
            slope += k as f64 * (self.b[k] * ck - self.a[k] * sk);
        }
        (value, slope)
    }

    /// `P(φ)` and `P′(φ)`.
    #[cfg(test)]
    pub(crate) fn eval(&self, phi: f64) -> (f64, f64) {
        let (s, c) = phi.sin_cos();
        self.eval_cs(c, s)
    }
}
