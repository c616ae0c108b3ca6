//! The identification Jacobian: how the TCP of a fixed joint reading moves
//! with the parameters.
//!
//! With `X = (x, y, z, φ)` and `r(X, p) = 0` the four independent link
//! equations (see the module `closure`), implicit differentiation gives
//!
//! ```text
//! dX/dp = −(∂r/∂X)⁻¹ ∂r/∂p
//! ```
//!
//! whose first three rows are the TCP's. `∂r/∂X` is the forward Jacobian
//! `A` of the analysis; it is invertible away from direct singularities.

use super::closure::Geometry;
use super::parameters::ErrorModel;
use nalgebra::DMatrix;

/// The 3 × [`ErrorModel::len`] identification Jacobian `∂(x, y, z)/∂p` of
/// one measurement with readings `q`, at the pose `pose = (x, y, z, φ)`
/// that the parameters `values` give them. `None` at a direct singularity,
/// for non-finite input, or for a vector of the wrong length.
///
/// ```
/// use axisym::calibration::{jacobian, ErrorModel};
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let model = ErrorModel::new(&m);
/// let h = m.home();
/// let j = jacobian::identification(&model, &model.values(m.spec()), h.q,
///     [h.tcp[0], h.tcp[1], h.tcp[2], h.phi]).unwrap();
/// assert_eq!((j.nrows(), j.ncols()), (3, 31));
/// // lengthening every link lowers the platform
/// let l: f64 = (0..4).map(|c| j[(2, 7 * c + 3)]).sum();
/// assert!(l < 0.0);
/// ```
pub fn identification(
    model: &ErrorModel,
    values: &[f64],
    q: [f64; 3],
    pose: [f64; 4],
) -> Option<DMatrix<f64>> {
    if values.len() != model.len() || model.classes.len() != 4 {
        return None;
    }
    tcp_jacobian(&Geometry::new(model, values), q, pose)
}

pub(crate) fn tcp_jacobian(g: &Geometry, q: [f64; 3], pose: [f64; 4]) -> Option<DMatrix<f64>> {
    let (_, p) = g.partials(q, pose);
    let inv = p.pose.try_inverse()?;
    let mut j = DMatrix::<f64>::zeros(3, g.len());
    for c in 0..4 {
        let cols = g.columns(c);
        for row in 0..3 {
            let w = -inv[(row, c)];
            for (k, &col) in cols.iter().enumerate() {
                j[(row, col)] += w * p.params[c][k];
            }
        }
    }
    j.iter().all(|v| v.is_finite()).then_some(j)
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// Against central differences of the pose solved by Newton with the
    /// parameters moved, on every preset.
    #[test]
    fn matches_finite_differences() {
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap();
            let model = ErrorModel::new(&m);
            let mut v = model.values(m.spec());
            // away from the zero offsets, so the offset columns are exercised
            for arm in 0..3 {
                v[28 + arm] = 0.002 * (arm as f64 + 1.0);
            }
            let shifted = crate::Manipulator::new(model.apply(&m, &v).unwrap()).unwrap();
            let h = shifted.home();
            let s = 0.05 * m.scale();
            let tcp = [h.tcp[0] + s, h.tcp[1] - s, h.tcp[2] + 0.5 * s];
            let ik = crate::ik::solve(&shifted, tcp).unwrap();
            let q = ik.q;
            let g = Geometry::new(&model, &v);
            let x = [tcp[0], tcp[1], tcp[2], ik.phi];
            assert!(g.residuals(q, x).amax() < 1e-12);
            let j = identification(&model, &v, q, x).unwrap();
            for col in 0..model.len() {
                let step = 1e-6;
                let mut plus = v.clone();
                plus[col] += step;
                let mut minus = v.clone();
                minus[col] -= step;
                let xp = Geometry::new(&model, &plus).pose(q, x, m.scale()).unwrap();
                let xm = Geometry::new(&model, &minus).pose(q, x, m.scale()).unwrap();
                for row in 0..3 {
                    let fd = (xp[row] - xm[row]) / (2.0 * step);
                    assert!(
                        (fd - j[(row, col)]).abs() < 1e-6 * (1.0 + fd.abs()),
                        "{name} {} row {row}: {fd} vs {}",
                        model.parameters()[col].name,
                        j[(row, col)]
                    );
                }
            }
        }
    }

    /// The pose of the closure equations is the library's forward
    /// kinematics, offsets included.
    #[test]
    fn pose_is_the_forward_kinematics() {
        let m = crate::presets::get("tau-quadrilateral").unwrap();
        let model = ErrorModel::new(&m);
        let mut v = model.values(m.spec());
        v[28] = 0.002;
        v[30] = -0.001;
        let spec = model.apply(&m, &v).unwrap();
        let shifted = crate::Manipulator::new(spec).unwrap();
        let h = shifted.home();
        let q = [h.q[0] + 0.1, h.q[1] + 0.05, h.q[2] - 0.02];
        let fk = crate::fk::solve(&shifted, q, crate::fk::FkSeed::Home).unwrap();
        let g = Geometry::new(&model, &v);
        let x = g
            .pose(q, [h.tcp[0], h.tcp[1], h.tcp[2], h.phi], m.scale())
            .unwrap();
        for k in 0..3 {
            assert!((x[k] - fk.tcp[k]).abs() < 1e-10);
        }
        assert!(shifted.max_closure_error(h.q, h.tcp, h.phi) < 1e-12);
    }
}

#[cfg(test)]
mod gauges {
    use super::*;

    /// Every named gauge direction is in the null space of the
    /// identification Jacobian of any configuration, on every preset.
    #[test]
    fn gauge_templates_are_invisible() {
        for name in crate::presets::names() {
            let m = crate::presets::get(name).unwrap_or_else(|| panic!("{name}"));
            let model = ErrorModel::new(&m);
            let v = model.values(m.spec());
            let h = m.home();
            let s = 0.05 * m.scale();
            let tcp = [h.tcp[0] - s, h.tcp[1] + s, h.tcp[2] - 0.5 * s];
            let Ok(ik) = crate::ik::solve(&m, tcp) else {
                panic!("{name}")
            };
            let Some(j) = identification(&model, &v, ik.q, [tcp[0], tcp[1], tcp[2], ik.phi]) else {
                panic!("{name}")
            };
            let templates = model.gauge_templates(&v);
            assert_eq!(templates.len(), 8);
            for (gauge, _, t) in templates {
                let t = nalgebra::DVector::from_vec(t);
                let moved = &j * &t;
                assert!(
                    moved.amax() < 1e-12 * j.amax() * t.amax(),
                    "{name}: {gauge} moves the TCP by {}",
                    moved.amax()
                );
                // and a direction that is not a gauge does move it
            }
            let mut a = nalgebra::DVector::zeros(model.len());
            a[0] = 1.0;
            assert!((&j * &a).amax() > 1e-3);
        }
    }
}
