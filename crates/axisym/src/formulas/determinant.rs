//! The determinant of the 4×4 forward Jacobian, the sign of which tells the
//! assembly mode (DESIGN §3).

use core::ops::{Add, Mul, Sub};

/// Determinant of a 4×4 matrix by 2×2 minors of its first two and last
/// two columns; for `f64`, and for the SIMD lanes' vectors (the same
/// minors in the same order, so each lane rounds as the scalar call does).
#[inline(always)]
pub(crate) fn det4<T>(a: &[[T; 4]; 4]) -> T
where
    T: Copy + Add<Output = T> + Sub<Output = T> + Mul<Output = T>,
{
    let s0 = a[0][0] * a[1][1] - a[1][0] * a[0][1];
    let s1 = a[0][0] * a[2][1] - a[2][0] * a[0][1];
    let s2 = a[0][0] * a[3][1] - a[3][0] * a[0][1];
    let s3 = a[1][0] * a[2][1] - a[2][0] * a[1][1];
    let s4 = a[1][0] * a[3][1] - a[3][0] * a[1][1];
    let s5 = a[2][0] * a[3][1] - a[3][0] * a[2][1];
    let c5 = a[2][2] * a[3][3] - a[3][2] * a[2][3];
    let c4 = a[1][2] * a[3][3] - a[3][2] * a[1][3];
    let c3 = a[1][2] * a[2][3] - a[2][2] * a[1][3];
    let c2 = a[0][2] * a[3][3] - a[3][2] * a[0][3];
    let c1 = a[0][2] * a[2][3] - a[2][2] * a[0][3];
    let c0 = a[0][2] * a[1][3] - a[1][2] * a[0][3];
    s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0
}
