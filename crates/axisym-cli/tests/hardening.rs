//! Issue 22 ("Hardening"), the command line's cases, one test each by name:
//! every input bounded, one error style, cells named by line and column,
//! columns passed through, headers in any case; and hostile inputs to every
//! command, the motion and dynamics ones included.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::run;

#[test]
fn workspace_resolution_100000_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let (code, stdout, err) = run(
        &[
            "workspace",
            "--robot",
            "tau-triangular",
            "--resolution",
            "100000",
            "--out",
            out,
        ],
        "",
    );
    assert_eq!(code, 2, "{err}");
    assert!(stdout.is_empty());
    assert!(
        err.starts_with("error: invalid value '100000' for '--resolution <N>'"),
        "{err}"
    );
    assert!(err.contains("at most 2000 cells per side"), "{err}");
    assert!(err.contains("960 GB"), "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn resolution_0_is_refused() {
    for n in ["0", "1", "-3", "many"] {
        let (code, _, err) = run(
            &[
                "workspace",
                "--robot",
                "tau-triangular",
                &format!("--resolution={n}"),
                "--out",
                "/nonexistent",
            ],
            "",
        );
        assert_eq!(code, 2, "{n}: {err}");
        assert!(err.starts_with("error: invalid value"), "{n}: {err}");
    }
    let (_, _, err) = run(
        &[
            "workspace",
            "--robot",
            "tau-triangular",
            "--resolution",
            "0",
        ],
        "",
    );
    assert!(err.contains("at least 2 cells per side"), "{err}");
}

#[test]
fn other_sizes_and_counts_are_bounded() {
    let design = |extra: &[&str]| {
        let mut args = vec![
            "design",
            "--robot",
            "tau-triangular",
            "--region",
            "0.6:1.9",
            "-o",
            "/nonexistent/x.toml",
        ];
        args.extend_from_slice(extra);
        run(&args, "")
    };
    for extra in [
        &["--evaluations", "0"][..],
        &["--evaluations", "100000000000"],
        &["--samples", "1"],
        &["--samples", "100000000"],
        &["--rows", "0"],
        &["--starts", "0"],
    ] {
        let (code, _, err) = design(extra);
        assert_eq!(code, 2, "{extra:?}: {err}");
        assert!(err.starts_with("error: invalid value"), "{extra:?}: {err}");
    }
    let (code, _, err) = run(
        &[
            "design",
            "--robot",
            "tau-triangular",
            "--region",
            "0.6:1.9,-0.2:0.2",
            "--samples",
            "100000",
            "--rows",
            "10000",
            "-o",
            "/nonexistent/x.toml",
        ],
        "",
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("at most 1000000 poses in a box region"),
        "{err}"
    );
    let (code, _, err) = run(&["verify", "--step", "1e-12", "--out", "/nonexistent"], "");
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: --step must be a length in [1e-6, 1.5] m"),
        "{err}"
    );
    let (code, _, err) = run(
        &["calibrate", "--robot", "tau-triangular", "--plan", "0"],
        "",
    );
    assert_eq!(code, 2);
    assert!(
        err.starts_with("error: invalid value '0' for '--plan <N>'"),
        "{err}"
    );
}

#[test]
fn a_non_numeric_cell_is_named_with_line_and_column() {
    let input = "x,y,z\n1.2,0,0\n1.2,abc,0\n\n1.3,0,\n";
    let (code, stdout, err) = run(&["ik", "--robot", "tau-triangular"], input);
    assert_eq!(code, 1);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines.len(), 4);
    assert!(lines[2].starts_with("1.2,,0.0,") && lines[2].ends_with(",invalid"));
    assert!(lines[3].ends_with(",invalid"));
    let messages: Vec<&str> = err.lines().collect();
    assert_eq!(
        messages[0],
        "error: <stdin>, line 3, column 2 (`y`): `abc` is not a number; the row goes out `invalid`"
    );
    // the blank line is skipped by the CSV reader; the file's line numbers stay
    assert_eq!(
        messages[1],
        "error: <stdin>, line 5, column 3 (`z`): is empty; the row goes out `invalid`"
    );
    assert_eq!(
        messages[2],
        "error: 2 of 3 rows not ok (1 ok, 2 invalid); first failing row: <stdin>, line 3"
    );
    // the same in every command that reads rows
    for args in [
        &["fk", "--robot", "tau-triangular"][..],
        &["fk", "--all", "--robot", "tau-triangular"],
        &["ik", "--all", "--robot", "tau-triangular"],
        &["ik", "--independent", "--robot", "tau-triangular"],
        &["analyze", "--robot", "tau-triangular"],
    ] {
        let header = if args[0] == "fk" { "q1,q2,q3" } else { "x,y,z" };
        let (code, _, err) = run(args, format!("{header}\n0.1,zz,0.2\n"));
        assert_eq!(code, 1, "{args:?}");
        assert!(
            err.starts_with("error: <stdin>, line 2, column 2 ("),
            "{args:?}: {err}"
        );
        assert!(err.contains("`zz` is not a number"), "{args:?}: {err}");
    }
    // CRLF line ends and blank lines: still the file's line numbers
    let (_, _, err) = run(
        &["ik", "--robot", "tau-triangular"],
        "x,y,z\r\n1.2,0,0\r\n\r\n\r\n1,a,0\r\n",
    );
    assert!(
        err.starts_with("error: <stdin>, line 5, column 2 (`y`)"),
        "{err}"
    );
    // many bad cells: the first ten named, the rest counted
    let many = format!("x,y,z\n{}", "a,b,c\n".repeat(5));
    let (_, _, err) = run(&["ik", "--robot", "tau-triangular"], &many);
    assert_eq!(err.matches("is not a number").count(), 10);
    assert!(
        err.contains("error: <stdin>: 5 more cells are not numbers (not listed)"),
        "{err}"
    );
}

#[test]
fn extra_columns_pass_through_with_keep_columns() {
    let input = "id,x,y,z,note\n7,1.2,0,0,first\n8,1.3,0,0,\"a, b\"\n";
    // by default the contract is unchanged: other columns are ignored
    let (code, plain, _) = run(&["ik", "--robot", "tau-triangular"], input);
    assert_eq!(code, 0);
    assert!(plain.starts_with("x,y,z,q1,q2,q3,phi,status\n"));
    let (code, kept, _) = run(
        &["ik", "--robot", "tau-triangular", "--keep-columns"],
        input,
    );
    assert_eq!(code, 0);
    let lines: Vec<&str> = kept.lines().collect();
    assert_eq!(lines[0], "x,y,z,q1,q2,q3,phi,status,id,note");
    let plain: Vec<&str> = plain.lines().collect();
    assert_eq!(lines[1], format!("{},7,first", plain[1]));
    assert_eq!(lines[2], format!("{},8,\"a, b\"", plain[2]));
    // one row per solution: each carries its input row's columns
    let (_, all, _) = run(
        &["ik", "--all", "--robot", "tau-triangular", "--keep-columns"],
        input,
    );
    assert!(all.starts_with("x,y,z,solution,q1,q2,q3,phi,modes,status,id,note\n"));
    assert!(all
        .lines()
        .skip(1)
        .all(|l| l.ends_with(",7,first") || l.ends_with(",8,\"a, b\"")));
    let (_, fk, _) = run(
        &["fk", "--robot", "tau-triangular", "--keep-columns"],
        "t,q1,q2,q3\n0.5,-1.1658799403322122,1.4172073526193958,1.0855947947404734\n",
    );
    assert!(fk.starts_with("q1,q2,q3,x,y,z,phi,status,t\n"), "{fk}");
    assert!(fk.lines().nth(1).unwrap().ends_with(",ok,0.5"), "{fk}");
}

#[test]
fn headers_are_case_insensitive() {
    let (code, upper, _) = run(&["ik", "--robot", "tau-triangular"], "X, Y ,Z\n1.2,0,0\n");
    let (_, lower, _) = run(&["ik", "--robot", "tau-triangular"], "x,y,z\n1.2,0,0\n");
    assert_eq!(code, 0);
    assert_eq!(upper, lower);
    // a column twice, in two cases, is still a duplicate
    let (code, _, err) = run(&["ik", "--robot", "tau-triangular"], "x,X,y,z\n1,1,0,0\n");
    assert_eq!(code, 2);
    assert!(err.contains("column `x` appears more than once"), "{err}");
}

#[test]
fn every_command_errors_in_one_style() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("x.png");
    let cases: Vec<Vec<&str>> = vec![
        vec!["ik", "--robot", "no-such-robot"],
        vec!["fk", "--robot", "tau-triangular", "/no/such.csv"],
        vec!["analyze", "--robot", "tau-triangular", "/no/such.csv"],
        vec!["presets", "nope"],
        vec!["workspace", "--robot", "nope"],
        vec![
            "draw",
            "--robot",
            "tau-triangular",
            "--tcp",
            "9,9,9",
            "-o",
            png.to_str().unwrap(),
        ],
        vec![
            "design",
            "--robot",
            "tau-triangular",
            "--region",
            "x",
            "-o",
            "/no/x.toml",
        ],
        vec!["calibrate", "--robot", "tau-triangular", "/no/such.csv"],
        vec!["rehome", "/no/such.toml"],
        vec!["verify", "--step", "0"],
        vec!["trajectory", "--robot", "tau-triangular", "/no/such.csv"],
        vec![
            "trajectory",
            "--robot",
            "tau-triangular",
            "--gcode",
            "/no/such.ngc",
        ],
        vec!["dynamics", "--robot", "tau-triangular", "/no/such.csv"],
        vec!["export", "--robot", "nope", "--mjcf", "-"],
        vec!["serve", "--robot", "nope"],
    ];
    for args in cases {
        let (code, _, err) = run(&args, "");
        assert_ne!(code, 0, "{args:?}");
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(!err.contains("axisym: "), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn a_1e300_on_arm_3_is_named_by_the_command() {
    let (_, text, _) = run(&["presets", "tau-triangular"], "");
    let arm3 = text.match_indices("[[arm]]").nth(2).unwrap().0;
    let at = arm3 + text[arm3..].find("a = ").unwrap();
    let end = at + text[at..].find('\n').unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.toml");
    std::fs::write(&path, format!("{}a = 1e300{}", &text[..at], &text[end..])).unwrap();
    let (code, _, err) = run(&["ik", "--robot", path.to_str().unwrap()], "x,y,z\n");
    assert_eq!(code, 2);
    let line = text[..at].matches('\n').count() + 1;
    assert!(
        err.contains(&format!(
            "huge.toml`, line {line}, column 5: arm[3].link[1].a: arm 3, link 1: `a` = 1e300: out of range"
        )),
        "{err}"
    );
}

mod hostile {
    use super::run;
    use proptest::prelude::*;

    /// Exit 0, 1 (a path the robot cannot follow) or 2 (bad input), an
    /// `error: ` message with every failure, never a panic; and a failed
    /// run leaves no output file behind (nothing partial written as whole).
    fn no_panic_and_no_partial_file(
        code: i32,
        err: &str,
        out: &std::path::Path,
    ) -> Result<(), TestCaseError> {
        prop_assert!(matches!(code, 0..=2), "{code}: {err}");
        prop_assert!(!err.contains("panicked"), "{err}");
        if code != 0 {
            prop_assert!(err.contains("error: "), "{code}: {err}");
            prop_assert!(!out.exists(), "{code}: {err}");
        } else {
            prop_assert!(out.exists(), "{err}");
        }
        Ok(())
    }

    /// An option's value, or the option left out (`None`).
    /// (Mostly left out, so that whole runs are tried too.)
    fn value(values: &'static [&'static str]) -> impl Strategy<Value = Option<&'static str>> {
        prop::option::weighted(0.3, prop::sample::select(values))
    }

    /// `valid` rows with the `hostile` ones mixed in.
    fn mixed(valid: Vec<&str>, hostile: Vec<&str>) -> String {
        let mut rows = valid;
        for (i, h) in hostile.into_iter().enumerate() {
            rows.insert((i * 7919) % (rows.len() + 1), h);
        }
        rows.concat()
    }

    /// The arguments with each option given as `--flag=value` (a value may
    /// start with `-`).
    fn with_options(args: &mut Vec<String>, options: &[(&str, Option<&str>)]) {
        for (flag, v) in options {
            if let Some(v) = v {
                args.push(format!("{flag}={v}"));
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

        /// Any size past its bound: exit 2 with the bound, at once, for
        /// every sized option.
        #[test]
        fn sizes_past_their_bound_are_refused(n in 2001u64..u64::MAX, which in 0usize..4) {
            let n = n.to_string();
            let args: Vec<&str> = match which {
                0 => vec!["workspace", "--robot", "tau-triangular", "--out", "/nonexistent", "--resolution", &n],
                1 => vec!["design", "--robot", "tau-triangular", "--region", "0.6:1.9", "-o", "/no/x.toml", "--samples", &n],
                2 => vec!["design", "--robot", "tau-triangular", "--region", "0.6:1.9", "-o", "/no/x.toml", "--starts", &n],
                _ => vec!["calibrate", "--robot", "tau-triangular", "-o", "/no/x.toml", "--plan", &n],
            };
            let (code, _, err) = run(&args, "");
            prop_assert!(code == 2 && err.starts_with("error: invalid value"), "{args:?}: {code} {err}");
        }

        /// Robot files from fragments, re-homed by the command: exit 0 or 2,
        /// never a panic or an abort.
        #[test]
        fn rehome_never_panics(
            parts in prop::collection::vec(prop::sample::select(vec![
                "name = \"x\"\n", "[home]\n", "tcp = [1.2, 0.0, 0.0]\n", "yaw = 0.5\n",
                "q = [-1.17, 1.42, 1.09]\n", "q = [nan, 0, 0]\n", "[[arm]]\n",
                "mode = \"right\"\n", "mode = \"left\"\n", "[[arm.link]]\n", "a = 0.9\n",
                "a = 1e300\n", "h = 0.0\n", "l = 1.0\n", "p = [0.1, 0.0, -0.6]\n", "=", "[",
            ]), 0..30),
            keep in prop::sample::select(vec!["tcp", "readings"]),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let path = dir.path().join("r.toml");
            std::fs::write(&path, parts.concat()).unwrap();
            let (code, _, err) = run(&["rehome", path.to_str().unwrap(), "--keep", keep], "");
            prop_assert!(code == 0 || (code == 2 && err.starts_with("error: ")), "{code}: {err}");
        }

        /// Waypoints from fragments (repeated, out of reach, not numbers,
        /// short rows) and limits, period, grid and blend from hostile
        /// values: `axisym trajectory` answers, or refuses with a message.
        #[test]
        fn trajectory_never_panics(
            valid in prop::collection::vec(prop::sample::select(vec![
                "1.0,0.0,0.0\n", "1.3,0.2,0.05\n", "1.6,0.0,0.0\n", "1.2,-0.3,0.1\n",
            ]), 0..6),
            hostile in prop::collection::vec(prop::sample::select(vec![
                "1.6,0.0,0.0\n1.6,0.0,0.0\n", "nan,0,0\n", "1e300,0,0\n", "abc,0,0\n",
                "9,9,9\n", "1.2,0.1\n", ",,\n", "\n", "inf,0,0\n", "1.4,0.0,0.0,7\n",
                "0.1,0,0\n", "1.2,0,1.5\n",
            ]), 0..2),
            header in prop::sample::select(vec!["x,y,z\n", "x,y,z\n", "X,Y,Z\n", "", "a,b\n"]),
            velocity in value(&["3,3,3", "0,1,1", "-1,2,2", "nan,1,1", "1e300,1e300,1e300", "1e-300,1,1", "2,2", "x"]),
            acceleration in value(&["30,30,30", "0,30,30", "inf,30,30", "1e-300,1,1", "30"]),
            jerk in value(&["600,600,600", "0,1,1", "nan,1,1", "1e-300,1,1"]),
            feed in value(&["0.5", "0", "-1", "nan", "1e-300", "1e300"]),
            period in value(&["1e-3", "0", "-1e-3", "nan", "1e-12", "1e300", "abc"]),
            grid in value(&["0", "1", "2", "10", "100000000"]),
            blend in value(&["0", "0.01", "-1", "nan", "1e300"]),
            max_condition in value(&["0", "1", "nan", "1e300"]),
            degrees in any::<bool>(),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let out = dir.path().join("out.csv");
            let mut args: Vec<String> = ["trajectory", "--robot", "tau-triangular", "-o", out.to_str().unwrap()]
                .map(String::from)
                .to_vec();
            // the limits the robot file lacks, unless the case gives its own
            let velocity = velocity.or(Some("3,3,3"));
            let acceleration = acceleration.or(Some("30,30,30"));
            with_options(&mut args, &[
                ("--velocity", velocity), ("--acceleration", acceleration), ("--jerk", jerk),
                ("--feed", feed), ("--period", period), ("--grid", grid), ("--blend", blend),
                ("--max-condition", max_condition),
            ]);
            if degrees {
                args.push("--degrees".into());
            }
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, _, err) = run(&args, format!("{header}{}", mixed(valid, hostile)));
            no_panic_and_no_partial_file(code, &err, &out)?;
        }

        /// G-code programs from fragments (every supported word, huge and
        /// NaN numbers, degenerate arcs, unsupported planes and words).
        #[test]
        fn gcode_never_panics(
            valid in prop::collection::vec(prop::sample::select(vec![
                "G21", "G90", "G0 X10 Y0 Z0", "G1 X100 F3000", "G1 Y-80 F600", "G2 X10 Y10 I5 J0",
                "G3 X0 Y20 I-10 J10 Z5", "G91", "G1 X5", "(comment)", "N10 G1 Y50", "G17",
            ]), 0..8),
            hostile in prop::collection::vec(prop::sample::select(vec![
                "G20", "G1 X1e300", "G3 X0 Y0 R-5", "G2 I0 J0", "G2 X20 Y0 R5", "F0", "F-100",
                "G1 Xnan", "M3 S1000", "G18", "%", "G1 X", "garbage", "G1 Z-1e9", "G4 P1", "M2",
            ]), 0..2),
            velocity in value(&["3,3,3", "0,1,1", "nan,1,1"]),
            origin in value(&["1.2,0,-0.1", "nan,0,0", "1e300,0,0", "1,2"]),
            start in value(&["1.2,0,-0.1", "9,9,9"]),
            blend in value(&["0", "1e-3", "-1"]),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let program = dir.path().join("p.ngc");
            let lines: Vec<String> = valid.iter().map(|l| format!("{l}\n")).collect();
            let hostile: Vec<String> = hostile.iter().map(|l| format!("{l}\n")).collect();
            std::fs::write(
                &program,
                mixed(lines.iter().map(String::as_str).collect(), hostile.iter().map(String::as_str).collect()),
            )
            .unwrap();
            let out = dir.path().join("out.csv");
            let mut args: Vec<String> = [
                "trajectory", "--robot", "tau-triangular", "--acceleration", "30,30,30",
                "--gcode", program.to_str().unwrap(), "-o", out.to_str().unwrap(),
            ]
            .map(String::from)
            .to_vec();
            with_options(&mut args, &[
                ("--velocity", velocity.or(Some("3,3,3"))), ("--origin", origin.or(Some("1.2,0,-0.1"))),
                ("--start", start), ("--blend", blend),
            ]);
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, _, err) = run(&args, "");
            no_panic_and_no_partial_file(code, &err, &out)?;
        }

        /// Timed trajectories from fragments (times out of order, NaN,
        /// readings out of assembly, short rows) and `[mass]` tables with
        /// hostile entries: `axisym dynamics` answers or refuses.
        #[test]
        fn dynamics_never_panics(
            valid in prop::collection::vec(prop::sample::select(vec![
                "0.0,-1.17,1.42,1.09\n", "0.001,-1.171,1.421,1.091\n", "0.002,-1.172,1.422,1.092\n",
                "0.003,-1.173,1.423,1.093\n",
            ]), 0..5),
            hostile in prop::collection::vec(prop::sample::select(vec![
                "0.001,-1.17,1.42,1.09\n", "nan,0,0,0\n", "0.003,1e300,0,0\n", "0.004,9,9,9\n",
                "x,1,2,3\n", "0.005,1\n", "\n",
            ]), 0..2),
            mass in prop::collection::vec(prop::sample::select(vec![
                "arm_inertia = [0.08, 0.05, 0.06]\n", "link_mass = [0.4]\n", "platform_mass = 1.7\n",
                "gravity = 9.81\n",
            ]), 0..4),
            bad_mass in prop::collection::vec(prop::sample::select(vec![
                "link_mass = [-1]\n", "platform_mass = nan\n", "payload = 1e300\n",
                "platform_com = [0.03]\n", "=\n",
            ]), 0..2),
            payload in value(&["0", "2", "-1", "nan", "1e300"]),
            degrees in any::<bool>(),
            statics in any::<bool>(),
        ) {
            let dir = tempfile::tempdir().unwrap();
            let (_, text, _) = run(&["presets", "tau-triangular"], "");
            let robot = dir.path().join("r.toml");
            std::fs::write(&robot, format!("{text}\n[mass]\n{}", mixed(mass, bad_mass))).unwrap();
            let out = dir.path().join("out.csv");
            let mut args: Vec<String> = ["dynamics", "--robot", robot.to_str().unwrap(), "-o", out.to_str().unwrap()]
                .map(String::from)
                .to_vec();
            with_options(&mut args, &[("--payload", payload)]);
            if degrees {
                args.push("--degrees".into());
            }
            if statics {
                args.extend(["--static", "--resolution", "8"].map(String::from));
            }
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let (code, _, err) = run(&args, format!("t,q1,q2,q3\n{}", mixed(valid, hostile)));
            no_panic_and_no_partial_file(code, &err, &out)?;
        }
    }
}
