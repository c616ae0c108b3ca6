//! The lanes on AVX2 and FMA, chosen at run time: the only `unsafe` code of
//! the crate.
//!
//! `wide` picks its vector width when it is compiled, so a default build
//! (x86-64 with SSE2) runs its `f64x4` as two 128-bit halves even on a CPU
//! with AVX2. This module instead compiles the [kernel] a
//! second time, inside functions with `#[target_feature(enable =
//! "avx2,fma")]`, on a four-lane type of its own ([`F64x4`]: one `__m256d`
//! register, its operations the AVX/AVX2/FMA intrinsics), and enters them
//! only after [`available`] has found both features on the running CPU.
//!
//! # Safety
//!
//! Executing an AVX2 or FMA instruction on a CPU without it is undefined
//! behaviour; nothing else here is unsafe (the intrinsics used take no
//! pointers except the unaligned loads and stores of whole `[f64; 4]`
//! arrays). The argument is that no such instruction can run on a CPU
//! without the features:
//!
//! 1. [`F64x4`] is private to this module, so only this module can create
//!    one or instantiate the kernel with it;
//! 2. it is created and used only inside the `#[target_feature]` functions
//!    [`lanes_avx2`] and [`solve_slice_avx2`] (the tests: inside
//!    `#[target_feature]` test helpers), and
//! 3. those are called only from [`lanes`] and [`solve_slice`], right after
//!    [`available`] returned `true`.
//!
//! Every `unsafe` block in the impls of [`F64x4`] relies on that; its
//! comment says `// SAFETY: AVX2 + FMA (module docs)`.
//!
//! # Numerics
//!
//! The same IEEE operations as the portable lanes, except that `sin_cos`'s
//! argument reduction and polynomials, and `atan2`'s polynomial, use fused
//! multiply-adds, and `atan2` reduces its argument with one division
//! instead of two (`(y − x)/(y + x)`, exact numerator by Sterbenz, in place
//! of `(y/x − 1)/(y/x + 1)`). Both stay within the trait's bounds of libm
//! (the tests below).

#![allow(unsafe_code)]

use super::kernel::{self, LaneSolutions};
use super::lane::Lane;
use crate::manipulator::Manipulator;
use crate::model::error::IkError;
use crate::model::solution::IkSolution;
use core::arch::x86_64::*;
use core::ops::{Add, AddAssign, BitAnd, BitAndAssign, BitOr, Div, Mul, Neg, Not, Sub};

/// Whether the running CPU has AVX2 and FMA (detected once, then cached by
/// the standard library).
#[inline]
pub(super) fn available() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

/// The kernel on up to four TCPs in AVX2 lanes, or `None` where the CPU lacks
/// AVX2 or FMA.
#[inline]
pub(super) fn lanes(m: &Manipulator, tcps: &[[f64; 3]]) -> Option<LaneSolutions> {
    if !available() {
        return None;
    }
    // SAFETY: the CPU has AVX2 and FMA (checked just above).
    Some(unsafe { lanes_avx2(m, tcps) })
}

/// The kernel on up to four TCPs from the yaw seeds `near`, in AVX2 lanes,
/// or `None` where the CPU lacks AVX2 or FMA.
#[inline]
pub(super) fn lanes_near(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    near: &[f64; 4],
) -> Option<LaneSolutions> {
    if !available() {
        return None;
    }
    // SAFETY: the CPU has AVX2 and FMA (checked just above).
    Some(unsafe { lanes_near_avx2(m, tcps, near) })
}

/// `solve_slice` in AVX2 lanes; `false` (and `out` untouched) where the CPU
/// lacks AVX2 or FMA.
#[inline]
pub(super) fn solve_slice(
    m: &Manipulator,
    tcps: &[[f64; 3]],
    out: &mut [Result<IkSolution, IkError>],
) -> bool {
    if !available() {
        return false;
    }
    // SAFETY: the CPU has AVX2 and FMA (checked just above).
    unsafe { solve_slice_avx2(m, tcps, out) };
    true
}

#[target_feature(enable = "avx2,fma")]
fn lanes_avx2(m: &Manipulator, tcps: &[[f64; 3]]) -> LaneSolutions {
    kernel::lanes::<F64x4>(m, tcps)
}

#[target_feature(enable = "avx2,fma")]
fn lanes_near_avx2(m: &Manipulator, tcps: &[[f64; 3]], near: &[f64; 4]) -> LaneSolutions {
    kernel::lanes_near::<F64x4>(m, tcps, near)
}

#[target_feature(enable = "avx2,fma")]
fn solve_slice_avx2(m: &Manipulator, tcps: &[[f64; 3]], out: &mut [Result<IkSolution, IkError>]) {
    kernel::solve_slice::<F64x4>(m, tcps, out);
}

/// Four f64 in one AVX register. Exists only where AVX2 and FMA do (module
/// docs).
#[derive(Clone, Copy)]
#[repr(transparent)]
struct F64x4(__m256d);

macro_rules! binary {
    ($trait:ident, $method:ident, $intrinsic:ident) => {
        impl $trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, other: F64x4) -> F64x4 {
                // SAFETY: AVX2 + FMA (module docs)
                F64x4(unsafe { $intrinsic(self.0, other.0) })
            }
        }
    };
}

binary!(Add, add, _mm256_add_pd);
binary!(Sub, sub, _mm256_sub_pd);
binary!(Mul, mul, _mm256_mul_pd);
binary!(Div, div, _mm256_div_pd);
binary!(BitAnd, bitand, _mm256_and_pd);
binary!(BitOr, bitor, _mm256_or_pd);

impl AddAssign for F64x4 {
    #[inline(always)]
    fn add_assign(&mut self, other: F64x4) {
        *self = *self + other;
    }
}

impl BitAndAssign for F64x4 {
    #[inline(always)]
    fn bitand_assign(&mut self, other: F64x4) {
        *self = *self & other;
    }
}

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        self.xor(F64x4::splat(-0.0))
    }
}

impl Not for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn not(self) -> F64x4 {
        self.xor(F64x4::splat(f64::from_bits(u64::MAX)))
    }
}

impl F64x4 {
    #[inline(always)]
    fn xor(self, other: F64x4) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_xor_pd(self.0, other.0) })
    }

    /// The lanes' bits shifted left by `N` (as u64).
    #[inline(always)]
    fn shift_left<const N: i32>(self) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_castsi256_pd(_mm256_slli_epi64::<N>(_mm256_castpd_si256(self.0))) })
    }

    /// The lanes' bits plus `n` (as u64).
    #[inline(always)]
    fn add_bits(self, n: i64) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe {
            _mm256_castsi256_pd(_mm256_add_epi64(
                _mm256_castpd_si256(self.0),
                _mm256_set1_epi64x(n),
            ))
        })
    }

    #[inline(always)]
    fn cmp<const OP: i32>(self, other: F64x4) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_cmp_pd::<OP>(self.0, other.0) })
    }

    /// Lanes whose lowest bit (as u64) is set.
    #[inline(always)]
    fn low_bit_set(self) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe {
            let one = _mm256_set1_epi64x(1);
            let low = _mm256_and_si256(_mm256_castpd_si256(self.0), one);
            _mm256_castsi256_pd(_mm256_cmpeq_epi64(low, one))
        })
    }

    /// The sign bit of every lane.
    #[inline(always)]
    fn sign_bits(self) -> F64x4 {
        self & F64x4::splat(-0.0)
    }
}

/// `c0 + c1 x + … ` by Horner's rule in fused multiply-adds.
#[inline(always)]
fn horner<const N: usize>(x: F64x4, c: [f64; N]) -> F64x4 {
    let mut p = F64x4::splat(c[N - 1]);
    for &k in c[..N - 1].iter().rev() {
        p = p.mul_add(x, F64x4::splat(k));
    }
    p
}

impl Lane for F64x4 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_set1_pd(v) })
    }
    #[inline(always)]
    fn new(v: [f64; 4]) -> Self {
        // SAFETY: AVX2 + FMA (module docs); reads the four f64 of `v`.
        F64x4(unsafe { _mm256_loadu_pd(v.as_ptr()) })
    }
    #[inline(always)]
    fn to_array(self) -> [f64; 4] {
        let mut v = [0.0; 4];
        // SAFETY: AVX2 + FMA (module docs); writes the four f64 of `v`.
        unsafe { _mm256_storeu_pd(v.as_mut_ptr(), self.0) };
        v
    }
    #[inline(always)]
    fn abs(self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_andnot_pd(F64x4::splat(-0.0).0, self.0) })
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_sqrt_pd(self.0) })
    }
    #[inline(always)]
    fn floor(self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_round_pd::<{ _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC }>(self.0) })
    }
    #[inline(always)]
    fn round(self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe {
            _mm256_round_pd::<{ _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC }>(self.0)
        })
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        self.abs() | sign.sign_bits()
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_max_pd(self.0, other.0) })
    }
    #[inline(always)]
    fn min(self, other: Self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_min_pd(self.0, other.0) })
    }
    #[inline(always)]
    fn cmp_eq(self, other: Self) -> Self {
        self.cmp::<_CMP_EQ_OQ>(other)
    }
    #[inline(always)]
    fn cmp_gt(self, other: Self) -> Self {
        self.cmp::<_CMP_GT_OQ>(other)
    }
    #[inline(always)]
    fn cmp_ge(self, other: Self) -> Self {
        self.cmp::<_CMP_GE_OQ>(other)
    }
    #[inline(always)]
    fn cmp_lt(self, other: Self) -> Self {
        self.cmp::<_CMP_LT_OQ>(other)
    }
    #[inline(always)]
    fn cmp_le(self, other: Self) -> Self {
        self.cmp::<_CMP_LE_OQ>(other)
    }
    #[inline(always)]
    fn is_finite(self) -> Self {
        self.abs().cmp_lt(F64x4::splat(f64::INFINITY))
    }
    #[inline(always)]
    fn blend(self, t: Self, f: Self) -> Self {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_blendv_pd(f.0, t.0, self.0) })
    }
    #[inline(always)]
    fn move_mask(self) -> u32 {
        // SAFETY: AVX2 + FMA (module docs)
        unsafe { _mm256_movemask_pd(self.0) as u32 }
    }

    #[inline(always)]
    fn mul_add(self, b: F64x4, c: F64x4) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_fmadd_pd(self.0, b.0, c.0) })
    }

    #[inline(always)]
    fn mul_neg_add(self, b: F64x4, c: F64x4) -> F64x4 {
        // SAFETY: AVX2 + FMA (module docs)
        F64x4(unsafe { _mm256_fnmadd_pd(self.0, b.0, c.0) })
    }

    /// Cody–Waite reduction by π/2 in three parts and the Cephes minimax
    /// polynomials of sin and cos on [−π/4, π/4] (the portable lanes'
    /// algorithm, in fused multiply-adds). For |x| beyond 2⁵⁰ the result is
    /// (0, 1), as meaningless as any there.
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const SIN: [f64; 6] = [
            -1.666_666_666_666_663_072_95E-1,
            8.333_333_333_322_118_588_78E-3,
            -1.984_126_982_958_953_859_96E-4,
            2.755_731_362_138_572_452_13E-6,
            -2.505_074_776_285_780_728_66E-8,
            1.589_623_015_765_465_680_60E-10,
        ];
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const COS: [f64; 6] = [
            4.166_666_666_666_659_292_18E-2,
            -1.388_888_888_887_305_641_16E-3,
            2.480_158_728_885_170_453_48E-5,
            -2.755_731_417_929_673_881_12E-7,
            2.087_570_084_197_473_167_78E-9,
            -1.135_853_652_138_768_173_00E-11,
        ];
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const DP1: f64 = 7.853_981_554_508_209_228_515_625E-1 * 2.0;
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const DP2: f64 = 7.946_627_356_147_928_367_14E-9 * 2.0;
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const DP3: f64 = 3.061_616_997_868_382_943_07E-17 * 2.0;
        const MAGIC: f64 = 4_503_599_627_370_496.0; // 2⁵², for the integer bits
        let splat = F64x4::splat;
        let xa = self.abs();
        let y = (xa * splat(core::f64::consts::FRAC_2_PI)).round();
        // y + 2⁵² holds y in its low mantissa bits (0 ≤ y < 2⁵⁰)
        let quadrant = y + splat(MAGIC);
        let x = y.mul_neg_add(
            splat(DP3),
            y.mul_neg_add(splat(DP2), y.mul_neg_add(splat(DP1), xa)),
        );
        let x2 = x * x;
        let s = (x * x2).mul_add(horner(x2, SIN), x);
        let c = (x2 * x2).mul_add(horner(x2, COS), x2.mul_neg_add(splat(0.5), splat(1.0)));
        let overflow = y.cmp_gt(splat(1_125_899_906_842_624.0)); // 2⁵⁰
        let s = overflow.blend(splat(0.0), s);
        let c = overflow.blend(splat(1.0), c);
        // odd quadrants swap sin and cos
        let swap = quadrant.low_bit_set();
        // sin: negative in quadrants 2, 3 (bit 1), and for negative x
        let sin_sign = (quadrant.shift_left::<62>().xor(self)).sign_bits();
        let sin = swap.blend(c, s).xor(sin_sign);
        // cos: negative in quadrants 1, 2 (bit 1 of quadrant + 1)
        let cos_sign = quadrant.add_bits(1).shift_left::<62>().sign_bits();
        let cos = swap.blend(s, c).xor(cos_sign);
        (sin, cos)
    }

    /// Reduction to the first octant, then to |z| ≤ tan(π/8)-ish by
    /// `(y − x)/(y + x)` above y/x = 0.66, and the Cephes rational
    /// approximation of atan (the portable lanes' algorithm with one
    /// division less). atan2(±∞, ±∞) is ±π/4 or ±3π/4 as in libm.
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const P: [f64; 5] = [
            -6.485_021_904_942_025_371_773E1,
            -1.228_866_684_490_136_173_410E2,
            -7.500_855_792_314_704_667_340E1,
            -1.615_753_718_733_365_076_637E1,
            -8.750_608_600_031_904_122_785E-1,
        ];
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const Q: [f64; 6] = [
            1.945_506_571_482_613_964_425E2,
            4.853_903_996_359_136_964_868E2,
            4.328_810_604_912_902_668_951E2,
            1.650_270_098_316_988_542_046E2,
            2.485_846_490_142_306_297_962E1,
            1.0,
        ];
        // π/4 = FRAC_PI_4 + MORE_BITS_O2 to twice the precision
        #[allow(clippy::excessive_precision)] // the Cephes coefficients as published
        const MORE_BITS_O2: f64 = 6.123_233_995_736_765_886_130E-17 * 0.5;
        let splat = F64x4::splat;
        let y = self;
        let (xa, ya) = (x.abs(), y.abs());
        let swap = ya.cmp_gt(xa);
        let mut big = swap.blend(ya, xa);
        let mut small = swap.blend(xa, ya);
        let both_infinite = !xa.is_finite() & !ya.is_finite() & xa.cmp_eq(ya);
        if both_infinite.move_mask() != 0 {
            big = both_infinite.blend(splat(1.0), big);
            small = both_infinite.blend(splat(1.0), small);
        }
        // small ≤ big; above 0.66 the argument moves by π/4
        let medium = small.cmp_ge(splat(0.66) * big);
        let numerator = medium.blend(small - big, small);
        let denominator = medium.blend(small + big, big);
        let z = numerator / denominator;
        let zz = z * z;
        let px = horner(zz, P);
        let qx = horner(zz, Q);
        let mut re = (px / qx).mul_add(z * zz, z);
        re += medium & splat(MORE_BITS_O2);
        re += medium & splat(FRAC_PI_4);
        re = swap.blend(splat(FRAC_PI_2) - re, re);
        re = (x | y).cmp_eq(splat(0.0)).blend(splat(0.0), re);
        re = negative(x).blend(splat(PI) - re, re);
        re.xor(y.sign_bits())
    }
}

/// Lanes whose sign bit is set (−0.0 included, NaN by its bit).
#[inline(always)]
fn negative(v: F64x4) -> F64x4 {
    // SAFETY: AVX2 + FMA (module docs)
    F64x4(unsafe {
        _mm256_castsi256_pd(_mm256_cmpgt_epi64(
            _mm256_setzero_si256(),
            _mm256_castpd_si256(v.0),
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[target_feature(enable = "avx2,fma")]
    fn trigonometry() {
        super::super::lane::tests::check_trigonometry::<F64x4>();
    }

    #[target_feature(enable = "avx2,fma")]
    fn wrap() {
        super::super::kernel::tests::check_wrap::<F64x4>();
    }

    #[target_feature(enable = "avx2,fma")]
    fn special_values() {
        super::super::lane::tests::check_special_values::<F64x4>();
    }

    #[test]
    fn avx2_trigonometry_matches_libm() {
        if available() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            unsafe { trigonometry() }
        }
    }

    #[test]
    fn avx2_special_values_match_libm() {
        if available() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            unsafe { special_values() }
        }
    }

    #[test]
    fn avx2_wrap_matches_scalar_wrap() {
        if available() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            unsafe { wrap() }
        }
    }
}
