//! The roots found: a fixed-size list of angles with their cosines and
//! sines, a root added unless one is already near it.

use crate::formulas::trig_roots::poly::MAX_DEGREE;

/// Most real roots in one period.
pub(crate) const MAX_ROOTS: usize = 2 * MAX_DEGREE;

/// Capacity of the root list: a flat stretch of `P` at rounding level (a
/// touching root) may be reported at a few points, so room is left beyond
/// [`MAX_ROOTS`]; the caller merges what describes one configuration.
pub(crate) const ROOT_CAPACITY: usize = 2 * MAX_ROOTS;

/// Two refined simple roots closer than this (rad) are one.
pub(super) const SIMPLE_MERGE: f64 = 1e-12;

/// A touching root closer than this (rad) to another root is that root.
pub(super) const TOUCHING_MERGE: f64 = 1e-7;

/// The real roots found, ascending in [0, 2π).
#[derive(Debug, Clone, Copy)]
pub(crate) struct TrigRoots {
    pub len: usize,
    pub phi: [f64; ROOT_CAPACITY],
    /// `(cos φ, sin φ)` of each root, to rounding.
    pub cs: [(f64, f64); ROOT_CAPACITY],
}

impl TrigRoots {
    pub(super) const EMPTY: TrigRoots = TrigRoots {
        len: 0,
        phi: [0.0; ROOT_CAPACITY],
        cs: [(1.0, 0.0); ROOT_CAPACITY],
    };

    #[cfg(test)]
    pub(crate) fn as_slice(&self) -> &[f64] {
        &self.phi[..self.len]
    }

    /// The roots with their `(cos φ, sin φ)`, in increasing order of φ.
    pub(crate) fn with_cos_sin(&self) -> impl Iterator<Item = (f64, f64, f64)> + '_ {
        self.phi[..self.len]
            .iter()
            .zip(&self.cs[..self.len])
            .map(|(&phi, &(c, s))| (phi, c, s))
    }

    /// Adds a root with its `(cos φ, sin φ)` unless one is within `merge`
    /// (rad) of it.
    pub(super) fn push(&mut self, phi: f64, cs: (f64, f64), merge: f64) {
        let apart = |p: f64| {
            let d = (p - phi).abs();
            d.min(core::f64::consts::TAU - d)
        };
        if self.phi[..self.len].iter().any(|&p| apart(p) <= merge) {
            return;
        }
        if self.len < ROOT_CAPACITY {
            self.phi[self.len] = phi;
            self.cs[self.len] = cs;
            self.len += 1;
        }
    }

    /// Sorts the roots by φ (insertion sort: at most [`ROOT_CAPACITY`]).
    pub(super) fn sort(&mut self) {
        for i in 1..self.len {
            let mut j = i;
            while j > 0 && self.phi[j - 1].total_cmp(&self.phi[j]).is_gt() {
                self.phi.swap(j - 1, j);
                self.cs.swap(j - 1, j);
                j -= 1;
            }
        }
    }
}
