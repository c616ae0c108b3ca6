//! What a fit moves and what it holds: the free parameters and their column
//! scales, the directions no measurement sees (gauges, fixed at their
//! nominal values), the `θ` the encoder offsets carry, and the number of
//! parameters a perfect data set identifies.

use super::closure::Geometry;
use super::error::CalibrationError;
use super::identifiability::{self, Gauge};
use super::parameters::ErrorModel;
use super::rows::{stacked, Row};
use nalgebra::{DMatrix, DVector};

/// The `θ` kept nominal for the offset/θ gauge: that of the first distinct
/// link of every arm whose offset is free (and which is free itself).
pub(super) fn carried_thetas(model: &ErrorModel, fixed: &[usize]) -> Vec<usize> {
    let offset0 = 7 * model.classes.len();
    let mut out = Vec::new();
    for arm in 0..3 {
        if fixed.contains(&(offset0 + arm)) {
            continue;
        }
        if let Some(c) = model.classes.iter().position(|c| c.arm == arm) {
            let theta = 7 * c + 1;
            if !fixed.contains(&theta) {
                out.push(theta);
            }
        }
    }
    out
}

/// The free parameters, their column scales and the fixed directions, from
/// the Jacobian at the nominal parameters.
pub(crate) struct Setup {
    /// Indices of the parameters the fit moves.
    pub free: Vec<usize>,
    /// Their column norms.
    pub scales: Vec<f64>,
    /// Orthonormal fixed directions in scaled coordinates over `free`.
    pub null: Vec<DVector<f64>>,
    /// The named ones, reported.
    pub gauges: Vec<Gauge>,
}

impl Setup {
    pub(super) fn new(
        model: &ErrorModel,
        g: &Geometry,
        rows: &[Row],
        fixed: &[usize],
        carried: &[usize],
        nominal: &[f64],
    ) -> Result<Self, CalibrationError> {
        let identifiable = structural_rank(model, fixed, nominal);
        if rows.is_empty() || 3 * rows.len() < identifiable {
            return Err(CalibrationError::TooFewMeasurements {
                measurements: rows.len(),
                identifiable,
                needed: identifiable.div_ceil(3).max(1),
            });
        }
        let j = stacked(g, rows)?;
        Ok(Setup::from_jacobian(
            model,
            &j,
            fixed,
            carried,
            nominal,
            rows.len(),
        ))
    }

    pub(crate) fn from_jacobian(
        model: &ErrorModel,
        j: &DMatrix<f64>,
        fixed: &[usize],
        carried: &[usize],
        nominal: &[f64],
        measurements: usize,
    ) -> Self {
        let norms: Vec<f64> = (0..model.len()).map(|c| j.column(c).norm()).collect();
        let largest = norms.iter().copied().fold(0.0, f64::max);
        let mut free = Vec::new();
        let mut scales = Vec::new();
        let mut gauges = Vec::new();
        for (i, &n) in norms.iter().enumerate() {
            if fixed.contains(&i) {
                continue;
            }
            if n > 1e-12 * largest {
                free.push(i);
                scales.push(n);
            } else {
                gauges.push(Gauge {
                    name: model.parameters()[i].name.clone(),
                    description: format!(
                        "not seen by any of the {measurements} measurements: kept at its nominal value"
                    ),
                    components: vec![(model.parameters()[i].name.clone(), 1.0)],
                });
            }
        }
        let mut named = Vec::new();
        for (name, description, t) in model.gauge_templates(nominal) {
            let support_free = t
                .iter()
                .enumerate()
                .all(|(i, v)| *v == 0.0 || free.contains(&i));
            if !support_free {
                // the offset/θ gauge whose θ is held: reported, the offset
                // carries it
                let held: Vec<usize> = t
                    .iter()
                    .enumerate()
                    .filter(|(i, v)| **v != 0.0 && !free.contains(i))
                    .map(|(i, _)| i)
                    .collect();
                if held.len() == 1 && carried.contains(&held[0]) {
                    gauges.push(Gauge {
                        name,
                        description: format!(
                            "{description}: {} is kept at its nominal value, the offset \
                             carries the common angle",
                            model.parameters()[held[0]].name
                        ),
                        components: t
                            .iter()
                            .enumerate()
                            .filter(|(_, v)| **v != 0.0)
                            .map(|(i, v)| (model.parameters()[i].name.clone(), *v))
                            .collect(),
                    });
                }
                continue;
            }
            let ts = DVector::from_fn(free.len(), |k, _| t[free[k]] * scales[k]);
            named.push(ts);
            gauges.push(Gauge {
                name,
                description,
                components: t
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| **v != 0.0)
                    .map(|(i, v)| (model.parameters()[i].name.clone(), *v))
                    .collect(),
            });
        }
        let null = identifiability::orthonormal(&named);
        Setup {
            free,
            scales,
            null,
            gauges,
        }
    }

    /// The scaled Jacobian over the free parameters with the directions
    /// `null` projected out.
    pub(crate) fn reduce(&self, j: &DMatrix<f64>, null: &[DVector<f64>]) -> DMatrix<f64> {
        let js = DMatrix::from_fn(j.nrows(), self.free.len(), |r, k| {
            j[(r, self.free[k])] / self.scales[k]
        });
        identifiability::project(&js, null)
    }

    /// An unexcited direction (scaled coordinates over `free`) as a gauge.
    pub(crate) fn unnamed(&self, model: &ErrorModel, u: &DVector<f64>, n: usize) -> Gauge {
        let mut comps: Vec<(String, f64)> = self
            .free
            .iter()
            .enumerate()
            .map(|(k, &i)| (model.parameters()[i].name.clone(), u[k] / self.scales[k]))
            .collect();
        comps.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        let biggest = comps.first().map_or(0.0, |c| c.1.abs());
        comps.retain(|c| c.1.abs() >= 0.1 * biggest);
        Gauge {
            name: format!("unnamed {n}"),
            description: "a combination these measurements do not see to first order: a special \
                          geometry (e.g. the coupled arm's links triangular or parallel) or too \
                          little variety in the poses; kept at its nominal value"
                .into(),
            components: comps,
        }
    }
}

/// The number of parameters a perfect data set identifies: the free ones
/// less the gauges among them.
pub(crate) fn structural_rank(model: &ErrorModel, fixed: &[usize], nominal: &[f64]) -> usize {
    let free = model.len() - fixed.len();
    let gauges = model
        .gauge_templates(nominal)
        .iter()
        .filter(|(_, _, t)| {
            t.iter()
                .enumerate()
                .all(|(i, v)| *v == 0.0 || !fixed.contains(&i))
        })
        .count();
    free.saturating_sub(gauges)
}
