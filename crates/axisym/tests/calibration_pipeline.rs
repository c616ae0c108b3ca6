//! The whole calibration pipeline as a user runs it: plan 60 poses with the
//! default options on the nominal robot, measure them on a robot built
//! ±1 mm (every length), ±0.05° (every θ) and ±0.1° (every encoder offset)
//! off the drawing with 10 µm of noise per axis, calibrate with the default
//! options, then compare the calibrated model with the real robot on 100
//! other poses spread over the same region. The fast tests run two presets
//! with fewer candidates; the sweep over every preset and random
//! manipulators of every clustering is `#[ignore]`d (run it in release):
//!
//! ```sh
//! cargo test --release -p axisym --test calibration_pipeline -- --ignored --nocapture
//! ```

#![allow(clippy::unwrap_used, clippy::float_cmp)]

mod common;

use axisym::analysis::Configuration;
use axisym::calibration::{
    self, ErrorModel, Kind, Measurement, Options, PlanOptions, Region, SingularMargin,
    SINGULAR_MARGIN,
};
use axisym::fk::{self, FkSeed};
use axisym::Manipulator;
use common::{random_manipulator, Rng, CLUSTERINGS};

/// A normal deviate (Box–Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u = rng.unit().max(1e-300);
    let v = rng.unit();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

fn sign(rng: &mut Rng) -> f64 {
    if rng.unit() < 0.5 {
        -1.0
    } else {
        1.0
    }
}

/// The robot as built: every length ±`length`, every θ ±0.05°, every
/// encoder offset ±0.1° (random signs).
fn built_off(m: &Manipulator, length: f64, rng: &mut Rng) -> Option<Manipulator> {
    let model = ErrorModel::new(m);
    let mut v = model.values(m.spec());
    for (i, p) in model.parameters().iter().enumerate() {
        let size = match p.kind {
            Kind::Offset => 0.1_f64.to_radians(),
            Kind::Theta => 0.05_f64.to_radians(),
            _ => length,
        };
        v[i] += size * sign(rng);
    }
    Manipulator::new(model.apply(m, &v).ok()?).ok()
}

/// The real robot at the planned readings, measured with `noise` per axis;
/// readings the real robot cannot assemble near the planned pose are not
/// measured (the robot cannot be sent there).
fn measure(
    real: &Manipulator,
    configs: &[Configuration],
    noise: f64,
    rng: &mut Rng,
) -> Vec<Measurement> {
    configs
        .iter()
        .filter_map(|c| {
            let pose = fk::FkSolution {
                tcp: c.tcp,
                phi: c.phi,
            };
            let x = fk::solve(real, c.q, FkSeed::Near { q: c.q, pose }).ok()?;
            Some(Measurement {
                q: c.q,
                tcp: [
                    x.tcp[0] + noise * normal(rng),
                    x.tcp[1] + noise * normal(rng),
                    x.tcp[2] + noise * normal(rng),
                ],
            })
        })
        .collect()
}

/// `n` configurations of the real robot spread over the region (uniform in
/// volume), within its limits and not singular.
fn held_out(real: &Manipulator, region: &Region, n: usize, rng: &mut Rng) -> Vec<Configuration> {
    let mut out = Vec::new();
    let mut tries = 0;
    let margin = SingularMargin::of(real, SINGULAR_MARGIN);
    while out.len() < n && tries < 100 * n {
        tries += 1;
        let r2 = rng.range(region.r[0].powi(2), region.r[1].powi(2));
        let az = rng.range(region.azimuth[0], region.azimuth[1]);
        let z = rng.range(region.z[0], region.z[1]);
        let tcp = [r2.sqrt() * az.cos(), r2.sqrt() * az.sin(), z];
        let Ok(sol) = axisym::ik::solve(real, tcp) else {
            continue;
        };
        let c = Configuration::new(tcp, sol);
        if margin.admits(real, &c) {
            out.push(c);
        }
    }
    out
}

/// RMS TCP error of `model` at the real robot's configurations, and how
/// many of them `model` assembled.
fn rms_at(model: &Manipulator, configs: &[Configuration]) -> (f64, usize) {
    let mut sum = 0.0;
    let mut n = 0;
    for c in configs {
        let pose = fk::FkSolution {
            tcp: c.tcp,
            phi: c.phi,
        };
        if let Ok(x) = fk::solve(model, c.q, FkSeed::Near { q: c.q, pose }) {
            sum += (0..3).map(|k| (x.tcp[k] - c.tcp[k]).powi(2)).sum::<f64>();
            n += 1;
        }
    }
    ((sum / n.max(1) as f64).sqrt(), n)
}

/// What one run of the pipeline gave.
#[derive(Debug)]
struct Outcome {
    name: String,
    measured: usize,
    fit_rms: f64,
    held_out_rms: f64,
    held_out_used: usize,
    /// The median of the predicted distribution of the RMS.
    predicted_rms: f64,
    /// Its 10 % and 90 % quantiles.
    predicted_range: [f64; 2],
    /// The root of the expected mean square.
    predicted_mean: f64,
    condition: f64,
    failures: Vec<String>,
}

/// Where the user measures.
#[derive(Debug, Clone, Copy)]
enum Poses {
    /// The default plan of 60 from this many candidates.
    Plan(usize),
    /// 60 configurations a user picked around home (±15% of the scale in
    /// x, ±25% in y, ±10% in height).
    AroundHome,
}

fn pipeline(nominal: &Manipulator, seed: u64, candidates: usize) -> Outcome {
    let prior = if std::env::var("ORACLE").is_ok() {
        calibration::Prior {
            length: 1e-3,
            angle: 0.05_f64.to_radians(),
            offset: 0.1_f64.to_radians(),
        }
    } else {
        calibration::Prior::default()
    };
    pipeline_with(nominal, seed, Poses::Plan(candidates), Some(prior))
}

fn around_home(nominal: &Manipulator, n: usize, rng: &mut Rng) -> Vec<Configuration> {
    let h = nominal.home().tcp;
    let s = nominal.scale();
    let margin = SingularMargin::of(nominal, SINGULAR_MARGIN);
    let mut out = Vec::new();
    for _ in 0..100 * n {
        if out.len() >= n {
            break;
        }
        let tcp = [
            h[0] + s * rng.range(-0.15, 0.15),
            h[1] + s * rng.range(-0.25, 0.25),
            h[2] + s * rng.range(-0.1, 0.1),
        ];
        if let Ok(sol) = axisym::ik::solve(nominal, tcp) {
            let c = Configuration::new(tcp, sol);
            if margin.admits(nominal, &c) {
                out.push(c);
            }
        }
    }
    out
}

fn pipeline_with(
    nominal: &Manipulator,
    seed: u64,
    poses: Poses,
    prior: Option<calibration::Prior>,
) -> Outcome {
    let mut rng = Rng(seed);
    let real = (0..20)
        .find_map(|_| built_off(nominal, 1e-3, &mut rng))
        .unwrap();
    let configs = match poses {
        Poses::Plan(candidates) => {
            calibration::plan(
                nominal,
                60,
                &PlanOptions {
                    candidates,
                    ..Default::default()
                },
            )
            .unwrap()
            .configurations
        }
        Poses::AroundHome => around_home(nominal, 60, &mut rng),
    };
    let rows = measure(&real, &configs, 10e-6, &mut rng);
    let options = Options {
        skip_bad_rows: true,
        prior,
        ..Options::default()
    };
    let cal = calibration::identify(nominal, &rows, &options).unwrap();
    let check = held_out(&real, &Region::of(nominal), 100, &mut rng);
    let (held_out_rms, held_out_used) = rms_at(&cal.manipulator, &check);
    Outcome {
        name: nominal.name().to_string(),
        measured: rows.len(),
        fit_rms: cal.after.rms,
        held_out_rms,
        held_out_used,
        // the check poses keep the plan's margin from singularities: the
        // prediction over the same part of the region
        predicted_rms: cal.predicted.map_or(f64::NAN, |p| p.clear_rms),
        predicted_range: cal.predicted.map_or([f64::NAN; 2], |p| p.range),
        predicted_mean: cal.predicted.map_or(f64::NAN, |p| p.mean_square_root),
        condition: cal.observability.condition,
        failures: cal.failures.iter().map(|f| f.to_string()).collect(),
    }
}

fn random(k: usize) -> Manipulator {
    let c = CLUSTERINGS[k % 3];
    let mut seed = 0xB011_0000 + 131 * k as u64;
    loop {
        if let Some(g) = random_manipulator(seed, c, 1.0) {
            if built_off(&g.manipulator, 1e-3, &mut Rng(seed)).is_some() {
                return g.manipulator;
            }
        }
        seed += 1;
    }
}

/// Candidates for the plan: the default in release, fewer in debug.
fn candidates() -> usize {
    if cfg!(debug_assertions) {
        600
    } else {
        PlanOptions::default().candidates
    }
}

/// What every run must give: the calibrated model within 50 µm RMS on the
/// poses not used, and either no failure or a failure that says so.
fn check(o: &Outcome) {
    assert!(o.held_out_used >= 95, "{o:?}");
    if o.failures.is_empty() {
        assert!(o.fit_rms < 3e-5, "{o:?}");
        assert!(o.held_out_rms <= 50e-6, "{o:?}");
    }
}

/// Issue 22's case: triangular-411-b, the default plan, a robot built
/// ±1 mm off. Before, 3 of 60 planned readings did not assemble on the
/// real robot and the fit ended at 11.8 mm RMS without saying so.
#[test]
fn triangular_411_b_with_the_default_plan() {
    let m = axisym::presets::get("triangular-411-b").unwrap();
    let o = pipeline(&m, 0x22, candidates());
    check(&o);
    assert_eq!(o.measured, 60, "{o:?}");
    assert!(o.failures.is_empty(), "{o:?}");
    assert!(o.held_out_rms <= 50e-6, "{o:?}");
    let ratio = o.predicted_rms / o.held_out_rms;
    assert!((0.5..=2.0).contains(&ratio), "{o:?}");
}

#[test]
fn tau_quadrilateral_with_the_default_plan() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let o = pipeline(&m, 0x23, candidates());
    check(&o);
    assert!(o.failures.is_empty(), "{o:?}");
    assert!(o.held_out_rms <= 50e-6, "{o:?}");
}

#[test]
#[ignore = "sweep: every preset and random manipulators of every clustering; run in release"]
fn sweep_every_preset_and_random_manipulators() {
    // another draw of the robots as built, the noise and the check poses
    // (the same plans): SWEEP_SEED=1, 2, ...
    let draw: u64 = std::env::var("SWEEP_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let mut all = Vec::new();
    for (k, name) in axisym::presets::names().enumerate() {
        let m = axisym::presets::get(name).unwrap();
        all.push(pipeline(&m, 0xA5 + k as u64 + 0x1000 * draw, candidates()));
    }
    for k in 0..9 {
        let m = random(k);
        let mut o = pipeline(&m, 0xB5 + k as u64 + 0x1000 * draw, candidates());
        o.name = format!("random {:?} #{k}", CLUSTERINGS[k % 3]);
        all.push(o);
    }
    println!(
        "case | measured | fit RMS (um) | other poses RMS (um) | predicted (um) | ratio | 80% range (um) | root mean square (um) | condition | failures"
    );
    for o in &all {
        println!(
            "{} | {} | {:.1} | {:.1} | {:.1} | {:.2} | {:.1}-{:.1} | {:.1} | {:.1e} | {}",
            o.name,
            o.measured,
            o.fit_rms * 1e6,
            o.held_out_rms * 1e6,
            o.predicted_rms * 1e6,
            o.predicted_rms / o.held_out_rms,
            o.predicted_range[0] * 1e6,
            o.predicted_range[1] * 1e6,
            o.predicted_mean * 1e6,
            o.condition,
            o.failures.len()
        );
    }
    for o in &all {
        check(o);
    }
    // every run that did not say it failed is within 50 µm. Its prediction
    // (the median of the RMS's distribution) is within a factor 2 of the
    // RMS on the other poses in all but one run, within 3 in every one,
    // and for each clustering the root mean square of the predictions is
    // within a factor 2 of that of the measured RMS. (A factor 2 cannot
    // hold in every draw: when one weakly determined direction carries
    // the error, the RMS is |z| times its root mean square, z normal; over
    // six draws of this sweep, 99 of 102 runs were within 2, and 80 % of
    // the measured RMS within the predicted 80 % range, as they should.)
    let trusted: Vec<&Outcome> = all.iter().filter(|o| o.failures.is_empty()).collect();
    println!("{} of {} runs without a failure", trusted.len(), all.len());
    let ratio = |o: &Outcome| o.predicted_rms / o.held_out_rms;
    let within = |o: &&&Outcome, k: f64| (1.0 / k..=k).contains(&ratio(o));
    let two = trusted.iter().filter(|o| within(o, 2.0)).count();
    let range = trusted
        .iter()
        .filter(|o| (o.predicted_range[0]..=o.predicted_range[1]).contains(&o.held_out_rms))
        .count();
    println!(
        "prediction within a factor 2 in {two} of {} runs; the measured RMS within the predicted 80% range in {range}",
        trusted.len()
    );
    for o in &trusted {
        assert!(o.held_out_rms <= 50e-6, "{o:?}");
        assert!(within(&o, 3.0), "{o:?}");
    }
    assert!(two + 1 >= trusted.len(), "{all:?}");
    for clustering in ["3/2/1", "2/2/2", "4/1/1"] {
        let runs: Vec<&&Outcome> = trusted
            .iter()
            .filter(|o| clustering_of(&o.name) == clustering)
            .collect();
        assert!(!runs.is_empty(), "{clustering}");
        let predicted: f64 = runs.iter().map(|o| o.predicted_rms.powi(2)).sum();
        let measured: f64 = runs.iter().map(|o| o.held_out_rms.powi(2)).sum();
        let r = (predicted / measured).sqrt();
        println!(
            "{clustering}: {} runs, predicted / measured (root mean squares) {r:.2}",
            runs.len()
        );
        assert!((0.5..=2.0).contains(&r), "{clustering}: {r} {runs:?}");
    }
    assert!(trusted.len() + 2 >= all.len(), "{all:?}");
}

/// The clustering of a sweep case, by its name.
fn clustering_of(name: &str) -> &'static str {
    if name.starts_with("tau-") || name.contains("C321") {
        "3/2/1"
    } else if name.starts_with("symmetric-") || name.contains("C222") {
        "2/2/2"
    } else {
        "4/1/1"
    }
}

/// Whether the prior helps, on poses not used: MAP (the default) against
/// least squares, on the default plan and on poses picked around home.
#[test]
#[ignore = "sweep; run in release"]
fn sweep_prior_against_least_squares() {
    println!("case | poses | MAP: other poses RMS (um), predicted, failures | least squares: same");
    let mut cases: Vec<Manipulator> = axisym::presets::names()
        .map(|n| axisym::presets::get(n).unwrap())
        .collect();
    cases.extend((0..6).map(random));
    let mut better = [0, 0];
    for (k, m) in cases.iter().enumerate() {
        for (p, poses) in [Poses::Plan(candidates()), Poses::AroundHome]
            .into_iter()
            .enumerate()
        {
            let seed = 0xC5 + k as u64;
            let map = pipeline_with(m, seed, poses, Some(calibration::Prior::default()));
            let ls = pipeline_with(m, seed, poses, None);
            if map.held_out_rms <= ls.held_out_rms {
                better[p] += 1;
            }
            println!(
                "{} | {poses:?} | {:.1}, {:.1}, {} | {:.1}, {:.1}, {}",
                m.name(),
                map.held_out_rms * 1e6,
                map.predicted_rms * 1e6,
                map.failures.len(),
                ls.held_out_rms * 1e6,
                ls.predicted_rms * 1e6,
                ls.failures.len()
            );
        }
    }
    println!(
        "MAP at least as good as least squares: {} of {} with the plan, {} of {} around home",
        better[0],
        cases.len(),
        better[1],
        cases.len()
    );
}
