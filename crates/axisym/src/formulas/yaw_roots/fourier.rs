//! E from its Fourier coefficients: nine samples, the coefficients read
//! off them, their amplitudes, and the tables of the grid `2πm/18` on
//! which the bounds evaluate E.

use crate::formulas::coupled::Coupled;
use crate::formulas::trig_roots::NINTHS;
#[cfg(not(feature = "std"))]
use crate::math::Float as _;

/// The nine samples of E at `2πn/9` and its Fourier coefficients
/// `E(φ) = Σ_k a_k cos kφ + b_k sin kφ` (exact for degree 4 but for
/// rounding), with the index of the sample of largest |E|.
pub(super) struct Fourier {
    pub(super) samples: [f64; 9],
    pub(super) far: usize,
    pub(super) a: [f64; 5],
    pub(super) b: [f64; 5],
}

pub(super) fn fourier(coupled: &Coupled) -> Fourier {
    let mut samples = [0.0; 9];
    let mut far = 0;
    for (n, &(c, s)) in NINTHS.iter().enumerate() {
        samples[n] = coupled.e(c, s);
        if samples[n].abs() > samples[far].abs() {
            far = n;
        }
    }
    let mut a = [0.0; 5];
    let mut b = [0.0; 5];
    for k in 0..=4 {
        let (mut sa, mut sb) = (0.0, 0.0);
        for (n, e) in samples.iter().enumerate() {
            let (c, s) = NINTHS[(k * n) % 9];
            sa += e * c;
            sb += e * s;
        }
        let w = if k == 0 { 1.0 / 9.0 } else { 2.0 / 9.0 };
        a[k] = w * sa;
        b[k] = w * sb;
    }
    Fourier { samples, far, a, b }
}

/// `hypot(a_k, b_k)` without `hypot`'s care for overflow: the proofs
/// that use it need `Q` above [`SMALLEST_MAGNITUDE`], where no square
/// underflows out of the margin, and fail on an infinite square.
///
/// [`SMALLEST_MAGNITUDE`]: super::bound::SMALLEST_MAGNITUDE
#[inline]
pub(super) fn amplitude(f: &Fourier, k: usize) -> f64 {
    (f.a[k] * f.a[k] + f.b[k] * f.b[k]).sqrt()
}

/// `(cos, sin)` of `2πm/36`.
pub(super) const THIRTY_SIXTHS: [(f64, f64); 36] = [
    (1.0, 0.0),
    (0.984807753012208, 0.17364817766693033),
    (0.9396926207859084, 0.3420201433256687),
    (0.8660254037844387, 0.49999999999999994),
    (0.766044443118978, 0.6427876096865393),
    (0.6427876096865394, 0.766044443118978),
    (0.5000000000000001, 0.8660254037844386),
    (0.3420201433256688, 0.9396926207859083),
    (0.17364817766693041, 0.984807753012208),
    (6.123233995736766e-17, 1.0),
    (-0.1736481776669303, 0.984807753012208),
    (-0.3420201433256685, 0.9396926207859084),
    (-0.4999999999999998, 0.8660254037844387),
    (-0.6427876096865394, 0.766044443118978),
    (-0.7660444431189779, 0.6427876096865395),
    (-0.8660254037844385, 0.5000000000000003),
    (-0.9396926207859083, 0.3420201433256689),
    (-0.984807753012208, 0.17364817766693028),
    (-1.0, 1.2246467991473532e-16),
    (-0.9848077530122081, -0.17364817766693003),
    (-0.9396926207859084, -0.34202014332566866),
    (-0.8660254037844386, -0.5000000000000001),
    (-0.7660444431189783, -0.6427876096865389),
    (-0.6427876096865395, -0.7660444431189779),
    (-0.5000000000000004, -0.8660254037844384),
    (-0.34202014332566855, -0.9396926207859084),
    (-0.17364817766693033, -0.984807753012208),
    (-1.8369701987210297e-16, -1.0),
    (0.17364817766692997, -0.9848077530122081),
    (0.342020143325669, -0.9396926207859083),
    (0.49999999999999933, -0.866025403784439),
    (0.6427876096865393, -0.7660444431189781),
    (0.7660444431189778, -0.6427876096865396),
    (0.8660254037844388, -0.49999999999999967),
    (0.9396926207859084, -0.3420201433256686),
    (0.984807753012208, -0.1736481776669304),
];

/// Nodes of [`isolate`]'s and [`lower_bound`]'s grid: `2πm/18` (18 nodes
/// halved up to 4 times cost fewer evaluations here than 36, 12 or 9).
///
/// [`isolate`]: super::isolate
/// [`lower_bound`]: super::bound::lower_bound
pub(super) const NODES: usize = 18;

/// The [`THIRTY_SIXTHS`] index of `k·2πm/`[`NODES`].
pub(super) const NODE_INDEX: [[usize; 5]; NODES] = node_index();

const fn node_index() -> [[usize; 5]; NODES] {
    let mut out = [[0; 5]; NODES];
    let mut m = 0;
    while m < NODES {
        let mut k = 0;
        while k < 5 {
            out[m][k] = (k * m * (36 / NODES)) % 36;
            k += 1;
        }
        m += 1;
    }
    out
}
