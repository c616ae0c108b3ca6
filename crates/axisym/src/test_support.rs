//! Shared by the unit tests (compiled only for them): a deterministic
//! pseudo-random sequence, and arm readings to test the forward kinematics
//! on.

use crate::manipulator::Manipulator;

/// A 64-bit linear congruential sequence of uniform numbers in [0, 1):
/// the same for the same seed on every platform.
pub(crate) struct Uniform(u64);

impl Uniform {
    pub(crate) fn new(seed: u64) -> Self {
        Uniform(seed)
    }

    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `count` tries at arm readings, alternately the IK's of a random pose over
/// the presets' workspace (r = 0.4–2.1 m, all azimuths, z = ±0.3 m; skipped
/// when unreachable) and uniformly random ones in (−π, π] (often with no
/// assembly, or only on other assemblies).
pub(crate) fn arm_readings(m: &Manipulator, count: usize, seed: u64) -> Vec<[f64; 3]> {
    let mut uniform = Uniform::new(seed);
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        if i % 2 == 0 {
            let r = 0.4 + 1.7 * uniform.next();
            let a = core::f64::consts::TAU * uniform.next();
            let z = 0.6 * uniform.next() - 0.3;
            if let Ok(s) = crate::ik::solve(m, [r * a.cos(), r * a.sin(), z]) {
                out.push(s.q);
            }
        } else {
            out.push(
                [0, 1, 2].map(|_| core::f64::consts::TAU * uniform.next() - core::f64::consts::PI),
            );
        }
    }
    out
}

/// TCPs on an `n × n` grid over a manipulator's workspace box (the cells'
/// centres in r and z), each twice: on the half-plane y = 0 and turned by
/// the azimuth `azimuth(i, j)` of its cell.
pub(crate) fn box_tcps(
    m: &Manipulator,
    n: usize,
    azimuth: impl Fn(usize, usize) -> f64,
) -> Vec<[f64; 3]> {
    let b = crate::analysis::workspace::Bounds::of(m);
    let mut out = Vec::with_capacity(2 * n * n);
    for j in 0..n {
        for i in 0..n {
            let r = b.r[0] + (i as f64 + 0.5) * (b.r[1] - b.r[0]) / n as f64;
            let z = b.z[0] + (j as f64 + 0.5) * (b.z[1] - b.z[0]) / n as f64;
            let a = azimuth(i, j);
            out.push([r, 0.0, z]);
            out.push([r * a.cos(), r * a.sin(), z]);
        }
    }
    out
}
