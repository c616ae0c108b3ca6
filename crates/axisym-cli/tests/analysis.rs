//! End-to-end tests of `axisym analyze`, `axisym workspace` and `axisym draw`.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use common::run;

const RADIAL: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../examples/radial-sweep.csv"
);
const ANALYZE_HEADER: &str = "x,y,z,q1,q2,q3,phi,phi_p,j11,j12,j13,j21,j22,j23,j31,j32,j33,\
                              dphi_dx,dphi_dy,dphi_dz,cond,sv1,sv2,sv3,singularity,status";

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

#[test]
fn analyze_writes_every_column_and_agrees_with_ik() {
    let (code, out, err) = run(&["analyze", "--robot", "tau-quadrilateral", RADIAL], b"");
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().next().unwrap(), ANALYZE_HEADER);
    let (_, ik, _) = run(&["ik", "--robot", "tau-quadrilateral", RADIAL], b"");
    let analysed = rows(&out);
    let solved = rows(&ik);
    assert_eq!(analysed.len(), solved.len());
    assert!(analysed.len() > 100);
    for (a, s) in analysed.iter().zip(&solved) {
        assert_eq!(a.len(), 26);
        assert_eq!(a[25], "ok");
        // x, y, z, q1..q3, phi as `ik` writes them
        for k in 0..7 {
            assert!((num(&a[k]) - num(&s[k])).abs() < 1e-9, "{a:?} vs {s:?}");
        }
        let sv = [num(&a[21]), num(&a[22]), num(&a[23])];
        assert!(sv[0] >= sv[1] && sv[1] >= sv[2] && sv[2] > 0.0);
        assert!((num(&a[20]) - sv[0] / sv[2]).abs() < 1e-9 * num(&a[20]));
        let singularity = num(&a[24]);
        assert!(singularity > 0.0 && singularity <= 1.0);
        // |J| bounded by its largest singular value
        for j in &a[8..17] {
            assert!(num(j).abs() <= sv[0] * (1.0 + 1e-12));
        }
    }
    // along y = z = 0 the yaw is the parasitic part plus φ_m: phi − phi_p is constant
    let phi_m: Vec<f64> = analysed.iter().map(|a| num(&a[6]) - num(&a[7])).collect();
    assert!(phi_m.iter().all(|v| (v - phi_m[0]).abs() < 1e-12));
}

#[test]
fn analyze_statuses_degrees_and_exit_code() {
    let input = b"x,y,z\n1.2,0,0\n9,0,0\nnan,0,0\n1.3,0.1,0\n";
    let (code, out, err) = run(&["analyze", "--robot", "tau-triangular"], input);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("2 unreachable") || err.contains("unreachable"),
        "{err}"
    );
    let r = rows(&out);
    assert_eq!(r.len(), 4);
    assert_eq!(r[0][25], "ok");
    assert_eq!(r[1][25], "unreachable");
    assert!(r[1][3..25].iter().all(String::is_empty));
    assert_eq!(r[2][25], "invalid");
    assert_eq!(r[3][25], "ok");

    let (code, deg, _) = run(
        &["analyze", "--robot", "tau-triangular", "--degrees"],
        input,
    );
    assert_eq!(code, 1);
    let d = rows(&deg);
    // angles and angle rates in degrees; the condition number and the
    // distance are dimensionless
    for k in [3, 4, 5, 6, 8, 12, 17, 21] {
        let (rad, deg) = (num(&r[0][k]), num(&d[0][k]));
        assert!(
            (rad.to_degrees() - deg).abs() < 1e-9 * (1.0 + deg.abs()),
            "column {k}"
        );
    }
    for k in [20, 24] {
        assert!((num(&r[0][k]) - num(&d[0][k])).abs() < 1e-12 * num(&r[0][k]));
    }
}

#[test]
fn workspace_writes_maps_csv_and_summary() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("maps");
    let (code, out, err) = run(
        &[
            "workspace",
            "--robot",
            "symmetric-parallel",
            "--resolution",
            "40",
            "--out",
            out_dir.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 0, "{err}");
    for needle in [
        "reachable:",
        "area",
        "phi_m:",
        "condition number: min",
        "phi_p: min",
    ] {
        assert!(out.contains(needle), "{needle} in {out}");
    }
    for map in ["reachability", "condition", "parasitic-yaw"] {
        let png = std::fs::read(out_dir.join(format!("symmetric-parallel-{map}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg =
            std::fs::read_to_string(out_dir.join(format!("symmetric-parallel-{map}.svg"))).unwrap();
        assert!(svg.contains("<svg") && svg.contains("</svg>"));
        assert!(svg.contains("r (m)"), "axis label in {map}");
    }
    let csv = std::fs::read_to_string(out_dir.join("symmetric-parallel-workspace.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "r,z,status,q1,q2,q3,phi,phi_p,cond,sv1,sv2,sv3,singularity"
    );
    let cells: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(cells.len(), 40 * 40);
    let reachable = cells.iter().filter(|c| c[2] == "reachable").count();
    assert!(reachable > 100);
    // the summary's count and area agree with the CSV
    assert!(
        out.contains(&format!("reachable: {reachable} of 1600 cells")),
        "{out}"
    );
    for c in &cells {
        assert_eq!(c.len(), 13);
        if c[2] == "unreachable" {
            assert!(c[3..].iter().all(|f| f.is_empty()));
        } else {
            assert!(num(c[8]) >= 1.0);
        }
    }
}

#[test]
fn workspace_limits_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().to_str().unwrap();
    let args = |extra: &[&'static str]| {
        let mut a = vec![
            "workspace",
            "--robot",
            "tau-triangular",
            "--resolution",
            "30",
            "--out",
            out_dir,
        ];
        a.extend_from_slice(extra);
        a
    };
    let (code, out, err) = run(
        &args(&["--column-radius", "0.5", "--joint-cone", "1.5707963"]),
        b"",
    );
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("column radius 0.5 m") && out.contains("joint cone 90.0°"),
        "{out}"
    );
    assert!(out.contains("collision"), "{out}");
    let (code, _, err) = run(&args(&["--joint-cone", "4"]), b"");
    assert_eq!(code, 2);
    assert!(err.contains("(0, π]"), "{err}");
}

#[test]
fn draw_writes_svg_and_png() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("robot.svg");
    let png = dir.path().join("robot.PNG");
    let (code, _, err) = run(
        &[
            "draw",
            "--robot",
            "tau-triangular",
            "-o",
            svg.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("tau-triangular"));
    let (code, _, err) = run(
        &[
            "draw",
            "--robot",
            "symmetric-quadrilateral",
            "--tcp",
            "1.4,-0.3,-0.2",
            "-o",
            png.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");

    // unreachable pose: exit 1 and a message; bad extension or TCP: exit 2
    let (code, _, err) = run(
        &[
            "draw",
            "--robot",
            "tau-triangular",
            "--tcp",
            "9,0,0",
            "-o",
            svg.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 1);
    assert!(err.contains("unreachable"), "{err}");
    let bad = dir.path().join("robot.jpg");
    let (code, _, err) = run(
        &[
            "draw",
            "--robot",
            "tau-triangular",
            "-o",
            bad.to_str().unwrap(),
        ],
        b"",
    );
    assert_eq!(code, 2);
    assert!(err.contains(".svg or .png"), "{err}");
    let (code, _, _) = run(
        &[
            "draw",
            "--robot",
            "tau-triangular",
            "--tcp",
            "1,2",
            "-o",
            "x.svg",
        ],
        b"",
    );
    assert_eq!(code, 2);
}
