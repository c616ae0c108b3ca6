//! Every real root of a trigonometric polynomial of degree ≤ 4 over one
//! period, without an initial guess: the root finder of the forward
//! kinematics' eliminated equation (see `solvers/fk/elimination.rs`).
//!
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`TrigPoly::roots`]: every real root, by the method its degree takes; the unit tests |
//! | `poly.rs` | [`TrigPoly`] (R1): its coefficients from `2n + 1` samples, `P`, `P′` and `P″` from `(cos φ, sin φ)` |
//! | `tables.rs` | the `(cos, sin)` tables: the finest grid (64 points), the sample points of degrees 2 and 4 ([`NINTHS`]) |
//! | `found.rs` | [`TrigRoots`]: the roots found with their `(cos φ, sin φ)`, merged and sorted |
//! | `turn.rs` | `(cos φ, sin φ)` turned by a small angle, by Taylor series (no `sin_cos`) |
//! | `isolation.rs` | every root on the circle (R2)–(R3): excluded, monotone or halved intervals, Halley's refinement |
//! | `factored.rs` | degree 2 in closed form (R4)–(R5): Ferrari's factors, their certificate, each root polished |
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
//!
//! [`quartic`]: crate::formulas::quartic

mod factored;
mod found;
mod isolation;
mod poly;
mod tables;
mod turn;

pub(crate) use found::TrigRoots;
pub(crate) use poly::TrigPoly;
#[cfg(test)]
pub(crate) use tables::FIFTHS;
pub(crate) use tables::NINTHS;

impl TrigPoly {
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
}

#[cfg(test)]
mod tests {
    use super::tables::GRID;
    use super::turn::small_sin_cos;
    use super::*;
    #[cfg(not(feature = "std"))]
    use crate::math::Float as _;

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
