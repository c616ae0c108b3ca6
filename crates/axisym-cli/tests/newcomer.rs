//! What a new user hit following the README and the guide (issue 32,
//! "Why" 3), each case by name: the right answer, or a clear error that
//! names its cause (exit 2) and writes nothing.

#![allow(clippy::unwrap_used)]

mod common;

use common::run;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A robot file with a mass model (tau-triangular's geometry).
fn robot_with_mass(dir: &Path) -> std::path::PathBuf {
    let (code, text, _) = run(&["presets", "tau-triangular"], "");
    assert_eq!(code, 0);
    let path = dir.join("mass.toml");
    std::fs::write(
        &path,
        text + "\n[mass]\nlink_mass = [0.4]\nplatform_mass = 1.7\npayload = 0.8\n",
    )
    .unwrap();
    path
}

#[test]
fn dynamics_static_resolution_checked_as_workspace_checks_it() {
    let dir = tempfile::tempdir().unwrap();
    let robot = robot_with_mass(dir.path());
    for (n, says) in [
        ("0", "at least 2"),
        ("1", "at least 2"),
        ("5000", "at most 2000"),
        ("-5", "must be positive"),
    ] {
        let out = dir.path().join(format!("h{n}.csv"));
        let args = [
            "dynamics",
            "--robot",
            s(&robot),
            "--static",
            "--resolution",
            n,
            "-o",
            s(&out),
        ];
        let (code, _, err) = run(&args, "");
        assert_eq!(code, 2, "{n}: {err}");
        assert!(err.contains(says), "{n}: {err}");
        assert!(!out.exists(), "{n}");
        // the same words as workspace's
        let (wcode, _, werr) = run(
            &["workspace", "--robot", "tau-triangular", "--resolution", n],
            "",
        );
        assert_eq!(wcode, 2, "{werr}");
        assert!(werr.contains(says), "{n}: {werr}");
    }
    // a valid one still runs
    let out = dir.path().join("h.csv");
    let (code, _, err) = run(
        &[
            "dynamics",
            "--robot",
            s(&robot),
            "--static",
            "--resolution",
            "8",
            "-o",
            s(&out),
        ],
        "",
    );
    assert!(code == 0 || code == 1, "{err}");
    assert!(out.exists());
}

#[test]
fn waypoint_1e300_is_named_as_itself() {
    let (code, out, err) = run(
        &[
            "trajectory",
            "--robot",
            "tau-triangular",
            "--velocity",
            "2,2,2",
            "--acceleration",
            "10,10,10",
        ],
        "x,y,z\n1.2,0,0\n1e300,0,0\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("waypoint 2") && err.contains("1e300"), "{err}");
    assert!(!err.contains("NaN"), "{err}");
    assert!(out.is_empty());
}

#[test]
fn fk_all_refuses_q1_1e308_as_the_api_does() {
    for all in [true, false] {
        let mut args = vec!["fk", "--robot", "tau-triangular"];
        if all {
            args.push("--all");
        }
        // q1 = 1e308, then home's readings
        let (code, out, err) = run(
            &args,
            "q1,q2,q3\n1e308,0,0\n-1.1658799403322122,1.4172073526193958,1.0855947947404734\n",
        );
        assert_eq!(code, 1, "{err}");
        let rows: Vec<&str> = out.lines().collect();
        assert!(rows[1].ends_with(",invalid"), "{out}");
        assert!(rows.iter().skip(2).all(|r| r.ends_with(",ok")), "{out}");
        assert!(
            err.contains("line 2") && err.contains("`1e308` is out of range"),
            "{err}"
        );
    }
}

#[test]
fn robot_file_offset_1e9_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, text, _) = run(&["presets", "tau-triangular"], "");
    let path = dir.path().join("r.toml");
    std::fs::write(
        &path,
        text.replacen("mode = \"left\"\n", "mode = \"left\"\noffset = 1e9\n", 1),
    )
    .unwrap();
    let (code, _, err) = run(&["fk", "--robot", s(&path)], "q1,q2,q3\n0,0,0\n");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("offset") && err.contains("out of range"),
        "{err}"
    );
}

#[test]
fn arm_inertia_of_two_names_its_field() {
    let dir = tempfile::tempdir().unwrap();
    let (_, text, _) = run(&["presets", "tau-triangular"], "");
    let path = dir.path().join("r.toml");
    std::fs::write(&path, text + "\n[mass]\narm_inertia = [0.1, 0.2]\n").unwrap();
    let (code, _, err) = run(&["fk", "--robot", s(&path)], "q1,q2,q3\n0,0,0\n");
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("mass.arm_inertia: "), "{err}");
    assert!(err.contains("line") && err.contains("column"), "{err}");
}

#[test]
fn wrong_mode_gets_a_hint() {
    let dir = tempfile::tempdir().unwrap();
    let (_, text, _) = run(&["presets", "tau-triangular"], "");
    let path = dir.path().join("r.toml");
    // arm 1 (the coupled arm) is "right"
    std::fs::write(
        &path,
        text.replacen("mode = \"right\"", "mode = \"left\"", 1),
    )
    .unwrap();
    let (code, _, err) = run(&["ik", "--robot", s(&path)], "x,y,z\n1.2,0,0\n");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("hint") && err.contains("arm 1") && err.contains("mode = \"right\""),
        "{err}"
    );
}

#[test]
fn home_yaw_in_degrees_gets_a_hint() {
    let dir = tempfile::tempdir().unwrap();
    let (_, text, _) = run(&["presets", "tau-triangular"], "");
    // home moved off the x axis, its yaw written in degrees
    let (_, ik, _) = run(
        &["ik", "--robot", "tau-triangular"],
        "x,y,z\n1.1,0.2,0.05\n",
    );
    let phi: f64 = ik
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .nth(6)
        .unwrap()
        .parse()
        .unwrap();
    let edited = text
        .replace("tcp = [1.2, 0.0, 0.0]", "tcp = [1.1, 0.2, 0.05]")
        .replace("yaw = 0.0", &format!("yaw = {:.6}", phi.to_degrees()));
    assert_ne!(edited, text);
    let path = dir.path().join("r.toml");
    std::fs::write(&path, edited).unwrap();
    let (code, _, err) = run(&["ik", "--robot", s(&path)], "x,y,z\n1.2,0,0\n");
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("hint") && err.contains("degrees") && err.contains("radians"),
        "{err}"
    );
}

#[test]
fn torque_below_holding_torque_names_the_drive_and_torque() {
    let dir = tempfile::tempdir().unwrap();
    let robot = robot_with_mass(dir.path());
    let out = dir.path().join("t.csv");
    let (code, _, err) = run(
        &[
            "trajectory",
            "--robot",
            s(&robot),
            "--velocity",
            "2,2,2",
            "--acceleration",
            "10,10,10",
            "--torque",
            "0.001,100,100",
            "-o",
            s(&out),
        ],
        "x,y,z\n1.2,0,0\n1.0,0.2,0\n",
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("drive 1") && err.contains("holding torque") && err.contains("N·m"),
        "{err}"
    );
    assert!(!out.exists());
}

#[test]
fn velocity_1e_minus_300_is_named() {
    let (code, _, err) = run(
        &[
            "trajectory",
            "--robot",
            "tau-triangular",
            "--velocity",
            "1e-300,2,2",
            "--acceleration",
            "10,10,10",
        ],
        "x,y,z\n1.2,0,0\n1.0,0.2,0\n",
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("velocity of arm 1") && err.contains("1e-300"),
        "{err}"
    );
}

/// Joint readings and TCPs of a robot built off the drawing, and the
/// nominal file's TCPs (m), for the calibration cases.
fn measurements(dir: &Path, scale: f64) -> std::path::PathBuf {
    let plan = dir.join("plan.csv");
    let (code, _, err) = run(
        &[
            "calibrate",
            "--robot",
            "tau-triangular",
            "--plan",
            "30",
            "--candidates",
            "300",
            "-o",
            s(&plan),
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&plan).unwrap();
    let mut out = String::from("q1,q2,q3,x,y,z\n");
    for line in text.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        out.push_str(&format!(
            "{},{},{},{},{},{}\n",
            v[0],
            v[1],
            v[2],
            v[3] * scale,
            v[4] * scale,
            v[5] * scale
        ));
    }
    let path = dir.join(format!("meas{scale}.csv"));
    std::fs::write(&path, out).unwrap();
    path
}

#[test]
fn calibration_row_prefix_is_not_doubled() {
    let dir = tempfile::tempdir().unwrap();
    let good = measurements(dir.path(), 1.0);
    // every row but three unusable: too few left
    let text = std::fs::read_to_string(&good).unwrap();
    let mut bad = String::new();
    for (k, line) in text.lines().enumerate() {
        if k == 0 || k > 27 {
            bad.push_str(line);
        } else {
            bad.push_str("0,0,0,nan,0,0");
        }
        bad.push('\n');
    }
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, bad).unwrap();
    let cal = dir.path().join("cal.toml");
    let (code, _, err) = run(
        &[
            "calibrate",
            "--robot",
            "tau-triangular",
            s(&path),
            "-o",
            s(&cal),
        ],
        "",
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("row 2:"), "{err}");
    assert!(!err.contains("row 2: row 2"), "{err}");
    assert!(!err.contains("skipped: row"), "{err}");
    assert!(!cal.exists());
}

#[test]
fn calibration_in_millimetres_gets_a_unit_hint() {
    let dir = tempfile::tempdir().unwrap();
    let mm = measurements(dir.path(), 1000.0);
    let cal = dir.path().join("cal.toml");
    for strict in [false, true] {
        let mut args = vec![
            "calibrate",
            "--robot",
            "tau-triangular",
            s(&mm),
            "-o",
            s(&cal),
        ];
        if strict {
            args.push("--strict");
        }
        let (code, _, err) = run(&args, "");
        assert_eq!(code, 2, "{err}");
        assert!(
            err.contains("hint") && err.contains("millimetres") && err.contains("metres"),
            "{err}"
        );
        assert!(!cal.exists());
    }
}

#[test]
fn negative_number_in_a_flag_says_must_be_positive() {
    let dir = tempfile::tempdir().unwrap();
    let good = measurements(dir.path(), 1.0);
    let cal = dir.path().join("cal.toml");
    let base = [
        "calibrate",
        "--robot",
        "tau-triangular",
        s(&good),
        "-o",
        s(&cal),
    ];
    for (flag, value, says) in [
        ("--noise", "-1e-5", "not a positive length"),
        ("--tolerance-angle", "-0.1", "not a positive angle"),
        ("--candidates", "-5", "must be positive"),
    ] {
        let mut args = base.to_vec();
        args.extend([flag, value]);
        let (code, _, err) = run(&args, "");
        assert_eq!(code, 2, "{flag}: {err}");
        assert!(err.contains(says), "{flag}: {err}");
        assert!(!err.contains("unexpected argument"), "{flag}: {err}");
        assert!(!cal.exists());
    }
    for args in [
        &[
            "workspace",
            "--robot",
            "tau-triangular",
            "--column-radius",
            "-1",
        ][..],
        &["verify", "--step", "-0.001"][..],
        &[
            "design",
            "--robot",
            "tau-triangular",
            "--region",
            "0.9:1.5",
            "--max-condition",
            "-5",
            "-o",
            "x.toml",
        ][..],
    ] {
        let (code, _, err) = run(args, "");
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
        assert!(
            err.contains("≥ 0") || err.contains("must be"),
            "{args:?}: {err}"
        );
    }
}

/// Negative limits reach the limit checks (the flags take hyphen values)
/// and are refused by them, exit 2.
#[test]
fn trajectory_negative_jerk_and_period_say_must_be_positive() {
    for extra in [&["--jerk", "-1,600,600"][..], &["--period", "-0.001"][..]] {
        let mut args = vec![
            "trajectory",
            "--robot",
            "tau-triangular",
            "--velocity",
            "2,2,2",
            "--acceleration",
            "10,10,10",
        ];
        args.extend_from_slice(extra);
        let (code, _, err) = run(&args, "x,y,z\n1.2,0,0\n1.0,0.2,0\n");
        assert_eq!(code, 2, "{err}");
        assert!(!err.contains("unexpected argument"), "{err}");
        assert!(err.contains("must be"), "{err}");
    }
}
