//! The roots that [`find`](super::find) and [`all`](super::all) return,
//! and the polish on E that each gets.

use crate::formulas::coupled::Coupled;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// Largest number of real roots of E.
pub const MAX_ROOTS: usize = 8;

/// The real roots φ of E, each polished, sorted by φ in (φ_0 − π, φ_0 + π).
#[derive(Debug, Clone, Copy)]
pub(crate) struct YawRoots {
    pub len: usize,
    pub phi: [f64; MAX_ROOTS],
}

impl YawRoots {
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.phi[..self.len]
    }

    /// Adds a root unless one is within 1e-12 rad of it (or the set is
    /// full).
    pub(super) fn push(&mut self, phi: f64) {
        if self.phi[..self.len]
            .iter()
            .any(|&p| (p - phi).abs() <= 1e-12)
        {
            return;
        }
        if self.len < MAX_ROOTS {
            self.phi[self.len] = phi;
            self.len += 1;
        }
    }
}

/// Newton on E itself from a root of the polynomial. The polynomial root
/// is already accurate to ~1e-12, so one step lands at rounding level; a
/// larger first step (an ill-conditioned polynomial root) is followed by at
/// most three more, each kept only if it reduces |E|.
pub(super) fn polish(coupled: &Coupled, mut phi: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let mut v = coupled.value(c, s);
    for iteration in 0..4 {
        if v.e == 0.0 || v.de == 0.0 {
            break;
        }
        let next = phi - v.e / v.de;
        if iteration == 0 && (next - phi).abs() <= 1e-7 {
            return next;
        }
        let (s, c) = next.sin_cos();
        let w = coupled.value(c, s);
        if !(w.e.abs() < v.e.abs()) {
            break;
        }
        let done = (next - phi).abs() <= 1e-15 * (1.0 + phi.abs());
        phi = next;
        v = w;
        if done {
            break;
        }
    }
    phi
}
