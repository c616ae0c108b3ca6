//! Every preset: structure, home, and the round trips over its workspace.

mod common;

use axisym::fk::{self, FkSeed};
use axisym::{ik, presets};
use common::{config_diff, Rng};

const EXPECTED: [(&str, &str); 8] = [
    ("tau-triangular", "3/2/1"),
    ("tau-quadrilateral", "3/2/1"),
    ("tau-parallel", "3/2/1"),
    ("symmetric-parallel", "2/2/2"),
    ("symmetric-quadrilateral", "2/2/2"),
    ("symmetric-triangular", "2/2/2"),
    ("triangular-411-a", "4/1/1"),
    ("triangular-411-b", "4/1/1"),
];

#[test]
fn every_preset_is_listed_valid_and_of_its_clustering() {
    let names: Vec<&str> = presets::names().collect();
    assert_eq!(names, EXPECTED.map(|(n, _)| n).to_vec());
    for (name, clustering) in EXPECTED {
        let m = presets::get(name).unwrap_or_else(|| panic!("{name} is valid"));
        assert_eq!(m.structure().clustering(), clustering, "{name}");
        assert!(presets::description(name).unwrap().contains("axisym's own"));
        let h = m.home();
        assert!(m.max_closure_error(h.q, h.tcp, h.phi) < 1e-12, "{name}");
        let sol = ik::solve(&m, h.tcp).unwrap();
        assert!(config_diff(sol.q, sol.phi, h.q, h.phi) < 1e-12, "{name}");
    }
}

/// The TCP sits in the centre between the four parallelogram joints; for
/// the Quadrilateral Symmetric SCARA that centre has P31's horizontal position.
#[test]
fn tcp_is_the_centre_of_the_parallelogram_joints() {
    for (name, _) in EXPECTED {
        let m = presets::get(name).unwrap();
        let mut centre = [0.0, 0.0];
        let mut n = 0usize;
        for (arm, links) in m.structure().parallelograms() {
            for &link in &links[..2] {
                let p = m.arms()[arm].links[link].p;
                centre[0] += p[0];
                centre[1] += p[1];
                n += 1;
            }
        }
        assert_eq!(n, 4, "{name}");
        assert!(
            centre[0].abs() < 1e-12 && centre[1].abs() < 1e-12,
            "{name}: {centre:?}"
        );
    }
    let m = presets::get("symmetric-quadrilateral").unwrap();
    let p31 = m.arms()[2].links[0].p;
    assert!(p31[0].abs() < 1e-15 && p31[1].abs() < 1e-15);
}

/// The shipped example path: the paper's radial sweep, 0.5 m to 2.0 m at
/// y = z = 0, is solved on every preset, cold and along the path alike.
#[test]
fn radial_sweep_is_reachable_on_every_preset() {
    for (name, _) in EXPECTED {
        let m = presets::get(name).unwrap();
        let mut path = ik::PathIk::new(&m);
        for i in 0..=150 {
            let tcp = [0.5 + 0.01 * i as f64, 0.0, 0.0];
            let warm = path
                .solve(tcp)
                .unwrap_or_else(|e| panic!("{name} at {tcp:?}: {e}"));
            let cold = ik::solve(&m, tcp).unwrap();
            assert!(
                config_diff(warm.q, warm.phi, cold.q, cold.phi) < 1e-12,
                "{name} {tcp:?}"
            );
            assert!(m.max_closure_error(warm.q, tcp, warm.phi) < 1e-12);
        }
    }
}

/// Random poses across each preset's workspace: IK then FK gives back the
/// TCP to 1e-9 m, FK then IK gives back q to 1e-9 rad, and every solution
/// closes all six link equations to 1e-10 m.
#[test]
fn round_trips_over_the_workspace() {
    for (name, _) in EXPECTED {
        let m = presets::get(name).unwrap();
        let mut rng = Rng(0x5eed ^ name.len() as u64);
        let (mut solved, mut tried) = (0, 0);
        // the same configurations as one path of large jumps: Newton from
        // the previous pose does not settle, and the elimination must still
        // pick home's assembly (not the solution nearest the previous pose)
        let mut jumps = fk::PathFk::new(&m);
        while tried < 600 {
            tried += 1;
            let r = rng.range(0.3, 2.3);
            let azimuth = rng.range(-std::f64::consts::PI, std::f64::consts::PI);
            let tcp = [r * azimuth.cos(), r * azimuth.sin(), rng.range(-0.4, 0.4)];
            let Ok(sol) = ik::solve(&m, tcp) else {
                continue;
            };
            solved += 1;
            let closure = m.max_closure_error(sol.q, tcp, sol.phi);
            assert!(closure <= 1e-10, "{name} {tcp:?}: closure {closure}");
            let back = fk::solve(&m, sol.q, FkSeed::Home)
                .unwrap_or_else(|e| panic!("{name} FK at {tcp:?} q {:?}: {e}", sol.q));
            let d = (0..3)
                .map(|i| (back.tcp[i] - tcp[i]).abs())
                .fold(0.0, f64::max);
            assert!(d <= 1e-9, "{name} {tcp:?}: FK∘IK error {d} m");
            let along = jumps
                .solve(sol.q)
                .unwrap_or_else(|e| panic!("{name} path FK at {tcp:?} q {:?}: {e}", sol.q));
            let d = (0..3)
                .map(|i| (along.tcp[i] - tcp[i]).abs())
                .fold(0.0, f64::max);
            assert!(
                d <= 1e-9,
                "{name} {tcp:?}: FK∘IK error {d} m along the path"
            );
            let again = ik::solve(&m, back.tcp).unwrap();
            let dq = config_diff(again.q, again.phi, sol.q, sol.phi);
            assert!(dq <= 1e-9, "{name} {tcp:?}: IK∘FK error {dq} rad");
        }
        assert!(
            solved >= 200,
            "{name}: only {solved} of {tried} random poses reachable"
        );
    }
}

/// Axis symmetry: rotating the TCP about the axis rotates every arm angle
/// and the yaw by the same angle.
#[test]
fn axis_symmetry() {
    for (name, _) in EXPECTED {
        let m = presets::get(name).unwrap();
        let tcp = [1.3, 0.1, 0.05];
        let base = ik::solve(&m, tcp).unwrap();
        for alpha in [-2.5f64, -0.7, 0.3, 1.9, 3.1] {
            let (s, c) = alpha.sin_cos();
            let rotated = [c * tcp[0] - s * tcp[1], s * tcp[0] + c * tcp[1], tcp[2]];
            let sol = ik::solve(&m, rotated).unwrap();
            let expected = base.q.map(|q| q + alpha);
            assert!(
                config_diff(sol.q, sol.phi, expected, base.phi + alpha) < 1e-10,
                "{name} {alpha}"
            );
        }
    }
}
