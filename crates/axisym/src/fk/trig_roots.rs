//! Every real root of a trigonometric polynomial of degree ≤ 4 over one
//! period, without an initial guess: the root finder of the forward
//! kinematics' eliminated equation (see [`super::elimination`]).
//!
//! A trigonometric polynomial
//!
//! ```text
//! P(φ) = a_0 + Σ_{k=1..n} (a_k cos kφ + b_k sin kφ)          (R1)
//! ```
//!
//! of degree `n` is fixed by `2n + 1` equally spaced samples, exactly: its
//! Fourier coefficients are their discrete Fourier transform (as in the
//! IK's `yaw_roots`). It has at most `2n` real roots per period.
//!
//! The roots are isolated on the circle itself, so no root hides at
//! infinity (the half-angle substitution of `yaw_roots` needs a rotation for
//! that) and no polynomial of twice the degree is formed. `P` and `P′` are
//! evaluated on a grid of 32 points (cosines from a table, no trigonometric
//! call). On each grid interval `[u, v]`, Taylor's theorem with
//! `|P″| ≤ M_2 = Σ k² hypot(a_k, b_k)` bounds `P` from below,
//!
//! ```text
//! |P(u + δ)| ≥ |P(u)| − δ |P′(u)| − δ² M_2 / 2,   0 ≤ δ ≤ (v − u)/2     (R2)
//! ```
//!
//! (and alike from `v`), and `|P′| ≥ |P′(u)| − δ M_2` bounds its slope. An
//! interval is either *excluded* (the bound (R2) exceeds the rounding level
//! of `P` from both ends: no root), or *monotone* (the slope bound keeps
//! `P′` away from zero with one sign: at most one root, present exactly when
//! the ends differ in sign; it is refined by Newton's method kept inside the
//! bracket), or it is halved. Halving stops at a width of about 1e-13 rad;
//! such an interval is a touching (double) root when `|P|` there is within
//! the rounding level. So every real root is found, and no root is reported
//! where `|P|` provably exceeds its rounding level.
//!
//! Fixed-size arrays throughout: no heap allocation.

/// Highest degree handled.
pub(crate) const MAX_DEGREE: usize = 4;

/// Most real roots in one period.
pub(crate) const MAX_ROOTS: usize = 2 * MAX_DEGREE;

/// Capacity of the root list: a flat stretch of `P` at rounding level (a
/// touching root) may be reported at a few points, so room is left beyond
/// [`MAX_ROOTS`]; the caller merges what describes one configuration.
pub(crate) const ROOT_CAPACITY: usize = 2 * MAX_ROOTS;

/// Two refined simple roots closer than this (rad) are one.
const SIMPLE_MERGE: f64 = 1e-12;

/// A touching root closer than this (rad) to another root is that root.
const TOUCHING_MERGE: f64 = 1e-7;

/// Grid intervals per period.
const GRID_POINTS: usize = 32;

/// Halving stops below this width (rad).
const FINEST: f64 = 1e-13;

/// `(cos, sin)` of `2πi/32`: the grid.
const GRID: [(f64, f64); 32] = [
    (1.0, 0.0),
    (0.9807852804032304, 0.19509032201612825),
    (0.9238795325112867, 0.3826834323650898),
    (0.8314696123025452, 0.5555702330196022),
    (0.7071067811865476, 0.7071067811865475),
    (0.5555702330196023, 0.8314696123025452),
    (0.38268343236508984, 0.9238795325112867),
    (0.19509032201612833, 0.9807852804032304),
    (6.123233995736766e-17, 1.0),
    (-0.1950903220161282, 0.9807852804032304),
    (-0.3826834323650897, 0.9238795325112867),
    (-0.555570233019602, 0.8314696123025455),
    (-0.7071067811865475, 0.7071067811865476),
    (-0.8314696123025453, 0.5555702330196022),
    (-0.9238795325112867, 0.3826834323650899),
    (-0.9807852804032304, 0.1950903220161286),
    (-1.0, 1.2246467991473532e-16),
    (-0.9807852804032304, -0.19509032201612836),
    (-0.9238795325112868, -0.38268343236508967),
    (-0.8314696123025455, -0.555570233019602),
    (-0.7071067811865477, -0.7071067811865475),
    (-0.5555702330196022, -0.8314696123025452),
    (-0.38268343236509034, -0.9238795325112865),
    (-0.19509032201612866, -0.9807852804032303),
    (-1.8369701987210297e-16, -1.0),
    (0.1950903220161283, -0.9807852804032304),
    (0.38268343236509, -0.9238795325112866),
    (0.5555702330196018, -0.8314696123025455),
    (0.7071067811865474, -0.7071067811865477),
    (0.8314696123025452, -0.5555702330196022),
    (0.9238795325112865, -0.3826834323650904),
    (0.9807852804032303, -0.19509032201612872),
];
/// `(cos, sin)` of `2πj/5`: the sample points of a degree-2 polynomial.
pub(crate) const FIFTHS: [(f64, f64); 5] = [
    (1.0, 0.0),
    (0.30901699437494745, 0.9510565162951535),
    (-0.8090169943749473, 0.5877852522924732),
    (-0.8090169943749476, -0.587785252292473),
    (0.30901699437494723, -0.9510565162951536),
];

/// `(cos, sin)` of `2πj/9`: the sample points of a degree-4 polynomial.
pub(crate) const NINTHS: [(f64, f64); 9] = [
    (1.0, 0.0),
    (0.766044443118978, 0.6427876096865393),
    (0.17364817766693041, 0.984807753012208),
    (-0.4999999999999998, 0.8660254037844387),
    (-0.9396926207859083, 0.3420201433256689),
    (-0.9396926207859084, -0.34202014332566866),
    (-0.5000000000000004, -0.8660254037844384),
    (0.17364817766692997, -0.9848077530122081),
    (0.7660444431189778, -0.6427876096865396),
];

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

/// The real roots found, ascending in [0, 2π).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrigRoots {
    pub len: usize,
    pub phi: [f64; ROOT_CAPACITY],
}

impl TrigRoots {
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.phi[..self.len]
    }

    /// Adds a root unless one is within `merge` (rad) of it.
    fn push(&mut self, phi: f64, merge: f64) {
        let apart = |p: f64| {
            let d = (p - phi).abs();
            d.min(std::f64::consts::TAU - d)
        };
        if self.phi[..self.len].iter().any(|&p| apart(p) <= merge) {
            return;
        }
        if self.len < ROOT_CAPACITY {
            self.phi[self.len] = phi;
            self.len += 1;
        }
    }
}

/// One grid interval, with `P` and `P′` at its ends.
#[derive(Debug, Clone, Copy, Default)]
struct Node {
    u: f64,
    v: f64,
    fu: f64,
    du: f64,
    fv: f64,
    dv: f64,
    width: f64,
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
    #[inline]
    pub(crate) fn eval_cs(&self, c: f64, s: f64) -> (f64, f64) {
        let (mut ck, mut sk) = (1.0, 0.0);
        let (mut value, mut slope) = (self.a[0], 0.0);
        for k in 1..=self.degree {
            let next = (ck * c - sk * s, sk * c + ck * s);
            ck = next.0;
            sk = next.1;
            value += self.a[k] * ck + self.b[k] * sk;
            slope += k as f64 * (self.b[k] * ck - self.a[k] * sk);
        }
        (value, slope)
    }

    /// `P(φ)` and `P′(φ)`.
    #[inline]
    pub(crate) fn eval(&self, phi: f64) -> (f64, f64) {
        let (s, c) = phi.sin_cos();
        self.eval_cs(c, s)
    }

    /// `P` and `P′` at grid point `i` (φ = 2πi/32).
    #[inline]
    fn eval_grid(&self, i: usize) -> (f64, f64) {
        let (mut value, mut slope) = (self.a[0], 0.0);
        for k in 1..=self.degree {
            let (ck, sk) = GRID[(k * i) % GRID_POINTS];
            value += self.a[k] * ck + self.b[k] * sk;
            slope += k as f64 * (self.b[k] * ck - self.a[k] * sk);
        }
        (value, slope)
    }

    /// Every real root in one period (R2), ascending in [0, 2π).
    pub(crate) fn roots(&self) -> TrigRoots {
        let mut out = TrigRoots {
            len: 0,
            phi: [0.0; ROOT_CAPACITY],
        };
        let mut m2 = 0.0;
        let mut size = self.a[0].abs();
        for k in 1..=self.degree {
            let r = self.a[k].hypot(self.b[k]);
            m2 += (k * k) as f64 * r;
            size += r;
        }
        // rounding of the evaluation itself, on top of the samples'
        let noise = self.noise + 16.0 * f64::EPSILON * size;
        if !(noise.is_finite() && m2.is_finite()) || size <= noise {
            // identically zero at rounding level, or not finite: no isolated root
            return out;
        }
        let step = std::f64::consts::TAU / GRID_POINTS as f64;
        let mut stack = [Node::default(); 64];
        let (mut f0, mut d0) = self.eval_grid(0);
        let (first_f, first_d) = (f0, d0);
        for i in 0..GRID_POINTS {
            let (f1, d1) = if i + 1 == GRID_POINTS {
                (first_f, first_d)
            } else {
                self.eval_grid(i + 1)
            };
            stack[0] = Node {
                u: i as f64 * step,
                v: (i + 1) as f64 * step,
                fu: f0,
                du: d0,
                fv: f1,
                dv: d1,
                width: step,
            };
            let mut depth = 1;
            while depth > 0 {
                depth -= 1;
                let node = stack[depth];
                if node.fu == 0.0 {
                    out.push(node.u, SIMPLE_MERGE);
                }
                let h = 0.5 * node.width;
                let low_u = node.fu.abs() - h * node.du.abs() - 0.5 * h * h * m2;
                let low_v = node.fv.abs() - h * node.dv.abs() - 0.5 * h * h * m2;
                if low_u > noise && low_v > noise {
                    continue; // excluded
                }
                let monotone = node.du.abs() - h * m2 > 0.0
                    && node.dv.abs() - h * m2 > 0.0
                    && (node.du > 0.0) == (node.dv > 0.0);
                if monotone {
                    if node.fu != 0.0 && node.fv != 0.0 && (node.fu < 0.0) != (node.fv < 0.0) {
                        out.push(self.refine(node), SIMPLE_MERGE);
                    }
                    continue;
                }
                if node.fu.abs() <= noise && node.fv.abs() <= noise {
                    // P at rounding level across the interval: a touching
                    // root (halving would not tell more)
                    out.push(node.u + h, TOUCHING_MERGE);
                    continue;
                }
                if node.width <= FINEST || depth + 2 > stack.len() {
                    let (phi, f) = if node.fu.abs() <= node.fv.abs() {
                        (node.u, node.fu)
                    } else {
                        (node.v, node.fv)
                    };
                    if f.abs() <= noise {
                        out.push(phi, TOUCHING_MERGE);
                    } else if (node.fu < 0.0) != (node.fv < 0.0) {
                        out.push(node.u + h, SIMPLE_MERGE);
                    }
                    continue;
                }
                let mid = node.u + h;
                let (fm, dm) = self.eval(mid);
                // right half below the left one: the left is taken first
                stack[depth] = Node {
                    u: mid,
                    v: node.v,
                    fu: fm,
                    du: dm,
                    fv: node.fv,
                    dv: node.dv,
                    width: h,
                };
                stack[depth + 1] = Node {
                    u: node.u,
                    v: mid,
                    fu: node.fu,
                    du: node.du,
                    fv: fm,
                    dv: dm,
                    width: h,
                };
                depth += 2;
            }
            f0 = f1;
            d0 = d1;
        }
        // intervals are visited left to right, but a refined root may
        // precede a touching one found in an earlier sub-interval: sort
        let roots = &mut out.phi[..out.len];
        roots.sort_by(f64::total_cmp);
        out
    }

    /// The root in a monotone bracket with a sign change: Newton's method
    /// from the secant point, kept inside the bracket (bisection otherwise).
    fn refine(&self, node: Node) -> f64 {
        let (mut u, mut v) = (node.u, node.v);
        let rising = node.fv > node.fu;
        let mut phi = u - node.fu * (v - u) / (node.fv - node.fu);
        for _ in 0..60 {
            if !(phi > u && phi < v) {
                phi = 0.5 * (u + v);
            }
            let (f, d) = self.eval(phi);
            if f == 0.0 {
                return phi;
            }
            if (f > 0.0) == rising {
                v = phi;
            } else {
                u = phi;
            }
            let next = if d != 0.0 { phi - f / d } else { 0.5 * (u + v) };
            if (next - phi).abs() <= 4.0 * f64::EPSILON * (1.0 + phi.abs()) || v - u <= FINEST {
                return next.clamp(u, v);
            }
            phi = next;
        }
        phi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial with prescribed real roots: Π (cos(φ − r) − cos ρ)-type
    /// products are awkward to expand, so build from samples of a product.
    fn from_fn(degree: usize, f: impl Fn(f64) -> f64) -> TrigPoly {
        let count = 2 * degree + 1;
        let mut table = [(0.0, 0.0); 9];
        let mut samples = [0.0; 9];
        for j in 0..count {
            let phi = std::f64::consts::TAU * j as f64 / count as f64;
            table[j] = (phi.cos(), phi.sin());
            samples[j] = f(phi);
        }
        TrigPoly::from_samples(&samples[..count], &table[..count], 1e-15)
    }

    #[test]
    fn grid_and_ninths_tables_are_the_angles() {
        for (i, (c, s)) in GRID.iter().enumerate() {
            let phi = std::f64::consts::TAU * i as f64 / 32.0;
            assert!((c - phi.cos()).abs() < 1e-15 && (s - phi.sin()).abs() < 1e-15);
        }
        for (i, (c, s)) in NINTHS.iter().enumerate() {
            let phi = std::f64::consts::TAU * i as f64 / 9.0;
            assert!((c - phi.cos()).abs() < 1e-15 && (s - phi.sin()).abs() < 1e-15);
        }
        for (i, (c, s)) in FIFTHS.iter().enumerate() {
            let phi = std::f64::consts::TAU * i as f64 / 5.0;
            assert!((c - phi.cos()).abs() < 1e-15 && (s - phi.sin()).abs() < 1e-15);
        }
    }

    #[test]
    fn eight_simple_roots_of_a_degree_four_product() {
        // Π_k sin((φ − r_k)/2) over 8 roots is a trigonometric polynomial of
        // degree 4 (an even number of half-angle factors).
        let r = [0.1, 0.5, 0.52, 1.9, 3.0, 4.4, 5.0, 6.2];
        let f = |phi: f64| r.iter().map(|rk| ((phi - rk) / 2.0).sin()).product::<f64>();
        let p = from_fn(4, f);
        for phi in [0.3, 2.0, 4.0] {
            assert!((p.eval(phi).0 - f(phi)).abs() < 1e-14);
        }
        let roots = p.roots();
        assert_eq!(roots.len, 8, "{:?}", roots.as_slice());
        for (found, expected) in roots.as_slice().iter().zip(r) {
            assert!((found - expected).abs() < 1e-12, "{found} vs {expected}");
        }
    }

    #[test]
    fn a_touching_root_and_none_where_the_minimum_is_positive() {
        // (cos φ − 1)·(cos φ + 1.5): touches zero at φ = 0 only
        let p = from_fn(2, |phi: f64| (phi.cos() - 1.0) * (phi.cos() + 1.5));
        let roots = p.roots();
        assert_eq!(roots.len, 1, "{:?}", roots.as_slice());
        assert!(roots.phi[0].abs() < 1e-6 || (roots.phi[0] - std::f64::consts::TAU).abs() < 1e-6);
        // lifted by 1e-6: no real root at all
        let p = from_fn(2, |phi: f64| (phi.cos() - 1.0) * (phi.cos() + 1.5) - 1e-6);
        assert_eq!(p.roots().len, 0);
    }

    #[test]
    fn two_roots_closer_than_the_grid() {
        let f = |phi: f64| ((phi - 2.0) / 2.0).sin() * ((phi - 2.0 - 1e-6) / 2.0).sin();
        let p = from_fn(1, f);
        let roots = p.roots();
        assert_eq!(roots.len, 2, "{:?}", roots.as_slice());
        assert!((roots.phi[0] - 2.0).abs() < 1e-9 && (roots.phi[1] - 2.0 - 1e-6).abs() < 1e-9);
    }
}
