//! What the measurements can see: column scaling, the SVD of the scaled
//! identification Jacobian, the unidentifiable (gauge) directions, and the
//! observability indices.
//!
//! Columns are scaled to unit norm (each parameter's effect on the stacked
//! TCP errors), so the singular values compare parameters of different
//! units. Directions along which no measurement changes — the gauges named
//! by [`Gauge`] and any the data happen not to excite — are fixed: the fit
//! moves the parameters only orthogonally to them (in scaled coordinates),
//! so the calibrated values keep their nominal components along them.

use nalgebra::{DMatrix, DVector};

/// Relative singular value below which a direction is unidentifiable.
pub const NULL_TOLERANCE: f64 = 1e-8;

/// A direction of the parameter space that the measurements cannot see.
///
/// ```
/// let g = axisym::calibration::Gauge {
///     name: "platform rotation".into(),
///     description: String::new(),
///     components: vec![("arm1.link1.p_x".into(), 0.1)],
/// };
/// assert_eq!(g.components.len(), 1);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Gauge {
    /// A short name: `arm1.link1.h + arm1.link1.p_z`, `arm2.offset −
    /// arm2.link1.theta`, `platform rotation`, or `unnamed 1` for a
    /// direction the data do not excite.
    pub name: String,
    /// What moving along it means.
    pub description: String,
    /// The direction in parameter units (m, rad): parameter name and
    /// component, largest first for an unnamed one.
    pub components: Vec<(String, f64)>,
}

/// Observability figures of a set of measurements, from the singular values
/// `σ_1 ≥ … ≥ σ_r` of the scaled identification Jacobian (3 rows per
/// measurement, the `r` identifiable directions).
///
/// ```
/// let o = axisym::calibration::Observability::from_singular_values(&[4.0, 2.0, 1.0], 12);
/// assert_eq!(o.condition, 4.0);
/// assert_eq!(o.smallest, 1.0);
/// assert_eq!(o.noise_amplification, 0.25);
/// assert!((o.product - 2.0 / 12f64.sqrt()).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Observability {
    /// The singular values, largest first.
    pub singular_values: Vec<f64>,
    /// `σ_1/σ_r`.
    pub condition: f64,
    /// `(σ_1 ⋯ σ_r)^{1/r} / √m` with `m` rows (Borm & Menq's O1).
    pub product: f64,
    /// `σ_r` (O3).
    pub smallest: f64,
    /// `σ_r² / σ_1`, the noise amplification index (Nahvi & Hollerbach, O4).
    pub noise_amplification: f64,
}

impl Observability {
    /// The figures of the given singular values (any order) of a Jacobian
    /// with `rows` rows; zero figures (and an infinite condition) when
    /// there are none.
    pub fn from_singular_values(values: &[f64], rows: usize) -> Self {
        let mut s: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
        s.sort_by(|a, b| b.total_cmp(a));
        let (first, last) = match (s.first(), s.last()) {
            (Some(&f), Some(&l)) => (f, l),
            _ => (0.0, 0.0),
        };
        let log_mean =
            s.iter().map(|v| v.max(f64::MIN_POSITIVE).ln()).sum::<f64>() / s.len().max(1) as f64;
        let product = if s.is_empty() {
            0.0
        } else {
            log_mean.exp() / (rows.max(1) as f64).sqrt()
        };
        Observability {
            condition: if last > 0.0 {
                first / last
            } else {
                f64::INFINITY
            },
            product,
            smallest: last,
            noise_amplification: if first > 0.0 {
                last * last / first
            } else {
                0.0
            },
            singular_values: s,
        }
    }
}

/// Orthonormal columns spanning the given vectors (modified Gram–Schmidt;
/// vectors already in the span are dropped).
pub(crate) fn orthonormal(vectors: &[DVector<f64>]) -> Vec<DVector<f64>> {
    let mut out: Vec<DVector<f64>> = Vec::new();
    for v in vectors {
        let norm0 = v.norm();
        if !(norm0 > 0.0) {
            continue;
        }
        let mut w = v.clone();
        for u in &out {
            let d = u.dot(&w);
            w.axpy(-d, u, 1.0);
        }
        let n = w.norm();
        if n > 1e-6 * norm0 {
            out.push(w / n);
        }
    }
    out
}

/// `J (I − N Nᵀ)`: the Jacobian with the fixed directions removed.
pub(crate) fn project(j: &DMatrix<f64>, null: &[DVector<f64>]) -> DMatrix<f64> {
    let mut out = j.clone();
    for u in null {
        let ju = j * u;
        out -= ju * u.transpose();
    }
    out
}

/// The identifiable part of a projected Jacobian: its singular values
/// above [`NULL_TOLERANCE`] relative, and the right singular vectors below
/// it that are not in `null` already (directions the data do not excite).
pub(crate) struct Spectrum {
    pub values: Vec<f64>,
    /// `(σ, u, v)` of the identifiable directions.
    pub directions: Vec<(f64, DVector<f64>, DVector<f64>)>,
    pub unexcited: Vec<DVector<f64>>,
}

pub(crate) fn spectrum(jp: &DMatrix<f64>, null: &[DVector<f64>]) -> Option<Spectrum> {
    let svd = jp.clone().try_svd(true, true, 1e-15, 1000)?;
    let u = svd.u.as_ref()?;
    let vt = svd.v_t.as_ref()?;
    let s = &svd.singular_values;
    let max = s.iter().copied().fold(0.0, f64::max);
    let mut values = Vec::new();
    let mut directions = Vec::new();
    let mut small = Vec::new();
    for i in 0..s.len() {
        let v = vt.row(i).transpose();
        if s[i] > NULL_TOLERANCE * max {
            values.push(s[i]);
            directions.push((s[i], u.column(i).into_owned(), v));
        } else {
            small.push(v);
        }
    }
    // right singular vectors of a wide matrix beyond its rows are not
    // returned by the thin SVD: complete the basis
    let n = jp.ncols();
    let mut basis: Vec<DVector<f64>> = null.to_vec();
    basis.extend(directions.iter().map(|d| d.2.clone()));
    let known = basis.len();
    basis.extend(small);
    basis.extend((0..n).map(|k| DVector::from_fn(n, |i, _| if i == k { 1.0 } else { 0.0 })));
    let all = orthonormal(&basis);
    let unexcited = all.into_iter().skip(known).collect();
    Some(Spectrum {
        values,
        directions,
        unexcited,
    })
}
