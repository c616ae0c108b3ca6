//! `axisym calibrate --predict POSES.csv --predict-out PRED.csv`: the TCP
//! error predicted per pose, checked against an independent evaluation of
//! `Σ = J C Jᵀ + s_m² I` (the Jacobian by central differences of the
//! forward kinematics over the report's parameters, `C` the report's
//! covariance) and `bound90` against sampling; `--predict` alone from the
//! calibrated file and the report; the model error; bad input (exit 2,
//! nothing written).
#![allow(clippy::unwrap_used, clippy::float_cmp)] // a failed unwrap is a failed test; figures written once compare exactly

mod common;

use axisym::calibration::{self, ErrorModel, PlanOptions};
use axisym::fk::{self, FkSeed};
use axisym::Manipulator;
use common::run;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A deterministic standard normal deviate (splitmix64, Box–Muller).
struct Normal(u64);

impl Normal {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (((z ^ (z >> 31)) >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    fn next(&mut self) -> f64 {
        let (u, v) = (self.unit(), self.unit());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// A tau-triangular built off the drawing (offsets, lengths), measured at
/// 40 planned poses with `noise` per axis: the measurements' CSV.
fn measurements(dir: &Path, noise: f64) -> PathBuf {
    let nominal = axisym::presets::get("tau-triangular").unwrap();
    let model = ErrorModel::new(&nominal);
    let mut v = model.values(nominal.spec());
    for (name, change) in [
        ("arm1.offset", 0.0015),
        ("arm3.offset", -0.001),
        ("arm2.link1.l", 4e-4),
    ] {
        v[model.index(name).unwrap()] += change;
    }
    let real = Manipulator::new(model.apply(&nominal, &v).unwrap()).unwrap();
    let plan = calibration::plan(
        &nominal,
        40,
        &PlanOptions {
            candidates: 300,
            ..Default::default()
        },
    )
    .unwrap();
    let mut rng = Normal(7);
    let mut text = String::from("q1,q2,q3,x,y,z\n");
    for c in &plan.configurations {
        let x = fk::solve(&real, c.q, FkSeed::Home).unwrap();
        let t = x.tcp.map(|v| v + noise * rng.next());
        text.push_str(&format!(
            "{},{},{},{},{},{}\n",
            c.q[0], c.q[1], c.q[2], t[0], t[1], t[2]
        ));
    }
    let path = dir.join(format!("meas{noise}.csv"));
    std::fs::write(&path, text).unwrap();
    path
}

/// Poses as TCPs: a few around home, one out of reach, one not a number.
fn poses(dir: &Path) -> PathBuf {
    let path = dir.join("poses.csv");
    std::fs::write(
        &path,
        "name,x,y,z\n\
         a,1.2,0,0\n\
         b,1.1,0.2,0.05\n\
         c,1.3,-0.15,-0.05\n\
         d,1.0,0.1,0.1\n\
         far,9,0,0\n\
         bad,x,0,0\n",
    )
    .unwrap();
    path
}

/// The rows of a CSV, split (no quoting in these files).
fn rows(path: &Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// `Σ = J C Jᵀ + s_m² I` at joint readings `q` of the calibrated robot,
/// `J` by central differences of the FK over the report's parameters.
fn reference_sigma(cal: &Manipulator, report: &serde_json::Value, q: [f64; 3]) -> [[f64; 3]; 3] {
    let c = &report["covariance"];
    let names: Vec<&str> = c["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    let matrix: Vec<Vec<f64>> = c["matrix"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        })
        .collect();
    let me = c["model_error"].as_f64().unwrap();
    let model = ErrorModel::new(cal);
    let base = model.values(cal.spec());
    let x0 = fk::solve(cal, q, FkSeed::Home).unwrap();
    let pose = x0;
    let tcp_at = |k: usize, h: f64| {
        let mut v = base.clone();
        v[model.index(names[k]).unwrap()] += h;
        let m = Manipulator::new(model.apply(cal, &v).unwrap()).unwrap();
        fk::solve(&m, q, FkSeed::Near { q, pose }).unwrap().tcp
    };
    let h = 1e-6;
    let jac: Vec<[f64; 3]> = (0..names.len())
        .map(|k| {
            let (p, m) = (tcp_at(k, h), tcp_at(k, -h));
            [0, 1, 2].map(|r| (p[r] - m[r]) / (2.0 * h))
        })
        .collect();
    let mut out = [[0.0; 3]; 3];
    for (r, row) in out.iter_mut().enumerate() {
        for (t, cell) in row.iter_mut().enumerate() {
            let mut sum = 0.0;
            for (a, ja) in jac.iter().enumerate() {
                for (b, jb) in jac.iter().enumerate() {
                    sum += ja[r] * matrix[a][b] * jb[t];
                }
            }
            *cell = sum + if r == t { me * me } else { 0.0 };
        }
    }
    out
}

/// The share of 40 000 errors drawn from `N(0, Σ)` within `b` (`Σ = L Lᵀ`,
/// Cholesky).
fn sampled_share(sigma: &[[f64; 3]; 3], b: f64) -> f64 {
    let mut l = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..=i {
            let sum: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            l[i][j] = if i == j {
                (sigma[i][i] - sum).max(0.0).sqrt()
            } else if l[j][j] > 0.0 {
                (sigma[i][j] - sum) / l[j][j]
            } else {
                0.0
            };
        }
    }
    let mut rng = Normal(11);
    let n = 40_000;
    let inside = (0..n)
        .filter(|_| {
            let z = [rng.next(), rng.next(), rng.next()];
            let e: f64 = (0..3)
                .map(|i| (0..3).map(|k| l[i][k] * z[k]).sum::<f64>().powi(2))
                .sum();
            e.sqrt() <= b
        })
        .count();
    inside as f64 / n as f64
}

#[test]
fn predict_writes_sigma_and_bound90_per_pose_from_the_covariance() {
    let dir = tempfile::tempdir().unwrap();
    let meas = measurements(dir.path(), 10e-6);
    let poses = poses(dir.path());
    let (cal, report, pred) = (
        dir.path().join("cal.toml"),
        dir.path().join("report.json"),
        dir.path().join("pred.csv"),
    );
    let (code, out, err) = run(
        &[
            "calibrate",
            "--robot",
            "tau-triangular",
            s(&meas),
            "-o",
            s(&cal),
            "--noise",
            "10e-6",
            "--report",
            s(&report),
            "--predict",
            s(&poses),
            "--predict-out",
            s(&pred),
        ],
        "",
    );
    // two poses have no prediction: exit 1, said on standard error
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("calibration: ok"), "{out}");
    assert!(
        out.contains("predicted TCP error at 6 poses (2 without a prediction)"),
        "{out}"
    );
    assert!(err.contains("first at line 6: unreachable"), "{err}");
    let table = rows(&pred);
    assert_eq!(
        table[0],
        ["name", "x", "y", "z", "sigma", "bound90", "status"]
    );
    assert_eq!(table.len(), 7);
    assert_eq!(&table[5][4..], ["", "", "unreachable"]);
    assert_eq!(&table[6][4..], ["", "", "invalid"]);
    // the input's columns as read
    assert_eq!(table[6][..4], ["bad", "x", "0", "0"]);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let calibrated = axisym::robot_file::parse(&std::fs::read_to_string(&cal).unwrap()).unwrap();
    for row in &table[1..5] {
        assert_eq!(row[6], "ok", "{row:?}");
        let tcp = [1, 2, 3].map(|k| row[k].parse::<f64>().unwrap());
        let (sigma, bound): (f64, f64) = (row[4].parse().unwrap(), row[5].parse().unwrap());
        let q = axisym::ik::solve(&calibrated, tcp).unwrap().q;
        let reference = reference_sigma(&calibrated, &json, q);
        let trace = reference[0][0] + reference[1][1] + reference[2][2];
        assert!(
            (sigma / trace.sqrt() - 1.0).abs() < 1e-3,
            "{row:?}: {sigma} against {}",
            trace.sqrt()
        );
        // nine in ten within bound90 (the sampling's deviation is 0.0015)
        let share = sampled_share(&reference, bound);
        assert!((share - 0.9).abs() < 0.008, "{row:?}: {share}");
        assert!(bound > sigma && sigma > 0.0, "{row:?}");
    }
    // the report and the summary carry the region's figures and the
    // covariance
    let p = &json["predicted"];
    for key in ["rms", "clear_rms", "near_singular_rms", "model_error"] {
        assert!(p[key].as_f64().is_some_and(f64::is_finite), "{key}: {p}");
    }
    assert!(p["near_singular"].as_u64().is_some(), "{p}");
    assert!(out.contains("poses near a singularity"), "{out}");

    // --predict alone, from the calibrated file and the report: the same
    let again = dir.path().join("again.csv");
    let (code, out, err) = run(
        &[
            "calibrate",
            "--robot",
            s(&cal),
            "--covariance",
            s(&report),
            "--predict",
            s(&poses),
            "--predict-out",
            s(&again),
        ],
        "",
    );
    assert_eq!(code, 1, "{out}{err}");
    let second = rows(&again);
    assert_eq!(second.len(), table.len());
    for (a, b) in table.iter().zip(&second).skip(1) {
        assert_eq!(a[6], b[6]);
        if a[6] == "ok" {
            for k in [4, 5] {
                let (x, y): (f64, f64) = (a[k].parse().unwrap(), b[k].parse().unwrap());
                assert!((x / y - 1.0).abs() < 1e-6, "{a:?} {b:?}");
            }
        }
    }
}

/// Residuals well above the expected noise: a model error, added to every
/// prediction, and said so.
#[test]
fn predict_widens_by_the_model_error_the_residuals_show() {
    let dir = tempfile::tempdir().unwrap();
    // 60 µm of noise, 10 µm expected
    let meas = measurements(dir.path(), 60e-6);
    let poses = poses(dir.path());
    let (cal, report, pred) = (
        dir.path().join("cal.toml"),
        dir.path().join("report.json"),
        dir.path().join("pred.csv"),
    );
    let (_, out, err) = run(
        &[
            "calibrate",
            "--robot",
            "tau-triangular",
            s(&meas),
            "-o",
            s(&cal),
            "--noise",
            "10e-6",
            "--report",
            s(&report),
            "--predict",
            s(&poses),
            "--predict-out",
            s(&pred),
        ],
        "",
    );
    assert!(out.contains("a model error of"), "{out}{err}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let c = &json["covariance"];
    let (sigma, noise, me) = (
        c["sigma"].as_f64().unwrap(),
        c["noise"].as_f64().unwrap(),
        c["model_error"].as_f64().unwrap(),
    );
    assert_eq!(noise, 10e-6);
    // s_m = √(σ² − noise²), σ the fit's residual deviation (about 60 µm)
    assert!((me - (sigma * sigma - noise * noise).sqrt()).abs() < 1e-12 * sigma);
    assert!(sigma > 40e-6 && sigma < 80e-6, "{sigma}");
    assert_eq!(json["predicted"]["model_error"].as_f64().unwrap(), me);
    for row in &rows(&pred)[1..5] {
        let s: f64 = row[4].parse().unwrap();
        assert!(s >= 3f64.sqrt() * me, "{row:?}: {s} against {me}");
    }
}

#[test]
fn predict_bad_input_is_named_exit_2_and_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let meas = measurements(dir.path(), 10e-6);
    let (cal, pred) = (dir.path().join("cal.toml"), dir.path().join("pred.csv"));
    let no_columns = dir.path().join("cols.csv");
    std::fs::write(&no_columns, "a,b,c\n1.2,0,0\n").unwrap();
    let ragged = dir.path().join("ragged.csv");
    std::fs::write(&ragged, "x,y,z\n1.2,0,0\n1.1,0\n").unwrap();
    for (poses, says) in [(&no_columns, "needs columns q1,q2,q3"), (&ragged, "line 3")] {
        let (code, _, err) = run(
            &[
                "calibrate",
                "--robot",
                "tau-triangular",
                s(&meas),
                "-o",
                s(&cal),
                "--predict",
                s(poses),
                "--predict-out",
                s(&pred),
            ],
            "",
        );
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(says), "{err}");
        assert!(!cal.exists() && !pred.exists(), "{err}");
    }
    // --predict alone: a report that is not JSON, one without covariance
    let good = dir.path().join("good.csv");
    std::fs::write(&good, "x,y,z\n1.2,0,0\n").unwrap();
    let not_json = dir.path().join("r.json");
    std::fs::write(&not_json, "predicted: 3").unwrap();
    let empty = dir.path().join("e.json");
    std::fs::write(&empty, "{\"covariance\": null}").unwrap();
    for (report, says) in [(&not_json, "not JSON"), (&empty, "no `covariance`")] {
        let (code, _, err) = run(
            &[
                "calibrate",
                "--robot",
                "tau-triangular",
                "--covariance",
                s(report),
                "--predict",
                s(&good),
                "--predict-out",
                s(&pred),
            ],
            "",
        );
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(says), "{err}");
        assert!(!pred.exists());
    }
    // --predict-out without --predict, and the reverse: refused
    for extra in [&["--predict-out", "p.csv"][..], &["--predict", "p.csv"][..]] {
        let mut args = vec![
            "calibrate",
            "--robot",
            "tau-triangular",
            s(&meas),
            "-o",
            s(&cal),
        ];
        args.extend_from_slice(extra);
        let (code, _, err) = run(&args, "");
        assert_eq!(code, 2, "{err}");
        assert!(!cal.exists());
    }
}
