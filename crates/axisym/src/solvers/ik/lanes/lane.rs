//! What the lane kernel needs of a vector of four f64: arithmetic, masks
//! (all-ones / all-zeros lanes, as `wide` and the x86 comparisons give
//! them), and vectorised `sin_cos` and `atan2`.
//!
//! Two implementations: `wide::f64x4` (portable: one AVX register when the
//! whole build targets AVX, else two SSE2 or NEON registers), here; and the
//! AVX2 + FMA one chosen at run time, in `avx2.rs`.

use core::ops::{Add, AddAssign, BitAnd, BitAndAssign, BitOr, Div, Mul, Neg, Not, Sub};
use wide::{f64x4, CmpEq, CmpGe, CmpGt, CmpLe, CmpLt};

/// Four f64 lanes. Comparisons return masks of the same type; `blend` and
/// `move_mask` read masks. Every operation is lane by lane and IEEE 754
/// (no reassociation), except where a method says it fuses.
pub(super) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + BitAnd<Output = Self>
    + BitAndAssign
    + BitOr<Output = Self>
    + Not<Output = Self>
{
    /// All four lanes `v`.
    fn splat(v: f64) -> Self;
    /// The lanes from an array.
    fn new(v: [f64; 4]) -> Self;
    /// The lanes as an array.
    fn to_array(self) -> [f64; 4];
    /// `|x|`.
    fn abs(self) -> Self;
    /// Correctly rounded square root.
    fn sqrt(self) -> Self;
    /// Round towards −∞.
    fn floor(self) -> Self;
    /// Round to the nearest integer, ties to even.
    fn round(self) -> Self;
    /// The magnitude of `self` with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// The larger of two lanes (which one a NaN gives is the type's own).
    fn max(self, other: Self) -> Self;
    /// The smaller of two lanes (which one a NaN gives is the type's own).
    fn min(self, other: Self) -> Self;
    /// `self == other` (false for NaN).
    fn cmp_eq(self, other: Self) -> Self;
    /// `self > other` (false for NaN).
    fn cmp_gt(self, other: Self) -> Self;
    /// `self >= other` (false for NaN).
    fn cmp_ge(self, other: Self) -> Self;
    /// `self < other` (false for NaN).
    fn cmp_lt(self, other: Self) -> Self;
    /// `self <= other` (false for NaN).
    fn cmp_le(self, other: Self) -> Self;
    /// Lanes that are neither infinite nor NaN.
    fn is_finite(self) -> Self;
    /// For a mask `self`: `t` where set, `f` where not.
    fn blend(self, t: Self, f: Self) -> Self;
    /// For a mask `self`: bit `i` set where lane `i` is.
    fn move_mask(self) -> u32;
    /// `self · b + c`: fused (one rounding) where the type has FMA, else a
    /// product and a sum.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// `c − self · b`: fused (one rounding) where the type has FMA, else a
    /// product and a difference.
    fn mul_neg_add(self, b: Self, c: Self) -> Self;
    /// `(sin, cos)`, within an absolute 2 ε of libm for |x| up to a few
    /// thousand turns.
    fn sin_cos(self) -> (Self, Self);
    /// `atan2(self, x)`, within 2 ulp of libm for finite arguments.
    fn atan2(self, x: Self) -> Self;

    /// The mask with lanes set where `bits` has bit `i` set.
    #[inline(always)]
    fn mask_of(bits: u32) -> Self {
        let lane = |i: u32| {
            if bits & (1 << i) != 0 {
                f64::from_bits(u64::MAX)
            } else {
                0.0
            }
        };
        Self::new([lane(0), lane(1), lane(2), lane(3)])
    }
}

impl Lane for f64x4 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        f64x4::from(v)
    }
    #[inline(always)]
    fn new(v: [f64; 4]) -> Self {
        f64x4::new(v)
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        f64x4::to_array(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64x4::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn floor(self) -> Self {
        f64x4::floor(self)
    }
    #[inline(always)]
    fn round(self) -> Self {
        f64x4::round(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        f64x4::copysign(self, sign)
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        f64x4::max(self, other)
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        f64x4::min(self, other)
    }
    #[inline(always)]
    fn cmp_eq(self, other: Self) -> Self {
        CmpEq::cmp_eq(self, other)
    }
    #[inline(always)]
    fn cmp_gt(self, other: Self) -> Self {
        CmpGt::cmp_gt(self, other)
    }
    #[inline(always)]
    fn cmp_ge(self, other: Self) -> Self {
        CmpGe::cmp_ge(self, other)
    }
    #[inline(always)]
    fn cmp_lt(self, other: Self) -> Self {
        CmpLt::cmp_lt(self, other)
    }
    #[inline(always)]
    fn cmp_le(self, other: Self) -> Self {
        CmpLe::cmp_le(self, other)
    }
    #[inline(always)]
    fn is_finite(self) -> Self {
        f64x4::is_finite(self)
    }
    #[inline(always)]
    fn blend(self, t: Self, f: Self) -> Self {
        f64x4::blend(self, t, f)
    }
    #[inline(always)]
    fn move_mask(self) -> u32 {
        f64x4::move_mask(self) as u32
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        self * b + c
    }
    #[inline(always)]
    fn mul_neg_add(self, b: Self, c: Self) -> Self {
        c - self * b
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64x4::sin_cos(self)
    }
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        f64x4::atan2(self, x)
    }
}

#[cfg(all(test, feature = "std"))]
pub(super) mod tests {
    use super::*;

    /// splitmix64, for reproducible random inputs.
    pub(in super::super) fn rng(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn ulps(a: f64, b: f64) -> f64 {
        if a.to_bits() == b.to_bits() || (a.abs() + b.abs()).to_bits() == 0 {
            return 0.0;
        }
        (a - b).abs() / (f64::EPSILON * b.abs().max(f64::MIN_POSITIVE))
    }

    /// A lane type's `sin_cos` and `atan2` against the platform's libm,
    /// over the arguments the solver meets (|φ| up to a few turns; any
    /// direction, from nearly parallel to an axis to the diagonal): within
    /// an absolute 2 ε (sin_cos) and 2 ulp (atan2).
    #[inline(always)]
    pub(in super::super) fn check_trigonometry<V: Lane>() {
        let mut state = 1;
        let (mut worst_sc, mut worst_at) = (0.0_f64, 0.0_f64);
        for _ in 0..50_000 {
            let phi: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 40.0);
            let (s, c) = V::new(phi).sin_cos();
            let (s, c) = (s.to_array(), c.to_array());
            for lane in 0..4 {
                let (s0, c0) = phi[lane].sin_cos();
                worst_sc = worst_sc.max((s[lane] - s0).abs().max((c[lane] - c0).abs()));
            }
            let y: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 1e3);
            let x: [f64; 4] = core::array::from_fn(|_| (rng(&mut state) - 0.5) * 1e-3);
            let u: [f64; 4] = core::array::from_fn(|_| rng(&mut state) - 0.5);
            let w: [f64; 4] = core::array::from_fn(|_| rng(&mut state) - 0.5);
            for (y, x) in [(y, x), (x, y), (u, w)] {
                let a = V::new(y).atan2(V::new(x)).to_array();
                for lane in 0..4 {
                    worst_at = worst_at.max(ulps(a[lane], y[lane].atan2(x[lane])));
                }
            }
        }
        assert!(
            worst_sc <= 2.0 * f64::EPSILON,
            "sin_cos off by {worst_sc:e}"
        );
        assert!(worst_at <= 2.0, "atan2 off by {worst_at} ulp");
    }

    /// Signed zeros, infinities and the octant boundaries of `atan2` (the
    /// sign of a zero result is free), and
    /// `sin_cos` at zero and at multiples of π/4, against libm.
    #[inline(always)]
    pub(in super::super) fn check_special_values<V: Lane>() {
        let inf = f64::INFINITY;
        let values = [
            0.0, -0.0, 1.0, -1.0, 0.66, -0.66, 1.5, -2.5, inf, -inf, 1e-300, -1e300,
        ];
        for &y in &values {
            for &x in &values {
                let a = V::splat(y).atan2(V::splat(x)).to_array()[0];
                let want = y.atan2(x);
                assert!(
                    ulps(a, want) <= 2.0
                        && (want == 0.0 || a.is_sign_negative() == want.is_sign_negative()),
                    "atan2({y}, {x}) = {a}, libm {want}"
                );
            }
        }
        for k in -16..=16 {
            let phi = f64::from(k) * core::f64::consts::FRAC_PI_4;
            let (s, c) = V::splat(phi).sin_cos();
            let (s0, c0) = phi.sin_cos();
            assert!(
                (s.to_array()[0] - s0).abs() <= 2.0 * f64::EPSILON,
                "sin {phi}"
            );
            assert!(
                (c.to_array()[0] - c0).abs() <= 2.0 * f64::EPSILON,
                "cos {phi}"
            );
        }
    }

    #[test]
    fn portable_trigonometry_matches_libm() {
        check_trigonometry::<f64x4>();
    }

    #[test]
    fn portable_special_values_match_libm() {
        check_special_values::<f64x4>();
    }
}
