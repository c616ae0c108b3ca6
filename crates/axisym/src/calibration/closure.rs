//! The closure equations of the distinct links as functions of the pose and
//! of the parameters: what the identification differentiates.
//!
//! For a distinct link with parameters `(a, θ, h, l, p)` on arm `i` with
//! encoder offset `o_i`, at reading `q_i` and pose `X = (x, y, z, φ)`:
//!
//! ```text
//! r = |P − U| − l,   P = (x, y, z) + R_z(φ)·p,   U = (a cos ψ, a sin ψ, h),   ψ = q_i + o_i + θ
//! ```
//!
//! (eq. 1–6 of the paper with the offset). The four distinct links give four
//! independent equations in the four unknowns `X`.

use super::error::CalibrationError;
use super::parameters::ErrorModel;
use crate::{Manipulator, ManipulatorSpec};
use nalgebra::{Matrix4, Vector4};

/// One distinct link's values.
#[derive(Debug, Clone, Copy)]
struct Row {
    arm: usize,
    a: f64,
    /// θ + the arm's offset.
    psi0: f64,
    h: f64,
    l: f64,
    p: [f64; 3],
}

/// The four distinct links of a parameter vector.
#[derive(Debug, Clone)]
pub(crate) struct Geometry {
    rows: [Row; 4],
    /// Index of the offset parameter of arm 0.
    offset0: usize,
    n: usize,
}

/// The derivatives of the four residuals at a pose.
pub(crate) struct Partials {
    /// `∂r/∂X`.
    pub pose: Matrix4<f64>,
    /// `∂r/∂p`, 4 × (number of parameters), row-major by residual: only the
    /// eight entries of each row that depend on the parameter vector are
    /// non-zero.
    pub params: Vec<[f64; 8]>,
}

/// Newton steps of [`Geometry::pose`].
const NEWTON: usize = 40;

impl Geometry {
    pub(crate) fn new(model: &ErrorModel, values: &[f64]) -> Self {
        let offset0 = 7 * model.classes.len();
        let mut rows = [Row {
            arm: 0,
            a: 0.0,
            psi0: 0.0,
            h: 0.0,
            l: 0.0,
            p: [0.0; 3],
        }; 4];
        for (c, class) in model.classes.iter().enumerate().take(4) {
            let v = &values[7 * c..7 * c + 7];
            rows[c] = Row {
                arm: class.arm,
                a: v[0],
                psi0: v[1] + values[offset0 + class.arm],
                h: v[2],
                l: v[3],
                p: [v[4], v[5], v[6]],
            };
        }
        Geometry {
            rows,
            offset0,
            n: model.len(),
        }
    }

    /// The parameter indices of residual `c`'s eight non-zero partials:
    /// its seven link parameters, then its arm's offset.
    pub(crate) fn columns(&self, c: usize) -> [usize; 8] {
        let b = 7 * c;
        [
            b,
            b + 1,
            b + 2,
            b + 3,
            b + 4,
            b + 5,
            b + 6,
            self.offset0 + self.rows[c].arm,
        ]
    }

    /// The number of parameters.
    pub(crate) fn len(&self) -> usize {
        self.n
    }

    /// The four residuals (m) at reading `q` and pose `x`.
    pub(crate) fn residuals(&self, q: [f64; 3], x: [f64; 4]) -> Vector4<f64> {
        let (s, c) = x[3].sin_cos();
        Vector4::from_fn(|k, _| {
            let row = &self.rows[k];
            let d = difference(row, q[row.arm], x, c, s);
            (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - row.l
        })
    }

    /// The residuals and their derivatives with respect to the pose and the
    /// parameters.
    pub(crate) fn partials(&self, q: [f64; 3], x: [f64; 4]) -> (Vector4<f64>, Partials) {
        let (s, c) = x[3].sin_cos();
        let mut r = Vector4::zeros();
        let mut pose = Matrix4::zeros();
        let mut params = vec![[0.0; 8]; 4];
        for (k, row) in self.rows.iter().enumerate() {
            let d = difference(row, q[row.arm], x, c, s);
            let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
            r[k] = n - row.l;
            let e = if n > 0.0 {
                [d[0] / n, d[1] / n, d[2] / n]
            } else {
                [0.0; 3]
            };
            let [px, py, _] = row.p;
            // ∂P/∂φ = (−s px − c py, c px − s py, 0)
            let dp_dphi = [-s * px - c * py, c * px - s * py];
            pose[(k, 0)] = e[0];
            pose[(k, 1)] = e[1];
            pose[(k, 2)] = e[2];
            pose[(k, 3)] = e[0] * dp_dphi[0] + e[1] * dp_dphi[1];
            let (sp, cp) = (q[row.arm] + row.psi0).sin_cos();
            let d_angle = -(e[0] * (-row.a * sp) + e[1] * (row.a * cp));
            params[k] = [
                -(e[0] * cp + e[1] * sp), // a
                d_angle,                  // θ
                -e[2],                    // h
                -1.0,                     // l
                e[0] * c + e[1] * s,      // p_x
                -e[0] * s + e[1] * c,     // p_y
                e[2],                     // p_z
                d_angle,                  // offset
            ];
        }
        (r, Partials { pose, params })
    }

    /// Newton on the four equations from `start`: the pose of reading `q`,
    /// or `None` when it does not converge (to 1e-12 of `scale`).
    pub(crate) fn pose(&self, q: [f64; 3], start: [f64; 4], scale: f64) -> Option<[f64; 4]> {
        match self.newton(q, start, scale) {
            (x, true) => Some(x),
            (x, false) => {
                let r = self.residuals(q, x);
                (r.amax() <= 1e3 * 1e-12 * scale).then_some(x)
            }
        }
    }

    /// [`Self::pose`] without its fallback: `None` unless Newton settles
    /// within its steps. Next to a fold of the assembly (a direct
    /// singularity) Newton slows down, and just beyond one, where no pose
    /// exists, it stalls at a small residual that the fallback would
    /// accept: what the fit must not take for a pose.
    pub(crate) fn settled_pose(
        &self,
        q: [f64; 3],
        start: [f64; 4],
        scale: f64,
    ) -> Option<[f64; 4]> {
        match self.newton(q, start, scale) {
            (x, true) => Some(x),
            _ => None,
        }
    }

    /// Newton's steps from `start`: where they end, and whether they
    /// settled (residual within 1e-12 of `scale`, step within 1e-9).
    fn newton(&self, q: [f64; 3], start: [f64; 4], scale: f64) -> ([f64; 4], bool) {
        let mut x = start;
        let tol = 1e-12 * scale;
        let step_limit = 0.2 * scale;
        for _ in 0..NEWTON {
            let (r, p) = self.partials(q, x);
            if !r.iter().all(|v| v.is_finite()) {
                return ([f64::NAN; 4], false);
            }
            let Some(dx) = p.pose.lu().solve(&(-r)) else {
                return ([f64::NAN; 4], false);
            };
            // keep a step within reach of the linearisation
            let len = dx.fixed_rows::<3>(0).norm() + scale * dx[3].abs();
            let t = if len > step_limit {
                step_limit / len
            } else {
                1.0
            };
            for i in 0..4 {
                x[i] += t * dx[i];
            }
            if r.amax() <= tol && len <= 1e-9 * scale {
                return (x, true);
            }
        }
        (x, false)
    }
}

fn difference(row: &Row, q: f64, x: [f64; 4], c: f64, s: f64) -> [f64; 3] {
    let [px, py, pz] = row.p;
    let (sp, cp) = (q + row.psi0).sin_cos();
    [
        x[0] + c * px - s * py - row.a * cp,
        x[1] + s * px + c * py - row.a * sp,
        x[2] + pz - row.h,
    ]
}

/// Applying a parameter vector needs the closure equations (home is
/// re-solved on the new geometry), so it lives here, above [`ErrorModel`].
impl ErrorModel {
    /// The description with a parameter vector applied to a nominal
    /// manipulator: every link of a distinct link gets its `a`, `θ`, `l`,
    /// `p_x`, `p_y`, and its `h` and `p_z` move by the same amounts, so a
    /// parallelogram stays one. Home is recomputed: the same readings, the
    /// TCP and yaw where the new geometry puts them, so the result closes.
    ///
    /// # Errors
    ///
    /// [`CalibrationError::NotAssembled`] (row 0: home) when home's
    /// readings do not assemble with the new geometry;
    /// [`CalibrationError::Mismatch`] for a vector of the wrong length or a
    /// manipulator the model was not made from.
    pub fn apply(
        &self,
        nominal: &Manipulator,
        values: &[f64],
    ) -> Result<ManipulatorSpec, CalibrationError> {
        let mut spec = nominal.spec().clone();
        let fits = spec.arms.len() == 3
            && self.classes.iter().all(|c| {
                c.links
                    .iter()
                    .all(|&l| spec.arms.get(c.arm).is_some_and(|a| l < a.links.len()))
            });
        if values.len() != self.len() || !fits {
            return Err(CalibrationError::Mismatch {
                expected: self.len(),
                found: values.len(),
            });
        }
        let before = self.values(&spec);
        for (c, class) in self.classes.iter().enumerate() {
            let v = &values[7 * c..7 * c + 7];
            let b = &before[7 * c..7 * c + 7];
            for &l in &class.links {
                let link = &mut spec.arms[class.arm].links[l];
                link.a = v[0];
                link.theta = v[1];
                link.h += v[2] - b[2];
                link.l = v[3];
                link.p[0] = v[4];
                link.p[1] = v[5];
                link.p[2] += v[6] - b[6];
            }
        }
        for arm in 0..3 {
            spec.arms[arm].offset = values[7 * self.classes.len() + arm];
        }
        let home = nominal.home();
        let geometry = Geometry::new(self, values);
        let pose = geometry
            .pose(
                home.q,
                [home.tcp[0], home.tcp[1], home.tcp[2], home.phi],
                nominal.scale(),
            )
            .ok_or(CalibrationError::NotAssembled {
                row: 0,
                error: crate::FkError::NoAssembly {
                    residual: nominal.scale(),
                },
            })?;
        spec.home.tcp = [pose[0], pose[1], pose[2]];
        spec.home.yaw = crate::arm::wrap(pose[3]);
        Ok(spec)
    }
}
