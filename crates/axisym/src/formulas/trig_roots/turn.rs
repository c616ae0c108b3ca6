//! `(cos φ, sin φ)` turned by a small angle: the iterations of the root
//! finders step the cosine and sine of their iterate instead of calling
//! `sin_cos`.

#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// `(cos φ, sin φ)` at an angle `phi` near `from` whose cosine and sine are
/// `(c, s)`: turned by the difference when it is small, else computed.
#[inline]
pub(super) fn turned(from: f64, c: f64, s: f64, phi: f64) -> (f64, f64) {
    let d = phi - from;
    if d == 0.0 {
        (c, s)
    } else if d.abs() <= 0.25 {
        let (sd, cd) = small_sin_cos(d);
        (c * cd - s * sd, s * cd + c * sd)
    } else {
        let (s, c) = phi.sin_cos();
        (c, s)
    }
}

/// `(sin δ, cos δ)` for |δ| ≤ 0.25 by their Taylor series (error below
/// 1e-18): a step of Newton's method turns the cosine and sine of the
/// iterate instead of calling `sin_cos`.
#[inline]
pub(super) fn small_sin_cos(d: f64) -> (f64, f64) {
    // Horner in x = δ², the reciprocals of the factorial ratios as
    // constants (a multiplication instead of a division each)
    let x = d * d;
    let s = d
        * (1.0
            - x * (1.0 / 6.0)
                * (1.0
                    - x * (1.0 / 20.0)
                        * (1.0
                            - x * (1.0 / 42.0)
                                * (1.0 - x * (1.0 / 72.0) * (1.0 - x * (1.0 / 110.0))))));
    let c = 1.0
        - x * 0.5
            * (1.0
                - x * (1.0 / 12.0)
                    * (1.0
                        - x * (1.0 / 30.0)
                            * (1.0
                                - x * (1.0 / 56.0)
                                    * (1.0 - x * (1.0 / 90.0) * (1.0 - x * (1.0 / 132.0))))));
    (s, c)
}
