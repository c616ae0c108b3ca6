//! Every real root of the coupled arm's eliminated yaw equation, without an
//! initial guess (DESIGN §2, "polynomial").
//!
//! `E(φ) = N_s² + N_c² − D²` (see [`crate::ik`]) is a trigonometric
//! polynomial of degree 4. Its nine Fourier coefficients are read off nine
//! equally spaced samples (exact for degree 4). The half-angle substitution
//! `t = tan((φ − φ_0)/2)` turns it into a polynomial of degree 8 in `t`;
//! `φ_0` is chosen so that `φ_0 + π` (where `t → ∞`) is the sample with the
//! largest |E|, so no root hides at infinity and the leading coefficient is
//! as large as it can be. The real roots of the polynomial are isolated by
//! the roots of its derivatives (between two consecutive critical points the
//! polynomial is monotone), refined by safeguarded Newton, and each is
//! polished on `E(φ)` itself. Touching (double) roots are kept.
//!
//! Fixed-size arrays throughout: no heap allocation.

use crate::formulas::coupled::Coupled;
use crate::formulas::trig_roots::{TrigPoly, NINTHS};
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Largest number of real roots of E.
pub const MAX_ROOTS: usize = 8;

/// Polynomial coefficients (lowest degree first) of `(1 + t²)^(4−k)·Re((1 + i t)^(2k))`
/// (row `2k`) and of `…·Im(…)` (row `2k + 1`), k = 0..4: the half-angle images
/// of `cos kθ` and `sin kθ` multiplied by `(1 + t²)⁴`.
const BASIS: [[f64; 9]; 10] = basis();

const fn basis() -> [[f64; 9]; 10] {
    let mut out = [[0.0; 9]; 10];
    let mut k = 0;
    while k <= 4 {
        // (1 + i t)^(2k): real and imaginary coefficient arrays
        let mut re = [0i64; 9];
        let mut im = [0i64; 9];
        re[0] = 1;
        let mut n = 0;
        while n < 2 * k {
            // multiply by (1 + i t): (re + i im)(1 + i t) = (re − t im) + i (im + t re)
            let mut nre = [0i64; 9];
            let mut nim = [0i64; 9];
            let mut d = 0;
            while d < 9 {
                nre[d] += re[d];
                nim[d] += im[d];
                if d + 1 < 9 {
                    nre[d + 1] -= im[d];
                    nim[d + 1] += re[d];
                }
                d += 1;
            }
            re = nre;
            im = nim;
            n += 1;
        }
        // multiply both by (1 + t²)^(4 − k)
        let mut m = 0;
        while m < 4 - k {
            let mut nre = [0i64; 9];
            let mut nim = [0i64; 9];
            let mut d = 0;
            while d < 9 {
                nre[d] += re[d];
                nim[d] += im[d];
                if d + 2 < 9 {
                    nre[d + 2] += re[d];
                    nim[d + 2] += im[d];
                }
                d += 1;
            }
            re = nre;
            im = nim;
            m += 1;
        }
        let mut d = 0;
        while d < 9 {
            out[2 * k][d] = re[d] as f64;
            out[2 * k + 1][d] = im[d] as f64;
            d += 1;
        }
        k += 1;
    }
    out
}

/// The real roots φ of E, each polished, sorted by φ in (φ_0 − π, φ_0 + π).
#[derive(Debug, Clone, Copy)]
pub(crate) struct YawRoots {
    pub len: usize,
    pub phi: [f64; MAX_ROOTS],
}

impl YawRoots {
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.phi[..self.len]
    }

    /// Adds a root unless one is within 1e-12 rad of it (or the set is
    /// full).
    fn push(&mut self, phi: f64) {
        if self.phi[..self.len]
            .iter()
            .any(|&p| (p - phi).abs() <= 1e-12)
        {
            return;
        }
        if self.len < MAX_ROOTS {
            self.phi[self.len] = phi;
            self.len += 1;
        }
    }
}

/// The nine samples of E at `2πn/9` and its Fourier coefficients
/// `E(φ) = Σ_k a_k cos kφ + b_k sin kφ` (exact for degree 4 but for
/// rounding), with the index of the sample of largest |E|.
struct Fourier {
    samples: [f64; 9],
    far: usize,
    a: [f64; 5],
    b: [f64; 5],
}

fn fourier(coupled: &Coupled) -> Fourier {
    let mut samples = [0.0; 9];
    let mut far = 0;
    for (n, &(c, s)) in NINTHS.iter().enumerate() {
        samples[n] = coupled.e(c, s);
        if samples[n].abs() > samples[far].abs() {
            far = n;
        }
    }
    let mut a = [0.0; 5];
    let mut b = [0.0; 5];
    for k in 0..=4 {
        let (mut sa, mut sb) = (0.0, 0.0);
        for (n, e) in samples.iter().enumerate() {
            let (c, s) = NINTHS[(k * n) % 9];
            sa += e * c;
            sb += e * s;
        }
        let w = if k == 0 { 1.0 / 9.0 } else { 2.0 / 9.0 };
        a[k] = w * sa;
        b[k] = w * sb;
    }
    Fourier { samples, far, a, b }
}

/// How far from zero a lower bound of `|E|` over all φ must be, relative
/// to the magnitude bound `Q` of E's terms ([`Coupled::magnitude`]), for
/// [`rootless`] to conclude.
///
/// The rounding of a computed value of E, of its nine-sample Fourier
/// coefficients, of the bound itself and of the degree-8 polynomial built
/// from the coefficients is a few hundred ulps of `Q` at most (about
/// 1e-13 `Q`), so 1e-6 leaves six orders of magnitude: where the bound
/// holds, every computed value of E (at any φ, and every value of the
/// polynomial in `t` divided by `(1 + t²)⁴`) has one sign and is at least
/// about 1e-6 `Q` away from zero. Newton's steps `|E/E′|` are then at least
/// `1e-6/4` rad (`|E′| ≤ 4Q`), above the 1e-8 at which it stops, and
/// [`find`] sees no sign change and no touching critical point (its
/// threshold is 64 ulps of the polynomial's magnitude, below 1e-11 `Q`).
pub(crate) const ROOTLESS_MARGIN: f64 = 1e-6;

/// `(cos, sin)` of `2πm/36`.
const THIRTY_SIXTHS: [(f64, f64); 36] = [
    (1.0, 0.0),
    (0.984807753012208, 0.17364817766693033),
    (0.9396926207859084, 0.3420201433256687),
    (0.8660254037844387, 0.49999999999999994),
    (0.766044443118978, 0.6427876096865393),
    (0.6427876096865394, 0.766044443118978),
    (0.5000000000000001, 0.8660254037844386),
    (0.3420201433256688, 0.9396926207859083),
    (0.17364817766693041, 0.984807753012208),
    (6.123233995736766e-17, 1.0),
    (-0.1736481776669303, 0.984807753012208),
    (-0.3420201433256685, 0.9396926207859084),
    (-0.4999999999999998, 0.8660254037844387),
    (-0.6427876096865394, 0.766044443118978),
    (-0.7660444431189779, 0.6427876096865395),
    (-0.8660254037844385, 0.5000000000000003),
    (-0.9396926207859083, 0.3420201433256689),
    (-0.984807753012208, 0.17364817766693028),
    (-1.0, 1.2246467991473532e-16),
    (-0.9848077530122081, -0.17364817766693003),
    (-0.9396926207859084, -0.34202014332566866),
    (-0.8660254037844386, -0.5000000000000001),
    (-0.7660444431189783, -0.6427876096865389),
    (-0.6427876096865395, -0.7660444431189779),
    (-0.5000000000000004, -0.8660254037844384),
    (-0.34202014332566855, -0.9396926207859084),
    (-0.17364817766693033, -0.984807753012208),
    (-1.8369701987210297e-16, -1.0),
    (0.17364817766692997, -0.9848077530122081),
    (0.342020143325669, -0.9396926207859083),
    (0.49999999999999933, -0.866025403784439),
    (0.6427876096865393, -0.7660444431189781),
    (0.7660444431189778, -0.6427876096865396),
    (0.8660254037844388, -0.49999999999999967),
    (0.9396926207859084, -0.3420201433256686),
    (0.984807753012208, -0.1736481776669304),
];

/// A lower bound of `σ·E(φ)` over all φ, `σ` the sign of `a_0`, from the
/// Fourier coefficients: the larger of
///
/// * `|a_0| − Σ_{k≥1} hypot(a_k, b_k)` (the triangle inequality), and
/// * `min_m σ·E(2πm/N) − h²/8 · Σ_k k² hypot(a_k, b_k)`, `h = 2π/N`,
///   `N` = [`NODES`]:
///   between two nodes E is at least its chord (at least the smaller node
///   value) less `h²/8 · max |E″|`.
fn lower_bound(f: &Fourier) -> f64 {
    let sign = if f.a[0] < 0.0 { -1.0 } else { 1.0 };
    let hypot = |k: usize| amplitude(f, k);
    let spread: f64 = (1..=4).map(hypot).sum();
    let triangle = f.a[0].abs() - spread;
    if triangle > 0.0 {
        return triangle;
    }
    let curvature: f64 = (1..=4).map(|k| (k * k) as f64 * hypot(k)).sum();
    let h = core::f64::consts::TAU / NODES as f64;
    let mut min = f64::INFINITY;
    for m in 0..NODES {
        let mut e = f.a[0];
        for k in 1..=4 {
            let (c, s) = THIRTY_SIXTHS[NODE_INDEX[m][k]];
            e += f.a[k] * c + f.b[k] * s;
        }
        min = min.min(sign * e);
    }
    triangle.max(min - 0.125 * h * h * curvature)
}

/// `hypot(a_k, b_k)` without `hypot`'s care for overflow: the proofs
/// that use it need `Q` above [`SMALLEST_MAGNITUDE`], where no square
/// underflows out of the margin, and fail on an infinite square.
#[inline]
fn amplitude(f: &Fourier, k: usize) -> f64 {
    (f.a[k] * f.a[k] + f.b[k] * f.b[k]).sqrt()
}

/// Below this `Q` (E's terms smaller than any robot in metres can make,
/// about `scale⁸`), [`rootless`] and [`isolate`] decide nothing.
const SMALLEST_MAGNITUDE: f64 = 1e-120;

fn rootless_by(coupled: &Coupled, f: &Fourier) -> bool {
    let q = coupled.magnitude();
    // NaN coefficients fail the comparison
    q.is_finite() && q >= SMALLEST_MAGNITUDE && lower_bound(f) > ROOTLESS_MARGIN * q
}

/// Whether E provably has no real root: a lower bound of `|E|` over all φ
/// from its Fourier coefficients ([`lower_bound`]) exceeds
/// [`ROOTLESS_MARGIN`] `· Q`, so E keeps one sign. Nine evaluations of E
/// and a few hundred flops, no root finding. `false` decides nothing (E may
/// or may not have roots).
///
/// Where it is `true`, [`find`] returns no root and Newton on E
/// ([`crate::formulas::coupled::newton_at`]) does not settle, so the
/// semi-numerical method ends with [`crate::IkError::NoYaw`].
pub(crate) fn rootless(coupled: &Coupled) -> bool {
    rootless_by(coupled, &fourier(coupled))
}

/// Nodes of [`isolate`]'s and [`lower_bound`]'s grid: `2πm/18` (18 nodes
/// halved up to 4 times cost fewer evaluations here than 36, 12 or 9).
const NODES: usize = 18;

/// The real roots of E, each alone in a known interval where E is strictly
/// monotone, or `None` if the grid does not settle it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Isolated {
    pub len: usize,
    /// The roots (rad), each refined to rounding level on E itself.
    pub phi: [f64; MAX_ROOTS],
}

impl Isolated {
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.phi[..self.len]
    }
}

/// Every real root of E, proven complete, without the polynomial: `None`
/// where the bounds do not decide (near a double root, or where E is too
/// wiggly for the grid), and the caller must use [`find`].
///
/// On the [`NODES`] intervals of the grid `2πm/18`, with E's values and slopes at
/// the nodes from its Fourier coefficients and `M_2 = Σ k² hypot(a_k, b_k)
/// ≥ |E″|`, an interval either
///
/// * has no root: both ends have one sign and the smaller `|E|` less
///   `h²/8 · M_2` (below the chord) still exceeds the margin; or
/// * has exactly one: the ends have opposite signs and
///   `|E′| ≥ |E′(node)| − h M_2` stays above the margin (E strictly
///   monotone). The root is then refined by bisection and Newton on E.
///
/// The margins are [`ROOTLESS_MARGIN`] `· Q` (and `4 Q` for the slope),
/// far above rounding, so [`find`] finds the same roots: none in the first
/// kind of interval (no sign change, nothing near zero), and in the second
/// the one root (the sign change) and nothing else (E′ is far from zero
/// wherever E is near it). `find` polishes its roots to rounding level, so
/// they and these agree to about 1e-12 rad.
pub(crate) fn isolate(coupled: &Coupled) -> Option<Isolated> {
    let f = fourier(coupled);
    let q = coupled.magnitude();
    if !q.is_finite() || !(q >= SMALLEST_MAGNITUDE) {
        return None;
    }
    let hypot = |k: usize| amplitude(&f, k);
    let mut out = Isolated {
        len: 0,
        phi: [0.0; MAX_ROOTS],
    };
    // no root at all by the triangle inequality (as `rootless`)
    if f.a[0].abs() - (1..=4).map(hypot).sum::<f64>() > ROOTLESS_MARGIN * q {
        return Some(out);
    }
    let grid = Grid {
        f: &f,
        margin: ROOTLESS_MARGIN * q,
        m2: (1..=4).map(|k| (k * k) as f64 * hypot(k)).sum(),
        m3: (1..=4).map(|k| (k * k * k) as f64 * hypot(k)).sum(),
    };
    let node = |m: usize| {
        let (mut e, mut de) = (f.a[0], 0.0);
        for k in 1..=4 {
            let (c, s) = THIRTY_SIXTHS[NODE_INDEX[m][k]];
            e += f.a[k] * c + f.b[k] * s;
            de += k as f64 * (f.b[k] * c - f.a[k] * s);
        }
        [e, de]
    };
    let h = core::f64::consts::TAU / NODES as f64;
    let mut v0 = node(0);
    for m in 0..NODES {
        let v1 = node((m + 1) % NODES);
        let lo = h * m as f64;
        grid.settle(coupled, lo, lo + h, v0, v1, 4, &mut out)?;
        v0 = v1;
    }
    Some(out)
}

/// The [`THIRTY_SIXTHS`] index of `k·2πm/`[`NODES`].
const NODE_INDEX: [[usize; 5]; NODES] = node_index();

const fn node_index() -> [[usize; 5]; NODES] {
    let mut out = [[0; 5]; NODES];
    let mut m = 0;
    while m < NODES {
        let mut k = 0;
        while k < 5 {
            out[m][k] = (k * m * (36 / NODES)) % 36;
            k += 1;
        }
        m += 1;
    }
    out
}

/// What [`isolate`] needs to decide an interval.
struct Grid<'a> {
    f: &'a Fourier,
    margin: f64,
    /// `Σ k² hypot(a_k, b_k) ≥ |E″|`.
    m2: f64,
    /// `Σ k³ hypot(a_k, b_k) ≥ |E‴|`.
    m3: f64,
}

impl Grid<'_> {
    /// E and E′ at φ from the coefficients.
    fn at(&self, phi: f64) -> [f64; 2] {
        let (s1, c1) = phi.sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        let (mut e, mut de) = (self.f.a[0], 0.0);
        for k in 1..=4 {
            (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
            e += self.f.a[k] * c + self.f.b[k] * s;
            de += k as f64 * (self.f.b[k] * c - self.f.a[k] * s);
        }
        [e, de]
    }

    /// Decides `[lo, hi]` with E, E′ at its ends: no root, or one (refined
    /// and pushed), splitting in halves up to `depth` times; `None` if
    /// undecided.
    #[allow(clippy::too_many_arguments)]
    fn settle(
        &self,
        coupled: &Coupled,
        lo: f64,
        hi: f64,
        [e0, d0]: [f64; 2],
        [e1, d1]: [f64; 2],
        depth: usize,
        out: &mut Isolated,
    ) -> Option<()> {
        let h = hi - lo;
        let margin = self.margin;
        if !(e0.abs() > margin && e1.abs() > margin) {
            return None;
        }
        let decided = if (e0 > 0.0) == (e1 > 0.0) {
            // no root: E stays above its chord less h²/8 max |E″|
            e0.abs().min(e1.abs()) - 0.125 * h * h * self.m2 > margin
        } else {
            // one root: E′ keeps one sign (its chord less h²/8 max |E‴|)
            let monotone = (d0 > 0.0) == (d1 > 0.0)
                && d0.abs().min(d1.abs()) - 0.125 * h * h * self.m3 > 4.0 * margin;
            if monotone {
                if out.len == MAX_ROOTS {
                    return None;
                }
                out.phi[out.len] = refine(coupled, lo, hi, e0, e1)?;
                out.len += 1;
            }
            monotone
        };
        if decided {
            return Some(());
        }
        if depth == 0 {
            return None;
        }
        let mid = 0.5 * (lo + hi);
        let vm = self.at(mid);
        self.settle(coupled, lo, mid, [e0, d0], vm, depth - 1, out)?;
        self.settle(coupled, mid, hi, vm, [e1, d1], depth - 1, out)
    }
}

/// The root of E in `[lo, hi]`, where E is strictly monotone from `e_lo`
/// to `e_hi` (opposite signs): Newton on E from the secant point, kept
/// inside a shrinking bracket (bisection when it leaves it), until a Newton
/// step is below 1e-12 rad (quadratic convergence: the point is then within
/// rounding of the root). Small steps rotate (cos φ, sin φ) by a Taylor
/// series, as [`crate::formulas::coupled::newton_at`] does. `None` if it
/// does not settle in 60 steps.
fn refine(coupled: &Coupled, mut lo: f64, mut hi: f64, e_lo: f64, e_hi: f64) -> Option<f64> {
    let positive_at_lo = e_lo > 0.0;
    let mut phi = lo + (hi - lo) * e_lo / (e_lo - e_hi);
    if !(phi > lo && phi < hi) {
        phi = 0.5 * (lo + hi);
    }
    let (mut s, mut c) = phi.sin_cos();
    for _ in 0..60 {
        let v = coupled.value(c, s);
        if v.e == 0.0 {
            return Some(phi);
        }
        if (v.e > 0.0) == positive_at_lo {
            lo = phi;
        } else {
            hi = phi;
        }
        let newton = phi - v.e / v.de;
        if (newton - phi).abs() <= 1e-12 && newton >= lo && newton <= hi {
            return Some(newton);
        }
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        let step = next - phi;
        if step.abs() < 1e-2 {
            // cos δ, sin δ to 1e-17 for |δ| < 0.01
            let d2 = step * step;
            let cd = 1.0 - d2 * (0.5 - d2 * (1.0 / 24.0 - d2 / 720.0));
            let sd = step * (1.0 - d2 * (1.0 / 6.0 - d2 * (1.0 / 120.0 - d2 / 5040.0)));
            (c, s) = (c * cd - s * sd, s * cd + c * sd);
        } else {
            (s, c) = next.sin_cos();
        }
        phi = next;
    }
    None
}

/// Every real root of E, as [`find`] gives them (the same roots to about
/// 1e-12 rad, in the same order: ascending in `(φ_0 − π, φ_0 + π)`), but
/// isolated on the circle from E's Fourier coefficients by the forward
/// kinematics' root finder ([`TrigPoly::roots`](crate::formulas::trig_roots),
/// rigorous bounds, touching roots at E's rounding level), which costs a
/// fraction of the degree-8 half-angle polynomial's isolation. Each root is
/// polished on E itself, as [`find`]'s are.
pub(crate) fn all(coupled: &Coupled) -> YawRoots {
    let f = fourier(coupled);
    let mut out = YawRoots {
        len: 0,
        phi: [0.0; MAX_ROOTS],
    };
    let q = coupled.magnitude();
    if f.samples[f.far] == 0.0 || !f.samples[f.far].is_finite() || !q.is_finite() {
        return out;
    }
    let poly = TrigPoly {
        degree: 4,
        a: f.a,
        b: f.b,
        noise: 256.0 * f64::EPSILON * q,
    };
    // into find's range (φ_far − 2π, φ_far), ascending
    let phi_far = core::f64::consts::TAU * f.far as f64 / 9.0;
    for phi in poly.roots().with_cos_sin().map(|(phi, _, _)| phi) {
        let phi = polish(coupled, phi);
        let phi = if phi < phi_far {
            phi
        } else {
            phi - core::f64::consts::TAU
        };
        out.push(phi);
    }
    out.phi[..out.len].sort_unstable_by(f64::total_cmp);
    out
}

/// Finds every real root of E.
pub(crate) fn find(coupled: &Coupled) -> YawRoots {
    find_with(coupled, true)
}

/// [`find`]; `shortcut`: return at once (no root) where [`rootless`] holds
/// (`false` for the tests that check it changes nothing).
fn find_with(coupled: &Coupled, shortcut: bool) -> YawRoots {
    // Fourier coefficients from nine samples.
    let fourier = fourier(coupled);
    let Fourier { samples, far, a, b } = fourier;
    let mut out = YawRoots {
        len: 0,
        phi: [0.0; MAX_ROOTS],
    };
    if samples[far] == 0.0 || !samples[far].is_finite() {
        return out;
    }
    if shortcut && rootless_by(coupled, &fourier) {
        return out;
    }
    // Rotate to θ = φ − φ_0 with φ_0 = φ_far − π.
    let (s_far, c_far) = (NINTHS[far].1, NINTHS[far].0);
    let phi_far = core::f64::consts::TAU * far as f64 / 9.0;
    let phi0 = phi_far - core::f64::consts::PI;
    let (c1, s1) = (-c_far, -s_far); // cos, sin of φ_0
    let mut poly = [0.0; 9];
    let (mut ck, mut sk) = (1.0, 0.0);
    for k in 0..=4 {
        let ak = a[k] * ck + b[k] * sk;
        let bk = -a[k] * sk + b[k] * ck;
        for d in 0..9 {
            poly[d] += ak * BASIS[2 * k][d] + bk * BASIS[2 * k + 1][d];
        }
        let next_c = ck * c1 - sk * s1;
        let next_s = sk * c1 + ck * s1;
        ck = next_c;
        sk = next_s;
    }
    let mut t_roots = [0.0; MAX_ROOTS];
    let n = real_roots(&poly, &mut t_roots);
    for &t in &t_roots[..n] {
        out.push(polish(coupled, phi0 + 2.0 * t.atan()));
    }
    out
}

/// Newton on E itself from a root of the polynomial. The polynomial root
/// is already accurate to ~1e-12, so one step lands at rounding level; a
/// larger first step (an ill-conditioned polynomial root) is followed by at
/// most three more, each kept only if it reduces |E|.
fn polish(coupled: &Coupled, mut phi: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let mut v = coupled.value(c, s);
    for iteration in 0..4 {
        if v.e == 0.0 || v.de == 0.0 {
            break;
        }
        let next = phi - v.e / v.de;
        if iteration == 0 && (next - phi).abs() <= 1e-7 {
            return next;
        }
        let (s, c) = next.sin_cos();
        let w = coupled.value(c, s);
        if !(w.e.abs() < v.e.abs()) {
            break;
        }
        let done = (next - phi).abs() <= 1e-15 * (1.0 + phi.abs());
        phi = next;
        v = w;
        if done {
            break;
        }
    }
    phi
}

fn eval(p: &[f64], t: f64) -> f64 {
    p.iter().rev().fold(0.0, |acc, &c| acc * t + c)
}

/// Real roots of the polynomial `p` (lowest degree first, at most degree 8),
/// ascending. Returns how many were written.
pub(crate) fn real_roots(p: &[f64; 9], out: &mut [f64; MAX_ROOTS]) -> usize {
    let mut degree = 8;
    while degree > 0 && p[degree] == 0.0 {
        degree -= 1;
    }
    if degree == 0 {
        return 0;
    }
    // Fujiwara's bound on the roots' magnitude: 2 max |a_{n−k}/a_n|^(1/k)
    // (the last term halved), far tighter than Cauchy's.
    let lead = p[degree];
    let mut bound = 0.0_f64;
    for k in 1..=degree {
        let mut ratio = (p[degree - k] / lead).abs();
        if k == degree {
            ratio *= 0.5;
        }
        bound = bound.max(ratio.powf(1.0 / k as f64));
    }
    let bound = 2.0 * bound * (1.0 + 1e-12) + f64::MIN_POSITIVE;
    roots_in(&p[..=degree], -bound, bound, 1e-12, out)
}

fn roots_in(p: &[f64], lo: f64, hi: f64, accuracy: f64, out: &mut [f64; MAX_ROOTS]) -> usize {
    let degree = p.len() - 1;
    if degree == 2 && p[2] != 0.0 {
        // closed form, without cancellation
        let (a, b, c) = (p[2], p[1], p[0]);
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return 0;
        }
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        let (r1, r2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
        let (r1, r2) = (r1.min(r2), r1.max(r2));
        let mut n = 0;
        for r in [r1, r2] {
            if r.is_finite() && r >= lo && r <= hi && (n == 0 || r > out[0]) {
                out[n] = r;
                n += 1;
            }
        }
        return n;
    }
    if degree == 1 {
        let t = -p[0] / p[1];
        if t.is_finite() && t >= lo && t <= hi {
            out[0] = t;
            return 1;
        }
        return 0;
    }
    // Critical points: the real roots of p'.
    let mut dp = [0.0; 8];
    for d in 1..=degree {
        dp[d - 1] = d as f64 * p[d];
    }
    let mut crit = [0.0; MAX_ROOTS];
    // Critical points only bracket, and p is flat there: p(c + δ) − p(c) is
    // of order δ², far below rounding for δ = 1e-9, so the test for a
    // touching root below is unaffected.
    let nc = roots_in(&dp[..degree], lo, hi, 1e-9, &mut crit);
    let mut points = [0.0; MAX_ROOTS + 2];
    points[0] = lo;
    points[1..=nc].copy_from_slice(&crit[..nc]);
    points[nc + 1] = hi;
    let mut n = 0;
    let magnitude = |t: f64| p.iter().rev().fold(0.0, |acc, &c| acc * t.abs() + c.abs());
    for w in 0..=nc {
        let (u, v) = (points[w], points[w + 1]);
        let (pu, pv) = (eval(p, u), eval(p, v));
        // A critical point where p touches zero is a (double) root.
        if w > 0 && pu.abs() <= 64.0 * f64::EPSILON * magnitude(u) {
            if n == 0 || out[n - 1] < u {
                out[n] = u;
                n += 1;
            }
            continue;
        }
        if pu.signum() != pv.signum() && pv != 0.0 && n < MAX_ROOTS.min(degree) {
            out[n] = monotone_root(p, u, v, pu, pv, accuracy);
            n += 1;
        } else if pv == 0.0 && w == nc && n < MAX_ROOTS.min(degree) {
            out[n] = v;
            n += 1;
        }
    }
    n
}

/// The root of `p` in [u, v] where it is monotone with a sign change.
fn monotone_root(
    p: &[f64],
    mut u: f64,
    mut v: f64,
    mut pu: f64,
    mut pv: f64,
    accuracy: f64,
) -> f64 {
    // The Illinois variant of regula falsi (superlinear from any bracket,
    // never creeping like Newton far from a root of a high-degree polynomial
    // or next to a flat critical point) until the bracket is small, then
    // Newton for the last digits, kept inside the bracket.
    let mut last_side = 0i8;
    let mut t = u - pu * (v - u) / (pv - pu);
    for _ in 0..100 {
        if !(t > u && t < v) {
            t = 0.5 * (u + v);
        }
        let (mut value, mut slope, mut size) = (0.0, 0.0, 0.0);
        for &c in p.iter().rev() {
            slope = slope * t + value;
            value = value * t + c;
            size = size * t.abs() + c.abs();
        }
        // at rounding level: the root is as accurate as the polynomial allows
        if value.abs() <= 16.0 * f64::EPSILON * size {
            return t;
        }
        if (value < 0.0) == (pu < 0.0) {
            u = t;
            pu = value;
            if last_side == -1 {
                pv *= 0.5;
            }
            last_side = -1;
        } else {
            v = t;
            pv = value;
            if last_side == 1 {
                pu *= 0.5;
            }
            last_side = 1;
        }
        let tol = accuracy * (1.0 + t.abs());
        if v - u <= tol {
            return 0.5 * (u + v);
        }
        let next = if v - u < 1e-3 * (1.0 + t.abs()) && slope != 0.0 {
            t - value / slope
        } else {
            u - pu * (v - u) / (pv - pu)
        };
        if (next - t).abs() <= tol {
            return next;
        }
        t = next;
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn basis_is_the_half_angle_image() {
        for theta in [-2.9f64, -1.0, 0.0, 0.4, 2.5] {
            let t = (theta / 2.0).tan();
            let w = (1.0 + t * t).powi(4);
            for k in 0..=4 {
                let c = eval(&BASIS[2 * k], t) / w;
                let s = eval(&BASIS[2 * k + 1], t) / w;
                assert!((c - (k as f64 * theta).cos()).abs() < 1e-12);
                assert!((s - (k as f64 * theta).sin()).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn roots_of_a_known_polynomial() {
        // (t − 1)(t + 2)(t − 0.5)(t² + 1) and a double root at 3: (t − 3)²
        let roots = [1.0, -2.0, 0.5, 3.0, 3.0];
        let mut p = [0.0; 9];
        p[0] = 1.0;
        let mut deg = 0;
        for r in roots {
            let mut q = [0.0; 9];
            for d in 0..=deg {
                q[d + 1] += p[d];
                q[d] -= r * p[d];
            }
            p = q;
            deg += 1;
        }
        // times (t² + 1)
        let mut q = [0.0; 9];
        for d in 0..=deg {
            q[d] += p[d];
            q[d + 2] += p[d];
        }
        let mut out = [0.0; MAX_ROOTS];
        let n = real_roots(&q, &mut out);
        let found = &out[..n];
        for r in [-2.0, 0.5, 1.0, 3.0] {
            assert!(
                found.iter().any(|f| (f - r).abs() < 1e-7),
                "{r} not in {found:?}"
            );
        }
        assert!(n <= 5, "{found:?}");
    }

    /// The shortcut changes nothing: over a grid of every preset's box
    /// (and off the plane y = 0), `find` with and without it returns the
    /// same roots bit for bit, and where `rootless` holds the full search
    /// finds no root. The shortcut must also fire, or the test proves
    /// nothing.
    #[test]
    fn rootless_shortcut_never_hides_a_root() {
        let mut fired = 0;
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            for tcp in crate::test_support::box_tcps(&m, 70, |i, j| 0.37 * (i + 3 * j) as f64) {
                let c = Coupled::new(&m.constraints, tcp);
                let full = find_with(&c, false);
                let fast = find_with(&c, true);
                assert_eq!(full.as_slice(), fast.as_slice(), "{name} {tcp:?}");
                if rootless(&c) {
                    fired += 1;
                    assert_eq!(full.len, 0, "{name} {tcp:?}: {:?}", full.as_slice());
                    // and E keeps one sign on a fine sampling
                    let sign = c.e(1.0, 0.0).signum();
                    for k in 0..2000 {
                        let (s, co) = (k as f64 * core::f64::consts::TAU / 2000.0).sin_cos();
                        assert!(c.e(co, s) * sign > 0.0, "{name} {tcp:?}");
                    }
                }
            }
        }
        assert!(fired > 1000, "the shortcut fired {fired} times");
    }

    /// The bound is a lower bound: on random trigonometric polynomials of
    /// degree 4, never above the minimum over a fine sampling.
    #[test]
    fn lower_bound_is_below_the_minimum() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for _ in 0..2000 {
            let mut f = Fourier {
                samples: [0.0; 9],
                far: 0,
                a: [0.0; 5],
                b: [0.0; 5],
            };
            let scale = 10f64.powf(3.0 * next());
            for k in 1..=4 {
                f.a[k] = next() * scale / k as f64;
                f.b[k] = next() * scale / k as f64;
            }
            f.a[0] = 3.0 * next() * scale;
            let bound = lower_bound(&f);
            let sign = if f.a[0] < 0.0 { -1.0 } else { 1.0 };
            let mut min = f64::INFINITY;
            for n in 0..20_000 {
                let phi = n as f64 * core::f64::consts::TAU / 20_000.0;
                let mut e = f.a[0];
                for k in 1..=4 {
                    let (s, c) = (k as f64 * phi).sin_cos();
                    e += f.a[k] * c + f.b[k] * s;
                }
                min = min.min(sign * e);
            }
            assert!(bound <= min + 1e-12 * scale, "{bound} > {min}");
        }
    }

    /// Wherever [`isolate`] settles, it has found exactly the roots of the
    /// polynomial search, each to 1e-10 rad; and it settles in most of
    /// every preset's box.
    #[test]
    fn isolate_finds_the_roots_of_find() {
        let (mut settled, mut total) = (0, 0);
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            for tcp in crate::test_support::box_tcps(&m, 60, |i, j| 0.61 * (2 * i + j) as f64) {
                let c = Coupled::new(&m.constraints, tcp);
                total += 1;
                let Some(iso) = isolate(&c) else {
                    continue;
                };
                settled += 1;
                let full = find_with(&c, false);
                assert_eq!(
                    iso.len,
                    full.len,
                    "{name} {tcp:?}: {:?} vs {:?}",
                    iso.as_slice(),
                    full.as_slice()
                );
                for &p in iso.as_slice() {
                    let near = full.as_slice().iter().any(|&q| {
                        let d = (p - q).rem_euclid(core::f64::consts::TAU);
                        d.min(core::f64::consts::TAU - d) < 1e-10
                    });
                    assert!(near, "{name} {tcp:?}: {p} not in {:?}", full.as_slice());
                }
            }
        }
        assert!(settled > total * 3 / 4, "{settled} of {total}");
    }

    #[test]
    fn all_gives_the_roots_of_find_in_its_order() {
        // every preset's workspace box, on and off the half-plane y = 0
        let (mut differ, mut total) = (0, 0);
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            for tcp in crate::test_support::box_tcps(&m, 50, |i, j| 0.61 * (2 * i + j) as f64) {
                let c = Coupled::new(&m.constraints, tcp);
                let fast = all(&c);
                let full = find(&c);
                total += 1;
                if fast.len != full.len {
                    // only at a touching root, where the two decide
                    // at rounding level: E's smallest |value| there
                    // is at E's rounding level
                    differ += 1;
                    let q = c.magnitude();
                    for &p in fast.as_slice().iter().chain(full.as_slice()) {
                        let (sn, cs) = p.sin_cos();
                        assert!(c.e(cs, sn).abs() <= 1e-9 * q, "{name} {tcp:?}");
                    }
                    continue;
                }
                let q = c.magnitude();
                let residual = |x: f64| {
                    let (sn, cs) = x.sin_cos();
                    c.e(cs, sn).abs() / q
                };
                for (&p, &f) in fast.as_slice().iter().zip(full.as_slice()) {
                    if (p - f).abs() < 1e-10 {
                        continue;
                    }
                    // apart only in a cluster of nearly multiple
                    // roots, where find's polish can stop short:
                    // there the isolated root is the better one
                    differ += 1;
                    assert!(
                        (p - f).abs() < 1e-3 && residual(p) <= residual(f) + 1e-14,
                        "{name} {tcp:?}: {p} vs {f} ({:e} vs {:e})",
                        residual(p),
                        residual(f)
                    );
                }
            }
        }
        eprintln!("{differ} of {total} differ");
        assert!(differ * 1000 <= total, "{differ} of {total} differ");
    }
}
