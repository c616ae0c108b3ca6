//! An upper arm as an elastic beam: the tip's 6×6 compliance of an
//! Euler–Bernoulli cantilever, and where the tip is.
//!
//! The beam lies in the horizontal plane, clamped at the column and pointing
//! from the axis to its **tip**, the centroid of the arm's upper-arm joints
//! `U_ij` (at the centroid's height). Its frame `B` turns with the arm: `x`
//! along the beam, `y = z × x`, `z` up. The joints are rigidly attached to
//! the tip, so a tip displacement `δ` and small rotation `ω` move joint `U`
//! by `δ + ω × d`, `d = U − tip`, and lengthen a link of direction `e`
//! (from `U` to `P`) by `−(e·δ + (d × e)·ω)`.
//!
//! The tip compliance (forces and moments at the tip, in `B`, to its
//! displacements and rotations) of a cantilever of free length `L`:
//!
//! ```text
//! δx = L/(EA) Fx                 θx = L/(GJ) Mx
//! δy = L³/(3EI) Fy + L²/(2EI) Mz θz = L²/(2EI) Fy + L/(EI) Mz
//! δz = L³/(3EI) Fz − L²/(2EI) My θy = −L²/(2EI) Fz + L/(EI) My
//! ```
//!
//! (shear deformation left out, a slender beam).

#[cfg(not(feature = "std"))]
use crate::math::Float as _;
use crate::model::link::Link;
use crate::model::stiffness::ArmBeam;
use nalgebra::{Matrix6, Vector3};

/// The most links one arm may carry (the 4/1/1's coupled arm has 4).
pub const MAX_ARM_LINKS: usize = 4;

/// The beam of one arm, laid out once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Beam {
    /// The tip's compliance in `B` (m/N, rad/(N·m), …).
    pub(crate) compliance: Matrix6<f64>,
    /// The beam's direction from the arm's reference angle: `B`'s `x` is
    /// at angle `q + beta` about the axis.
    pub(crate) beta: f64,
    /// Each link's `d = U − tip` in `B` (m), the arm's links in order.
    pub(crate) offsets: [Vector3<f64>; MAX_ARM_LINKS],
}

/// The cantilever's tip compliance in its own frame (see the module docs).
pub(crate) fn tip_compliance(e: f64, g: f64, area: f64, i: f64, j: f64, l: f64) -> Matrix6<f64> {
    let ei = e * i;
    let mut c = Matrix6::zeros();
    c[(0, 0)] = l / (e * area);
    c[(1, 1)] = l * l * l / (3.0 * ei);
    c[(2, 2)] = c[(1, 1)];
    c[(3, 3)] = l / (g * j);
    c[(4, 4)] = l / ei;
    c[(5, 5)] = l / ei;
    let b = l * l / (2.0 * ei);
    c[(1, 5)] = b;
    c[(5, 1)] = b;
    c[(2, 4)] = -b;
    c[(4, 2)] = -b;
    c
}

impl Beam {
    /// Arm `arm`'s beam (from 0) carrying `links` (the arm's, offsets
    /// folded into `θ`).
    pub(crate) fn new(beam: &ArmBeam, arm: usize, links: &[Link]) -> Beam {
        let n = links.len() as f64;
        // the joints at q = 0, in the arm's frame
        let joint = |link: &Link| {
            let (s, c) = link.theta.sin_cos();
            Vector3::new(link.a * c, link.a * s, link.h)
        };
        let tip = links.iter().map(joint).sum::<Vector3<f64>>() / n;
        let beta = tip.y.atan2(tip.x);
        let radius = tip.x.hypot(tip.y);
        let length = beam.length.map_or(radius, |v| v.of(arm));
        let (s, c) = beta.sin_cos();
        let mut offsets = [Vector3::zeros(); MAX_ARM_LINKS];
        for (o, link) in offsets.iter_mut().zip(links) {
            let d = joint(link) - tip;
            *o = Vector3::new(c * d.x + s * d.y, -s * d.x + c * d.y, d.z);
        }
        Beam {
            compliance: tip_compliance(
                beam.e.of(arm),
                beam.g.of(arm),
                beam.area.of(arm),
                beam.i.of(arm),
                beam.j.of(arm),
                length,
            ),
            beta,
            offsets,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The compliance against the deflection of a cantilever under a tip
    /// load integrated from its curvature M(x)/(EI) (the load's moment at
    /// x is F (L − x)), by the midpoint rule.
    #[test]
    fn bending_terms_integrate_the_curvature() {
        let (e, i, l) = (7.0e10, 3.0e-7, 0.9);
        let c = tip_compliance(e, 2.6e10, 1e-3, i, 2e-7, l);
        let n = 20_000;
        let (mut slope, mut deflection) = (0.0, 0.0);
        let dx = l / n as f64;
        for k in 0..n {
            let x = (k as f64 + 0.5) * dx;
            let curvature = (l - x) / (e * i); // unit force
            slope += curvature * dx;
            deflection += curvature * (l - x) * dx;
        }
        assert!((c[(1, 1)] - deflection).abs() < 1e-7 * deflection);
        assert!((c[(5, 1)] - slope).abs() < 1e-7 * slope);
        assert!((c[(2, 2)] - deflection).abs() < 1e-7 * deflection);
        // +Fz lifts the tip: the rotation about y is negative
        assert!((c[(4, 2)] + slope).abs() < 1e-7 * slope);
        assert_eq!(c.transpose(), c);
    }

    #[test]
    fn the_tip_is_the_joints_centroid() {
        let links = [
            Link {
                a: 0.5,
                h: 0.1,
                l: 1.0,
                p: [0.0; 3],
                theta: 0.2,
            },
            Link {
                a: 0.5,
                h: -0.1,
                l: 1.0,
                p: [0.0; 3],
                theta: 0.2,
            },
        ];
        let beam = Beam::new(&ArmBeam::uniform(7e10, 2.6e10, 1e-3, 1e-7, 2e-7), 0, &links);
        assert!((beam.beta - 0.2).abs() < 1e-15);
        assert!((beam.offsets[0] - Vector3::new(0.0, 0.0, 0.1)).norm() < 1e-15);
        assert!((beam.compliance[(0, 0)] - 0.5 / (7e10 * 1e-3)).abs() < 1e-25);
    }
}
