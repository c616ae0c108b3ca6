//! End-to-end tests of `axisym calibrate`: plan, measure (the forward
//! kinematics of a robot that differs from the nominal one), calibrate, and
//! the bad inputs.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;
use std::path::Path;

const BIN: &str = env!("CARGO_BIN_EXE_axisym");

/// Runs the command; returns (exit code, stdout, stderr).
fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A "real" tau-quadrilateral: encoder offsets and a longer link.
fn real_robot(dir: &Path) -> std::path::PathBuf {
    let nominal = axisym::presets::get("tau-quadrilateral").unwrap();
    // changed through the error model, so the parallelograms stay exact and
    // home closes
    let model = axisym::calibration::ErrorModel::new(&nominal);
    let mut v = model.values(nominal.spec());
    for (name, change) in [
        ("arm1.offset", 0.0015),
        ("arm3.offset", -0.001),
        ("arm2.link1.l", 4e-4),
    ] {
        v[model.index(name).unwrap()] += change;
    }
    let spec = model.apply(&nominal, &v).unwrap();
    let path = dir.join("real.toml");
    std::fs::write(&path, axisym::robot_file::to_toml(&spec)).unwrap();
    path
}

/// Plans `n` poses, measures them on the real robot: the measurement CSV.
fn measurements(dir: &Path, n: usize) -> String {
    let real = real_robot(dir);
    let poses = dir.join("poses.csv");
    let (code, out, err) = run(&[
        "calibrate",
        "--plan",
        &n.to_string(),
        "--robot",
        "tau-quadrilateral",
        "--candidates",
        "300",
        "-o",
        s(&poses),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("observability"), "{out}");
    let meas = dir.join("measurements.csv");
    let (code, _, err) = run(&["fk", "--robot", s(&real), s(&poses), "-o", s(&meas)]);
    assert_eq!(code, 0, "{err}");
    std::fs::read_to_string(meas).unwrap()
}

#[test]
fn plan_measure_calibrate() {
    let dir = tempfile::tempdir().unwrap();
    let text = measurements(dir.path(), 30);
    assert!(text.starts_with("q1,q2,q3,x,y,z,phi,status"));
    let meas = dir.path().join("measurements.csv");
    let cal = dir.path().join("calibrated.toml");
    let report = dir.path().join("report.json");
    let plots = dir.path().join("plots");
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&meas),
        "-o",
        s(&cal),
        "--report",
        s(&report),
        "--plot",
        s(&plots),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    for needle in [
        "TCP error before",
        "TCP error after",
        "arm1.offset",
        "platform rotation",
        "observability",
        "condition",
    ] {
        assert!(out.contains(needle), "{needle}: {out}");
    }
    // the calibrated robot reproduces the measurements
    let fk = dir.path().join("fk.csv");
    let (code, _, err) = run(&["fk", "--robot", s(&cal), s(&meas), "-o", s(&fk)]);
    assert_eq!(code, 0, "{err}");
    let measured: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').take(6).map(|v| v.parse().unwrap()).collect())
        .collect();
    let predicted = std::fs::read_to_string(fk).unwrap();
    for (m, p) in measured.iter().zip(predicted.lines().skip(1)) {
        let p: Vec<f64> = p.split(',').take(6).map(|v| v.parse().unwrap()).collect();
        for k in 3..6 {
            assert!((m[k] - p[k]).abs() < 1e-8, "{m:?} {p:?}");
        }
    }
    let toml = std::fs::read_to_string(&cal).unwrap();
    assert!(
        toml.contains("calibrated by `axisym calibrate` from 30 measurements"),
        "{toml}"
    );
    assert!(toml.contains("offset = "));
    let json = std::fs::read_to_string(&report).unwrap();
    for key in [
        "\"before\"",
        "\"after\"",
        "\"parameters\"",
        "\"gauges\"",
        "\"observability\"",
        "\"std_dev\"",
        "\"noise_amplification\"",
    ] {
        assert!(json.contains(key), "{key}");
    }
    assert!(plots.join("residuals.svg").exists() && plots.join("residuals.png").exists());

    // a fixed parameter stays where it was
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&meas),
        "-o",
        s(&cal),
        "--fix",
        "arm2.*",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let fixed = axisym::robot_file::parse(&std::fs::read_to_string(&cal).unwrap()).unwrap();
    let nominal = axisym::presets::spec("tau-quadrilateral").unwrap();
    assert_eq!(fixed.spec().arms[1], nominal.arms[1]);
}

#[test]
fn degrees_are_honoured() {
    let dir = tempfile::tempdir().unwrap();
    let text = measurements(dir.path(), 12);
    let deg: String = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                return format!("{l}\n");
            }
            let v: Vec<&str> = l.split(',').collect();
            let q: Vec<String> = v[..3]
                .iter()
                .map(|x| x.parse::<f64>().unwrap().to_degrees().to_string())
                .collect();
            format!("{},{},{},{}\n", q[0], q[1], q[2], v[3..].join(","))
        })
        .collect();
    let path = dir.path().join("deg.csv");
    std::fs::write(&path, deg).unwrap();
    let cal = dir.path().join("cal.toml");
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&path),
        "-o",
        s(&cal),
        "--degrees",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let after = out
        .lines()
        .find(|l| l.starts_with("TCP error after"))
        .unwrap();
    let rms: f64 = after
        .split("RMS ")
        .nth(1)
        .unwrap()
        .split(' ')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(rms < 1e-8, "{after}");
}

#[test]
fn bad_rows_are_named() {
    let dir = tempfile::tempdir().unwrap();
    let text = measurements(dir.path(), 30);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // line 4: a missing value; line 6: readings no assembly has (the
    // header is line 1)
    let mut v: Vec<String> = lines[3].split(',').map(str::to_string).collect();
    v[4] = String::new();
    lines[3] = v.join(",");
    let mut v: Vec<String> = lines[5].split(',').map(str::to_string).collect();
    v[1] = "3.0".into();
    v[2] = "-3.0".into();
    lines[5] = v.join(",");
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, lines.join("\n") + "\n").unwrap();
    let cal = dir.path().join("cal.toml");
    // skipped, the rest suffices: exit 1, both rows named
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&bad),
        "-o",
        s(&cal),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("skipped row 4: `y` is not a finite number"),
        "{err}"
    );
    assert!(
        err.contains("skipped row 6: the joint readings cannot be assembled"),
        "{err}"
    );
    // strict: exit 2 naming the first
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&bad),
        "-o",
        s(&cal),
        "--strict",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("row 4: `y` is not a finite number"), "{err}");
    // too few
    let few = dir.path().join("few.csv");
    std::fs::write(
        &few,
        text.lines().take(6).collect::<Vec<_>>().join("\n") + "\n",
    )
    .unwrap();
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&few),
        "-o",
        s(&cal),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("at least 8 measurements"), "{err}");
    // a missing column
    let nocol = dir.path().join("nocol.csv");
    std::fs::write(&nocol, "q1,q2,q3,x,y\n0,0,0,1,0\n").unwrap();
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&nocol),
        "-o",
        s(&cal),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("missing column `z`"), "{err}");
    // a TCP far from every configuration near its readings
    let mut far: Vec<String> = text.lines().map(str::to_string).collect();
    let mut v: Vec<String> = far[2].split(',').map(str::to_string).collect();
    v[3] = "25.0".into();
    far[2] = v.join(",");
    let farp = dir.path().join("far.csv");
    std::fs::write(&farp, far.join("\n") + "\n").unwrap();
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&farp),
        "-o",
        s(&cal),
        "--strict",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("row 3: the measured TCP is"), "{err}");
}

/// Issue 22, item 3: one way to count rows, the file's line number (the
/// header is line 1, blank lines count), as every other command: in the
/// warnings, the errors and the report.
#[test]
fn rows_are_named_by_their_line_in_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = measurements(dir.path(), 30);
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    // a blank line after the first measurement: the CSV reader skips it,
    // the line count does not
    lines.insert(2, String::new());
    // line 7 (the 5th measurement): a missing value
    let mut v: Vec<String> = lines[6].split(',').map(str::to_string).collect();
    v[4] = String::new();
    lines[6] = v.join(",");
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, lines.join("\n") + "\n").unwrap();
    let cal = dir.path().join("cal.toml");
    let report = dir.path().join("report.json");
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&bad),
        "-o",
        s(&cal),
        "--report",
        s(&report),
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("warning: skipped row 7: `y` is not a finite number")
            && !err.contains("row 7: row 7"),
        "{err}"
    );
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["skipped"][0]["row"], 7, "{json}");
    let used: Vec<u64> = json["after"]["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    // lines 2, 4, 5, 6, 8, ...: not 3 (blank) nor 7 (skipped)
    assert_eq!(&used[..5], &[2, 4, 5, 6, 8], "{json}");
    assert_eq!(used.len(), 29);
    assert_eq!(*used.last().unwrap(), 32);
    // --strict: the error names the line too
    let (code, _, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&bad),
        "-o",
        s(&cal),
        "--strict",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("row 7: `y` is not a finite number")
            && err.contains("named by their line in the file"),
        "{err}"
    );
}

/// Issue 22, item 4: radians read with `--degrees` skip every row; the
/// error says so, why, and hints at the flag (exit 2).
#[test]
fn radians_with_degrees_says_why() {
    let dir = tempfile::tempdir().unwrap();
    measurements(dir.path(), 30);
    let meas = dir.path().join("measurements.csv");
    let cal = dir.path().join("cal.toml");
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&meas),
        "-o",
        s(&cal),
        "--degrees",
    ]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("0 of 30 rows usable"), "{err}");
    assert!(
        err.contains("30 whose TCP is far") || err.contains("cannot assemble"),
        "{err}"
    );
    assert!(err.contains("drop --degrees"), "{err}");
}

/// The accuracy to expect is printed and in the report; a calibration
/// whose residual is far above the expected noise says it failed (exit 1).
#[test]
fn predicted_accuracy_and_failure_are_reported() {
    let dir = tempfile::tempdir().unwrap();
    measurements(dir.path(), 30);
    let meas = dir.path().join("measurements.csv");
    // 0.2 mm of error on one axis of every other row: no model fits it
    let text = std::fs::read_to_string(&meas).unwrap();
    let noisy: Vec<String> = text
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 || i % 2 == 0 {
                return l.to_string();
            }
            let mut v: Vec<String> = l.split(',').map(str::to_string).collect();
            v[5] = (v[5].parse::<f64>().unwrap() + 2e-4).to_string();
            v.join(",")
        })
        .collect();
    let noisy_path = dir.path().join("noisy.csv");
    std::fs::write(&noisy_path, noisy.join("\n") + "\n").unwrap();
    let cal = dir.path().join("cal.toml");
    let report = dir.path().join("report.json");
    // the exact measurements: ok, and the prediction is in the report
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&meas),
        "-o",
        s(&cal),
        "--report",
        s(&report),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("accuracy to expect on poses not measured"),
        "{out}"
    );
    assert!(out.contains("calibration: ok"), "{out}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let rms = json["predicted"]["rms"].as_f64().unwrap();
    let max = json["predicted"]["max"].as_f64().unwrap();
    assert!(rms > 0.0 && rms <= max, "{json}");
    assert_eq!(json["failed"], false);
    // measurements of the nominal robot itself (the CSV's rounding only):
    // converged at once, ok
    let poses = dir.path().join("poses.csv");
    let exact = dir.path().join("exact.csv");
    let (code, _, err) = run(&[
        "fk",
        "--robot",
        "tau-quadrilateral",
        s(&poses),
        "-o",
        s(&exact),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&exact),
        "-o",
        s(&cal),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(out.contains("calibration: ok"), "{out}");
    // the corrupted ones: written, but failed, with the rows to check
    let (code, out, err) = run(&[
        "calibrate",
        "--robot",
        "tau-quadrilateral",
        s(&noisy_path),
        "-o",
        s(&cal),
        "--report",
        s(&report),
        "--noise",
        "10e-6",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(err.contains("the calibration failed"), "{err}");
    assert!(err.contains("does not fit the measurements"), "{err}");
    assert!(out.contains("calibration: FAILED"), "{out}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(json["failed"], true);
    assert!(!json["failures"].as_array().unwrap().is_empty());
}
