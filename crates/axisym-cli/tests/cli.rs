//! End-to-end tests of the `axisym` command (DESIGN §4, command line).
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;
use predicates::prelude::*;
use std::io::{BufRead, BufReader, Write};
use std::process::Stdio;

const BIN: &str = env!("CARGO_BIN_EXE_axisym");
const RADIAL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/radial-sweep.csv"
);
const CIRCLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/circle.csv");
const IK_HEADER: &str = "x,y,z,q1,q2,q3,phi,status";
const FK_HEADER: &str = "q1,q2,q3,x,y,z,phi,status";

fn axisym() -> Command {
    Command::new(BIN)
}

/// Runs the command; returns (exit code, stdout, stderr).
fn run(args: &[&str], stdin: &[u8]) -> (i32, String, String) {
    let out = axisym().args(args).write_stdin(stdin).output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

/// Output rows (after the header) split into fields; the output never quotes.
fn rows(stdout: &str) -> Vec<Vec<String>> {
    stdout
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

/// The data rows of a CSV example file as numbers.
fn input_rows(path: &str) -> Vec<[f64; 3]> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(num).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

fn preset_names() -> Vec<&'static str> {
    axisym::presets::names().collect()
}

fn preset_text(name: &str) -> String {
    axisym::robot_file::to_toml(&axisym::presets::spec(name).unwrap())
}

#[test]
fn presets_lists_every_preset_name_first() {
    let (code, out, _) = run(&["presets"], b"");
    assert_eq!(code, 0);
    let lines: Vec<&str> = out.lines().collect();
    let names = preset_names();
    assert_eq!(lines.len(), names.len());
    for (line, name) in lines.iter().zip(&names) {
        let (first, rest) = line.split_once(' ').unwrap();
        assert_eq!(first, *name);
        assert_eq!(
            rest.trim_start(),
            axisym::presets::description(name).unwrap()
        );
    }
}

#[test]
fn presets_name_prints_a_robot_file_that_works_as_robot_path() {
    let (code, text, _) = run(&["presets", "tau-triangular"], b"");
    assert_eq!(code, 0);
    assert_eq!(text, preset_text("tau-triangular"));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tau.toml");
    std::fs::write(&path, &text).unwrap();
    let from_file = run(&["ik", "--robot", path.to_str().unwrap(), RADIAL], b"");
    let from_preset = run(&["ik", "--robot", "tau-triangular", RADIAL], b"");
    assert_eq!(from_file.0, 0, "{}", from_file.2);
    assert_eq!(from_file, from_preset);
}

#[test]
fn unknown_preset_exits_2_listing_the_names() {
    axisym()
        .args(["presets", "no-such-robot"])
        .assert()
        .code(2)
        .stdout("")
        .stderr(predicate::str::contains("unknown preset `no-such-robot`"))
        .stderr(predicate::str::contains("tau-triangular"))
        .stderr(predicate::str::contains("triangular-411-b"));
}

#[test]
fn unknown_robot_exits_2() {
    axisym()
        .args(["ik", "--robot", "no-such-robot", RADIAL])
        .assert()
        .code(2)
        .stdout("")
        .stderr(predicate::str::contains("no-such-robot"))
        .stderr(predicate::str::contains("tau-triangular"));
}

#[test]
fn ik_radial_sweep_is_all_ok() {
    let (code, out, err) = run(&["ik", "--robot", "tau-triangular", RADIAL], b"");
    assert_eq!(code, 0, "{err}");
    assert_eq!(err, "");
    assert_eq!(out.lines().next(), Some(IK_HEADER));
    let input = input_rows(RADIAL);
    let rows = rows(&out);
    assert_eq!(input.len(), 151);
    assert_eq!(rows.len(), input.len());
    let m = axisym::presets::get("tau-triangular").unwrap();
    for (row, tcp) in rows.iter().zip(&input) {
        assert_eq!(row.len(), 8);
        assert_eq!(row[7], "ok", "{row:?}");
        let echoed = [num(&row[0]), num(&row[1]), num(&row[2])];
        // echoed exactly (shortest round-trip formatting)
        assert_eq!(echoed.map(f64::to_bits), tcp.map(f64::to_bits));
        let q = [num(&row[3]), num(&row[4]), num(&row[5])];
        assert!(m.max_closure_error(q, *tcp, num(&row[6])) < 1e-11);
    }
}

#[test]
fn ik_methods_agree_and_unknown_method_exits_2() {
    // auto is the analytical method that applies (tests/verify.rs compares
    // every method with semi-numerical)
    let auto = run(&["ik", "-r", "symmetric-parallel", CIRCLE], b"");
    let parallel = run(
        &[
            "ik",
            "-r",
            "symmetric-parallel",
            "--method",
            "parallel",
            CIRCLE,
        ],
        b"",
    );
    assert_eq!(auto.0, 0);
    assert_eq!(auto, parallel);
    axisym()
        .args(["ik", "-r", "tau-triangular", "--method", "magic", RADIAL])
        .assert()
        .code(2)
        .stdout("")
        .stderr(predicate::str::contains("unknown method `magic`"));
}

#[test]
fn ik_then_fk_round_trips_through_csv_on_every_preset() {
    for name in preset_names() {
        for file in [CIRCLE, RADIAL] {
            let (code, ik, err) = run(&["ik", "--robot", name], &std::fs::read(file).unwrap());
            assert_eq!(code, 0, "{name} {file}: {err}");
            // fk reads q1,q2,q3 from the ik output and ignores its other columns.
            let (code, fk, err) = run(&["fk", "--robot", name, "-"], ik.as_bytes());
            assert_eq!(code, 0, "{name} {file}: {err}");
            assert_eq!(fk.lines().next(), Some(FK_HEADER));
            let (ik_rows, fk_rows) = (rows(&ik), rows(&fk));
            let input = input_rows(file);
            assert_eq!(fk_rows.len(), input.len());
            for ((f, i), tcp) in fk_rows.iter().zip(&ik_rows).zip(&input) {
                assert_eq!(f[7], "ok");
                assert_eq!(f[..3], i[3..6], "q echoed");
                for k in 0..3 {
                    assert!(
                        (num(&f[3 + k]) - tcp[k]).abs() < 1e-9,
                        "{name}: {f:?} {tcp:?}"
                    );
                }
                assert!((num(&f[6]) - num(&i[6])).abs() < 1e-9, "phi");
            }
        }
    }
}

#[test]
fn degrees_apply_to_inputs_and_outputs_alike() {
    let rad = run(&["ik", "-r", "tau-quadrilateral", CIRCLE], b"");
    let deg = run(&["ik", "-r", "tau-quadrilateral", CIRCLE, "--degrees"], b"");
    assert_eq!((rad.0, deg.0), (0, 0));
    for (r, d) in rows(&rad.1).iter().zip(rows(&deg.1)) {
        assert_eq!(r[..3], d[..3], "x,y,z are not angles");
        for k in 3..7 {
            assert!((num(&r[k]).to_degrees() - num(&d[k])).abs() < 1e-12);
        }
    }
    let (code, fk, err) = run(
        &["fk", "-r", "tau-quadrilateral", "--degrees"],
        deg.1.as_bytes(),
    );
    assert_eq!(code, 0, "{err}");
    for ((f, d), tcp) in rows(&fk).iter().zip(rows(&deg.1)).zip(input_rows(CIRCLE)) {
        for k in 0..3 {
            assert!((num(&f[3 + k]) - tcp[k]).abs() < 1e-9);
        }
        assert!((num(&f[6]) - num(&d[6])).abs() < 1e-7, "phi in degrees");
    }
    // home of tau-triangular is q = (-66.8, 81.2, 62.2) degrees at TCP (1.2, 0, 0)
    let (code, out, _) = run(
        &["fk", "-r", "tau-triangular", "--degrees"],
        b"q1,q2,q3\n-66.8,81.2,62.2\n",
    );
    assert_eq!(code, 0);
    let row = &rows(&out)[0];
    assert_eq!(row[..3], ["-66.8", "81.2", "62.2"]);
    assert!((num(&row[3]) - 1.2).abs() < 1e-12 && num(&row[4]).abs() < 1e-12);
}

#[test]
fn non_numbers_nan_and_inf_are_invalid_rows() {
    let input = "x,y,z\n1.2,0,0\nabc,0,0\n1.2,NaN,0\n1.2,0,inf\n-inf,0,0\n1.2,,0\n1.3,0,0\n";
    axisym()
        .args(["ik", "-r", "tau-triangular"])
        .write_stdin(input)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("5 invalid"))
        .stderr(predicate::str::contains("2 ok"))
        .stderr(predicate::str::contains("line 3"))
        .stdout(predicate::function(|out: &str| {
            let r = rows(out);
            let status: Vec<&str> = r.iter().map(|r| r[7].as_str()).collect();
            status
                == [
                    "ok", "invalid", "invalid", "invalid", "invalid", "invalid", "ok",
                ]
                && r[1].join(",") == ",0.0,0.0,,,,,invalid"
                && r[2].join(",") == "1.2,NaN,0.0,,,,,invalid"
                && r[3].join(",") == "1.2,0.0,inf,,,,,invalid"
                && r[4].join(",") == "-inf,0.0,0.0,,,,,invalid"
        }));
    axisym()
        .args(["fk", "-r", "tau-triangular"])
        .write_stdin("q1,q2,q3\nx,0,0\n")
        .assert()
        .code(1)
        .stdout(format!("{FK_HEADER}\n,0.0,0.0,,,,,invalid\n"))
        .stderr(predicate::str::contains("1 invalid").and(predicate::str::contains("line 2")));
}

#[test]
fn unreachable_row_does_not_stop_the_path() {
    let input = "x,y,z\n1.2,0,0\n5,0,0\n1.21,0,0\n1.22,0.01,0\n";
    let (code, out, err) = run(&["ik", "-r", "tau-triangular"], input.as_bytes());
    assert_eq!(code, 1);
    assert!(
        err.contains("1 unreachable") && err.contains("line 3"),
        "{err}"
    );
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 5);
    assert_eq!(lines[2], "5.0,0.0,0.0,,,,,unreachable");
    for l in [lines[1], lines[3], lines[4]] {
        assert!(l.ends_with(",ok"), "{l}");
    }
}

#[test]
fn line_numbers_count_empty_lines_and_quoted_newlines() {
    let input = "x,y,z\n1.2,0,0\n\n\n\"1.2\n\",0,0\n7,0,0\n";
    let (code, out, err) = run(&["ik", "-r", "tau-triangular"], input.as_bytes());
    assert_eq!(code, 1);
    assert_eq!(rows(&out).len(), 3, "empty lines are skipped");
    assert!(err.contains("line 7"), "{err}");
}

#[test]
fn missing_column_exits_2_naming_file_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("path.csv");
    std::fs::write(&path, "x,z\n1.2,0\n").unwrap();
    axisym()
        .args(["ik", "-r", "tau-triangular", path.to_str().unwrap()])
        .assert()
        .code(2)
        .stdout("")
        .stderr(predicate::str::contains("path.csv"))
        .stderr(predicate::str::contains("missing column `y`"));
    axisym()
        .args(["fk", "-r", "tau-triangular"])
        .write_stdin("x,y,z\n1,2,3\n")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("`q1`, `q2`, `q3`"));
}

#[test]
fn malformed_rows_exit_2_naming_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.csv");
    std::fs::write(&path, "x,y,z\n1.2,0,0\n1.2,0\n1.3,0,0\n").unwrap();
    axisym()
        .args(["ik", "-r", "tau-triangular", path.to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("bad.csv, line 3"));
    std::fs::write(&path, b"x,y,z,note\n1.2,0,0,ok\n1.2,0,0,\xff\n").unwrap();
    axisym()
        .args(["ik", "-r", "tau-triangular", path.to_str().unwrap()])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("bad.csv, line 3").and(predicate::str::contains("UTF-8")));
    axisym()
        .args(["ik", "-r", "tau-triangular", "no-such-file.csv"])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("no-such-file.csv"));
    axisym()
        .args(["ik", "-r", "tau-triangular"])
        .write_stdin("")
        .assert()
        .code(2)
        .stderr(predicate::str::contains("empty"));
}

/// Writes `text` to a robot file and runs ik with it.
fn robot_file_error(text: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("broken-robot.toml");
    std::fs::write(&path, text).unwrap();
    let (code, out, err) = run(&["ik", "-r", path.to_str().unwrap(), RADIAL], b"");
    assert_eq!(code, 2, "{err}");
    assert_eq!(out, "");
    assert!(err.contains("broken-robot.toml"), "{err}");
    assert!(err.contains("line "), "{err}");
    err
}

#[test]
fn robot_file_errors_name_file_line_and_field() {
    let text = preset_text("tau-triangular");
    let err = robot_file_error(&text.replacen("h = 0.0\n", "", 1));
    assert!(err.contains("missing field `h`"), "{err}");
    let err = robot_file_error(&text.replacen("l = ", "l = -", 1));
    assert!(err.contains("arm[1].link[1].l"), "{err}");
    let line = text.lines().position(|l| l.starts_with("l = ")).unwrap() + 1;
    assert!(err.contains(&format!("line {line},")), "{err}");
    robot_file_error("this is = not toml [");
}

#[test]
fn crlf_and_bom_work() {
    let mut input = b"\xEF\xBB\xBFx,y,z\r\n1.2,0,0\r\n\r\n1.3,0.1,0\r\n".to_vec();
    let plain = run(
        &["ik", "-r", "tau-parallel"],
        b"x,y,z\n1.2,0,0\n1.3,0.1,0\n",
    );
    assert_eq!(plain.0, 0);
    assert_eq!(run(&["ik", "-r", "tau-parallel"], &input), plain);
    // a BOM before a quoted header field
    input = b"\xEF\xBB\xBF\"x\",\"y\",\"z\"\r\n1.2,0,0\r\n1.3,0.1,0".to_vec();
    assert_eq!(run(&["ik", "-r", "tau-parallel"], &input), plain);
}

#[test]
fn extra_columns_in_any_order_and_quoted_numbers() {
    let plain = run(
        &["ik", "-r", "tau-parallel"],
        b"x,y,z\n1.2,0,0.05\n1.3,0.1,0\n",
    );
    let input = "id,z,note,y,x\n1,\"0.05\",\"a, b\",0,\"1.2\"\n2, 0 ,\"say \"\"hi\"\"\",0.1, 1.3\n";
    assert_eq!(run(&["ik", "-r", "tau-parallel"], input.as_bytes()), plain);
    assert_eq!(plain.0, 0);
}

#[test]
fn header_only_gives_header_only() {
    axisym()
        .args(["ik", "-r", "tau-triangular"])
        .write_stdin("z,y,x\n")
        .assert()
        .code(0)
        .stdout(format!("{IK_HEADER}\n"))
        .stderr("");
    axisym()
        .args(["fk", "-r", "tau-triangular", "-"])
        .write_stdin("q1,q2,q3")
        .assert()
        .code(0)
        .stdout(format!("{FK_HEADER}\n"));
}

#[test]
fn output_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("out.csv");
    axisym()
        .args([
            "ik",
            "-r",
            "tau-triangular",
            RADIAL,
            "-o",
            path.to_str().unwrap(),
        ])
        .assert()
        .code(0)
        .stdout("");
    let (_, expected, _) = run(&["ik", "-r", "tau-triangular", RADIAL], b"");
    assert_eq!(std::fs::read_to_string(&path).unwrap(), expected);
    // writing over the input is refused before anything is written
    let p = path.to_str().unwrap();
    axisym()
        .args(["fk", "-r", "tau-triangular", p, "-o", p])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("is the input file"));
    assert_eq!(std::fs::read_to_string(&path).unwrap(), expected);
}

#[test]
fn closed_output_pipe_ends_quietly() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.csv");
    let mut f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
    writeln!(f, "x,y,z").unwrap();
    for i in 0..20_000 {
        writeln!(f, "{},0,0", 0.5 + 1.5 * f64::from(i % 151) / 150.0).unwrap();
    }
    drop(f);
    for args in [
        vec!["ik", "-r", "tau-triangular", path.to_str().unwrap()],
        vec!["presets"],
    ] {
        let mut child = std::process::Command::new(BIN)
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let mut first = String::new();
        stdout.read_line(&mut first).unwrap();
        drop(stdout);
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert_eq!(stderr, "", "{args:?}");
        assert_eq!(out.status.code(), Some(0), "{args:?}");
    }
}
