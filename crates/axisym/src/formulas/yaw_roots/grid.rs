//! Every real root of E proven complete without the polynomial: the
//! grid `2πm/18` of E's values and slopes, each interval without a root
//! or with one where E is monotone (refined on E), or halved.

use crate::formulas::coupled::Coupled;
use crate::formulas::yaw_roots::bound::{ROOTLESS_MARGIN, SMALLEST_MAGNITUDE};
use crate::formulas::yaw_roots::fourier::{
    amplitude, fourier, Fourier, NODES, NODE_INDEX, THIRTY_SIXTHS,
};
use crate::formulas::yaw_roots::roots::MAX_ROOTS;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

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
///
/// [`find`]: super::find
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
