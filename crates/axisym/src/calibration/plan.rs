//! Planning the measurements: N joint configurations that maximise an
//! observability index.
//!
//! Candidates are TCP positions spread over a region of the workspace (a
//! Halton sequence in radius², azimuth and height, so their density is
//! uniform in volume), solved by the inverse kinematics on home's assembly
//! and kept when they are within the robot's `[limits]` and away from
//! singularities. The chosen set maximises the product of the singular
//! values of the scaled identification Jacobian restricted to the
//! identifiable directions (Borm & Menq's O1; D-optimality) by a DETMAX
//! exchange (Mitchell 1974): start from a greedy design, then repeatedly
//! add the candidate that raises the determinant most and remove the point
//! whose removal lowers it least, until the pair coincides.

use super::closure::Geometry;
use super::error::CalibrationError;
use super::identifiability::{self, Observability};
use super::jacobian::tcp_jacobian;
use super::parameters::ErrorModel;
use super::region::{halton, Region, SingularMargin, SINGULAR_MARGIN};
use super::setup::Setup;
use crate::analysis::Configuration;
use crate::fk::{self, FkSeed, FkSolution};
use crate::Manipulator;
use nalgebra::{DMatrix, Matrix3};

/// Robots built off the drawing that a candidate must assemble on.
const PERTURBED_ROBOTS: usize = 12;

/// How to plan.
///
/// ```
/// let o = axisym::calibration::PlanOptions::default();
/// assert_eq!(o.candidates, 10_000);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlanOptions {
    /// The region; `None`: [`Region::of`] the manipulator.
    pub region: Option<Region>,
    /// Candidate configurations to choose from.
    pub candidates: usize,
    /// Smallest scaled distance of a candidate to an inverse and to a
    /// direct singularity ([`crate::analysis::singularities::SingularityReport::inverse`],
    /// [`crate::analysis::singularities::SingularityReport::direct`]), as a fraction of
    /// home's. The most informative poses lie near the edges of the
    /// workspace; too close to a direct singularity, the real robot's
    /// readings may belong to no nearby assembly of the nominal model.
    pub min_singular_distance: f64,
    /// Parameters the calibration will keep fixed (see
    /// [`super::Options::fix`]).
    pub fix: Vec<String>,
    /// Largest number of DETMAX exchanges.
    pub max_exchanges: usize,
    /// Build tolerance (m): a candidate must also assemble, near its
    /// nominal pose and in home's working modes, on twelve robots that
    /// differ from the nominal one by
    /// ±this in every length and ±3·this/scale rad in every angle and
    /// offset (deterministic sign patterns), so that the real robot can be
    /// sent there. 0 turns the check off.
    pub build_tolerance: f64,
    /// Largest sensitivity of a candidate to build errors, as a multiple
    /// of home's: the RMS TCP displacement that random errors of one
    /// `build_tolerance` in every length (and `build_tolerance`/scale rad in
    /// every angle) cause there, on the nominal robot and on the twelve built
    /// off it. It grows without bound toward a direct singularity, where
    /// the real robot's pose at the planned readings is far from the
    /// nominal one, or missing.
    pub max_sensitivity: f64,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            region: None,
            candidates: 10_000,
            min_singular_distance: SINGULAR_MARGIN,
            fix: Vec::new(),
            max_exchanges: 500,
            build_tolerance: 1e-3,
            max_sensitivity: 5.0,
        }
    }
}

/// The outcome of [`plan`].
#[derive(Debug, Clone)]
pub struct Plan {
    /// The configurations to measure (readings `q`, and the TCP and yaw the
    /// nominal model predicts there).
    pub configurations: Vec<Configuration>,
    /// Figures of the chosen set.
    pub observability: Observability,
    /// Usable candidates the set was chosen from.
    pub candidates: usize,
    /// Exchanges made after the greedy start.
    pub exchanges: usize,
    /// The TCP error variance that least squares on these configurations
    /// leaves, averaged over the candidates (uniform over the region), per
    /// unit variance of the measurement noise: `tr(M (JᵀJ)⁻¹)` over the
    /// identifiable directions, `M` the mean information of a candidate.
    /// Times σ² (per axis), the mean square of the TCP error to expect
    /// (m²) without a prior; what the last exchanges minimise.
    pub mean_variance: f64,
}

/// Chooses `n` configurations to measure.
///
/// ```
/// use axisym::calibration::{plan, PlanOptions};
/// let m = axisym::presets::get("symmetric-parallel").unwrap();
/// let p = plan(&m, 12, &PlanOptions { candidates: 400, ..Default::default() }).unwrap();
/// assert_eq!(p.configurations.len(), 12);
/// assert!(p.observability.smallest > 0.0);
/// ```
///
/// # Errors
///
/// [`CalibrationError::TooFewMeasurements`] when `n` cannot identify the
/// model, [`CalibrationError::TooFewCandidates`] when the region holds
/// fewer usable candidates than `n`, [`CalibrationError::InvalidOption`],
/// [`CalibrationError::UnknownParameter`].
pub fn plan(m: &Manipulator, n: usize, options: &PlanOptions) -> Result<Plan, CalibrationError> {
    let region = options.region.unwrap_or_else(|| Region::of(m));
    region.check()?;
    if !(options.min_singular_distance >= 0.0 && options.min_singular_distance <= 1.0) {
        return Err(CalibrationError::InvalidOption {
            option: "min_singular_distance",
            rule: "a fraction of home's distance in [0, 1]",
        });
    }
    let margin = SingularMargin::of(m, options.min_singular_distance);
    let model = ErrorModel::new(m);
    let fixed = model.select(&options.fix)?;
    let values = model.values(m.spec());
    let identifiable = super::setup::structural_rank(&model, &fixed, &values);
    if 3 * n < identifiable || n == 0 {
        return Err(CalibrationError::TooFewMeasurements {
            measurements: n,
            identifiable,
            needed: identifiable.div_ceil(3).max(1),
        });
    }
    let g = Geometry::new(&model, &values);
    if !(options.build_tolerance >= 0.0 && options.build_tolerance < 0.1 * m.scale()) {
        return Err(CalibrationError::InvalidOption {
            option: "build_tolerance",
            rule: "a length in [0, scale/10)",
        });
    }
    let perturbed: Vec<(Geometry, Option<Manipulator>)> = if options.build_tolerance > 0.0 {
        let mut state = 0x9E37_79B9_7F4A_7C15_u64;
        (0..PERTURBED_ROBOTS)
            .map(|_| {
                let mut v = values.clone();
                for (i, p) in model.parameters().iter().enumerate() {
                    state ^= state << 13;
                    state ^= state >> 7;
                    state ^= state << 17;
                    let sign = if state & 1 == 0 { 1.0 } else { -1.0 };
                    let t = options.build_tolerance;
                    v[i] += sign
                        * if p.kind.is_angle() {
                            3.0 * t / m.scale()
                        } else {
                            t
                        };
                }
                // the robot itself where it validates: its forward
                // kinematics also checks that the pose keeps home's working
                // modes (a link near its arm may flip on the real robot)
                let robot = model
                    .apply(m, &v)
                    .ok()
                    .and_then(|spec| Manipulator::new(spec).ok());
                (Geometry::new(&model, &v), robot)
            })
            .collect()
    } else {
        Vec::new()
    };
    // the RMS TCP displacement of random build errors of one tolerance
    // unit (lengths t, angles t/scale) at a configuration
    let unit = if options.build_tolerance > 0.0 {
        options.build_tolerance
    } else {
        1e-3
    };
    let weights: Vec<f64> = model
        .parameters()
        .iter()
        .map(|p| {
            if p.kind.is_angle() {
                unit / m.scale()
            } else {
                unit
            }
        })
        .collect();
    let sensitivity = |j: &DMatrix<f64>| -> f64 {
        (0..j.ncols())
            .map(|c| j.column(c).norm_squared() * weights[c] * weights[c])
            .sum::<f64>()
            .sqrt()
    };
    let h = m.home();
    let home_sensitivity = tcp_jacobian(&g, h.q, [h.tcp[0], h.tcp[1], h.tcp[2], h.phi])
        .map_or(f64::INFINITY, |j| sensitivity(&j));
    let sensitivity_limit = options.max_sensitivity * home_sensitivity;
    let mut configs = Vec::new();
    let mut blocks = Vec::new();
    let attempts = options.candidates.saturating_mul(20).max(100);
    for k in 1..=attempts {
        if configs.len() >= options.candidates {
            break;
        }
        let tcp = region.point(halton(k, 2), halton(k, 3), halton(k, 5));
        let Ok(sol) = crate::ik::solve(m, tcp) else {
            continue;
        };
        let c = Configuration::new(tcp, sol);
        if !margin.admits(m, &c) {
            continue;
        }
        let pose = [tcp[0], tcp[1], tcp[2], c.phi];
        let seed = FkSeed::Near {
            q: c.q,
            pose: FkSolution { tcp, phi: c.phi },
        };
        let reached: Option<Vec<[f64; 4]>> = perturbed
            .iter()
            .map(|(geometry, robot)| match robot {
                Some(r) => fk::solve(r, c.q, seed)
                    .ok()
                    .map(|x| [x.tcp[0], x.tcp[1], x.tcp[2], x.phi]),
                None => geometry.pose(c.q, pose, m.scale()),
            })
            .collect();
        let Some(reached) = reached else {
            continue;
        };
        let Some(j) = tcp_jacobian(&g, c.q, pose) else {
            continue;
        };
        // how far a build error moves the TCP here, on the drawing and on
        // the robots built off it
        let mut worst = sensitivity(&j);
        for ((geometry, _), x) in perturbed.iter().zip(&reached) {
            let s = tcp_jacobian(geometry, c.q, *x).map_or(f64::INFINITY, |jp| sensitivity(&jp));
            worst = worst.max(s);
        }
        if !(worst <= sensitivity_limit) {
            continue;
        }
        configs.push(c);
        blocks.push(j);
    }
    if configs.len() < n {
        return Err(CalibrationError::TooFewCandidates {
            found: configs.len(),
            needed: n,
        });
    }
    // scale and project with the whole candidate set, then express every
    // candidate's block in an orthonormal basis of the identifiable
    // directions
    let mut all = DMatrix::zeros(3 * blocks.len(), model.len());
    for (k, b) in blocks.iter().enumerate() {
        all.view_mut((3 * k, 0), (3, model.len())).copy_from(b);
    }
    let setup = Setup::from_jacobian(&model, &all, &fixed, &[], &values, configs.len());
    let jp = setup.reduce(&all, &setup.null);
    let spectrum =
        identifiability::spectrum(&jp, &setup.null).ok_or(CalibrationError::TooFewCandidates {
            found: 0,
            needed: n,
        })?;
    let r = spectrum.directions.len();
    let basis = DMatrix::from_fn(setup.free.len(), r, |i, k| spectrum.directions[k].2[i]);
    let reduced: Vec<DMatrix<f64>> = (0..configs.len())
        .map(|k| jp.rows(3 * k, 3) * &basis)
        .collect();

    let (chosen, exchanges) = detmax(&reduced, n, r, options.max_exchanges);
    let mean = mean_information(&reduced, r);
    let (chosen, more) = integrated(&reduced, &mean, chosen, r, options.max_exchanges);
    let exchanges = exchanges + more;
    let mut stacked = DMatrix::zeros(3 * n, r);
    for (k, &c) in chosen.iter().enumerate() {
        stacked.rows_mut(3 * k, 3).copy_from(&reduced[c]);
    }
    let sv = stacked.singular_values();
    let inv = inverse(&information(&reduced, &chosen, r, ridge(&reduced, r)));
    let mean_variance = (&mean * inv).trace();
    Ok(Plan {
        configurations: chosen.iter().map(|&c| configs[c]).collect(),
        observability: Observability::from_singular_values(sv.as_slice(), 3 * n),
        mean_variance,
        candidates: configs.len(),
        exchanges,
    })
}

/// `det(I₃ + s·G M⁻¹ Gᵀ)`: the factor by which adding (`s = 1`) or removing
/// (`s = −1`) a block multiplies `det M`.
fn factor(g: &DMatrix<f64>, inv: &DMatrix<f64>, s: f64) -> f64 {
    let h = g * inv * g.transpose();
    let m = Matrix3::from_fn(|i, j| if i == j { 1.0 } else { 0.0 } + s * h[(i, j)]);
    m.determinant()
}

fn information(blocks: &[DMatrix<f64>], set: &[usize], r: usize, ridge: f64) -> DMatrix<f64> {
    let mut m = DMatrix::identity(r, r) * ridge;
    for &k in set {
        m += blocks[k].transpose() * &blocks[k];
    }
    m
}

fn inverse(m: &DMatrix<f64>) -> DMatrix<f64> {
    m.clone()
        .cholesky()
        .map(|c| c.inverse())
        .unwrap_or_else(|| DMatrix::identity(m.nrows(), m.ncols()))
}

/// From the D-optimal set, exchanges that lower the TCP error variance
/// averaged over the region (I-optimality): `tr(M (Σ GᵀG)⁻¹)`, `M` the
/// mean of `GᵀG` over every candidate (uniform over the region, so `M`
/// weighs each parameter direction by what it does to the TCP there).
/// D-optimality makes every direction visible but can leave one that
/// matters over the region weak (seen: a random 4/1/1 manipulator whose
/// coupled-arm angle difference, poorly seen, left 20–50 µm RMS on poses
/// not used); this is the criterion the predicted accuracy measures.
/// Each round adds the candidate that lowers it most and removes the
/// point whose removal raises it least, until they coincide.
fn integrated(
    blocks: &[DMatrix<f64>],
    m: &DMatrix<f64>,
    mut set: Vec<usize>,
    r: usize,
    max_exchanges: usize,
) -> (Vec<usize>, usize) {
    let ridge = ridge(blocks, r);
    // the change of tr(M Inv) by adding (s = 1) or removing (s = −1) G:
    // −s tr((I + s G Inv Gᵀ)⁻¹ G Inv M Inv Gᵀ)
    let change = |g: &DMatrix<f64>, inv: &DMatrix<f64>, q: &DMatrix<f64>, s: f64| -> f64 {
        let gi = g * inv;
        let h = &gi * g.transpose();
        let a = Matrix3::from_fn(|i, j| if i == j { 1.0 } else { 0.0 } + s * h[(i, j)]);
        let w = g * q * g.transpose();
        let w = Matrix3::from_fn(|i, j| w[(i, j)]);
        match a.try_inverse() {
            Some(ai) => -s * (ai * w).trace(),
            None => f64::INFINITY,
        }
    };
    let mut exchanges = 0;
    while exchanges < max_exchanges {
        let inv = inverse(&information(blocks, &set, r, ridge));
        let q = &inv * m * &inv;
        let mut add = (0.0, usize::MAX);
        for (k, b) in blocks.iter().enumerate() {
            if set.contains(&k) {
                continue;
            }
            let d = change(b, &inv, &q, 1.0);
            if d < add.0 {
                add = (d, k);
            }
        }
        if add.1 == usize::MAX {
            break;
        }
        set.push(add.1);
        let inv = inverse(&information(blocks, &set, r, ridge));
        let q = &inv * m * &inv;
        let mut worst = (f64::INFINITY, 0);
        for (i, &k) in set.iter().enumerate() {
            let d = change(&blocks[k], &inv, &q, -1.0);
            if d < worst.0 {
                worst = (d, i);
            }
        }
        let removed = set.swap_remove(worst.1);
        if removed == add.1 {
            break;
        }
        exchanges += 1;
    }
    (set, exchanges)
}

/// The mean of `GᵀG` over the candidates.
fn mean_information(blocks: &[DMatrix<f64>], r: usize) -> DMatrix<f64> {
    let mut m = DMatrix::<f64>::zeros(r, r);
    for b in blocks {
        m += b.transpose() * b;
    }
    m / blocks.len().max(1) as f64
}

/// The regularisation of the information matrices: 10⁻⁶ of the mean
/// information per direction.
fn ridge(blocks: &[DMatrix<f64>], r: usize) -> f64 {
    let trace: f64 =
        blocks.iter().map(|b| b.norm_squared()).sum::<f64>() / blocks.len().max(1) as f64;
    1e-6 * trace / r.max(1) as f64
}

/// A greedy start, then DETMAX excursions of one point.
fn detmax(
    blocks: &[DMatrix<f64>],
    n: usize,
    r: usize,
    max_exchanges: usize,
) -> (Vec<usize>, usize) {
    let ridge = ridge(blocks, r);
    let mut set: Vec<usize> = Vec::with_capacity(n + 1);
    let mut inv = inverse(&information(blocks, &set, r, ridge));
    let best_addition = |set: &[usize], inv: &DMatrix<f64>| {
        let mut best = (f64::NEG_INFINITY, usize::MAX);
        for (k, b) in blocks.iter().enumerate() {
            if set.contains(&k) {
                continue;
            }
            let f = factor(b, inv, 1.0);
            if f > best.0 {
                best = (f, k);
            }
        }
        best.1
    };
    while set.len() < n {
        let k = best_addition(&set, &inv);
        if k == usize::MAX {
            break;
        }
        set.push(k);
        inv = inverse(&information(blocks, &set, r, ridge));
    }
    let mut exchanges = 0;
    while exchanges < max_exchanges {
        let add = best_addition(&set, &inv);
        if add == usize::MAX {
            break;
        }
        set.push(add);
        let inv_plus = inverse(&information(blocks, &set, r, ridge));
        let mut worst = (f64::NEG_INFINITY, 0);
        for (i, &k) in set.iter().enumerate() {
            let f = factor(&blocks[k], &inv_plus, -1.0);
            if f > worst.0 {
                worst = (f, i);
            }
        }
        let removed = set.swap_remove(worst.1);
        if removed == add {
            break;
        }
        exchanges += 1;
        inv = inverse(&information(blocks, &set, r, ridge));
    }
    (set, exchanges)
}
