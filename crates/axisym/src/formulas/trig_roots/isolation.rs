//! Every real root on the circle (R2)–(R3): a grid of 8 points per
//! degree, each interval excluded, monotone (one root at most, refined
//! by Halley's method) or halved.

use crate::formulas::trig_roots::found::{TrigRoots, SIMPLE_MERGE, TOUCHING_MERGE};
use crate::formulas::trig_roots::poly::TrigPoly;
use crate::formulas::trig_roots::tables::{GRID, GRID_POINTS};
use crate::formulas::trig_roots::turn::{small_sin_cos, turned};
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Halving stops below this width (rad).
const FINEST: f64 = 1e-13;

/// One end of an interval: φ, its cosine and sine, `P` and `P′` there.
#[derive(Debug, Clone, Copy)]
struct End {
    phi: f64,
    c: f64,
    s: f64,
    f: f64,
    d: f64,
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

    /// [`Self::roots`] for degree `N` (≥ the polynomial's).
    pub(super) fn roots_n<const N: usize>(&self) -> TrigRoots {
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
