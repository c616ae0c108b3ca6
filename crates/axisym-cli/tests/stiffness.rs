//! End-to-end tests of `axisym stiffness` (issue 30): the figures are the
//! library's, by the TCP or by the readings; bad input exits 2 naming the
//! field and writes nothing; a pose with no finite stiffness gets the
//! status `singular` and empty fields, never a NaN.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

mod common;

use axisym::analysis::Configuration;
use axisym::stiffness::Stiffness;
use axisym::Manipulator;
use common::run;

const MODEL: &str = "
[stiffness]
link_ea = [2.0e7, 2.0e7, 1.5e7]
drive = 2.0e6

[stiffness.beam]
e = 7.0e10
g = 2.6e10
area = 8.0e-4
i = 4.0e-7
j = 8.0e-7

[mass]
arm_inertia = [0.08, 0.05, 0.06]
link_mass = 0.4
platform_mass = 1.7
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

fn rows(csv: &str) -> Vec<Vec<String>> {
    csv.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

fn num(s: &str) -> f64 {
    s.parse().unwrap()
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

const TCPS: [[f64; 3]; 3] = [[1.1, 0.2, -0.1], [1.3, -0.3, 0.1], [0.9, 0.5, 0.0]];

#[test]
fn figures_are_the_library_s_by_tcp_and_by_readings() {
    let dir = tempfile::tempdir().unwrap();
    let r = robot(dir.path(), "tau-triangular", MODEL);
    let m = axisym::robot_file::parse(&std::fs::read_to_string(&r).unwrap()).unwrap();
    let s = Stiffness::new(&m).unwrap();
    let mass = m.spec().mass.clone().unwrap();
    let mut input = String::from("x,y,z\n");
    let mut joints = String::from("q1,q2,q3\n");
    for t in TCPS {
        input += &format!("{},{},{}\n", t[0], t[1], t[2]);
        let q = axisym::ik::solve(&m, t).unwrap().q;
        joints += &format!("{},{},{}\n", q[0], q[1], q[2]);
    }
    let load = "10,-20,-100,1,2,-3";
    let (code, out, err) = run(
        &["stiffness", "--robot", &r, "--matrix", "--load", load],
        &input,
    );
    assert_eq!(code, 0, "{err}");
    let header: Vec<&str> = out.lines().next().unwrap().split(',').collect();
    assert_eq!(
        &header[..9],
        &[
            "x",
            "y",
            "z",
            "k_min",
            "k_max",
            "k_min_dir_x",
            "k_min_dir_y",
            "k_min_dir_z",
            "f1"
        ]
    );
    assert_eq!(header[9], "K11");
    assert_eq!(header[44], "K66");
    assert_eq!(
        &header[45..],
        &["dx", "dy", "dz", "drx", "dry", "drz", "status"]
    );
    let wrench = [10.0, -20.0, -100.0, 1.0, 2.0, -3.0];
    for (row, t) in rows(&out).iter().zip(TCPS) {
        let c = Configuration::new(t, axisym::ik::solve(&m, t).unwrap());
        let k = s.at(&m, &c).unwrap();
        assert!(close(num(&row[3]), k.k_min()) && close(num(&row[4]), k.k_max()));
        for i in 0..3 {
            assert!(close(num(&row[5 + i]), k.k_min_direction()[i]));
        }
        let f1 = s.modes(&m, &c, &mass).unwrap().lowest().unwrap();
        assert!(close(num(&row[8]), f1));
        for i in 0..36 {
            assert!(close(num(&row[9 + i]), k.matrix[(i / 6, i % 6)]));
        }
        let u = k.deflection(wrench).unwrap();
        for i in 0..3 {
            assert!(close(num(&row[45 + i]), u.translation[i]));
            assert!(close(num(&row[48 + i]), u.rotation[i]));
        }
        assert_eq!(row[51], "ok");
    }
    // the same poses by their readings: the same figures (to the FK's rounding)
    let (code, by_q, err) = run(&["stiffness", "--robot", &r, "--joints"], &joints);
    assert_eq!(code, 0, "{err}");
    assert!(by_q.starts_with("q1,q2,q3,k_min,"));
    for (a, b) in rows(&by_q).iter().zip(rows(&out)) {
        for i in 3..9 {
            let (x, y) = (num(&a[i]), num(&b[i]));
            assert!((x - y).abs() <= 1e-6 * x.abs().max(1.0), "{x} {y}");
        }
    }
    // degrees: the rotations of the deflection in degrees
    let (code, deg, _) = run(
        &["stiffness", "--robot", &r, "--degrees", "--load", load],
        &input,
    );
    assert_eq!(code, 0);
    let (a, b) = (&rows(&deg)[0], &rows(&out)[0]);
    assert!(close(num(&a[14]), num(&b[50]).to_degrees()));
}

/// Bad input exits 2, names the field, and writes no output file.
#[test]
fn bad_input_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (
            MODEL.replace("drive = 2.0e6", "drive = -2.0e6"),
            "stiffness.drive",
        ),
        (MODEL.replace("g = 2.6e10", "g = 0.0"), "stiffness.beam.g"),
        (
            MODEL.replace(
                "link_ea = [2.0e7, 2.0e7, 1.5e7]",
                "link_ea = [2.0e7, 2.0e7]",
            ),
            "an array of three numbers (one per arm)",
        ),
        (
            MODEL.replace("link_ea = [2.0e7, 2.0e7, 1.5e7]\n", ""),
            "stiffness.link_ea",
        ),
        (MODEL.replace("drive = 2.0e6", "drives = 2.0e6"), "drives"),
    ];
    for (model, field) in cases {
        let r = robot(dir.path(), "tau-triangular", &model);
        let out = dir.path().join("out.csv");
        let (code, _, err) = run(
            &["stiffness", "--robot", &r, "-o", out.to_str().unwrap()],
            "x,y,z\n1.1,0.2,-0.1\n",
        );
        assert_eq!(code, 2, "{field}: {err}");
        assert!(err.contains(field), "{field}: {err}");
        assert!(!out.exists(), "{field}: an output was written");
    }
    let args: [(&[&str], &str); 5] = [
        (&["--load", "1,2"], "--load"),
        (&["--load", "1,2,nan"], "--load"),
        (&["--link-ea", "0"], "--link-ea"),
        (&["--drive", "1,2"], "--drive"),
        (&[], "[stiffness]"),
    ];
    for (extra, what) in args {
        let mut a = vec!["stiffness", "--robot", "tau-triangular"];
        a.extend_from_slice(extra);
        let (code, _, err) = run(&a, "x,y,z\n1.1,0.2,-0.1\n");
        assert_eq!(code, 2, "{what}: {err}");
        assert!(err.contains(what), "{what}: {err}");
    }
    let (code, _, err) = run(
        &["stiffness", "--robot", "tau-triangular", "--link-ea", "2e7"],
        "x,q\n1,2\n",
    );
    assert_eq!(code, 2);
    assert!(err.contains('y'), "{err}");
}

/// A TCP at a direct singularity: the smallest `|det A|` of a scan,
/// refined by golden sections in r and z (|det| is V-shaped across it).
fn direct_singular_tcp(m: &Manipulator) -> [f64; 3] {
    let det = |r: f64, z: f64| {
        let tcp = [r, 0.0, z];
        axisym::ik::solve(m, tcp)
            .ok()
            .and_then(|sol| {
                axisym::analysis::singularities::report(m, &Configuration::new(tcp, sol)).ok()
            })
            .map_or(f64::INFINITY, |rep| rep.direct_det)
    };
    let b = axisym::analysis::workspace::Bounds::of(m);
    let n = 40;
    let (dr, dz) = ((b.r[1] - b.r[0]) / n as f64, (b.z[1] - b.z[0]) / n as f64);
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for j in 0..n {
        for i in 0..n {
            let (r, z) = (
                b.r[0] + (i as f64 + 0.5) * dr,
                b.z[0] + (j as f64 + 0.5) * dz,
            );
            let d = det(r, z);
            if d < best.0 {
                best = (d, r, z);
            }
        }
    }
    let (_, mut r, mut z) = best;
    let golden = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let (x1, x2) = (b - g * (b - a), a + g * (b - a));
            if f(x1) < f(x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        0.5 * (a + b)
    };
    for _ in 0..4 {
        r = golden(&|x| det(x, z), r - dr, r + dr);
        z = golden(&|x| det(r, x), z - dz, z + dz);
    }
    assert!(det(r, z) < 1e-8);
    [r, 0.0, z]
}

/// A pose with no finite stiffness is `singular` with empty fields, one out
/// of reach `unreachable`; no NaN anywhere; exit 1.
#[test]
fn a_pose_with_no_finite_stiffness_gets_its_status_not_nan() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let t = direct_singular_tcp(&m);
    let input = format!("x,y,z\n1.1,0.2,-0.1\n{},{},{}\n9,0,0\n", t[0], t[1], t[2]);
    let (code, out, err) = run(
        &[
            "stiffness",
            "--robot",
            "tau-triangular",
            "--link-ea",
            "2e7",
            "--drive",
            "2e6",
            "--matrix",
            "--load",
            "0,0,-100",
        ],
        &input,
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        !out.to_lowercase().contains("nan") && !out.contains("inf"),
        "{out}"
    );
    let rows = rows(&out);
    assert_eq!(rows[0].last().unwrap(), "ok");
    assert_eq!(rows[1].last().unwrap(), "singular");
    assert_eq!(rows[2].last().unwrap(), "unreachable");
    for row in &rows[1..] {
        assert!(
            row[3..row.len() - 1].iter().all(String::is_empty),
            "{row:?}"
        );
    }
    assert!(
        err.contains("1 singular") && err.contains("1 unreachable"),
        "{err}"
    );
}

/// `workspace --map stiffness --map frequency`: the maps, and a CSV whose
/// every cell is the library's figure at that cell's configuration; the
/// summary's worst cell is the CSV's smallest k_min.
#[test]
fn workspace_maps_stiffness_and_frequency() {
    let dir = tempfile::tempdir().unwrap();
    let r = robot(dir.path(), "tau-triangular", MODEL);
    let m = axisym::robot_file::parse(&std::fs::read_to_string(&r).unwrap()).unwrap();
    let s = Stiffness::new(&m).unwrap();
    let mass = m.spec().mass.clone().unwrap();
    let out = dir.path().join("maps");
    let (code, summary, err) = run(
        &[
            "workspace",
            "--robot",
            &r,
            "--resolution",
            "24",
            "--out",
            out.to_str().unwrap(),
            "--map",
            "stiffness",
            "--map",
            "frequency",
        ],
        "",
    );
    assert_eq!(code, 0, "{err}");
    for map in ["stiffness", "frequency"] {
        let png = std::fs::read(out.join(format!("tau-triangular-{map}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
        let svg = std::fs::read_to_string(out.join(format!("tau-triangular-{map}.svg"))).unwrap();
        assert!(svg.contains("</svg>"));
    }
    let csv = std::fs::read_to_string(out.join("tau-triangular-stiffness.csv")).unwrap();
    assert!(csv.starts_with("r,z,k_min,f1,status\n"));
    let ws = std::fs::read_to_string(out.join("tau-triangular-workspace.csv")).unwrap();
    let mut checked = 0;
    let mut worst = f64::INFINITY;
    for (row, cell) in rows(&csv).iter().zip(rows(&ws)) {
        assert_eq!(row[0], cell[0]);
        assert_eq!(row[1], cell[1]);
        if cell[2] != "reachable" {
            assert!(row[2].is_empty() && row[3].is_empty());
            assert_eq!(row[4], cell[2]);
            continue;
        }
        let conf = Configuration {
            tcp: [num(&row[0]), 0.0, num(&row[1])],
            phi: num(&cell[6]),
            q: [num(&cell[3]), num(&cell[4]), num(&cell[5])],
        };
        match s.at(&m, &conf) {
            Ok(k) => {
                assert_eq!(row[4], "reachable");
                assert!(close(num(&row[2]), k.k_min()), "{row:?}");
                let f1 = s.modes(&m, &conf, &mass).unwrap().lowest().unwrap();
                assert!(close(num(&row[3]), f1), "{row:?}");
                worst = worst.min(k.k_min());
                checked += 1;
            }
            Err(e) => {
                assert_eq!(e.status(), "singular");
                assert_eq!(row[4], "singular");
            }
        }
    }
    assert!(checked > 50, "{checked}");
    assert!(
        summary.contains(&format!("k_min: worst {:.4e} N/um", worst * 1e-6)),
        "{summary}"
    );
    assert!(summary.contains("f1: lowest"), "{summary}");
}

/// `--map` without the tables it needs: exit 2, naming the table, and
/// nothing written.
#[test]
fn workspace_map_without_its_table_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let no_mass = robot(
        dir.path(),
        "tau-triangular",
        &MODEL[..MODEL.find("[mass]").unwrap()],
    );
    let cases = [
        ("tau-triangular", "stiffness", "[stiffness]"),
        (no_mass.as_str(), "frequency", "[mass]"),
    ];
    for (r, map, table) in cases {
        let out = dir.path().join(format!("out-{map}"));
        let (code, _, err) = run(
            &[
                "workspace",
                "--robot",
                r,
                "--resolution",
                "10",
                "--out",
                out.to_str().unwrap(),
                "--map",
                map,
            ],
            "",
        );
        assert_eq!(code, 2, "{err}");
        assert!(err.contains(table) && err.contains("--map"), "{err}");
        assert!(!out.exists(), "{map}: {out:?} was created");
    }
}
