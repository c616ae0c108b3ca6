//! `axisym ik --all`: every solution, one row each.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use assert_cmd::Command;

fn axisym() -> Command {
    Command::cargo_bin("axisym").unwrap()
}

#[test]
fn every_solution_one_row_each_and_unreachable_rows() {
    let out = axisym()
        .args(["ik", "--robot", "tau-triangular", "--all"])
        .write_stdin("x,y,z\n1.2,0,0\n5,0,0\n1.5,0.3,0.1\n")
        .assert()
        .code(1)
        .get_output()
        .stdout
        .clone();
    let text = String::from_utf8(out).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "x,y,z,solution,q1,q2,q3,phi,modes,status"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // the home pose first: solution 1 is on home's branch, in the declared modes
    assert_eq!(rows[0][3], "1");
    assert_eq!(rows[0][8], "RLL");
    let home = axisym::presets::get("tau-triangular").unwrap().home();
    let phi: f64 = rows[0][7].parse().unwrap();
    assert!((phi - home.phi).abs() < 1e-12);
    // solutions are numbered 1.. per pose, every row ok or a single unreachable row
    let first_pose: Vec<_> = rows.iter().take_while(|r| r[0] == "1.2").collect();
    assert!(first_pose.len() >= 2);
    for (n, r) in first_pose.iter().enumerate() {
        assert_eq!(r[3], (n + 1).to_string());
        assert_eq!(r[9], "ok");
        assert!(r[8].chars().all(|c| "RLM".contains(c)) && r[8].len() == 3);
    }
    let unreachable: Vec<_> = rows.iter().filter(|r| r[0] == "5.0").collect();
    assert_eq!(unreachable.len(), 1);
    assert_eq!(unreachable[0][3..], ["", "", "", "", "", "", "unreachable"]);
    assert!(rows.iter().any(|r| r[0] == "1.5" && r[3] == "1"));
}

#[test]
fn degrees_apply_to_every_solution() {
    let run = |extra: &[&str]| {
        let mut args = vec!["ik", "--robot", "symmetric-parallel", "--all"];
        args.extend_from_slice(extra);
        let out = axisym()
            .args(&args)
            .write_stdin("x,y,z\n1.3,0.2,0\n")
            .assert()
            .success()
            .get_output()
            .stdout
            .clone();
        String::from_utf8(out).unwrap()
    };
    let rad = run(&[]);
    let deg = run(&["--degrees"]);
    for (r, d) in rad.lines().skip(1).zip(deg.lines().skip(1)) {
        let r: Vec<&str> = r.split(',').collect();
        let d: Vec<&str> = d.split(',').collect();
        for i in 4..8 {
            let (a, b): (f64, f64) = (r[i].parse().unwrap(), d[i].parse().unwrap());
            assert!((a.to_degrees() - b).abs() < 1e-9);
        }
    }
}
