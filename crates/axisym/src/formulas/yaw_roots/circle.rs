//! Every real root of E as [`find`](super::find) gives them, found on the
//! circle by the forward kinematics' root finder.

use crate::formulas::coupled::Coupled;
use crate::formulas::trig_roots::TrigPoly;
use crate::formulas::yaw_roots::fourier::fourier;
use crate::formulas::yaw_roots::roots::{polish, YawRoots, MAX_ROOTS};

/// Every real root of E, as [`find`] gives them (the same roots to about
/// 1e-12 rad, in the same order: ascending in `(φ_0 − π, φ_0 + π)`), but
/// isolated on the circle from E's Fourier coefficients by the forward
/// kinematics' root finder ([`TrigPoly::roots`](crate::formulas::trig_roots),
/// rigorous bounds, touching roots at E's rounding level), which costs a
/// fraction of the degree-8 half-angle polynomial's isolation. Each root is
/// polished on E itself, as [`find`]'s are.
///
/// [`find`]: super::find
pub(crate) fn all(coupled: &Coupled) -> YawRoots {
    let f = fourier(coupled);
    let mut out = YawRoots {
        len: 0,
        phi: [0.0; MAX_ROOTS],
    };
    let q = coupled.magnitude();
    if f.samples[f.far] == 0.0 || !f.samples[f.far].is_finite() || !q.is_finite() {
        return out;
    }
    let poly = TrigPoly {
        degree: 4,
        a: f.a,
        b: f.b,
        noise: 256.0 * f64::EPSILON * q,
    };
    // into find's range (φ_far − 2π, φ_far), ascending
    let phi_far = core::f64::consts::TAU * f.far as f64 / 9.0;
    for phi in poly.roots().with_cos_sin().map(|(phi, _, _)| phi) {
        let phi = polish(coupled, phi);
        let phi = if phi < phi_far {
            phi
        } else {
            phi - core::f64::consts::TAU
        };
        out.push(phi);
    }
    out.phi[..out.len].sort_unstable_by(f64::total_cmp);
    out
}
