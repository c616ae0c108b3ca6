//! Every real root of a trigonometric polynomial of degree ≤ 4 over one
//! period, without an initial guess: the root finder of the forward
//! kinematics' eliminated equation (see `solvers/fk/elimination.rs`).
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
//! evaluated on a grid of 8 points per degree, at least 16 (cosines from a
//! table, no trigonometric call). On each interval `[u, v]` of width `w`,
//! the cubic Hermite interpolant `H` of `P` (the values and slopes at both
//! ends) is within
//!
//! ```text
//! |P − H| ≤ w⁴ M_4 / 384,   |P′ − H′| ≤ (√3/216) w³ M_4,
//! M_4 = Σ k⁴ hypot(a_k, b_k) ≥ |P⁗|,                                    (R2)
//! ```
//!
//! and in Bernstein form its control values
//! `P(u), P(u) + w P′(u)/3, P(v) − w P′(v)/3, P(v)` bound it (and
//! `P′(u), 3(b_2 − b_1)/w, P′(v)` bound `H′`) (R3). An interval is either
//! *excluded* (all control values beyond the error (R2) and the rounding
//! level of `P`, on one side of zero: no root), or *monotone* (likewise for
//! `P′`: at most one root, present exactly when the
//! ends differ in sign; it is refined by Newton's method kept inside the
//! bracket), or it is halved. Halving stops at a width of about 1e-13 rad;
//! such an interval is a touching (double) root when `|P|` there is within
//! the rounding level. So every real root is found, and no root is reported
//! where `|P|` provably exceeds its rounding level. Each root in a
//! monotone bracket is refined by Halley's method (Newton's with the
//! curvature) from the secant point.
//!
//! **Degree 2** (the forward kinematics' level case) is solved in closed
//! form first: the half-angle image of `P` is a quartic, factored into two
//! real quadratics (Ferrari, [`quartic`]); the factorization's backward
//! error proves that the roots of the factors are all of `P`'s, or the
//! isolation above decides ([`TrigPoly::roots_factored`], (R4)–(R5)). The
//! two agree wherever the certificate holds (tested on random and nearly
//! degenerate polynomials).
//!
//! Fixed-size arrays throughout: no heap allocation.

use crate::formulas::quartic;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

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

/// Points of the finest grid table (the grid used takes every
/// `64 / (8 · degree)`-th).
const GRID_POINTS: usize = 64;

/// Halving stops below this width (rad).
const FINEST: f64 = 1e-13;

/// How far above its rounding level `|P|` must be between two roots for
/// the factored degree 2 to report them as distinct without isolating.
const CERTAIN: f64 = 1e4;

/// `(cos, sin)` of `2πi/64`: the finest grid (the correctly rounded values,
/// which at π/4 are not `FRAC_1_SQRT_2` for both).
#[allow(clippy::approx_constant)]
const GRID: [(f64, f64); 64] = [
    (1.0, 0.0),
    (0.9951847266721969, 0.0980171403295606),
    (0.9807852804032304, 0.19509032201612825),
    (0.9569403357322088, 0.29028467725446233),
    (0.9238795325112867, 0.3826834323650898),
    (0.881921264348355, 0.47139673682599764),
    (0.8314696123025452, 0.5555702330196022),
    (0.773010453362737, 0.6343932841636455),
    (0.7071067811865476, 0.7071067811865475),
    (0.6343932841636455, 0.773010453362737),
    (0.5555702330196023, 0.8314696123025452),
    (0.4713967368259978, 0.8819212643483549),
    (0.38268343236508984, 0.9238795325112867),
    (0.29028467725446233, 0.9569403357322089),
    (0.19509032201612833, 0.9807852804032304),
    (0.09801714032956077, 0.9951847266721968),
    (6.123233995736766e-17, 1.0),
    (-0.09801714032956065, 0.9951847266721969),
    (-0.1950903220161282, 0.9807852804032304),
    (-0.29028467725446216, 0.9569403357322089),
    (-0.3826834323650897, 0.9238795325112867),
    (-0.4713967368259977, 0.881921264348355),
    (-0.555570233019602, 0.8314696123025455),
    (-0.6343932841636454, 0.7730104533627371),
    (-0.7071067811865475, 0.7071067811865476),
    (-0.773010453362737, 0.6343932841636455),
    (-0.8314696123025453, 0.5555702330196022),
    (-0.8819212643483549, 0.47139673682599786),
    (-0.9238795325112867, 0.3826834323650899),
    (-0.9569403357322088, 0.2902846772544624),
    (-0.9807852804032304, 0.1950903220161286),
    (-0.9951847266721968, 0.09801714032956083),
    (-1.0, 1.2246467991473532e-16),
    (-0.9951847266721969, -0.09801714032956059),
    (-0.9807852804032304, -0.19509032201612836),
    (-0.9569403357322089, -0.2902846772544621),
    (-0.9238795325112868, -0.38268343236508967),
    (-0.881921264348355, -0.47139673682599764),
    (-0.8314696123025455, -0.555570233019602),
    (-0.7730104533627371, -0.6343932841636453),
    (-0.7071067811865477, -0.7071067811865475),
    (-0.6343932841636459, -0.7730104533627367),
    (-0.5555702330196022, -0.8314696123025452),
    (-0.47139673682599786, -0.8819212643483549),
    (-0.38268343236509034, -0.9238795325112865),
    (-0.29028467725446244, -0.9569403357322088),
    (-0.19509032201612866, -0.9807852804032303),
    (-0.09801714032956045, -0.9951847266721969),
    (-1.8369701987210297e-16, -1.0),
    (0.09801714032956009, -0.9951847266721969),
    (0.1950903220161283, -0.9807852804032304),
    (0.29028467725446205, -0.9569403357322089),
    (0.38268343236509, -0.9238795325112866),
    (0.4713967368259976, -0.881921264348355),
    (0.5555702330196018, -0.8314696123025455),
    (0.6343932841636456, -0.7730104533627369),
    (0.7071067811865474, -0.7071067811865477),
    (0.7730104533627367, -0.6343932841636459),
    (0.8314696123025452, -0.5555702330196022),
    (0.8819212643483548, -0.4713967368259979),
    (0.9238795325112865, -0.3826834323650904),
    (0.9569403357322088, -0.2902846772544625),
    (0.9807852804032303, -0.19509032201612872),
    (0.9951847266721969, -0.0980171403295605),
];
/// `(cos, sin)` of `2πj/5`: the sample points of a degree-2 polynomial.
#[cfg(test)]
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
    /// `(cos φ, sin φ)` of each root, to rounding.
    pub cs: [(f64, f64); ROOT_CAPACITY],
}

impl TrigRoots {
    const EMPTY: TrigRoots = TrigRoots {
        len: 0,
        phi: [0.0; ROOT_CAPACITY],
        cs: [(1.0, 0.0); ROOT_CAPACITY],
    };

    #[cfg(test)]
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.phi[..self.len]
    }

    /// The roots with their `(cos φ, sin φ)`, in increasing order of φ.
    pub(crate) fn with_cos_sin(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.phi[..self.len]
            .iter()
            .zip(&self.cs[..self.len])
            .map(|(&phi, &(c, s))| (phi, c, s))
    }

    /// Adds a root with its `(cos φ, sin φ)` unless one is within `merge`
    /// (rad) of it.
    fn push(&mut self, phi: f64, cs: (f64, f64), merge: f64) {
        let apart = |p: f64| {
            let d = (p - phi).abs();
            d.min(core::f64::consts::TAU - d)
        };
        if self.phi[..self.len].iter().any(|&p| apart(p) <= merge) {
            return;
        }
        if self.len < ROOT_CAPACITY {
            self.phi[self.len] = phi;
            self.cs[self.len] = cs;
            self.len += 1;
        }
    }

    /// Sorts the roots by φ (insertion sort: at most [`ROOT_CAPACITY`]).
    fn sort(&mut self) {
        for i in 1..self.len {
            let mut j = i;
            while j > 0 && self.phi[j - 1].total_cmp(&self.phi[j]).is_gt() {
                self.phi.swap(j - 1, j);
                self.cs.swap(j - 1, j);
                j -= 1;
            }
        }
    }
}

/// `(cos φ, sin φ)` at an angle `phi` near `from` whose cosine and sine are
/// `(c, s)`: turned by the difference when it is small, else computed.
#[inline]
fn turned(from: f64, c: f64, s: f64, phi: f64) -> (f64, f64) {
    let d = phi - from;
    if d == 0.0 {
        (c, s)
    } else if d.abs() <= 0.25 {
        let (sd, cd) = small_sin_cos(d);
        (c * cd - s * sd, s * cd + c * sd)
    } else {
        let (s, c) = phi.sin_cos();
        (c, s)
    }
}

/// One end of an interval: φ, its cosine and sine, `P` and `P′` there.
#[derive(Debug, Clone, Copy)]
struct End {
    phi: f64,
    c: f64,
    s: f64,
    f: f64,
    d: f64,
}

/// `(sin δ, cos δ)` for |δ| ≤ 0.25 by their Taylor series (error below
/// 1e-18): a step of Newton's method turns the cosine and sine of the
/// iterate instead of calling `sin_cos`.
#[inline]
fn small_sin_cos(d: f64) -> (f64, f64) {
    // Horner in x = δ², the reciprocals of the factorial ratios as
    // constants (a multiplication instead of a division each)
    let x = d * d;
    let s = d
        * (1.0
            - x * (1.0 / 6.0)
                * (1.0
                    - x * (1.0 / 20.0)
                        * (1.0
                            - x * (1.0 / 42.0)
                                * (1.0 - x * (1.0 / 72.0) * (1.0 - x * (1.0 / 110.0))))));
    let c = 1.0
        - x * 0.5
            * (1.0
                - x * (1.0 / 12.0)
                    * (1.0
                        - x * (1.0 / 30.0)
                            * (1.0
                                - x * (1.0 / 56.0)
                                    * (1.0 - x * (1.0 / 90.0) * (1.0 - x * (1.0 / 132.0))))));
    (s, c)
}

/// Bounds of the isolation, fixed per polynomial.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    /// `M_4 = Σ k⁴ hypot(a_k, b_k) ≥ |P⁗|`.
    m4: f64,
    /// Rounding level of a value of `P`.
    noise: f64,
    /// Rounding level of a value of `P′`.
    noise_d: f64,
}

/// What the bounds (R2)–(R3) say about an interval.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Verdict {
    /// No root.
    Excluded,
    /// `P′` keeps one sign: one root if the ends differ in sign, else none.
    Monotone,
    /// Neither: halve.
    Unknown,
}

/// The cubic Hermite interpolant `H` of `P` on `[u, v]` (width `w`), in
/// Bernstein form, bounds `P` and `P′` (R2)–(R3).
#[inline]
fn verdict(u: &End, v: &End, w: f64, b: &Bounds) -> Verdict {
    let w2 = w * w;
    let err = w2 * w2 / 384.0 * b.m4 + b.noise;
    let b1 = u.f + w * u.d / 3.0;
    let b2 = v.f - w * v.d / 3.0;
    let lo = u.f.min(v.f).min(b1.min(b2));
    let hi = u.f.max(v.f).max(b1.max(b2));
    if lo > err || hi < -err {
        return Verdict::Excluded;
    }
    let err_d = 0.0081 * w2 * w * b.m4 + b.noise_d;
    let c1 = 3.0 * (b2 - b1) / w;
    let lo = u.d.min(v.d).min(c1);
    let hi = u.d.max(v.d).max(c1);
    if lo > err_d || hi < -err_d {
        Verdict::Monotone
    } else {
        Verdict::Unknown
    }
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
    fn eval_cs_n2<const N: usize>(&self, c: f64, s: f64) -> (f64, f64, f64) {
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
    fn eval_cs_n<const N: usize>(&self, c: f64, s: f64) -> (f64, f64) {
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

    /// `P` and `P′` at point `i` of the grid of `stride` (φ = 2π i·stride/64).
    #[inline(always)]
    fn eval_grid<const N: usize>(&self, i: usize, stride: usize) -> End {
        let (mut value, mut slope) = (self.a[0], 0.0);
        for k in 1..=N {
            let (ck, sk) = GRID[(k * i * stride) % GRID_POINTS];
            value += self.a[k] * ck + self.b[k] * sk;
            slope += k as f64 * (self.b[k] * ck - self.a[k] * sk);
        }
        let (c, s) = GRID[(i * stride) % GRID_POINTS];
        End {
            phi: core::f64::consts::TAU * (i * stride) as f64 / GRID_POINTS as f64,
            c,
            s,
            f: value,
            d: slope,
        }
    }

    /// Every real root in one period (R2), ascending in [0, 2π).
    pub(crate) fn roots(&self) -> TrigRoots {
        match self.degree {
            0 => TrigRoots::EMPTY,
            1 => self.roots_n::<1>(),
            2 => self.roots_factored().unwrap_or_else(|| self.roots_n::<2>()),
            3 => self.roots_n::<3>(),
            _ => self.roots_n::<4>(),
        }
    }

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

    /// [`Self::roots`] by isolation on the circle (R2)–(R3) at every degree
    /// (the tests' reference for the factored degree 2).
    #[cfg(test)]
    pub(crate) fn roots_isolated(&self) -> TrigRoots {
        match self.degree {
            0 => TrigRoots::EMPTY,
            1 => self.roots_n::<1>(),
            2 => self.roots_n::<2>(),
            3 => self.roots_n::<3>(),
            _ => self.roots_n::<4>(),
        }
    }

    /// [`Self::roots`] for degree `N` (≥ the polynomial's).
    fn roots_n<const N: usize>(&self) -> TrigRoots {
        let mut out = TrigRoots::EMPTY;
        let (mut m1, mut m4) = (0.0, 0.0);
        let mut size = self.a[0].abs();
        for k in 1..=self.degree {
            let r = self.a[k].hypot(self.b[k]);
            let kf = k as f64;
            m1 += kf * r;
            m4 += kf * kf * kf * kf * r;
            size += r;
        }
        // rounding of the evaluation itself, on top of the samples'
        let noise = self.noise + 16.0 * f64::EPSILON * size;
        if !(noise.is_finite() && m4.is_finite()) || size <= noise {
            // identically zero at rounding level, or not finite: no isolated root
            return out;
        }
        let bounds = Bounds {
            m4,
            noise,
            noise_d: 16.0 * f64::EPSILON * m1 + self.degree as f64 * self.noise,
        };
        let points = (8 * self.degree).clamp(16, GRID_POINTS);
        let stride = GRID_POINTS / points;
        let step = core::f64::consts::TAU / points as f64;
        // the exclusion test of `verdict` with the grid's constants hoisted
        // (one width for all intervals) and plain comparisons
        let w2 = step * step;
        let err = w2 * w2 / 384.0 * bounds.m4 + bounds.noise;
        let third = step / 3.0;
        let excluded = |u: &End, v: &End| {
            let (b1, b2) = (u.f + third * u.d, v.f - third * v.d);
            (u.f > err && v.f > err && b1 > err && b2 > err)
                || (u.f < -err && v.f < -err && b1 < -err && b2 < -err)
        };
        let mut left = self.eval_grid::<N>(0, stride);
        for i in 0..points {
            let mut right = self.eval_grid::<N>(i + 1, stride);
            if i + 1 == points {
                right.phi = core::f64::consts::TAU;
            }
            if left.f == 0.0 || !excluded(&left, &right) {
                self.isolate::<N>(left, right, step, &bounds, &mut out);
            }
            left = right;
        }
        // intervals are visited left to right, but a refined root may
        // precede a touching one found in an earlier sub-interval: sort
        out.sort();
        out
    }

    /// The roots in `[u.phi, v.phi)` (width `width`): excluded, monotone,
    /// touching, or halved (R2).
    fn isolate<const N: usize>(&self, u: End, v: End, width: f64, b: &Bounds, out: &mut TrigRoots) {
        if u.f == 0.0 {
            out.push(u.phi, (u.c, u.s), SIMPLE_MERGE);
        }
        let h = 0.5 * width;
        match verdict(&u, &v, width, b) {
            Verdict::Excluded => return,
            Verdict::Monotone => {
                if u.f != 0.0 && v.f != 0.0 && (u.f < 0.0) != (v.f < 0.0) {
                    let (phi, cs) = self.refine::<N>(u, v, b.noise);
                    out.push(phi, cs, SIMPLE_MERGE);
                }
                return;
            }
            Verdict::Unknown => {}
        }
        if u.f.abs() <= b.noise && v.f.abs() <= b.noise {
            // P at rounding level across the interval: a touching root
            // (halving would not tell more)
            out.push(
                u.phi + h,
                turned(u.phi, u.c, u.s, u.phi + h),
                TOUCHING_MERGE,
            );
            return;
        }
        if width <= FINEST {
            let nearer = if u.f.abs() <= v.f.abs() { u } else { v };
            if nearer.f.abs() <= b.noise {
                out.push(nearer.phi, (nearer.c, nearer.s), TOUCHING_MERGE);
            } else if (u.f < 0.0) != (v.f < 0.0) {
                out.push(u.phi + h, turned(u.phi, u.c, u.s, u.phi + h), SIMPLE_MERGE);
            }
            return;
        }
        // the arc's midpoint: the chord's, normalised (no sin_cos)
        let (cm, sm) = (u.c + v.c, u.s + v.s);
        let norm = (cm * cm + sm * sm).sqrt();
        let (c, s) = (cm / norm, sm / norm);
        let (f, d) = self.eval_cs_n::<N>(c, s);
        let mid = End {
            phi: u.phi + h,
            c,
            s,
            f,
            d,
        };
        self.isolate::<N>(u, mid, h, b, out);
        self.isolate::<N>(mid, v, h, b, out);
    }

    /// The root in a monotone bracket with a sign change: Halley's method
    /// (Newton's with the curvature: cubic convergence, two steps from the
    /// secant point to rounding level as a rule) from the secant point,
    /// kept inside the bracket (bisection otherwise), until `|P|` is at its
    /// rounding level `noise`; the cosine and sine of each iterate are
    /// turned from the last ones.
    fn refine<const N: usize>(&self, lo: End, hi: End, noise: f64) -> (f64, (f64, f64)) {
        let (mut u, mut v) = (lo.phi, hi.phi);
        let rising = hi.f > lo.f;
        let (mut phi, mut c, mut s) = (lo.phi, lo.c, lo.s);
        let mut next = u - lo.f * (v - u) / (hi.f - lo.f);
        // the root and its (cos, sin), turned from the last iterate's and
        // brought back to the unit circle (the turns round a little each)
        let done = |phi: f64, c: f64, s: f64, root: f64| {
            let (c, s) = turned(phi, c, s, root);
            let norm = 1.5 - 0.5 * (c * c + s * s);
            (root, (c * norm, s * norm))
        };
        for _ in 0..60 {
            if !(next > u && next < v) {
                next = 0.5 * (u + v);
            }
            let (sd, cd) = small_sin_cos(next - phi);
            (c, s) = (c * cd - s * sd, s * cd + c * sd);
            phi = next;
            let (f, d, d2) = self.eval_cs_n2::<N>(c, s);
            if f == 0.0 {
                return done(phi, c, s, phi);
            }
            if f.abs() <= noise {
                // at rounding level: one more Newton step can only add noise
                // below the polynomial's resolution, `f/P′`
                let last = if d != 0.0 { phi - f / d } else { phi };
                return done(phi, c, s, last.clamp(u, v));
            }
            if (f > 0.0) == rising {
                v = phi;
            } else {
                u = phi;
            }
            // Halley: φ − 2 f P′ / (2 P′² − f P″)
            let denominator = 2.0 * d * d - f * d2;
            next = if denominator != 0.0 && d != 0.0 {
                phi - 2.0 * f * d / denominator
            } else if d != 0.0 {
                phi - f / d
            } else {
                0.5 * (u + v)
            };
            if (next - phi).abs() <= 4.0 * f64::EPSILON * (1.0 + phi.abs()) || v - u <= FINEST {
                return done(phi, c, s, next.clamp(u, v));
            }
        }
        done(phi, c, s, phi)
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
            let phi = core::f64::consts::TAU * j as f64 / count as f64;
            table[j] = (phi.cos(), phi.sin());
            samples[j] = f(phi);
        }
        TrigPoly::from_samples(&samples[..count], &table[..count], 1e-15)
    }

    #[test]
    fn small_sin_cos_is_sin_cos() {
        for d in [-0.25, -0.1, -1e-5, 0.0, 1e-9, 0.03, 0.19, 0.25f64] {
            let (s, c) = small_sin_cos(d);
            assert!(
                (s - d.sin()).abs() < 2e-16 && (c - d.cos()).abs() < 2e-16,
                "{d}"
            );
        }
    }

    #[test]
    fn each_root_carries_its_cosine_and_sine() {
        let r = [0.1, 0.5, 0.52, 1.9, 3.0, 4.4, 5.0, 6.2];
        let f4 = |phi: f64| r.iter().map(|rk| ((phi - rk) / 2.0).sin()).product::<f64>();
        let f2 = |phi: f64| (phi.cos() - 0.3) * (phi.sin() + 0.2 * phi.cos() - 0.1);
        for p in [
            from_fn(4, f4),
            from_fn(2, f2),
            from_fn(1, |phi: f64| phi.sin() - 0.7),
        ] {
            let roots = p.roots();
            assert!(roots.len >= 2, "{:?}", roots.as_slice());
            for (phi, c, s) in roots.with_cos_sin() {
                assert!((c - phi.cos()).abs() < 1e-15 && (s - phi.sin()).abs() < 1e-15);
                // and it is a root: P there at its rounding level
                let (value, _) = p.eval_cs(c, s);
                assert!(value.abs() < 1e-14, "{value} at {phi}");
            }
        }
    }

    /// Roots of two sets agree: same number, each within `tol` (rad,
    /// around the circle).
    fn same_roots(x: &TrigRoots, y: &TrigRoots, tol: f64) -> bool {
        x.len == y.len
            && x.as_slice().iter().zip(y.as_slice()).all(|(a, b)| {
                let d = (a - b).abs();
                d.min(core::f64::consts::TAU - d) <= tol
            })
    }

    #[test]
    fn factored_degree_two_roots_are_the_isolated_ones() {
        let mut uniform = crate::test_support::Uniform::new(0x5eed);
        let mut next = || uniform.next();
        let (mut certified, mut total) = (0, 0);
        for case in 0..3000 {
            // four roots (some pairs close), or two, or a lifted minimum
            let r: Vec<f64> = (0..4).map(|_| core::f64::consts::TAU * next()).collect();
            let close = 10f64.powf(-1.0 - 9.0 * next());
            let lift = if case % 3 == 2 {
                0.5 * (next() - 0.5)
            } else {
                0.0
            };
            let f = |phi: f64| {
                let pair = if case % 5 == 0 { r[0] + close } else { r[1] };
                ((phi - r[0]) / 2.0).sin()
                    * ((phi - pair) / 2.0).sin()
                    * ((phi - r[2]) / 2.0).sin()
                    * ((phi - r[3]) / 2.0).sin()
                    + lift
            };
            let p = from_fn(2, f);
            let isolated = p.roots_isolated();
            total += 1;
            match p.roots_factored() {
                Some(factored) => {
                    certified += 1;
                    assert!(
                        same_roots(&factored, &isolated, 1e-9),
                        "case {case}: {:?} vs {:?}",
                        factored.as_slice(),
                        isolated.as_slice()
                    );
                }
                None => assert!(same_roots(&p.roots(), &isolated, 0.0)),
            }
        }
        // the certificate holds for all but the nearly degenerate cases
        eprintln!("certified {certified} of {total}");
        assert!(certified * 10 > total * 8, "{certified} of {total}");
    }

    #[test]
    fn grid_and_ninths_tables_are_the_angles() {
        for (i, (c, s)) in GRID.iter().enumerate() {
            let phi = core::f64::consts::TAU * i as f64 / 64.0;
            assert!((c - phi.cos()).abs() < 1e-15 && (s - phi.sin()).abs() < 1e-15);
        }
        for (i, (c, s)) in NINTHS.iter().enumerate() {
            let phi = core::f64::consts::TAU * i as f64 / 9.0;
            assert!((c - phi.cos()).abs() < 1e-15 && (s - phi.sin()).abs() < 1e-15);
        }
        for (i, (c, s)) in FIFTHS.iter().enumerate() {
            let phi = core::f64::consts::TAU * i as f64 / 5.0;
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
        assert!(roots.phi[0].abs() < 1e-6 || (roots.phi[0] - core::f64::consts::TAU).abs() < 1e-6);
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
