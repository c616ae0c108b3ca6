//! Streams (issue 6): every input row gives exactly one output row, in
//! order, whatever the input looks like; the same input gives the same
//! bytes; arbitrary CSV-ish input never panics the binary.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;
use proptest::prelude::*;

const BIN: &str = env!("CARGO_BIN_EXE_axisym");

/// Runs `axisym ARGS` on stdin; returns (exit code, stdout, stderr).
fn run(args: &[&str], stdin: &[u8], threads: Option<&str>) -> (i32, Vec<u8>, String) {
    let mut cmd = Command::new(BIN);
    cmd.args(args).write_stdin(stdin);
    if let Some(n) = threads {
        cmd.env("RAYON_NUM_THREADS", n);
    }
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap(),
        out.stdout,
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The (x, y, z) of every output row, parsed (empty or non-numbers as NaN).
fn output_xyz(stdout: &[u8]) -> Vec<[f64; 3]> {
    let text = std::str::from_utf8(stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("x,y,z,q1,q2,q3,phi,status"));
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), 8, "{l}");
            [0, 1, 2].map(|i| f[i].trim().parse().unwrap_or(f64::NAN))
        })
        .collect()
}

/// Same numbers bit for bit (NaN equal to NaN).
fn same(a: &[[f64; 3]], b: &[[f64; 3]]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(p, q)| {
            (0..3).all(|i| p[i].to_bits() == q[i].to_bits() || (p[i].is_nan() && q[i].is_nan()))
        })
}

/// A path of `n` rows, a few of them unreachable or invalid.
fn path(n: usize) -> (String, Vec<[f64; 3]>) {
    let mut text = String::from("x,y,z\n");
    let mut xyz = Vec::with_capacity(n);
    for i in 0..n {
        let a = i as f64 * 1e-3;
        let r = 1.0 + 0.5 * (i as f64 * 0.0137).sin();
        let mut p = [r * a.cos(), r * a.sin(), 0.1 * (i as f64 * 1e-2).cos()];
        match i % 997 {
            13 => p[0] = 5.0,           // unreachable
            14 => p[1] = f64::NAN,      // invalid
            15 => p[2] = f64::INFINITY, // invalid
            _ => {}
        }
        text.push_str(&format!("{},{},{}\n", p[0], p[1], p[2]));
        xyz.push(p);
    }
    (text, xyz)
}

#[test]
fn truncated_last_line_is_a_row() {
    let (code, out, err) = run(
        &["ik", "-r", "tau-triangular"],
        b"x,y,z\n1.2,0,0\n1.3,0.1,0",
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert!(same(&output_xyz(&out), &[[1.2, 0.0, 0.0], [1.3, 0.1, 0.0]]));
    // truncated in the middle of a number: still one row, as written
    let (_, out, _) = run(
        &["ik", "-r", "tau-triangular"],
        b"x,y,z\r\n1.2,0,0\r\n1.3,0.1,0.0",
        None,
    );
    assert!(same(&output_xyz(&out), &[[1.2, 0.0, 0.0], [1.3, 0.1, 0.0]]));
}

#[test]
fn empty_lines_in_the_middle_are_skipped() {
    let input = b"x,y,z\n1.2,0,0\n\n\n1.25,0,0\n\r\n1.3,0,0\n\n";
    let (code, out, err) = run(&["ik", "-r", "tau-triangular"], input, None);
    assert_eq!(code, 0, "{err}");
    assert!(same(
        &output_xyz(&out),
        &[[1.2, 0.0, 0.0], [1.25, 0.0, 0.0], [1.3, 0.0, 0.0]]
    ));
}

#[test]
fn hundred_thousand_rows_one_output_row_each_in_order() {
    let (text, xyz) = path(100_000);
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("path.csv");
    let output = dir.path().join("out.csv");
    std::fs::write(&input, &text).unwrap();
    let out = Command::new(BIN)
        .args(["ik", "-r", "tau-triangular"])
        .arg(&input)
        .arg("-o")
        .arg(&output)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "some rows are unreachable/invalid"
    );
    let written = std::fs::read(&output).unwrap();
    let got = output_xyz(&written);
    assert_eq!(got.len(), 100_000);
    assert!(same(&got, &xyz), "rows lost or reordered");
    // the statuses of the planted rows
    let text = String::from_utf8(written).unwrap();
    let lines: Vec<&str> = text.lines().skip(1).collect();
    assert!(lines[13].ends_with(",unreachable"), "{}", lines[13]);
    assert!(lines[14].ends_with(",invalid") && lines[15].ends_with(",invalid"));
    assert!(lines[16].ends_with(",ok"), "{}", lines[16]);
}

#[test]
fn same_input_same_bytes_across_runs_and_threads() {
    let (text, _) = path(20_000);
    for command in [
        vec!["ik", "-r", "tau-quadrilateral"],
        vec!["ik", "-r", "symmetric-parallel", "--method", "polynomial"],
    ] {
        let first = run(&command, text.as_bytes(), None);
        assert_eq!(first.0, 1);
        for threads in [None, Some("1"), Some("2"), Some("7")] {
            let again = run(&command, text.as_bytes(), threads);
            assert!(
                again == first,
                "{command:?} with {threads:?} threads differs"
            );
        }
    }
    // FK of the IK's output, twice
    let (_, ik_out, _) = run(&["ik", "-r", "tau-triangular"], text.as_bytes(), None);
    let fk_in: String = std::str::from_utf8(&ik_out)
        .unwrap()
        .lines()
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            format!("{},{},{}\n", f[3], f[4], f[5])
        })
        .collect();
    let a = run(&["fk", "-r", "tau-triangular"], fk_in.as_bytes(), None);
    let b = run(&["fk", "-r", "tau-triangular"], fk_in.as_bytes(), Some("2"));
    assert_eq!(a, b);
}

/// Data records as the csv crate reads them with the command's settings
/// (a header, strict field counts), or `None` when the CSV is malformed.
fn records(input: &[u8]) -> Option<usize> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .from_reader(input);
    let mut n = 0;
    for r in reader.byte_records() {
        r.ok()?;
        n += 1;
    }
    Some(n)
}

fn csv_ish() -> impl Strategy<Value = Vec<u8>> {
    let header = prop::sample::select(vec![
        "x,y,z\n",
        "z,y,x,note\n",
        "\u{feff}x,y,z\r\n",
        "\"x\",y,\"z\"\n",
        "x,z\n",
        "",
        "x,y,z",
    ]);
    let piece = prop::sample::select(vec![
        "1.2", "0", "-0.5", "0.3", "nan", "inf", "-inf", "1e300", "abc", "", " ", ",", ",", ",",
        "\n", "\n", "\r\n", "\"", "\"1.1\"", "\u{feff}", "\u{e9}", "\t", "#",
    ]);
    (
        header,
        prop::collection::vec(piece, 0..80),
        prop::option::of(any::<u8>()),
    )
        .prop_map(|(h, pieces, byte)| {
            let mut v = h.as_bytes().to_vec();
            for p in pieces {
                v.extend_from_slice(p.as_bytes());
            }
            v.extend(byte);
            v
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    /// Arbitrary CSV-ish bytes: exit 0, 1 or 2, never a panic; when it
    /// exits 0 or 1, one output row per data record.
    #[test]
    fn csv_ish_input_never_panics_and_loses_no_row(input in csv_ish()) {
        let (code, out, err) = run(&["ik", "-r", "tau-triangular"], &input, None);
        prop_assert!(matches!(code, 0..=2), "exit {code}: {err}");
        prop_assert!(!err.contains("panicked"), "{err}");
        if code == 2 {
            prop_assert!(!err.is_empty());
        } else {
            let n = records(&input);
            prop_assert!(n.is_some(), "exit {code} on malformed CSV: {err}");
            let text = String::from_utf8(out).unwrap();
            prop_assert_eq!(text.lines().count().saturating_sub(1), n.unwrap_or(0), "{}", err);
        }
    }
}
