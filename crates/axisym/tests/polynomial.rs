//! The all-solutions solver against the semi-numerical one and against a
//! dense scan of the paper's own equation for every mode combination.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use axisym::arm::{self, wrap};
use axisym::ik::{self, polynomial};
use axisym::{Manipulator, WorkingMode};
use common::{paper_f_in, platform_joint, random_manipulator, Clustering, Rng, CLUSTERINGS};
use proptest::prelude::*;

/// Every yaw at which the coupled arm closes, in any mode combination, from
/// a scan of `n` points over [−π, π] with bisection on each sign change.
fn scanned_yaws(m: &Manipulator, tcp: [f64; 3], n: usize) -> Vec<f64> {
    use WorkingMode::{Left, Right};
    let mut out = vec![];
    for modes in [[Right, Right], [Right, Left], [Left, Right], [Left, Left]] {
        let at = |i: usize| -std::f64::consts::PI + std::f64::consts::TAU * i as f64 / n as f64;
        for i in 0..n {
            let (a, b) = (at(i), at(i + 1));
            let (Some(fa), Some(fb)) = (paper_f_in(m, tcp, a, modes), paper_f_in(m, tcp, b, modes))
            else {
                continue;
            };
            // a sign change that is not the ±π wrap of the angle difference
            if fa.signum() == fb.signum() || (fa - fb).abs() > 1.0 {
                continue;
            }
            let (mut lo, mut hi, mut flo) = (a, b, fa);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                let Some(fm) = paper_f_in(m, tcp, mid, modes) else {
                    break;
                };
                if fm.signum() == flo.signum() {
                    lo = mid;
                    flo = fm;
                } else {
                    hi = mid;
                }
            }
            out.push(0.5 * (lo + hi));
        }
    }
    out
}

/// Whether the arms other than the coupled one reach their platform joints
/// at this yaw (else the yaw gives no IK solution).
fn others_reach(m: &Manipulator, tcp: [f64; 3], phi: f64) -> bool {
    m.structure().single_arms().iter().all(|&(arm, link)| {
        let link = &m.arms()[arm].links[link];
        let p = platform_joint(link, tcp, phi);
        matches!(arm::geometric(link, p), arm::ArmRoots::Two { .. })
    })
}

fn check_pose(m: &Manipulator, tcp: [f64; 3]) -> Result<usize, TestCaseError> {
    let all = polynomial::solve_all(m, tcp).unwrap();
    for s in &all {
        let closure = m.max_closure_error(s.q, tcp, s.phi);
        prop_assert!(closure <= 1e-10, "closure {closure} m at {tcp:?}: {s:?}");
    }
    if let Ok(semi) = ik::solve(m, tcp) {
        prop_assert!(
            all.iter().any(|s| s.home_branch
                && (0..3).all(|i| wrap(s.q[i] - semi.q[i]).abs() < 1e-9)
                && wrap(s.phi - semi.phi).abs() < 1e-9),
            "semi-numerical {semi:?} not among {all:?}"
        );
    }
    for phi in scanned_yaws(m, tcp, 20_000) {
        if !others_reach(m, tcp, phi) {
            continue;
        }
        prop_assert!(
            all.iter().any(|s| wrap(s.phi - phi).abs() < 1e-7),
            "scanned yaw {phi} missing at {tcp:?}: {:?}",
            all.iter().map(|s| s.phi).collect::<Vec<_>>()
        );
    }
    Ok(all.len())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn finds_every_solution_on_random_manipulators(
        seed in any::<u64>(),
        c in prop::sample::select(CLUSTERINGS.to_vec()),
        dt in prop::array::uniform3(-0.4f64..0.4),
    ) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let tcp = [g.tcp[0] + dt[0], g.tcp[1] + dt[1], g.tcp[2] + dt[2]];
        check_pose(&g.manipulator, tcp)?;
    }
}

#[test]
fn finds_every_solution_on_the_presets() {
    for name in axisym::presets::names() {
        let m = axisym::presets::get(name).unwrap();
        let mut rng = Rng(0xa11 ^ name.len() as u64);
        let mut total = 0;
        for _ in 0..12 {
            let r = rng.range(0.4, 2.1);
            let azimuth = rng.range(-3.1, 3.1);
            let tcp = [r * azimuth.cos(), r * azimuth.sin(), rng.range(-0.3, 0.3)];
            total += check_pose(&m, tcp).unwrap();
        }
        assert!(total > 0, "{name}: no solutions at all");
    }
}

/// The home configuration is among the solutions and sorts first.
#[test]
fn home_branch_solution_comes_first() {
    for name in axisym::presets::names() {
        let m = axisym::presets::get(name).unwrap();
        let h = m.home();
        let all = polynomial::solve_all(&m, h.tcp).unwrap();
        let first = all.as_slice()[0];
        assert!(first.home_branch, "{name}");
        assert!(wrap(first.phi - h.phi).abs() < 1e-12, "{name}");
        let letters: String = m.arms().iter().map(|a| a.mode.letter()).collect();
        assert_eq!(first.mode_letters(), letters);
    }
}

/// A root at φ = π exactly (where t = tan(φ/2) is infinite) is found: a
/// manipulator whose home yaw is π.
#[test]
fn root_at_yaw_pi_is_found() {
    for seed in 0..200u64 {
        let Some(g) = random_manipulator(seed, Clustering::C321, 1.0) else {
            continue;
        };
        // rotate the platform frame so that home's yaw becomes exactly π
        let mut spec = g.manipulator.spec().clone();
        let delta = std::f64::consts::PI - g.phi;
        let (s, c) = delta.sin_cos();
        for arm in spec.arms.iter_mut() {
            for link in arm.links.iter_mut() {
                let [x, y, z] = link.p;
                // P = R(φ) p = R(π) R(−δ) p: store p' = R(−δ) p
                link.p = [c * x + s * y, -s * x + c * y, z];
            }
        }
        spec.home.yaw = std::f64::consts::PI;
        let Ok(m) = Manipulator::new(spec) else {
            continue;
        };
        let all = polynomial::solve_all(&m, g.tcp).unwrap();
        assert!(
            all.iter()
                .any(|s| s.home_branch && wrap(s.phi - std::f64::consts::PI).abs() < 1e-9),
            "{:?}",
            all.iter().map(|s| s.phi).collect::<Vec<_>>()
        );
        return;
    }
    panic!("no random manipulator built");
}
