//! `axisym linuxcnc config` and `post`: the configuration's limits, the
//! post-processed feeds against the joints' limits (by finite differences
//! of the IK, independent of the controller's derivatives), refusals, and
//! bad input (exit 2, nothing written).
#![allow(clippy::unwrap_used, clippy::expect_used)] // a failed unwrap is a failed test

mod common;

use axisym::motion::gcode;
use axisym::Manipulator;
use common::run;
use std::path::{Path, PathBuf};

/// Drives for the tau-triangular preset: 11.5 deg/s, 57 deg/s², ranges
/// about home (q = -66.8, 81.2, 62.2 deg).
const DRIVES: &str = "\n[drives]\nvelocity = [0.2, 0.2, 0.2]\nacceleration = [1.0, 1.0, 1.0]\nposition = [[-2.6, 0.5], [-0.2, 2.9], [-0.4, 2.8]]\n";

const VOLUME: &str = "0.98,-0.22,-0.11,1.42,0.22,0.11";

const PROGRAM: &str = "(a square, an arc, a rapid)\nG21 G90 G17 G94 G64 P0.01\nS1000 M3\nG1 F30000 X1350 Y0 Z0\nG1 X1350 Y150 Z40 (up)\nG4 P0.5\nG61\nG2 X1200 Y150 I-75 J0\nG64 P0.01\nG0 X1200 Y0 Z0\nT1 M6\nM5\nM2\n";

fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "axisym-linuxcnc-test-{}-{name}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The preset with [drives], written to `dir/robot-in.toml`.
fn robot_file(dir: &Path) -> PathBuf {
    let (code, text, _) = run(&["presets", "tau-triangular"], "");
    assert_eq!(code, 0);
    let path = dir.join("robot-in.toml");
    std::fs::write(&path, text + DRIVES).unwrap();
    path
}

fn config(dir: &Path, extra: &[&str]) -> PathBuf {
    let robot = robot_file(dir);
    let out = dir.join("config");
    let mut args = vec![
        "linuxcnc",
        "config",
        "--robot",
        robot.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (code, _, err) = run(&args, "");
    assert_eq!(code, 0, "{err}");
    out.join("tau-triangular.ini")
}

/// `axisym linuxcnc post --config CONFIG INPUT -o OUTPUT EXTRA...`.
fn post(config: &Path, input: &Path, output: &Path, extra: &[&str]) -> (i32, String, String) {
    let mut args = vec![
        "linuxcnc",
        "post",
        "--config",
        config.to_str().unwrap(),
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    run(&args, "")
}

/// `text` with the `key = ...` line of `[section]` replaced by `line`, or
/// removed without one.
fn with_line(text: &str, section: &str, key: &str, line: Option<&str>) -> String {
    let at = text.find(&format!("[{section}]")).unwrap();
    let start = text[at..].find(&format!("\n{key} = ")).unwrap() + at + 1;
    let end = text[start..].find('\n').unwrap() + start + 1;
    match line {
        Some(l) => format!("{}{l}\n{}", &text[..start], &text[end..]),
        None => format!("{}{}", &text[..start], &text[end..]),
    }
}

/// `[section] key` of an INI, as a number.
fn value(ini: &str, section: &str, key: &str) -> f64 {
    let mut inside = false;
    for line in ini.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            inside = line == format!("[{section}]");
        } else if inside {
            if let Some((k, v)) = line.split_once('=') {
                if k.trim() == key {
                    return v.trim().parse().unwrap();
                }
            }
        }
    }
    panic!("no [{section}] {key}");
}

/// The preset with the drives, as the library builds it.
fn manipulator() -> Manipulator {
    let mut spec = axisym::presets::spec("tau-triangular").unwrap();
    spec.drives.velocity = Some([0.2; 3]);
    spec.drives.acceleration = Some([1.0; 3]);
    spec.drives.position = Some([[-2.6, 0.5], [-0.2, 2.9], [-0.4, 2.8]]);
    Manipulator::new(spec).unwrap()
}

fn ik(m: &Manipulator, p: [f64; 3]) -> [f64; 3] {
    axisym::ik::solve_with(
        m,
        p,
        axisym::ik::Method::Auto,
        axisym::ik::YawSeed::Reference,
    )
    .unwrap()
    .q
}

/// `J = ∂q/∂p` (rows per arm) and `∂²q_k/∂p²` along `u` by central
/// differences of the IK.
fn differences(m: &Manipulator, p: [f64; 3], u: [f64; 3]) -> ([[f64; 3]; 3], [f64; 3]) {
    let h = 1e-5;
    let at = |s: f64, d: [f64; 3]| ik(m, [0, 1, 2].map(|i| p[i] + s * d[i]));
    let mut j = [[0.0; 3]; 3];
    for axis in 0..3 {
        let mut d = [0.0; 3];
        d[axis] = 1.0;
        let (a, b) = (at(h, d), at(-h, d));
        for k in 0..3 {
            j[k][axis] = (a[k] - b[k]) / (2.0 * h);
        }
    }
    let h2 = 1e-4;
    let (a, c, b) = (at(h2, u), ik(m, p), at(-h2, u));
    let second = [0, 1, 2].map(|k| (a[k] - 2.0 * c[k] + b[k]) / (h2 * h2));
    (j, second)
}

#[test]
fn the_configuration_holds_the_drives_and_keeps_the_joints_within_them_for_any_program() {
    let dir = folder("any");
    let ini_path = config(&dir, &["--volume", VOLUME, "--any-program"]);
    let ini = std::fs::read_to_string(&ini_path).unwrap();
    for text in [
        "[EMCIO]\n",
        "EMCIO = io",
        "MAX_FEED_OVERRIDE = 1.0",
        "[AXISYM]",
        "units=mm",
    ] {
        assert!(ini.contains(text), "no `{text}` in the INI");
    }
    let robot = dir.join("config/robot.toml");
    assert!(ini.contains(&format!("robot={}", robot.display())));
    assert!(
        robot.is_file()
            && dir.join("config/tau-triangular.hal").is_file()
            && dir.join("config/tau-triangular.tbl").is_file()
    );
    let m = manipulator();
    for k in 0..3 {
        let s = format!("JOINT_{k}");
        assert!((value(&ini, &s, "MAX_VELOCITY") - 0.2f64.to_degrees()).abs() < 1e-6);
        assert!((value(&ini, &s, "MAX_ACCELERATION") - 1.0f64.to_degrees()).abs() < 1e-6);
        let range = m.spec().drives.position.unwrap()[k];
        assert!((value(&ini, &s, "MIN_LIMIT") - range[0].to_degrees()).abs() < 1e-6);
        assert!((value(&ini, &s, "MAX_LIMIT") - range[1].to_degrees()).abs() < 1e-6);
        assert!((value(&ini, &s, "HOME") - m.home().q[k].to_degrees()).abs() < 1e-6);
    }
    let v = value(&ini, "TRAJ", "MAX_LINEAR_VELOCITY") * 1e-3;
    let a = value(&ini, "AXIS_X", "MAX_ACCELERATION") * 1e-3;
    let reserve = value(&ini, "AXISYM", "RESERVE");
    let bounds: Vec<f64> = VOLUME.split(',').map(|s| s.parse().unwrap()).collect();
    for (k, axis) in ["AXIS_X", "AXIS_Y", "AXIS_Z"].iter().enumerate() {
        assert!((value(&ini, axis, "MIN_LIMIT") * 1e-3 - bounds[k]).abs() < 1e-9);
        assert!((value(&ini, axis, "MAX_LIMIT") * 1e-3 - bounds[k + 3]).abs() < 1e-9);
        assert!((value(&ini, axis, "MAX_ACCELERATION") * 1e-3 - a).abs() < 1e-9 * a);
    }
    assert!(
        (value(&ini, "TRAJ", "MAX_LINEAR_ACCELERATION") * 1e-3 - 3f64.sqrt() * a).abs() < 1e-8 * a
    );
    // anywhere in the volume, in any direction, at V and with every axis at
    // a: every joint within its velocity limit, J p̈ within (1 - reserve)
    // of its acceleration and ṗᵀHṗ within the reserve (a 9x9x5 grid between the
    // config's 13x13x7 and 26 directions)
    let mut worst_v = 0.0_f64;
    let mut worst_a = 0.0_f64;
    for i in 0..9 {
        for j in 0..9 {
            for l in 0..5 {
                let f = |n: usize, t: usize| (t as f64 + 0.5) / n as f64;
                let p = [
                    bounds[0] + f(9, i) * (bounds[3] - bounds[0]),
                    bounds[1] + f(9, j) * (bounds[4] - bounds[1]),
                    bounds[2] + f(5, l) * (bounds[5] - bounds[2]),
                ];
                for d in directions() {
                    let (jac, second) = differences(&m, p, d);
                    for k in 0..3 {
                        let rate = (0..3).map(|c| jac[k][c] * d[c]).sum::<f64>().abs();
                        let row = (0..3).map(|c| jac[k][c].abs()).sum::<f64>();
                        worst_v = worst_v.max(rate * v / 0.2);
                        worst_a = worst_a.max(
                            (row * a / (1.0 - reserve)).max(second[k].abs() * v * v / reserve)
                                / 1.0,
                        );
                    }
                }
            }
        }
    }
    assert!(
        worst_v <= 1.0 && worst_v > 0.5,
        "peak joint speed {worst_v} of its limit"
    );
    assert!(
        worst_a <= 1.0 && worst_a > 0.5,
        "peak acceleration share {worst_a}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

fn directions() -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                if (x, y, z) != (0, 0, 0) {
                    let n = ((x * x + y * y + z * z) as f64).sqrt();
                    out.push([x as f64 / n, y as f64 / n, z as f64 / n]);
                }
            }
        }
    }
    out
}

#[test]
fn posted_feeds_keep_every_joint_within_its_limits_and_other_words_pass_through() {
    let dir = folder("post");
    let ini = config(&dir, &["--volume", VOLUME]);
    let ini_text = std::fs::read_to_string(&ini).unwrap();
    let a = value(&ini_text, "AXIS_X", "MAX_ACCELERATION") * 1e-3;
    let input = dir.join("in.ngc");
    std::fs::write(&input, PROGRAM).unwrap();
    let output = dir.join("out.ngc");
    let report = dir.join("report.json");
    let report_arg = report.to_str().unwrap();
    let (code, out, err) = post(&ini, &input, &output, &["--report", report_arg]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("| 4 | G1 | 30000.0 |"), "{out}");
    let posted = std::fs::read_to_string(&output).unwrap();
    for words in [
        "(a square, an arc, a rapid)",
        "S1000 M3",
        "(up)",
        "G4 P0.5",
        "G61",
        "G64 P0.01",
        "T1 M6",
        "M5",
        "M2",
    ] {
        assert!(posted.contains(words), "`{words}` lost:\n{posted}");
    }
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert!(json["estimated_seconds"].as_f64().unwrap() > 0.0);
    let first = &json["lines"][0];
    assert_eq!(first["line"], 4);
    assert!(first["allowed_feed"].as_f64().unwrap() < 0.5);
    assert_eq!(first["limited_by"]["limit"], "velocity");
    // the posted program, read again: along every move, at its feed, each
    // joint's rate and acceleration bound within the limits
    let m = manipulator();
    let program = gcode::read(&posted, m.home().tcp, [0.0; 3]).unwrap();
    let original = gcode::read(PROGRAM, m.home().tcp, [0.0; 3]).unwrap();
    assert!(
        program.moves.len() > original.moves.len(),
        "no move was split"
    );
    let ends = |p: &gcode::Program| p.moves.last().unwrap().end;
    let (got, want) = (ends(&program), ends(&original));
    assert!(
        (0..3).all(|k| (got[k] - want[k]).abs() < 1e-6),
        "{got:?} {want:?}"
    );
    let mut worst = 0.0_f64;
    for mv in &program.moves {
        let feed = mv
            .feed
            .unwrap_or_else(|| value(&ini_text, "TRAJ", "MAX_LINEAR_VELOCITY") * 1e-3);
        for s in 0..=20 {
            let t = s as f64 / 20.0;
            let p = mv.point_at(t);
            let u = mv.tangent_at(t);
            let (jac, second) = differences(&m, p, u);
            for k in 0..3 {
                let rate = (0..3).map(|c| jac[k][c] * u[c]).sum::<f64>().abs() * feed;
                let row = (0..3).map(|c| jac[k][c].abs()).sum::<f64>();
                worst = worst
                    .max(rate / 0.2)
                    .max((row * a + second[k].abs() * feed * feed) / 1.0);
            }
        }
    }
    assert!(
        worst <= 1.0 + 1e-3 && worst > 0.8,
        "peak share of a joint's limit {worst}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_arc_past_a_joints_range_is_refused_naming_its_line_and_nothing_is_written() {
    let dir = folder("range");
    let ini = config(&dir, &["--volume", VOLUME]);
    let text = with_line(
        &std::fs::read_to_string(&ini).unwrap(),
        "JOINT_0",
        "MAX_LIMIT",
        Some("MAX_LIMIT = -61.0"),
    );
    assert!((value(&text, "JOINT_0", "MAX_LIMIT") + 61.0).abs() < 1e-12);
    std::fs::write(&ini, text).unwrap();
    let input = dir.join("in.ngc");
    std::fs::write(
        &input,
        "G21 G90 G17 G94\nG1 F6000 X1350 Y-50 Z0\nG3 X1050 Y-50 I-150 J0\nM2\n",
    )
    .unwrap();
    let output = dir.join("out.ngc");
    let (code, _, err) = post(&ini, &input, &output, &[]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("line 3") && err.contains("arm 1"), "{err}");
    assert!(!output.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_is_refused_with_exit_2_and_nothing_written() {
    let dir = folder("bad");
    // a folder that is not axisym's
    let robot = robot_file(&dir);
    let theirs = dir.join("theirs");
    std::fs::create_dir_all(&theirs).unwrap();
    std::fs::write(theirs.join("machine.ini"), "[EMC]\n").unwrap();
    let (code, _, err) = run(
        &[
            "linuxcnc",
            "config",
            "--robot",
            robot.to_str().unwrap(),
            "-o",
            theirs.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("not empty") && err.contains("[AXISYM]"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(&theirs).unwrap().count(), 1);
    // a robot without [drives]
    let bare = dir.join("bare");
    let (code, _, err) = run(
        &[
            "linuxcnc",
            "config",
            "--robot",
            "tau-triangular",
            "-o",
            bare.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("[drives] has no velocity, acceleration, position"),
        "{err}"
    );
    assert!(!bare.exists());
    // a volume the robot does not reach
    let far = dir.join("far");
    let (code, _, err) = run(
        &[
            "linuxcnc",
            "config",
            "--robot",
            robot.to_str().unwrap(),
            "-o",
            far.to_str().unwrap(),
            "--volume",
            "2.5,-0.1,-0.1,2.9,0.1,0.1",
        ],
        "",
    );
    assert_eq!(code, 2, "{err}");
    assert!(!far.exists());
    // an INI without a joint's limit
    let ini = config(&dir, &["--volume", VOLUME]);
    let text = std::fs::read_to_string(&ini).unwrap();
    let without = dir.join("without.ini");
    std::fs::write(&without, with_line(&text, "JOINT_1", "MAX_VELOCITY", None)).unwrap();
    let input = dir.join("in.ngc");
    std::fs::write(&input, PROGRAM).unwrap();
    let output = dir.join("out.ngc");
    let (code, _, err) = post(&without, &input, &output, &[]);
    assert_eq!(code, 2);
    assert!(err.contains("[JOINT_1] has no MAX_VELOCITY"), "{err}");
    // an INI that is not axisym's
    let foreign = dir.join("foreign.ini");
    std::fs::write(&foreign, "[EMC]\nVERSION = 1.1\n").unwrap();
    let (code, _, err) = post(&foreign, &input, &output, &[]);
    assert_eq!(code, 2);
    assert!(
        err.contains("not a configuration from `axisym linuxcnc config`"),
        "{err}"
    );
    // G-code it cannot honour: cutter compensation, a work offset
    for (program, word) in [
        ("G21\nG41 D1\nG1 F600 X1300\n", "G41"),
        ("G21\nG92 X0\nG1 F600 X1300\n", "G92"),
    ] {
        std::fs::write(&input, program).unwrap();
        let (code, _, err) = post(&ini, &input, &output, &[]);
        assert_eq!(code, 2, "{err}");
        assert!(err.contains("line 2") && err.contains(word), "{err}");
    }
    // a move out of the configuration's work volume (its axis limits)
    std::fs::write(&input, "G21\nG1 F600 X1300\nG1 X1500\n").unwrap();
    let (code, _, err) = post(&ini, &input, &output, &[]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("line 3") && err.contains("work volume"),
        "{err}"
    );
    assert!(!output.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn hardware_writes_a_template_whose_drive_pins_are_placeholders() {
    let dir = folder("hardware");
    let ini = config(&dir, &["--volume", VOLUME, "--hardware"]);
    let hal = std::fs::read_to_string(dir.join("config/tau-triangular.hal")).unwrap();
    for k in 0..3 {
        assert!(
            hal.contains(&format!(
                "joint.{k}.motor-pos-cmd => DRIVE-{k}-POSITION-COMMAND"
            )),
            "{hal}"
        );
        assert!(
            hal.contains(&format!(
                "DRIVE-{k}-POSITION-FEEDBACK => joint.{k}.motor-pos-fb"
            )),
            "{hal}"
        );
        // no simulated loop-back
        assert!(!hal.contains(&format!(
            "joint.{k}.motor-pos-cmd => joint.{k}.motor-pos-fb"
        )));
    }
    assert!(hal.contains("=> iocontrol.0.emc-enable-in") && hal.contains("DRIVE-ESTOP-OK"));
    let text = std::fs::read_to_string(&ini).unwrap();
    assert!(
        !text.contains("NO_FORCE_HOMING"),
        "a real machine homes before it runs"
    );
    assert!(text.contains("EMCIO = io") && text.contains("[AXISYM]"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_posted_program_to_a_pipe_is_written_in_place_not_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let dir = folder("post-fifo");
    let ini = config(&dir, &["--volume", VOLUME]);
    let input = dir.join("in.ngc");
    std::fs::write(&input, PROGRAM).unwrap();
    let fifo = dir.join("out.fifo");
    let _ = std::fs::remove_file(&fifo);
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, _, err) = post(&ini, &input, &fifo, &[]);
    assert_eq!(code, 0, "{err}");
    let posted = reader.join().unwrap();
    assert!(posted.contains("S1000 M3"), "{posted}");
    assert!(std::fs::metadata(&fifo).unwrap().file_type().is_fifo());
}
