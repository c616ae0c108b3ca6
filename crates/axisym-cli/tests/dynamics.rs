//! End-to-end tests of `axisym dynamics`: the torques of a trajectory file
//! are the library's, with given or finite-difference rates; the summary's
//! figures are those of the samples; `--static` gives the gravity torques;
//! bad input exits 2 naming the file, line and field.
#![allow(clippy::unwrap_used, clippy::float_cmp)] // a failed unwrap is a failed test

mod common;

use common::run;

use axisym::analysis::Configuration;
use axisym::dynamics::Dynamics;

const MASS: &str = "
[drives]
velocity = [3.0, 3.0, 3.0]
torque = [500.0, 500.0, 500.0]

[mass]
arm_inertia = [0.08, 0.05, 0.06]
link_mass = [0.4]
platform_mass = 1.7
platform_com = [0.03, -0.02, 0.05]
platform_inertia_z = 0.02
payload = 0.8
";

/// A robot file: the preset with `extra` appended.
fn robot(dir: &std::path::Path, preset: &str, extra: &str) -> String {
    let text = axisym::robot_file::to_toml(&axisym::presets::spec(preset).unwrap());
    let path = dir.join(format!("{preset}.toml"));
    std::fs::write(&path, format!("{text}\n{extra}")).unwrap();
    path.display().to_string()
}

/// A timed trajectory through home: q(t) = home + A sin(ω t), with its exact
/// rates; rows `t,q1,q2,q3[,qd..,qdd..]`.
fn trajectory(m: &axisym::Manipulator, samples: usize, rates: bool) -> String {
    let h = m.home();
    let j = axisym::analysis::jacobian::ik_jacobian(m, &Configuration::from(h))
        .unwrap()
        .dq_dx;
    // a TCP motion of ±5 cm along x and y mapped into the joints
    let dir: Vec<f64> = (0..3)
        .map(|k| j[(k, 0)] * 0.05 + j[(k, 1)] * 0.04)
        .collect();
    let mut s = String::from(if rates {
        "t,q1,q2,q3,qd1,qd2,qd3,qdd1,qdd2,qdd3\n"
    } else {
        "t,q1,q2,q3\n"
    });
    for i in 0..samples {
        let t = i as f64 * 0.01;
        let w = 3.0;
        let q: Vec<f64> = (0..3).map(|k| h.q[k] + dir[k] * (w * t).sin()).collect();
        s += &format!("{t},{},{},{}", q[0], q[1], q[2]);
        if rates {
            for v in &dir {
                s += &format!(",{}", v * w * (w * t).cos());
            }
            for v in &dir {
                s += &format!(",{}", -v * w * w * (w * t).sin());
            }
        }
        s += "\n";
    }
    s
}

fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

#[test]
fn trajectory_torques_are_the_library_s_and_the_summary_their_figures() {
    let dir = tempfile::tempdir().unwrap();
    let r = robot(dir.path(), "tau-triangular", MASS);
    let m = axisym::robot_file::parse(&std::fs::read_to_string(&r).unwrap()).unwrap();
    let d = Dynamics::new(&m).unwrap();
    let traj = trajectory(&m, 60, true);
    let samples = dir.path().join("samples.csv");
    let plots = dir.path().join("plots");
    let (code, out, err) = run(
        &[
            "dynamics",
            "--robot",
            &r,
            "-",
            "-o",
            samples.to_str().unwrap(),
            "--plot",
            plots.to_str().unwrap(),
        ],
        traj.as_bytes(),
    );
    assert_eq!(code, 0, "{err}");
    let written = std::fs::read_to_string(&samples).unwrap();
    let header = written.lines().next().unwrap();
    assert_eq!(
        header,
        "t,q1,q2,q3,x,y,z,phi,qd1,qd2,qd3,qdd1,qdd2,qdd3,tau1,tau2,tau3,power1,power2,power3,status"
    );
    let rows = rows(&written);
    assert_eq!(rows.len(), 60);
    let mut peak = [0.0_f64; 3];
    for row in &rows {
        assert_eq!(row[20], "ok");
        let c = Configuration {
            q: [num(&row[1]), num(&row[2]), num(&row[3])],
            tcp: [num(&row[4]), num(&row[5]), num(&row[6])],
            phi: num(&row[7]),
        };
        let qd = [num(&row[8]), num(&row[9]), num(&row[10])];
        let qdd = [num(&row[11]), num(&row[12]), num(&row[13])];
        let tau = d.inverse(&m, &c, qd, qdd).unwrap();
        for k in 0..3 {
            assert!((num(&row[14 + k]) - tau[k]).abs() < 1e-9 * (1.0 + tau[k].abs()));
            assert!((num(&row[17 + k]) - tau[k] * qd[k]).abs() < 1e-9 * (1.0 + tau[k].abs()));
            peak[k] = peak[k].max(tau[k].abs());
        }
    }
    let summary: Vec<Vec<String>> = self::rows(&out);
    assert_eq!(
        out.lines().next().unwrap(),
        "drive,peak_torque,rms_torque,peak_speed,peak_power,torque_limit,speed_limit,within_limits"
    );
    for k in 0..3 {
        let s = &summary[k];
        assert!((num(&s[1]) - peak[k]).abs() < 1e-9 * peak[k], "{s:?}");
        let rms = num(&s[2]);
        assert!(rms <= peak[k] && rms > 0.0);
        assert_eq!(s[5], "500");
        assert_eq!(s[7], "yes");
    }
    for f in ["torque-speed.png", "torque-speed.svg"] {
        assert!(
            std::fs::metadata(plots.join(f)).unwrap().len() > 1000,
            "{f}"
        );
    }
    // without the rates: finite differences on the grid, close to the exact
    let bare = trajectory(&m, 60, false);
    let (code, out_fd, err) = run(&["dynamics", "--robot", &r], bare.as_bytes());
    assert_eq!(code, 0, "{err}");
    for (a, b) in self::rows(&out_fd).iter().zip(&summary) {
        let (pa, pb) = (num(&a[1]), num(&b[1]));
        assert!((pa - pb).abs() < 1e-2 * pb, "{pa} vs {pb}");
    }
}

#[test]
fn exceeding_a_limit_or_failing_a_sample_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let tight = MASS.replace(
        "torque = [500.0, 500.0, 500.0]",
        "torque = [1e-3, 500.0, 500.0]",
    );
    let r = robot(dir.path(), "symmetric-parallel", &tight);
    let m = axisym::robot_file::parse(&std::fs::read_to_string(&r).unwrap()).unwrap();
    let (code, out, err) = run(
        &["dynamics", "--robot", &r],
        trajectory(&m, 20, true).as_bytes(),
    );
    assert_eq!(code, 1, "{err}");
    assert!(out.lines().nth(1).unwrap().ends_with(",no"), "{out}");
    assert!(err.contains("limits"), "{err}");
    // an unreachable sample: its row has a status, the rest are summarised
    let r = robot(dir.path(), "symmetric-parallel", MASS);
    let mut traj = trajectory(&m, 20, true);
    traj += "0.5,3,3,3,0,0,0,0,0,0\n";
    let (code, _, err) = run(&["dynamics", "--robot", &r, "-o", "-"], traj.as_bytes());
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("1 of 21 samples failed") && err.contains("line 22"),
        "{err}"
    );
}

#[test]
fn zero_mass_gives_zero_torques() {
    let dir = tempfile::tempdir().unwrap();
    let r = robot(dir.path(), "triangular-411-a", "[mass]\ngravity = 9.81\n");
    let m = axisym::robot_file::parse(&std::fs::read_to_string(&r).unwrap()).unwrap();
    let (code, out, err) = run(
        &["dynamics", "--robot", &r, "-o", "-"],
        trajectory(&m, 10, false).as_bytes(),
    );
    assert_eq!(code, 0, "{err}");
    for row in rows(&out) {
        assert!(row[14..20].iter().all(|v| num(v) == 0.0), "{row:?}");
    }
}

#[test]
fn static_map_holds_the_weight() {
    let dir = tempfile::tempdir().unwrap();
    let r = robot(
        dir.path(),
        "tau-quadrilateral",
        &MASS.replace("500.0", "1e9"),
    );
    let m = axisym::robot_file::parse(&std::fs::read_to_string(&r).unwrap()).unwrap();
    let d = Dynamics::new(&m).unwrap();
    let plots = dir.path().join("plots");
    let (code, out, err) = run(
        &[
            "dynamics",
            "--robot",
            &r,
            "--static",
            "--resolution",
            "12",
            "-o",
            "-",
            "--plot",
            plots.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        out.lines().next().unwrap(),
        "r,z,q1,q2,q3,phi,tau1,tau2,tau3,status"
    );
    let rows = rows(&out);
    assert_eq!(rows.len(), 144);
    let ok: Vec<_> = rows.iter().filter(|r| r[9] == "ok").collect();
    assert!(ok.len() > 20, "{}", ok.len());
    let mut peak = 0.0_f64;
    for row in ok {
        let c = Configuration {
            tcp: [num(&row[0]), 0.0, num(&row[1])],
            q: [num(&row[2]), num(&row[3]), num(&row[4])],
            phi: num(&row[5]),
        };
        let tau = d.inverse(&m, &c, [0.0; 3], [0.0; 3]).unwrap();
        for k in 0..3 {
            assert!((num(&row[6 + k]) - tau[k]).abs() < 1e-9 * (1.0 + tau[k].abs()));
        }
        peak = peak.max(tau[0].abs());
    }
    // the summary (on stderr with -o -): drive 1's peak holding torque
    let line = err.lines().nth(1).unwrap();
    assert!(line.starts_with("1,"), "{err}");
    assert!((num(line.split(',').nth(1).unwrap()) - peak).abs() < 1e-9 * peak);
    for f in ["holding-torque.png", "holding-torque.svg"] {
        assert!(
            std::fs::metadata(plots.join(f)).unwrap().len() > 1000,
            "{f}"
        );
    }
}

#[test]
fn bad_input_exits_2_naming_file_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    // no [mass]
    let (code, _, err) = run(&["dynamics", "--robot", "tau-triangular"], b"t,q1,q2,q3\n");
    assert_eq!(code, 2);
    assert!(err.contains("[mass]"), "{err}");
    // a bad [mass] entry: the robot file's message names the field and line
    for (bad, field) in [
        ("payload = 0.8", "payload = -0.8"),
        ("link_mass = [0.4]", "link_mass = [0.4, 0.4]"),
        ("platform_mass = 1.7", "platform_mass = nan"),
    ] {
        let r = robot(dir.path(), "tau-triangular", &MASS.replace(bad, field));
        let (code, _, err) = run(&["dynamics", "--robot", &r, "--static"], b"");
        assert_eq!(code, 2, "{field}: {err}");
        let name = field.split(' ').next().unwrap();
        assert!(err.contains(name) && err.contains("line"), "{field}: {err}");
    }
    let r = robot(dir.path(), "tau-triangular", MASS);
    let (code, _, err) = run(
        &["dynamics", "--robot", &r, "--payload", "-1", "--static"],
        b"",
    );
    assert_eq!(code, 2);
    assert!(err.contains("--payload"), "{err}");
    // trajectory errors
    let cases: [(&str, &str); 5] = [
        ("t,q1,q2\n0,0,0\n", "missing column `q3`"),
        (
            "t,q1,q2,q3\n0,0,0,0\n0,1,1,1\n0.1,1,1,1\n",
            "line 3, field `t`",
        ),
        ("t,q1,q2,q3\n0,0,x,0\n", "line 2, field `q2`"),
        ("t,q1,q2,q3,qd1\n0,0,0,0,0\n", "all of qd1"),
        ("t,q1,q2,q3\n0,0,0,0\n0.1,0,0,0\n", "at least 3 samples"),
    ];
    for (input, message) in cases {
        let (code, _, err) = run(&["dynamics", "--robot", &r], input.as_bytes());
        assert_eq!(code, 2, "{input}: {err}");
        assert!(
            err.contains(message) && err.contains("<stdin>"),
            "{input}: {err}"
        );
    }
}

#[test]
fn export_writes_the_mujoco_model() {
    let dir = tempfile::tempdir().unwrap();
    let r = robot(dir.path(), "triangular-411-b", MASS);
    let xml = dir.path().join("robot.xml");
    let (code, _, err) = run(
        &["export", "--robot", &r, "--mjcf", xml.to_str().unwrap()],
        b"",
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&xml).unwrap();
    assert!(text.starts_with("<mujoco model=\"triangular-411-b\">"));
    assert!(text.trim_end().ends_with("</mujoco>"));
    assert_eq!(text.matches("<connect ").count(), 6);
    assert_eq!(text.matches("type=\"ball\"").count(), 6);
    assert_eq!(text.matches("<freejoint").count(), 1);
    assert!(text.contains("ctrlrange=\"-500.0 500.0\""), "{text}");
    assert!(text.contains("gravity=\"0 0 -9.81\""));
    // to standard output, and for a robot without [mass]
    let (code, out, _) = run(&["export", "--robot", "tau-parallel", "--mjcf", "-"], b"");
    assert_eq!(code, 0);
    assert_eq!(out.matches("<connect ").count(), 6);
    let (code, _, err) = run(&["export", "--robot", "tau-parallel"], b"");
    assert_eq!(code, 2);
    assert!(err.contains("--mjcf"), "{err}");
}
