//! Whether E provably has no real root, from a lower bound of `|E|` over
//! all φ: nine evaluations of E, no root finding.

use crate::formulas::coupled::Coupled;
use crate::formulas::yaw_roots::fourier::{
    amplitude, fourier, Fourier, NODES, NODE_INDEX, THIRTY_SIXTHS,
};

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
///
/// [`find`]: super::find
pub(crate) const ROOTLESS_MARGIN: f64 = 1e-6;

/// A lower bound of `σ·E(φ)` over all φ, `σ` the sign of `a_0`, from the
/// Fourier coefficients: the larger of
///
/// * `|a_0| − Σ_{k≥1} hypot(a_k, b_k)` (the triangle inequality), and
/// * `min_m σ·E(2πm/N) − h²/8 · Σ_k k² hypot(a_k, b_k)`, `h = 2π/N`,
///   `N` = [`NODES`]:
///   between two nodes E is at least its chord (at least the smaller node
///   value) less `h²/8 · max |E″|`.
pub(super) fn lower_bound(f: &Fourier) -> f64 {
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

/// Below this `Q` (E's terms smaller than any robot in metres can make,
/// about `scale⁸`), [`rootless`] and [`isolate`] decide nothing.
///
/// [`isolate`]: super::isolate
pub(super) const SMALLEST_MAGNITUDE: f64 = 1e-120;

pub(super) fn rootless_by(coupled: &Coupled, f: &Fourier) -> bool {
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
///
/// [`find`]: super::find
pub(crate) fn rootless(coupled: &Coupled) -> bool {
    rootless_by(coupled, &fourier(coupled))
}
