//! `axisym ik --independent`: rows are independent poses, each from the
//! reference seed (the library's batch path, SIMD lanes); the output agrees
//! with the library's single-pose solver row by row (statuses identical,
//! angles within 1e-12 rad), is the same bytes on 1 and 2 threads, and
//! differs from the default (a path, with continuation) only where a path's
//! continuation changes the answer.

#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;
use axisym::ik::{semi_numerical, YawSeed};

const BIN: &str = env!("CARGO_BIN_EXE_axisym");

fn run(args: &[&str], stdin: &str, threads: &str) -> (i32, String) {
    let out = Command::new(BIN)
        .args(args)
        .env("RAYON_NUM_THREADS", threads)
        .write_stdin(stdin.as_bytes().to_vec())
        .output()
        .unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
    )
}

/// Scattered poses (more than one block of 4096 rows), some unreachable or
/// invalid.
fn poses(n: usize) -> (String, Vec<[f64; 3]>) {
    let mut text = String::from("x,y,z\n");
    let mut xyz = Vec::new();
    let mut state = 0x1234_5678_u64;
    let mut unit = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for i in 0..n {
        let mut p = [0.4 + 1.4 * unit(), 0.8 * unit() - 0.4, 0.4 * unit() - 0.2];
        match i % 101 {
            7 => p[0] = 5.0,
            8 => p[1] = f64::NAN,
            9 => p[2] = 1e300,
            _ => {}
        }
        text.push_str(&format!("{},{},{}\n", p[0], p[1], p[2]));
        xyz.push(p);
    }
    (text, xyz)
}

#[test]
fn independent_rows_agree_with_the_single_pose_solver() {
    let name = "tau-quadrilateral";
    let m = axisym::presets::get(name).unwrap();
    let (text, xyz) = poses(9000);
    let args = ["ik", "--robot", name, "--independent"];
    let (code, out) = run(&args, &text, "2");
    assert_eq!(code, 1, "some rows fail");
    let (_, one_thread) = run(&args, &text, "1");
    assert_eq!(out, one_thread, "same bytes on 1 and 2 threads");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("x,y,z,q1,q2,q3,phi,status"));
    let mut ok = 0;
    for (line, tcp) in lines.zip(&xyz) {
        let f: Vec<&str> = line.split(',').collect();
        // beyond 1e6 m the command line refuses a coordinate, as the API
        if tcp.iter().any(|v| v.abs() > 1e6) {
            assert_eq!(f[7], "invalid", "{line}");
            continue;
        }
        let want = semi_numerical::solve(&m, *tcp, YawSeed::Reference);
        match want {
            Ok(s) => {
                assert_eq!(f[7], "ok", "{line}");
                let got: Vec<f64> = f[3..7].iter().map(|v| v.parse().unwrap()).collect();
                let want = [s.q[0], s.q[1], s.q[2], s.phi];
                for (g, w) in got.iter().zip(want) {
                    let d = (g - w).abs();
                    let d = d.min((d - std::f64::consts::TAU).abs());
                    assert!(d <= 1e-12, "{line}: {want:?}");
                }
                ok += 1;
            }
            Err(e) => assert_eq!(f[7], e.status(), "{line}"),
        }
    }
    assert!(ok > xyz.len() / 2);
}

#[test]
fn independent_excludes_all() {
    let (code, _) = run(
        &["ik", "--robot", "tau-triangular", "--independent", "--all"],
        "x,y,z\n1,0,0\n",
        "1",
    );
    assert_eq!(code, 2);
}
