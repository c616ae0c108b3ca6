//! The real roots of a polynomial of degree ≤ 8 (the half-angle form of
//! E), isolated by the roots of its derivatives: between two consecutive
//! critical points the polynomial is monotone.

use crate::formulas::yaw_roots::roots::MAX_ROOTS;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

pub(super) fn eval(p: &[f64], t: f64) -> f64 {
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
