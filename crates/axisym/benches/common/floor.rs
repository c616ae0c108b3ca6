//! The floor of a single-pose IK: the work every pose needs whatever the
//! method (the yaw's `sin_cos`, a `sqrt`, then the three arm angles'
//! `atan2`, in that order), each pose's input depending on the last pose's
//! output so that poses cannot overlap in the pipeline. The IK benchmarks
//! are reported as multiples of it (BENCHMARKS.md, "Single-pose IK against
//! its floor"); shared by the criterion benchmarks and the instruction-count
//! gate.

/// One pose's floor after `carry`, the last pose's output: returns this
/// pose's output (small, so that the arguments keep their typical
/// magnitudes: a yaw of a tenth of a radian, angles' arguments of order 1).
#[inline(never)]
pub fn floor_pose(tcp: [f64; 3], carry: f64) -> f64 {
    let (s, c) = (0.1 * tcp[1] + carry).sin_cos();
    let r = (tcp[0] * tcp[0] + tcp[1] * tcp[1] + 0.01 * s * c).sqrt();
    let q1 = (tcp[1] + 0.1 * s).atan2(r);
    let q2 = (tcp[2] + 0.1 * q1).atan2(c * r);
    let q3 = (tcp[2] - 0.1 * q2).atan2(r - 0.1 * q1);
    1e-9 * (q1 + q2 + q3)
}
