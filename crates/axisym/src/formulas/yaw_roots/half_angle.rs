//! Every real root of E by the half-angle substitution: the polynomial of
//! degree 8 in `t = tan((φ − φ_0)/2)`, its real roots, each polished on E.

use crate::formulas::coupled::Coupled;
use crate::formulas::trig_roots::NINTHS;
use crate::formulas::yaw_roots::bound::rootless_by;
use crate::formulas::yaw_roots::fourier::{fourier, Fourier};
use crate::formulas::yaw_roots::polynomial::real_roots;
use crate::formulas::yaw_roots::roots::{polish, YawRoots, MAX_ROOTS};
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Polynomial coefficients (lowest degree first) of `(1 + t²)^(4−k)·Re((1 + i t)^(2k))`
/// (row `2k`) and of `…·Im(…)` (row `2k + 1`), k = 0..4: the half-angle images
/// of `cos kθ` and `sin kθ` multiplied by `(1 + t²)⁴`.
pub(super) const BASIS: [[f64; 9]; 10] = basis();

const fn basis() -> [[f64; 9]; 10] {
    let mut out = [[0.0; 9]; 10];
    let mut k = 0;
    while k <= 4 {
        // (1 + i t)^(2k): real and imaginary coefficient arrays
        let mut re = [0i64; 9];
        let mut im = [0i64; 9];
        re[0] = 1;
        let mut n = 0;
        while n < 2 * k {
            // multiply by (1 + i t): (re + i im)(1 + i t) = (re − t im) + i (im + t re)
            let mut nre = [0i64; 9];
            let mut nim = [0i64; 9];
            let mut d = 0;
            while d < 9 {
                nre[d] += re[d];
                nim[d] += im[d];
                if d + 1 < 9 {
                    nre[d + 1] -= im[d];
                    nim[d + 1] += re[d];
                }
                d += 1;
            }
            re = nre;
            im = nim;
            n += 1;
        }
        // multiply both by (1 + t²)^(4 − k)
        let mut m = 0;
        while m < 4 - k {
            let mut nre = [0i64; 9];
            let mut nim = [0i64; 9];
            let mut d = 0;
            while d < 9 {
                nre[d] += re[d];
                nim[d] += im[d];
                if d + 2 < 9 {
                    nre[d + 2] += re[d];
                    nim[d + 2] += im[d];
                }
                d += 1;
            }
            re = nre;
            im = nim;
            m += 1;
        }
        let mut d = 0;
        while d < 9 {
            out[2 * k][d] = re[d] as f64;
            out[2 * k + 1][d] = im[d] as f64;
            d += 1;
        }
        k += 1;
    }
    out
}

/// Finds every real root of E.
pub(crate) fn find(coupled: &Coupled) -> YawRoots {
    find_with(coupled, true)
}

/// [`find`]; `shortcut`: return at once (no root) where [`rootless`] holds
/// (`false` for the tests that check it changes nothing).
///
/// [`rootless`]: super::rootless
pub(super) fn find_with(coupled: &Coupled, shortcut: bool) -> YawRoots {
    // Fourier coefficients from nine samples.
    let fourier = fourier(coupled);
    let Fourier { samples, far, a, b } = fourier;
    let mut out = YawRoots {
        len: 0,
        phi: [0.0; MAX_ROOTS],
    };
    if samples[far] == 0.0 || !samples[far].is_finite() {
        return out;
    }
    if shortcut && rootless_by(coupled, &fourier) {
        return out;
    }
    // Rotate to θ = φ − φ_0 with φ_0 = φ_far − π.
    let (s_far, c_far) = (NINTHS[far].1, NINTHS[far].0);
    let phi_far = core::f64::consts::TAU * far as f64 / 9.0;
    let phi0 = phi_far - core::f64::consts::PI;
    let (c1, s1) = (-c_far, -s_far); // cos, sin of φ_0
    let mut poly = [0.0; 9];
    let (mut ck, mut sk) = (1.0, 0.0);
    for k in 0..=4 {
        let ak = a[k] * ck + b[k] * sk;
        let bk = -a[k] * sk + b[k] * ck;
        for d in 0..9 {
            poly[d] += ak * BASIS[2 * k][d] + bk * BASIS[2 * k + 1][d];
        }
        let next_c = ck * c1 - sk * s1;
        let next_s = sk * c1 + ck * s1;
        ck = next_c;
        sk = next_s;
    }
    let mut t_roots = [0.0; MAX_ROOTS];
    let n = real_roots(&poly, &mut t_roots);
    for &t in &t_roots[..n] {
        out.push(polish(coupled, phi0 + 2.0 * t.atan()));
    }
    out
}
