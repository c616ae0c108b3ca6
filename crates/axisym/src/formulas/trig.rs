//! Roots of the trigonometric equation `A + B sin φ + C cos φ = 0` (the
//! type of eq. 7 and 16), without `atan2` or `acos`.

use crate::formulas::arm::ACOS_ROUNDING;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// The two roots of `A + B sin φ + C cos φ = 0` as `(cos φ, sin φ)`:
/// `φ = β ∓ δ` with `β = atan2(B, C)` and `cos δ = −A / hypot(B, C)` (the
/// geometric form of eq. 9/11), computed without `atan2`/`acos`; `cos δ`
/// is clamped only within rounding. `None` when there is no real root, or
/// when `B = C = 0` (the equation does not depend on φ).
pub(crate) fn trig_roots(a: f64, b: f64, c: f64) -> Option<[(f64, f64); 2]> {
    let rho = (b * b + c * c).sqrt();
    if !(rho > 0.0) {
        return None;
    }
    let cos_d = -a / rho;
    let cos_d = if cos_d.abs() <= 1.0 {
        cos_d
    } else if cos_d.abs() <= 1.0 + ACOS_ROUNDING {
        cos_d.signum()
    } else {
        return None;
    };
    let sin_d = (1.0 - cos_d * cos_d).max(0.0).sqrt();
    let (cos_b, sin_b) = (c / rho, b / rho);
    Some([
        (cos_b * cos_d + sin_b * sin_d, sin_b * cos_d - cos_b * sin_d),
        (cos_b * cos_d - sin_b * sin_d, sin_b * cos_d + cos_b * sin_d),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trig_roots_solve_the_equation() {
        for (a, b, c) in [
            (0.3, 1.0, -0.5),
            (-1.0, 0.2, 2.0),
            (0.0, 0.0, 1.0),
            (1.0, 1.0, 0.0),
        ] {
            let roots = trig_roots(a, b, c).unwrap();
            for (cos, sin) in roots {
                assert!((a + b * sin + c * cos).abs() < 1e-15);
                assert!((cos * cos + sin * sin - 1.0).abs() < 1e-15);
            }
        }
        assert!(trig_roots(2.0, 1.0, 1.0).is_none());
        assert!(trig_roots(0.0, 0.0, 0.0).is_none());
    }
}
