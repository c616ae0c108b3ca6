//! `axisym fk --all`: every assembly, one row each; `fk`'s statuses.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use assert_cmd::Command;

fn axisym() -> Command {
    Command::cargo_bin("axisym").unwrap()
}

fn stdout(args: &[&str], input: &str, code: i32) -> String {
    let out = axisym()
        .args(args)
        .write_stdin(input.to_string())
        .assert()
        .code(code)
        .get_output()
        .stdout
        .clone();
    String::from_utf8(out).unwrap()
}

#[test]
fn every_assembly_one_row_each_home_first_and_unreachable_rows() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let h = m.home();
    let input = format!("q1,q2,q3\n{},{},{}\n0,0,0\n", h.q[0], h.q[1], h.q[2]);
    let text = stdout(&["fk", "--robot", "tau-quadrilateral", "--all"], &input, 1);
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "q1,q2,q3,solution,x,y,z,phi,assembly,status"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let (rest, home_rows): (Vec<_>, Vec<_>) = rows
        .iter()
        .partition(|r| r[0].parse::<f64>().unwrap().abs() < 1e-12);
    assert!(home_rows.len() >= 2, "{text}");
    // home's assembly first, and it is home
    assert_eq!(home_rows[0][8], "home");
    let v: Vec<f64> = home_rows[0][4..8]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
    for (value, expected) in v.iter().zip(h.tcp) {
        assert!((value - expected).abs() < 1e-9);
    }
    assert!((v[3] - h.phi).abs() < 1e-9);
    for (n, r) in home_rows.iter().enumerate() {
        assert_eq!(r[3], (n + 1).to_string());
        assert_eq!(r[9], "ok");
        assert!(["home", "other", "singular"].contains(&r[8]));
        let p: Vec<f64> = r[4..8].iter().map(|s| s.parse().unwrap()).collect();
        assert!(m.max_closure_error(h.q, [p[0], p[1], p[2]], p[3]) < 1e-9);
    }
    // q = 0 closes no link set: one row, empty fields, unreachable
    assert_eq!(rest.len(), 1);
    assert_eq!(rest[0][3..], ["", "", "", "", "", "", "unreachable"]);
}

#[test]
fn fk_says_unreachable_where_no_assembly_exists() {
    // the first case: this used to say no-convergence
    let text = stdout(
        &["fk", "--robot", "tau-quadrilateral"],
        "q1,q2,q3\n0,0,0\n",
        1,
    );
    let row = text.lines().nth(1).unwrap();
    assert!(row.ends_with(",unreachable"), "{row}");
}

#[test]
fn degrees_apply_to_input_and_yaw() {
    let m = axisym::presets::get("symmetric-parallel").unwrap();
    let q = m.home().q;
    let rad = stdout(
        &["fk", "--robot", "symmetric-parallel", "--all"],
        &format!("q1,q2,q3\n{},{},{}\n", q[0], q[1], q[2]),
        0,
    );
    let deg = stdout(
        &["fk", "--robot", "symmetric-parallel", "--all", "--degrees"],
        &format!(
            "q1,q2,q3\n{},{},{}\n",
            q[0].to_degrees(),
            q[1].to_degrees(),
            q[2].to_degrees()
        ),
        0,
    );
    assert_eq!(rad.lines().count(), deg.lines().count());
    for (r, d) in rad.lines().skip(1).zip(deg.lines().skip(1)) {
        let r: Vec<&str> = r.split(',').collect();
        let d: Vec<&str> = d.split(',').collect();
        for i in 4..7 {
            let (a, b): (f64, f64) = (r[i].parse().unwrap(), d[i].parse().unwrap());
            assert!((a - b).abs() < 1e-9);
        }
        let (a, b): (f64, f64) = (r[7].parse().unwrap(), d[7].parse().unwrap());
        assert!((a.to_degrees() - b).abs() < 1e-7);
        assert_eq!(r[8], d[8]);
    }
}
