//! `axisym verify` and `axisym ik --method` end to end.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::run;

use axisym::ik::Method;

const RADIAL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/radial-sweep.csv"
);

/// The `q1,q2,q3,phi` fields (radians) of every ok row.
fn angles(stdout: &str) -> Vec<[f64; 4]> {
    stdout
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f[7], "ok", "{l}");
            [3, 4, 5, 6].map(|i| f[i].parse::<f64>().unwrap())
        })
        .collect()
}

#[test]
fn verify_reproduces_section_vi_within_the_bound() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plots");
    let (code, stdout, stderr) = run(
        &["verify", "--out", out.to_str().unwrap(), "--step", "0.01"],
        b"",
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("151 poses"), "{stdout}");
    // the yaw spans beside the paper's statement, and its ordering
    assert!(
        stdout.contains("yaw ordering of Fig. 5: as the paper says"),
        "{stdout}"
    );
    for name in ["tau-quadrilateral", "tau-parallel"] {
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(name) && l.contains('°')),
            "{stdout}"
        );
    }
    // one row per manipulator and method, the four differences in degrees
    let rows: Vec<Vec<&str>> = stdout
        .lines()
        .map(|l| l.split_whitespace().collect::<Vec<_>>())
        .filter(|f| f.len() >= 7 && f[1].parse::<Method>().is_ok())
        .collect();
    assert_eq!(rows.len(), 9, "{stdout}");
    for preset in [
        "symmetric-parallel",
        "symmetric-quadrilateral",
        "tau-triangular",
    ] {
        assert_eq!(
            rows.iter().filter(|r| r[0] == preset).count(),
            3,
            "{stdout}"
        );
    }
    for method in ["parallel", "tcp-at-joint", "triangular"] {
        assert_eq!(rows.iter().filter(|r| r[1] == method).count(), 1);
    }
    for r in &rows {
        for d in &r[2..6] {
            let d: f64 = d.parse().unwrap();
            assert!((0.0..=1e-9).contains(&d), "{r:?}");
        }
        assert_eq!(r[6], "0", "no pose failed: {r:?}");
    }
    assert!(stdout.contains("every difference below the bound"));
    for figure in [
        "fig5a-symmetric-parallel",
        "fig5b-symmetric-quadrilateral",
        "fig5c-tau-triangular",
    ] {
        let png = std::fs::read(out.join(format!("{figure}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{figure}");
        let svg = std::fs::read_to_string(out.join(format!("{figure}.svg"))).unwrap();
        assert!(svg.starts_with("<svg"), "{figure}");
        for text in ["x (m)", "Angles (deg.)", "φ", "q3"] {
            assert!(svg.contains(text), "{figure}: {text}");
        }
        // four curves, one point per pose each
        assert!(svg.matches("<polyline").count() >= 4, "{figure}");
    }
}

#[test]
fn verify_rejects_a_bad_step() {
    let (code, _, stderr) = run(&["verify", "--out", "/nonexistent/x", "--step", "0"], b"");
    assert_eq!(code, 2);
    assert!(stderr.contains("--step"), "{stderr}");
}

/// Every method that applies to a preset agrees with semi-numerical on the
/// radial sweep through the command line, to 1e-9 degrees.
#[test]
fn ik_every_method_agrees_with_semi_numerical() {
    let cases = [
        ("tau-triangular", "triangular"),
        ("symmetric-parallel", "parallel"),
        ("tau-parallel", "parallel"),
        ("symmetric-quadrilateral", "tcp-at-joint"),
        ("triangular-411-b", "triangular"),
        ("tau-quadrilateral", "numerical"),
        ("tau-quadrilateral", "polynomial"),
        ("symmetric-parallel", "auto"),
    ];
    for (robot, method) in cases {
        let (code, semi, err) = run(
            &["ik", "-r", robot, "--method", "semi-numerical", RADIAL],
            b"",
        );
        assert_eq!(code, 0, "{err}");
        let (code, other, err) = run(&["ik", "-r", robot, "--method", method, RADIAL], b"");
        assert_eq!(code, 0, "{robot} {method}: {err}");
        let (a, b) = (angles(&semi), angles(&other));
        assert_eq!(a.len(), b.len());
        assert!(a.len() > 100);
        for (x, y) in a.iter().zip(&b) {
            for (u, v) in x.iter().zip(y) {
                assert!(
                    (u - v).abs().to_degrees() <= 1e-9,
                    "{robot} {method}: {u} vs {v}"
                );
            }
        }
    }
}

#[test]
fn ik_method_that_does_not_apply_exits_2_before_reading() {
    // malformed CSV on stdin: the method's error comes first
    let (code, stdout, stderr) = run(
        &["ik", "-r", "tau-triangular", "--method", "parallel"],
        b"not,a\n\"csv",
    );
    assert_eq!(code, 2);
    assert!(stdout.is_empty(), "{stdout}");
    assert!(
        stderr.contains("the parallel method does not apply"),
        "{stderr}"
    );
    assert!(stderr.contains("not parallel"), "{stderr}");
    let (code, _, stderr) = run(
        &[
            "ik",
            "-r",
            "symmetric-parallel",
            "--method",
            "tcp-at-joint",
            RADIAL,
        ],
        b"",
    );
    assert_eq!(code, 2);
    assert!(stderr.contains("horizontal position"), "{stderr}");
    let (code, _, stderr) = run(
        &[
            "ik",
            "-r",
            "tau-quadrilateral",
            "--method",
            "triangular",
            RADIAL,
        ],
        b"",
    );
    assert_eq!(code, 2);
    assert!(stderr.contains("apart horizontally"), "{stderr}");
}

#[test]
fn ik_method_help_lists_every_method() {
    let (code, stdout, _) = run(&["ik", "--help"], b"");
    assert_eq!(code, 0);
    for method in Method::ALL {
        assert!(stdout.contains(method.name()), "{}", method.name());
    }
    let (code, _, stderr) = run(&["ik", "-r", "tau-triangular", "--method", "magic"], b"");
    assert_eq!(code, 2);
    assert!(stderr.contains("unknown method `magic`"), "{stderr}");
}
