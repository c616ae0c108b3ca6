//! `axisym design` end to end. The results are checked by solving the
//! written robot file with the IK, not by reading the optimiser's numbers.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;
use axisym::{analysis, ik::PathIk, presets, robot_file, Manipulator};

const BIN: &str = env!("CARGO_BIN_EXE_axisym");

/// Few evaluations on a coarse sweep (41 poses): the tests stay quick in a
/// debug build. The result is then checked on the full 151-pose sweep.
const EVALUATIONS: &str = "80";

/// Runs the command; returns (exit code, stdout, stderr).
fn run(args: &[&str], threads: Option<&str>) -> (i32, String, String) {
    let mut cmd = Command::new(BIN);
    cmd.args(args);
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n);
    }
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Solves the sweep r = 0.6..1.9 m (151 poses) along the path: the yaw span
/// (deg) and the worst condition number; panics on a pose not solved.
fn sweep(m: &Manipulator) -> (f64, f64) {
    let mut ik = PathIk::new(m);
    let (mut lo, mut hi, mut worst) = (f64::INFINITY, f64::NEG_INFINITY, 0.0_f64);
    let mut previous: Option<f64> = None;
    for i in 0..=150 {
        let tcp = [0.6 + 1.3 * i as f64 / 150.0, 0.0, 0.0];
        let sol = ik
            .solve(tcp)
            .unwrap_or_else(|e| panic!("{} at {tcp:?}: {e}", m.name()));
        assert!(m.max_closure_error(sol.q, tcp, sol.phi) < 1e-10);
        let phi = previous.map_or(sol.phi, |p| p + axisym::arm::wrap(sol.phi - p));
        previous = Some(phi);
        lo = lo.min(phi);
        hi = hi.max(phi);
        let a =
            analysis::analyze_configuration(m, &analysis::Configuration::new(tcp, sol)).unwrap();
        worst = worst.max(a.conditioning.condition);
    }
    ((hi - lo).to_degrees(), worst)
}

#[test]
fn design_reduces_the_yaw_span_of_every_kind_of_preset() {
    let dir = tempfile::tempdir().unwrap();
    for name in [
        "symmetric-parallel",
        "tau-parallel",
        "symmetric-quadrilateral",
        "tau-triangular",
        "triangular-411-a",
    ] {
        let out = dir.path().join(format!("{name}.toml"));
        let out_s = out.to_str().unwrap();
        let (code, stdout, stderr) = run(
            &[
                "design",
                "--robot",
                name,
                "--region",
                "0.6:1.9",
                "--evaluations",
                EVALUATIONS,
                "--samples",
                "41",
                "-o",
                out_s,
            ],
            None,
        );
        assert_eq!(code, 0, "{name}: {stdout}{stderr}");
        for row in [
            "yaw span (deg)",
            "yaw RMS (deg)",
            "worst condition number",
            "GCI",
            "reachable fraction",
            "constraints",
        ] {
            assert!(stdout.contains(row), "{name}: {row} missing in\n{stdout}");
        }
        let text = std::fs::read_to_string(&out).unwrap();
        let designed = robot_file::parse(&text).unwrap();
        assert_eq!(designed.name(), format!("{name}-designed"));
        assert!(designed.spec().description.contains("axisym design"));
        assert!(designed.spec().description.contains(name));
        let start = presets::get(name).unwrap();
        assert_eq!(
            designed.structure().clustering(),
            start.structure().clustering()
        );
        let (span0, _) = sweep(&start);
        let (span1, worst1) = sweep(&designed);
        // symmetric-quadrilateral is already designed for a small span
        // (0.6° here), the others start at 18–98°
        let factor = if span0 > 5.0 { 0.5 } else { 0.8 };
        assert!(
            span1 < factor * span0,
            "{name}: span {span0:.2}° → {span1:.2}°"
        );
        assert!(worst1 <= 100.0, "{name}: condition {worst1}");
    }
}

#[test]
fn kept_property_keeps_its_method_and_plots_are_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("q.toml");
    let plots = dir.path().join("plots");
    let (code, stdout, stderr) = run(
        &[
            "design",
            "--robot",
            "symmetric-quadrilateral",
            "--region",
            "0.6:1.9",
            "--keep",
            "tcp-at-joint",
            "--evaluations",
            "40",
            "--samples",
            "21",
            "--plot",
            plots.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert!(stdout.contains("keeps tcp-at-joint"), "{stdout}");
    let m = robot_file::parse(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(m
        .applicability()
        .applies(axisym::ik::Method::TcpAtJoint)
        .is_ok());
    for stem in [
        "symmetric-quadrilateral-design-yaw",
        "symmetric-quadrilateral-design-layout",
    ] {
        for ext in ["png", "svg"] {
            let p = plots.join(format!("{stem}.{ext}"));
            assert!(
                std::fs::metadata(&p).unwrap().len() > 1000,
                "{}",
                p.display()
            );
        }
    }
}

#[test]
fn same_seed_same_bytes_whatever_the_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (threads, seed) in [("1", "5"), ("2", "5"), ("2", "6")] {
        let out = dir.path().join(format!("{threads}-{seed}.toml"));
        let (code, stdout, stderr) = run(
            &[
                "design",
                "--robot",
                "tau-quadrilateral",
                "--region",
                "0.6:1.9",
                "--evaluations",
                "120",
                "--starts",
                "4",
                "--samples",
                "21",
                "--seed",
                seed,
                "-o",
                out.to_str().unwrap(),
            ],
            Some(threads),
        );
        assert_eq!(code, 0, "{stdout}{stderr}");
        files.push(std::fs::read(&out).unwrap());
    }
    assert_eq!(files[0], files[1], "one thread and two threads differ");
    assert_ne!(files[1], files[2], "the seed changes nothing");
}

#[test]
fn bad_input_exits_2_with_a_clear_message() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.toml");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 7] = [
        (&["--region", "0.6:9.0"], "outside the reach"),
        (&["--region", "1.9:0.6"], "is empty"),
        (&["--region", "1.0:1.0"], "is empty"),
        (
            &["--region", "0.6:1.9", "--free", "a33"],
            "no parameter `a33` on this 2/2/2 manipulator",
        ),
        (
            &["--region", "0.6:1.9", "--free", "a31=1.5:2.0"],
            "exclude the start value",
        ),
        (&["--region", "0.6:1.9", "--evaluations", "0"], "at least 1"),
        (
            &["--region", "0.6:1.9", "--keep", "triangular"],
            "cannot keep `triangular`",
        ),
    ];
    for (extra, message) in cases {
        let mut args = vec!["design", "--robot", "symmetric-parallel", "-o", out];
        args.extend_from_slice(extra);
        let (code, stdout, stderr) = run(&args, None);
        assert_eq!(code, 2, "{extra:?}: {stdout}{stderr}");
        assert!(stderr.contains(message), "{extra:?}: {stderr}");
    }
}

#[test]
fn unmeetable_constraints_exit_1_with_the_best_candidate_and_what_it_violates() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.toml");
    let (code, stdout, stderr) = run(
        &[
            "design",
            "--robot",
            "tau-triangular",
            "--region",
            "0.6:1.9",
            "--max-condition",
            "2",
            "--evaluations",
            "30",
            "--samples",
            "21",
            "-o",
            out.to_str().unwrap(),
        ],
        None,
    );
    assert_eq!(code, 1, "{stdout}{stderr}");
    assert!(stdout.contains("VIOLATED"), "{stdout}");
    assert!(
        stderr.contains("no candidate meets the constraints"),
        "{stderr}"
    );
    assert!(stderr.contains("above the maximum 2"), "{stderr}");
    assert!(robot_file::parse(&std::fs::read_to_string(&out).unwrap()).is_ok());
}
