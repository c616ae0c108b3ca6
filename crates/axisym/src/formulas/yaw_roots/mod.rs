//! Every real root of the coupled arm's eliminated yaw equation, without an
//! initial guess (DESIGN §2, "polynomial").
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | the entry points, from the files below: [`find`], [`all`], [`isolate`], [`rootless`], [`MAX_ROOTS`]; the unit tests |
//! | `fourier.rs` | E's nine samples and Fourier coefficients, and its values on the grid `2πm/18` |
//! | `bound.rs` | [`rootless`]: a lower bound of `|E|` that proves E has no real root |
//! | `grid.rs` | [`isolate`]: every root, each alone in an interval of the grid where E is monotone, refined on E |
//! | `half_angle.rs` | [`find`]: the degree-8 polynomial in `t = tan((φ − φ_0)/2)` and its roots, polished on E |
//! | `polynomial.rs` | [`real_roots`](polynomial::real_roots): the real roots of a polynomial of degree ≤ 8, isolated by those of its derivatives |
//! | `circle.rs` | [`all`]: the roots of [`find`], found on the circle from E's Fourier coefficients |
//! | `roots.rs` | [`YawRoots`](roots::YawRoots), [`MAX_ROOTS`]: the roots [`find`] and [`all`] return, each polished on E |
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

mod bound;
mod circle;
mod fourier;
mod grid;
mod half_angle;
mod polynomial;
mod roots;

pub(crate) use bound::rootless;
pub(crate) use circle::all;
pub(crate) use grid::isolate;
pub(crate) use half_angle::find;
pub use roots::MAX_ROOTS;

#[cfg(test)]
mod tests {
    use super::bound::lower_bound;
    use super::fourier::Fourier;
    use super::half_angle::{find_with, BASIS};
    use super::polynomial::{eval, real_roots};
    use super::*;
    use crate::formulas::coupled::Coupled;
    #[cfg(not(feature = "std"))]
    use crate::math::Float as _;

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
