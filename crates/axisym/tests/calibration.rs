//! Calibration from synthetic measurements: a preset or a random
//! manipulator is perturbed within the model class (every distinct link's
//! parameters, σ 0.5 mm and 0.05°; every encoder offset, σ 0.1°); its
//! readings at 60 configurations reached continuously from home, with the
//! TCP measured to 10 µm per axis, must calibrate the unperturbed model so
//! that the TCP error at 40 *other* configurations falls to the noise level.

#![allow(clippy::unwrap_used, clippy::float_cmp)]

mod common;

use axisym::analysis::singularities;
use axisym::analysis::Configuration;
use axisym::calibration::{self, CalibrationError, ErrorModel, Kind, Measurement, Options};
use axisym::fk::{self, FkSeed};
use axisym::{FkError, Manipulator};
use common::{random_manipulator, Rng, CLUSTERINGS};

/// A normal deviate (Box–Muller).
fn normal(rng: &mut Rng) -> f64 {
    let u = rng.unit().max(1e-300);
    let v = rng.unit();
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

/// The nominal parameters perturbed: lengths by σ = 0.5 mm, link angles by
/// 0.05°, offsets by 0.1°.
fn perturbed(m: &Manipulator, rng: &mut Rng) -> (Vec<f64>, Manipulator) {
    try_perturbed(m, rng).unwrap()
}

fn try_perturbed(m: &Manipulator, rng: &mut Rng) -> Option<(Vec<f64>, Manipulator)> {
    let model = ErrorModel::new(m);
    let mut v = model.values(m.spec());
    for (i, p) in model.parameters().iter().enumerate() {
        let sigma = match p.kind {
            Kind::Offset => 0.1_f64.to_radians(),
            Kind::Theta => 0.05_f64.to_radians(),
            _ => 0.5e-3,
        };
        v[i] += sigma * normal(rng);
    }
    let spec = model.apply(m, &v).ok()?;
    Some((v, Manipulator::new(spec).ok()?))
}

/// `n` configurations of `real` reached from home along straight TCP paths
/// (path continuation), away from singularities: readings and true TCP.
fn configurations(real: &Manipulator, n: usize, rng: &mut Rng) -> Vec<([f64; 3], [f64; 3])> {
    let home = real.home().tcp;
    let s = real.scale();
    let mut out = Vec::new();
    let mut tries = 0;
    while out.len() < n && tries < 200 * n {
        tries += 1;
        let target = [
            home[0] + s * rng.range(-0.15, 0.15),
            home[1] + s * rng.range(-0.25, 0.25),
            home[2] + s * rng.range(-0.1, 0.1),
        ];
        let mut path = axisym::ik::PathIk::new(real);
        let mut last = None;
        for k in 0..=16 {
            let t = k as f64 / 16.0;
            let p = [
                home[0] + t * (target[0] - home[0]),
                home[1] + t * (target[1] - home[1]),
                home[2] + t * (target[2] - home[2]),
            ];
            last = path.solve(p).ok();
            if last.is_none() {
                break;
            }
        }
        let Some(sol) = last else { continue };
        let c = Configuration::new(target, sol);
        match singularities::report(real, &c) {
            Ok(r) if r.nearest() > 0.005 && r.kind().is_none() => {}
            _ => continue,
        }
        out.push((sol.q, target));
    }
    assert_eq!(out.len(), n, "too few configurations of {}", real.name());
    out
}

fn measure(configs: &[([f64; 3], [f64; 3])], noise: f64, rng: &mut Rng) -> Vec<Measurement> {
    configs
        .iter()
        .map(|(q, x)| Measurement {
            q: *q,
            tcp: [
                x[0] + noise * normal(rng),
                x[1] + noise * normal(rng),
                x[2] + noise * normal(rng),
            ],
        })
        .collect()
}

/// RMS of the forward-kinematics TCP error of `model` at the true
/// configurations.
fn fk_at(model: &Manipulator, q: [f64; 3], x: [f64; 3]) -> Option<[f64; 3]> {
    let near = FkSeed::Near {
        q,
        pose: fk::FkSolution {
            tcp: x,
            phi: model.reference_yaw(x),
        },
    };
    fk::solve(model, q, near).ok().map(|s| s.tcp)
}

fn fk_rms(model: &Manipulator, configs: &[([f64; 3], [f64; 3])]) -> f64 {
    let sum: f64 = configs
        .iter()
        .map(|(q, x)| {
            // seeded from the true pose: the readings of the real robot
            // need not assemble from the nominal model's home
            let near = FkSeed::Near {
                q: *q,
                pose: fk::FkSolution {
                    tcp: *x,
                    phi: model.reference_yaw(*x),
                },
            };
            let p = fk::solve(model, *q, near).unwrap().tcp;
            (0..3).map(|k| (p[k] - x[k]).powi(2)).sum::<f64>()
        })
        .sum();
    (sum / configs.len() as f64).sqrt()
}

/// The calibrated model's figures on unseen configurations.
fn check_calibration(nominal: &Manipulator, seed: u64, options: &Options) {
    let mut rng = Rng(seed);
    let (_, real) = perturbed(nominal, &mut rng);
    let fit = configurations(&real, 60, &mut rng);
    let mut check = configurations(&real, 40, &mut rng);
    // the "before" figure needs readings the nominal model assembles
    check.retain(|(q, x)| fk_at(nominal, *q, *x).is_some());
    assert!(check.len() >= 35, "{}", check.len());
    let noise = 10e-6;
    let measurements = measure(&fit, noise, &mut rng);
    let cal = calibration::identify(nominal, &measurements, options).unwrap();
    // a reading of the real robot near the edge of its workspace may not
    // assemble with the nominal model: skipped when asked, and reported
    assert!(cal.skipped.len() <= 3, "{:?}", cal.skipped);
    let before = fk_rms(nominal, &check);
    let after = fk_rms(&cal.manipulator, &check);
    let name = nominal.name();
    assert!(
        before > 3e-4,
        "{name}: the perturbation is too small to test ({before:e})"
    );
    assert!(
        after < 4e-5,
        "{name}: {before:e} m before, {after:e} m after"
    );
    // the fit's own residual is the noise: 3 axes of 10 µm
    assert!(
        cal.after.rms < 3.0 * noise && cal.after.rms > 0.5 * noise,
        "{name}: {}",
        cal.after.rms
    );
    let sigma = cal.sigma.unwrap();
    assert!(
        sigma > 0.5 * noise && sigma < 1.5 * noise,
        "{name}: σ = {sigma:e}"
    );
    // the gauge directions: named, and the calibrated values did not move
    // along them
    let named: Vec<&str> = cal.gauges.iter().map(|g| g.name.as_str()).collect();
    assert!(named.contains(&"platform rotation"), "{name}: {named:?}");
    assert_eq!(
        named.iter().filter(|n| n.contains(".p_z")).count(),
        4,
        "{name}: {named:?}"
    );
    assert_eq!(
        named.iter().filter(|n| n.contains(".offset")).count(),
        3,
        "{name}: {named:?}"
    );
    // four h/p_z pairs, three offset/θ, the platform rotation; the data may
    // leave a few more directions unexcited, reported unnamed
    assert_eq!(
        named.iter().filter(|n| !n.starts_with("unnamed")).count(),
        8,
        "{name}: {named:?}"
    );
    let model = ErrorModel::new(nominal);
    let index = |n: &str| model.index(n).unwrap();
    for g in &cal.gauges {
        if g.name == "platform rotation" || g.name.starts_with("unnamed") {
            // a rotation is linear only at the nominal point; an unnamed
            // direction is reported by its largest components only
            continue;
        }
        if g.name.contains(".offset") {
            // the offset carries the common angle: the first θ of the arm
            // stays at its nominal value, the offset is free
            let held: Vec<&calibration::Estimate> = g
                .components
                .iter()
                .map(|(p, _)| &cal.estimates[index(p)])
                .filter(|e| !e.free)
                .collect();
            assert_eq!(held.len(), 1, "{name}: {}", g.name);
            assert!(held[0].name.ends_with(".theta"), "{name}: {}", g.name);
            assert_eq!(held[0].value, held[0].nominal, "{name}: {}", g.name);
            continue;
        }
        // components of the change along the direction, in units of each
        // parameter's change scale: a linear gauge keeps its nominal value
        let along: f64 = g
            .components
            .iter()
            .map(|(p, c)| {
                let e = &cal.estimates[index(p)];
                c * e.column_norm.powi(2) * (e.value - e.nominal)
            })
            .sum();
        let change: f64 = g
            .components
            .iter()
            .map(|(p, _)| {
                let e = &cal.estimates[index(p)];
                (e.column_norm.powi(2) * (e.value - e.nominal)).abs()
            })
            .sum();
        assert!(
            along.abs() <= 1e-9 * change.max(1e-12) + 1e-15,
            "{name}: {} drifted: {along:e} of {change:e}",
            g.name
        );
    }
}

#[test]
fn calibrates_a_preset_of_every_clustering() {
    for (k, name) in ["tau-triangular", "symmetric-parallel", "triangular-411-a"]
        .into_iter()
        .enumerate()
    {
        let m = axisym::presets::get(name).unwrap();
        check_calibration(&m, 0xCA11 + k as u64, &Options::default());
    }
}

#[test]
fn calibrates_random_manipulators_of_every_clustering() {
    for (k, c) in CLUSTERINGS.into_iter().enumerate() {
        let mut seed = 0x5EED_0000 + 97 * k as u64;
        // a draw whose home survives the perturbation (a random home may
        // lie close to a singularity)
        let g = loop {
            if let Some(g) = random_manipulator(seed, c, 1.0) {
                if try_perturbed(&g.manipulator, &mut Rng(seed)).is_some() {
                    break g;
                }
            }
            seed += 1;
        };
        let options = Options {
            skip_bad_rows: true,
            ..Options::default()
        };
        check_calibration(&g.manipulator, seed, &options);
    }
}

fn small_case() -> (Manipulator, Vec<Measurement>) {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let mut rng = Rng(7);
    let (_, real) = perturbed(&m, &mut rng);
    let configs = configurations(&real, 30, &mut rng);
    (m, measure(&configs, 0.0, &mut rng))
}

#[test]
fn a_fixed_parameter_keeps_its_nominal_value() {
    let (m, rows) = small_case();
    let options = Options {
        fix: vec!["arm2.link1.l".into(), "arm3.*".into()],
        ..Options::default()
    };
    let cal = calibration::identify(&m, &rows, &options).unwrap();
    for e in &cal.estimates {
        if e.name == "arm2.link1.l" || e.name.starts_with("arm3.") {
            assert_eq!(e.value, e.nominal, "{}", e.name);
            assert!(!e.free && e.std_dev.is_none());
        }
    }
    // fixing arm 3's θ and offset removes their gauge
    assert!(!cal.gauges.iter().any(|g| g.name.starts_with("arm3.offset")));
    // an unknown name is an error naming it
    let bad = Options {
        fix: vec!["arm1.link9.a".into()],
        ..Options::default()
    };
    match calibration::identify(&m, &rows, &bad) {
        Err(CalibrationError::UnknownParameter { name, .. }) => assert_eq!(name, "arm1.link9.a"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn bad_input_names_the_row() {
    let (m, rows) = small_case();
    let o = Options::default();
    // too few
    match calibration::identify(&m, &rows[..5], &o) {
        Err(CalibrationError::TooFewMeasurements {
            measurements: 5,
            identifiable: 23,
            needed: 8,
        }) => {}
        other => panic!("{other:?}"),
    }
    // NaN
    let mut bad = rows.clone();
    bad[3].tcp[1] = f64::NAN;
    match calibration::identify(&m, &bad, &o) {
        Err(CalibrationError::NonFinite {
            row: 4,
            column: "y",
        }) => {}
        other => panic!("{other:?}"),
    }
    // a TCP no configuration near the readings reaches
    let mut bad = rows.clone();
    bad[6].tcp[0] += 5.0;
    match calibration::identify(&m, &bad, &o) {
        Err(CalibrationError::Unreachable {
            row: 7, distance, ..
        }) => {
            assert!((distance - 5.0).abs() < 0.01)
        }
        other => panic!("{other:?}"),
    }
    // readings that cannot be assembled
    let mut bad = rows.clone();
    bad[9].q = [0.0, 3.0, -3.0];
    match calibration::identify(&m, &bad, &o) {
        Err(CalibrationError::NotAssembled {
            row: 10,
            error: FkError::Unreachable | FkError::NoAssembly { .. } | FkError::Singular(_),
        }) => {}
        other => panic!("{other:?}"),
    }
    // skipping them instead, when the rest suffices
    let skip = Options {
        skip_bad_rows: true,
        ..Options::default()
    };
    let cal = calibration::identify(&m, &bad, &skip).unwrap();
    assert_eq!(cal.skipped.len(), 1);
    assert_eq!(cal.skipped[0].row, 10);
    assert!(!cal.after.rows.contains(&10));
    assert!(cal.after.rms < 1e-9);
}

#[test]
fn outliers_are_dropped_and_reported() {
    let (m, mut rows) = small_case();
    rows[11].tcp[2] += 2e-3;
    let o = Options {
        outliers: Some(20.0),
        ..Options::default()
    };
    let cal = calibration::identify(&m, &rows, &o).unwrap();
    assert_eq!(cal.dropped, vec![12]);
    // exact again without it, from millimetres before
    assert!(cal.before.rms > 1e-4);
    assert!(cal.after.rms < 1e-9, "{} {}", cal.after.rms, cal.iterations);
}

#[test]
fn the_calibrated_robot_file_validates_and_says_how_it_was_made() {
    let (m, rows) = small_case();
    let cal = calibration::identify(&m, &rows, &Options::default()).unwrap();
    let text = axisym::robot_file::to_toml(&cal.spec);
    let back = axisym::robot_file::parse(&text).unwrap();
    assert!(back.spec().description.contains("calibrated"));
    assert!(back.spec().arms.iter().any(|a| a.offset != 0.0));
    let h = back.home();
    assert!(back.max_closure_error(h.q, h.tcp, h.phi) < 1e-12);
    // home's readings are unchanged
    for i in 0..3 {
        assert!((h.q[i] - m.home().q[i]).abs() < 1e-9);
    }
}

#[test]
fn a_plan_is_within_the_region_and_identifies_the_model() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let options = calibration::PlanOptions {
        candidates: 600,
        ..Default::default()
    };
    let p = calibration::plan(&m, 20, &options).unwrap();
    assert_eq!(p.configurations.len(), 20);
    // 23 parameters less the directions this geometry leaves unexcited
    let rank = p.observability.singular_values.len();
    assert!((20..=23).contains(&rank), "{rank}");
    let region = calibration::Region::of(&m);
    for c in &p.configurations {
        let r = c.tcp[0].hypot(c.tcp[1]);
        assert!(r >= region.r[0] && r <= region.r[1]);
        assert!(m.max_closure_error(c.q, c.tcp, c.phi) < 1e-9);
    }
    // the exchanges improve on the greedy start: the TCP error variance
    // averaged over the region (the D-optimal exchanges before them raise
    // O1, which the last ones may trade for it)
    let greedy = calibration::plan(
        &m,
        20,
        &calibration::PlanOptions {
            max_exchanges: 0,
            ..options.clone()
        },
    )
    .unwrap();
    assert!(
        p.mean_variance <= greedy.mean_variance * (1.0 + 1e-12),
        "{} {}",
        p.mean_variance,
        greedy.mean_variance
    );
    assert!(p.mean_variance > 0.0 && p.observability.product > 0.0);
    // too few
    assert!(matches!(
        calibration::plan(&m, 7, &options),
        Err(CalibrationError::TooFewMeasurements { needed: 8, .. })
    ));
}

/// The planned configurations must be ones the *real* robot can be sent to:
/// on robots perturbed as in the synthetic tests (σ = 0.5 mm, 0.05°, 0.1°),
/// the forward kinematics from the nominal pose assembles at (nearly) every
/// planned reading. Without the build-tolerance check of the plan, 20 of 60
/// tau-quadrilateral and 18 of 60 triangular-411-b plans failed so.
#[test]
fn planned_configurations_assemble_on_a_perturbed_robot() {
    let mut rng = Rng(0xCA11);
    for name in [
        "tau-quadrilateral",
        "symmetric-quadrilateral",
        "triangular-411-b",
    ] {
        let m = axisym::presets::get(name).unwrap();
        let options = calibration::PlanOptions {
            candidates: 250,
            ..Default::default()
        };
        let plan = calibration::plan(&m, 60, &options).unwrap();
        assert_eq!(plan.configurations.len(), 60);
        for _ in 0..2 {
            let (_, real) = perturbed(&m, &mut rng);
            let failed = plan
                .configurations
                .iter()
                .filter(|c| {
                    let pose = fk::FkSolution {
                        tcp: c.tcp,
                        phi: c.phi,
                    };
                    fk::solve(&real, c.q, FkSeed::Near { q: c.q, pose }).is_err()
                })
                .count();
            assert!(
                failed <= 4,
                "{name}: {failed} of 60 planned readings do not assemble"
            );
        }
    }
}

/// The real robot's configurations at `n` TCPs spread over the nominal
/// robot's region, admitted by the prediction's margin.
fn spread(
    real: &Manipulator,
    nominal: &Manipulator,
    n: usize,
    rng: &mut Rng,
) -> Vec<Configuration> {
    let region = calibration::Region::of(nominal);
    let margin = calibration::SingularMargin::of(real, calibration::SINGULAR_MARGIN);
    let mut out = Vec::new();
    for _ in 0..100 * n {
        if out.len() >= n {
            break;
        }
        let r = rng.range(region.r[0].powi(2), region.r[1].powi(2)).sqrt();
        let az = rng.range(region.azimuth[0], region.azimuth[1]);
        let tcp = [
            r * az.cos(),
            r * az.sin(),
            rng.range(region.z[0], region.z[1]),
        ];
        if let Ok(sol) = axisym::ik::solve(real, tcp) {
            let c = Configuration::new(tcp, sol);
            if margin.admits(real, &c) {
                out.push(c);
            }
        }
    }
    out
}

fn rms_on(model: &Manipulator, configs: &[Configuration]) -> f64 {
    let pairs: Vec<([f64; 3], [f64; 3])> = configs.iter().map(|c| (c.q, c.tcp)).collect();
    fk_rms(model, &pairs)
}

/// Issue 22, item 3: a true arm-2 encoder offset of 0.1° comes back whole
/// in `arm2.offset`; the θ of arm 2's first link stays nominal.
#[test]
fn offset_vs_theta_gauge_the_offset_carries_it() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let model = ErrorModel::new(&m);
    let mut v = model.values(m.spec());
    let offset = 0.1_f64.to_radians();
    v[model.index("arm2.offset").unwrap()] += offset;
    let real = Manipulator::new(model.apply(&m, &v).unwrap()).unwrap();
    let plan = calibration::plan(
        &m,
        30,
        &calibration::PlanOptions {
            candidates: 300,
            ..Default::default()
        },
    )
    .unwrap();
    let rows: Vec<Measurement> = plan
        .configurations
        .iter()
        .map(|c| Measurement {
            q: c.q,
            tcp: fk::solve(&real, c.q, FkSeed::Home).unwrap().tcp,
        })
        .collect();
    for prior in [None, Some(calibration::Prior::default())] {
        let o = Options {
            prior,
            ..Options::default()
        };
        let cal = calibration::identify(&m, &rows, &o).unwrap();
        let get = |n: &str| cal.estimates.iter().find(|e| e.name == n).unwrap();
        let o2 = get("arm2.offset");
        assert!((o2.value - offset).abs() < 1e-9, "{prior:?}: {}", o2.value);
        let theta = get("arm2.link1.theta");
        assert_eq!(theta.value, theta.nominal);
        assert!(!theta.free);
        assert!(cal.after.rms < 1e-9, "{prior:?}: {}", cal.after.rms);
        let g = cal
            .gauges
            .iter()
            .find(|g| g.name.starts_with("arm2.offset"))
            .unwrap();
        assert!(
            g.description.contains("offset carries"),
            "{}",
            g.description
        );
    }
}

/// Issue 22, item 3: one 3 mm outlier among 60 rows with 10 µm noise costs
/// that row only (before, `--outliers 5` dropped three good rows too).
#[test]
fn one_outlier_costs_one_row() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let mut rng = Rng(0x0071);
    let (_, real) = perturbed(&m, &mut rng);
    let configs = configurations(&real, 60, &mut rng);
    let mut rows = measure(&configs, 10e-6, &mut rng);
    rows[17].tcp[0] += 3e-3;
    let o = Options {
        outliers: Some(5.0),
        ..Options::default()
    };
    let cal = calibration::identify(&m, &rows, &o).unwrap();
    assert_eq!(cal.dropped, vec![18]);
    assert!(cal.after.rms < 3e-5, "{}", cal.after.rms);
}

/// Issue 22, item 1: 60 measurements a user picked around home on a
/// Symmetric SCARA built 0.5 mm off. The fit sits at the noise level, but
/// poses not used come out worse: the calibration says so and points to
/// `--plan`; the prior (the default) does better on them than least
/// squares.
#[test]
fn poses_picked_around_home_say_they_leave_parameters_open() {
    let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    let mut rng = Rng(0x5CA1);
    let (_, real) = perturbed(&m, &mut rng);
    let configs = configurations(&real, 60, &mut rng);
    let rows = measure(&configs, 10e-6, &mut rng);
    let other = spread(&real, &m, 100, &mut rng);
    assert!(other.len() >= 95);
    let map = calibration::identify(&m, &rows, &Options::default()).unwrap();
    let ls = calibration::identify(
        &m,
        &rows,
        &Options {
            prior: None,
            ..Options::default()
        },
    )
    .unwrap();
    let (map_rms, ls_rms) = (
        rms_on(&map.manipulator, &other),
        rms_on(&ls.manipulator, &other),
    );
    assert!(map.after.rms < 3e-5, "{}", map.after.rms);
    assert!(
        map_rms <= ls_rms,
        "MAP {map_rms:e}, least squares {ls_rms:e}"
    );
    // worse than the fit on poses not used, and it says so
    assert!(map_rms > 2.0 * map.after.rms, "{map_rms:e}");
    let p = map.predicted.unwrap();
    assert!(p.rms > 2.0 * map.after.rms, "{p:?}");
    let said = map
        .failures
        .iter()
        .find(|f| matches!(f, calibration::Failure::Inaccurate { .. }))
        .unwrap_or_else(|| panic!("{:?}", map.failures));
    assert!(said.to_string().contains("--plan"), "{said}");
}

/// No input makes `identify` panic: random readings and TCPs, NaN,
/// infinities, huge and tiny values, duplicated rows, every option.
#[test]
fn no_input_makes_identify_panic() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let mut rng = Rng(0xBAD);
    let h = m.home();
    let specials = [f64::NAN, f64::INFINITY, -1e300, 1e-300, 0.0, 1e9];
    for case in 0..40 {
        let n = rng.below(30) + 1;
        let rows: Vec<Measurement> = (0..n)
            .map(|_| {
                let mut q = [0.0; 3];
                let mut x = [0.0; 3];
                for i in 0..3 {
                    q[i] = h.q[i] + rng.range(-0.3, 0.3) * (case % 4) as f64;
                    x[i] = h.tcp[i] + rng.range(-0.05, 0.05) * (case % 3) as f64;
                }
                if rng.below(10) == 0 {
                    q[rng.below(3)] = specials[rng.below(specials.len())];
                }
                if rng.below(10) == 0 {
                    x[rng.below(3)] = specials[rng.below(specials.len())];
                }
                Measurement { q, tcp: x }
            })
            .collect();
        let options = Options {
            skip_bad_rows: case % 2 == 0,
            outliers: (case % 5 == 0).then_some(1.5),
            prior: (case % 3 != 0).then(calibration::Prior::default),
            noise: [50e-6, 1e-12, 1.0][case % 3],
            max_iterations: [100, 1, 0][case % 3],
            ..Options::default()
        };
        if let Ok(cal) = calibration::identify(&m, &rows, &options) {
            assert!(cal.after.rms.is_finite());
            if let Some(p) = cal.predicted {
                assert!(p.rms.is_finite() && p.max.is_finite());
            }
        }
    }
    // options out of range are errors
    for o in [
        Options {
            noise: f64::NAN,
            ..Options::default()
        },
        Options {
            noise: -1.0,
            ..Options::default()
        },
        Options {
            outliers: Some(f64::INFINITY),
            ..Options::default()
        },
        Options {
            prior: Some(calibration::Prior {
                length: 0.0,
                ..Default::default()
            }),
            ..Options::default()
        },
    ] {
        assert!(matches!(
            calibration::identify(&m, &[], &o),
            Err(CalibrationError::InvalidOption { .. })
        ));
    }
}

/// Every row skipped: the error says how many and why.
#[test]
fn all_rows_skipped_says_why() {
    let (m, rows) = small_case();
    // readings in degrees read as radians: nothing assembles
    let bad: Vec<Measurement> = rows
        .iter()
        .map(|r| Measurement {
            q: r.q.map(f64::to_degrees),
            tcp: r.tcp,
        })
        .collect();
    let o = Options {
        skip_bad_rows: true,
        ..Options::default()
    };
    match calibration::identify(&m, &bad, &o) {
        Err(
            e @ CalibrationError::TooManySkipped {
                usable: 0,
                total: 30,
                ..
            },
        ) => {
            let text = e.to_string();
            assert!(text.contains("0 of 30 rows usable"), "{text}");
            assert!(text.contains("row 1"), "{text}");
        }
        other => panic!("{other:?}"),
    }
}
