//! Property tests on randomly generated manipulators of every clustering.

mod common;

use axisym::fk::{self, FkSeed};
use axisym::ik::{self, semi_numerical, YawSeed};
use axisym::Manipulator;
use common::{config_diff, connected, paper_f, random_manipulator, Clustering, CLUSTERINGS};
use proptest::prelude::*;

fn clustering() -> impl Strategy<Value = Clustering> {
    prop::sample::select(CLUSTERINGS.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// IK of home gives back home, and the generated configuration closes.
    #[test]
    fn home_solves_to_itself(seed in any::<u64>(), c in clustering()) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        prop_assert!(m.max_closure_error(g.q, g.tcp, g.phi) < 1e-12);
        let sol = ik::solve(m, g.tcp).unwrap();
        prop_assert!(config_diff(sol.q, sol.phi, g.q, g.phi) < 1e-9,
            "{:?} vs {:?} {}", sol, g.q, g.phi);
    }

    /// IK at configurations near home returns the configuration they were
    /// generated from (by FK of perturbed arm angles), cold and warm.
    #[test]
    fn ik_near_home_returns_generating_configuration(
        seed in any::<u64>(), c in clustering(),
        dq in prop::array::uniform3(-0.05f64..0.05),
    ) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        // Next to a direct singularity at home, home's assembly can meet
        // another one and vanish within the perturbation: the configuration
        // generated is then not near home's (see round_trips_along_a_path).
        if axisym::analysis::analyze(m, g.tcp).map_or(true, |a| a.singularity.nearest() < 1e-2) {
            return Ok(());
        }
        let q = [g.q[0] + dq[0], g.q[1] + dq[1], g.q[2] + dq[2]];
        let Ok(pose) = fk::solve(m, q, FkSeed::Home) else { return Ok(()) };
        let closure = m.max_closure_error(q, pose.tcp, pose.phi);
        prop_assert!(closure < 1e-10, "FK closure {closure}");
        let cold = ik::solve(m, pose.tcp).unwrap();
        prop_assert!(config_diff(cold.q, cold.phi, q, pose.phi) < 1e-9,
            "cold {:?} vs q {:?} phi {}", cold, q, pose.phi);
        let warm = semi_numerical::solve(m, pose.tcp, YawSeed::Near(g.phi)).unwrap();
        prop_assert!(config_diff(warm.q, warm.phi, q, pose.phi) < 1e-9);
        prop_assert!(m.max_closure_error(cold.q, pose.tcp, cold.phi) < 1e-10);
    }

    /// The solver's yaw is a root of the paper's own equation (14)/(15),
    /// evaluated independently with the geometric sub-problem, on home's
    /// branch: f crosses zero there in the same direction as at home.
    #[test]
    fn yaw_is_the_papers_root(
        seed in any::<u64>(), c in clustering(),
        dt in prop::array::uniform3(-0.03f64..0.03),
    ) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        let tcp = [g.tcp[0] + dt[0], g.tcp[1] + dt[1], g.tcp[2] + dt[2]];
        if !connected(m, tcp) {
            return Ok(());
        }
        let sol = ik::solve(m, tcp).unwrap();
        let f = paper_f(m, tcp, sol.phi).expect("reachable at the solution");
        prop_assert!(f.abs() < 1e-9, "f(phi) = {f}");
        // DESIGN §2's branch invariant, evaluated independently: f crosses
        // zero at the solver's yaw in the same direction as at home's.
        let slope = |tcp: [f64; 3], phi: f64| {
            let h = 1e-6;
            match (paper_f(m, tcp, phi - h), paper_f(m, tcp, phi + h)) {
                (Some(a), Some(b)) => Some((b - a) / (2.0 * h)),
                _ => None,
            }
        };
        let (Some(at_home), Some(here)) = (slope(g.tcp, g.phi), slope(tcp, sol.phi)) else {
            return Ok(());
        };
        prop_assert!(
            (at_home > 0.0) == (here > 0.0),
            "home's slope {at_home}, the solution's {here}"
        );
    }

    /// Nothing depends on arm order or link order: reversing both gives the
    /// same solution with the arm angles reversed.
    #[test]
    fn arm_and_link_order_do_not_matter(
        seed in any::<u64>(), c in clustering(),
        dt in prop::array::uniform3(-0.1f64..0.1),
    ) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        let mut spec = m.spec().clone();
        spec.arms.reverse();
        for arm in spec.arms.iter_mut() {
            arm.links.reverse();
        }
        let reversed = Manipulator::new(spec).unwrap();
        let tcp = [g.tcp[0] + dt[0], g.tcp[1] + dt[1], g.tcp[2] + dt[2]];
        match (ik::solve(m, tcp), ik::solve(&reversed, tcp)) {
            (Ok(a), Ok(b)) => {
                let qb = [b.q[2], b.q[1], b.q[0]];
                prop_assert!(config_diff(a.q, a.phi, qb, b.phi) < 1e-9, "{a:?} vs {b:?}");
            }
            (Err(a), Err(b)) => prop_assert_eq!(a.status(), b.status()),
            (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
        }
    }

    /// Nothing depends on where heights are measured from: shifting every
    /// upper-arm joint and the TCP by the same height changes nothing.
    #[test]
    fn height_datum_does_not_matter(seed in any::<u64>(), c in clustering(), shift in -2.0f64..2.0) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        let mut spec = m.spec().clone();
        for arm in spec.arms.iter_mut() {
            for link in arm.links.iter_mut() {
                link.h += shift;
            }
        }
        spec.home.tcp[2] += shift;
        let shifted = Manipulator::new(spec).unwrap();
        let tcp = [g.tcp[0] + 0.02, g.tcp[1] - 0.03, g.tcp[2] + 0.01];
        match (ik::solve(m, tcp), ik::solve(&shifted, [tcp[0], tcp[1], tcp[2] + shift])) {
            (Ok(a), Ok(b)) => prop_assert!(config_diff(a.q, a.phi, b.q, b.phi) < 1e-9),
            (Err(a), Err(b)) => prop_assert_eq!(a.status(), b.status()),
            (a, b) => prop_assert!(false, "{a:?} vs {b:?}"),
        }
    }

    /// IK∘FK and FK∘IK on random manipulators away from home, along the
    /// straight path from home (a cold forward solve can be ambiguous on
    /// such manipulators: two platform poses with the same arm angles may
    /// both be reachable from home; along a path the tracker follows the
    /// robot's own).
    #[test]
    fn round_trips_along_a_path(seed in any::<u64>(), c in clustering(), dt in prop::array::uniform3(-0.3f64..0.3)) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        if !connected(m, [g.tcp[0] + dt[0], g.tcp[1] + dt[1], g.tcp[2] + dt[2]]) {
            return Ok(());
        }
        // Near a direct singularity two assemblies nearly coincide and the
        // forward problem is ill-posed: the round trip is checked on paths
        // that stay away from singularities.
        let near_singular = (0..=32).any(|k| {
            let t = k as f64 / 32.0;
            let tcp = [g.tcp[0] + t * dt[0], g.tcp[1] + t * dt[1], g.tcp[2] + t * dt[2]];
            axisym::analysis::analyze(m, tcp).map_or(true, |a| a.singularity.nearest() < 1e-3)
        });
        if near_singular {
            return Ok(());
        }
        let mut ik_path = ik::PathIk::new(m);
        let mut fk_path = fk::PathFk::new(m);
        for k in 0..=32 {
            let t = k as f64 / 32.0;
            let tcp = [g.tcp[0] + t * dt[0], g.tcp[1] + t * dt[1], g.tcp[2] + t * dt[2]];
            let sol = ik_path.solve(tcp).unwrap();
            prop_assert!(m.max_closure_error(sol.q, tcp, sol.phi) < 1e-10);
            let back = fk_path.solve(sol.q).unwrap();
            let d = (0..3).map(|i| (back.tcp[i] - tcp[i]).abs()).fold(0.0, f64::max);
            // The arm angles carry rounding (~1e-15 rad), which reaches the
            // TCP through ∂x/∂q: large near a direct singularity, which a
            // random manipulator's path may pass close to.
            let gain = axisym::analysis::analyze(m, tcp)
                .ok()
                .and_then(|a| a.fk)
                .map_or(f64::INFINITY, |j| j.dx_dq.amax());
            prop_assert!(d < 1e-9 + 1e-14 * gain, "FK∘IK error {d} m at step {k} (|∂x/∂q| {gain:e})");
            let again = ik::semi_numerical::solve(m, back.tcp, YawSeed::Near(back.phi)).unwrap();
            prop_assert!(config_diff(again.q, again.phi, sol.q, sol.phi) < 1e-9);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    /// The cheap out-of-reach proof never claims a TCP the solvers reach:
    /// over a random manipulator's workspace box, wherever
    /// `provably_unreachable` holds, the semi-numerical method fails with
    /// status `unreachable` from the reference seed and from random yaws,
    /// and the polynomial method finds no solution at all.
    #[test]
    fn provably_unreachable_is_never_reachable(
        seed in any::<u64>(), c in clustering(),
        cells in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, -3.2f64..3.2, -3.2f64..3.2), 40),
    ) {
        let Some(g) = random_manipulator(seed, c, 1.0) else { return Ok(()) };
        let m = &g.manipulator;
        let b = axisym::analysis::workspace::Bounds::of(m);
        for (u, v, azimuth, yaw) in cells {
            let r = b.r[0] + u * (b.r[1] - b.r[0]);
            let z = b.z[0] + v * (b.z[1] - b.z[0]);
            let tcp = [r * azimuth.cos(), r * azimuth.sin(), z];
            if !semi_numerical::provably_unreachable(m, tcp) {
                continue;
            }
            for s in [YawSeed::Reference, YawSeed::Near(yaw)] {
                let e = semi_numerical::solve(m, tcp, s);
                prop_assert!(e.as_ref().is_err_and(|e| e.status() == "unreachable"),
                    "{tcp:?} {s:?}: {e:?}");
            }
            let all = ik::polynomial::solve_all(m, tcp).unwrap();
            prop_assert!(all.is_empty(), "{tcp:?}: {} solutions", all.len());
        }
    }
}

/// Two roots of the coupled arm valid by the branch rule (its working
/// modes, home's yaw branch) can complete on opposite sides of a direct
/// singularity. On this random 3/2/1 near one, Newton from the reference
/// seed and from home's yaw settles on the root in another assembly; the IK
/// goes on to the one in home's, which is the pose FK found from home's
/// (found by `ik_near_home_returns_generating_configuration`).
#[test]
fn a_root_in_another_assembly_gives_way_to_home_s() {
    let g = random_manipulator(16_494_893_145_891_121_014, Clustering::C321, 1.0).unwrap();
    let m = &g.manipulator;
    let q = [
        g.q[0] + 0.032_319_476_949_147_066,
        g.q[1] + 0.043_964_904_619_915_2,
        g.q[2] + 0.008_793_804_916_489_22,
    ];
    let pose = fk::solve(m, q, FkSeed::Home).unwrap();
    // the other valid root is there: same working modes, another assembly
    let all = ik::polynomial::solve_all(m, pose.tcp).unwrap();
    let home = all.iter().find(|s| s.home_branch).unwrap();
    assert!(all
        .iter()
        .any(|s| !s.home_branch && s.modes == home.modes && (s.phi - home.phi).abs() > 1.0));
    for seed in [YawSeed::Reference, YawSeed::Near(g.phi)] {
        for method in [ik::Method::SemiNumerical, ik::Method::Polynomial] {
            let sol = ik::solve_with(m, pose.tcp, method, seed).unwrap();
            assert!(
                config_diff(sol.q, sol.phi, q, pose.phi) < 1e-9,
                "{method:?} {seed:?}: {sol:?}"
            );
        }
    }
}
