//! Every IK method against the semi-numerical one (paper §VI, goal ≤ 1e-9
//! degrees), on the presets and on random manipulators of each special
//! geometry; applicability and `NotApplicable`.

mod common;

use axisym::ik::{self, Method, YawSeed};
use axisym::{presets, IkError, IkSolution, Manipulator, WhyNot};
use common::{
    config_diff, random_manipulator, random_special, Clustering, Rng, Special, CLUSTERINGS,
    SPECIALS,
};
use std::f64::consts::PI;

/// The bound of the issue: 1e-9 degrees on every angle.
const BOUND_DEG: f64 = 1e-9;

/// The methods compared with semi-numerical on `m`: every one that applies
/// but semi-numerical itself.
fn others(m: &Manipulator) -> Vec<Method> {
    m.applicability()
        .methods()
        .filter(|&method| method != Method::SemiNumerical)
        .collect()
}

fn diff_deg(a: &IkSolution, b: &IkSolution) -> f64 {
    config_diff(a.q, a.phi, b.q, b.phi).to_degrees()
}

/// Whether a solution has the coupled arm's parallel links crossed (the
/// anti-parallelogram) where home has them parallel: `φ − q` of the coupled
/// arm is constant on the parallel assembly. The two assemblies meet at a
/// bifurcation (a yaw-merge singularity); past it the semi-numerical method
/// may go on along the crossed one, whose branch invariants match home's,
/// while the parallel method solves the parallel assembly only.
fn crossed(m: &Manipulator, sol: &IkSolution) -> bool {
    if m.applicability().applies(Method::Parallel).is_err() {
        return false;
    }
    let arm = m.structure().coupled_arm();
    let h = m.home();
    axisym::arm::wrap((sol.phi - sol.q[arm]) - (h.phi - h.q[arm])).abs() > 1e-6
}

/// The largest difference (degrees) between `method` and semi-numerical
/// over `poses`, each pose seeded with the semi-numerical solution of the
/// previous one when `path` (continuation), else from the reference seed.
/// Both must succeed or fail together. A path ends (a random pose is
/// skipped) where the semi-numerical solution has crossed parallel links
/// (see [`crossed`]). Returns (worst, solved).
fn compare(m: &Manipulator, method: Method, poses: &[[f64; 3]], path: bool) -> (f64, usize) {
    let mut worst = 0.0_f64;
    let mut solved = 0;
    let mut seed = YawSeed::Reference;
    for &tcp in poses {
        let semi = ik::solve_with(m, tcp, Method::SemiNumerical, seed);
        if semi.as_ref().is_ok_and(|s| crossed(m, s)) {
            if path {
                break;
            }
            continue;
        }
        let other = ik::solve_with(m, tcp, method, seed);
        match (&semi, &other) {
            (Ok(a), Ok(b)) => {
                let d = diff_deg(a, b);
                assert!(
                    d <= BOUND_DEG,
                    "{}: {method} differs from semi-numerical by {d:e} degrees at {tcp:?}: {a:?} vs {b:?}",
                    m.name()
                );
                assert!(m.max_closure_error(b.q, tcp, b.phi) < 1e-10 * m.scale());
                worst = worst.max(d);
                solved += 1;
            }
            (Err(_), Err(_)) => {}
            _ => panic!(
                "{}: at {tcp:?} semi-numerical gives {semi:?} but {method} {other:?}",
                m.name()
            ),
        }
        if path {
            seed = semi.map_or(YawSeed::Reference, |s| YawSeed::Near(s.phi));
        }
    }
    (worst, solved)
}

/// The paper's radial sweep at y = z = 0, 0.5–2.0 m in 1 cm steps.
fn radial_sweep() -> Vec<[f64; 3]> {
    (0..=150)
        .map(|i| [0.5 + 0.01 * i as f64, 0.0, 0.0])
        .collect()
}

fn random_poses(seed: u64, n: usize) -> Vec<[f64; 3]> {
    let mut rng = Rng(seed);
    (0..n)
        .map(|_| {
            let r = rng.range(0.5, 2.0);
            let azimuth = rng.range(-PI, PI);
            [r * azimuth.cos(), r * azimuth.sin(), rng.range(-0.3, 0.3)]
        })
        .collect()
}

/// Which analytical methods each preset admits (its design, DESIGN §2's
/// table): tcp-at-joint, parallel, triangular.
const PRESET_METHODS: [(&str, [bool; 3]); 8] = [
    ("tau-triangular", [false, false, true]),
    ("tau-quadrilateral", [false, false, false]),
    ("tau-parallel", [false, true, false]),
    ("symmetric-parallel", [false, true, false]),
    ("symmetric-quadrilateral", [true, false, false]),
    ("symmetric-triangular", [false, false, true]),
    ("triangular-411-a", [false, false, true]),
    ("triangular-411-b", [false, false, true]),
];

const ANALYTICAL: [Method; 3] = [Method::TcpAtJoint, Method::Parallel, Method::Triangular];

#[test]
fn presets_admit_the_methods_of_their_design() {
    assert_eq!(
        PRESET_METHODS.map(|(n, _)| n).to_vec(),
        presets::names().collect::<Vec<_>>()
    );
    for (name, expected) in PRESET_METHODS {
        let m = presets::get(name).unwrap();
        for (method, applies) in ANALYTICAL.into_iter().zip(expected) {
            assert_eq!(
                m.applicability().applies(method).is_ok(),
                applies,
                "{name}: {method}"
            );
        }
        let auto = m.applicability().auto();
        let first = ANALYTICAL
            .into_iter()
            .zip(expected)
            .find(|(_, a)| *a)
            .map_or(Method::SemiNumerical, |(method, _)| method);
        assert_eq!(auto, first, "{name}");
        assert_eq!(Method::Auto.resolve(&m), Ok(auto));
        for always in [Method::SemiNumerical, Method::Polynomial, Method::Numerical] {
            assert_eq!(always.resolve(&m), Ok(always));
        }
    }
}

#[test]
fn methods_that_do_not_apply_say_why() {
    for (name, expected) in PRESET_METHODS {
        let m = presets::get(name).unwrap();
        for (method, applies) in ANALYTICAL.into_iter().zip(expected) {
            if applies {
                continue;
            }
            let err = ik::solve_with(&m, [1.2, 0.0, 0.0], method, YawSeed::Reference).unwrap_err();
            let IkError::NotApplicable {
                method: name_of,
                why,
            } = err
            else {
                panic!("{name}: {method} gives {err:?}")
            };
            assert_eq!(name_of, method.name());
            match (method, why) {
                (Method::TcpAtJoint, WhyNot::NoJointAtTcp { offsets, .. }) => {
                    assert!(offsets.iter().all(|&o| o > 1e-3), "{name}: {offsets:?}");
                }
                (Method::Parallel, WhyNot::NotParallel { .. }) => {}
                (Method::Triangular, WhyNot::UpperJointsApart { distance, .. }) => {
                    assert!(distance > 1e-3, "{name}: {distance}");
                }
                other => panic!("{name}: unexpected reason {other:?}"),
            }
            assert_eq!(err.status(), "invalid");
            let text = err.to_string();
            assert!(
                text.contains(method.name()) && text.contains("does not apply"),
                "{text}"
            );
            assert_eq!(method.resolve(&m), Err(err));
        }
    }
    // parallel on the Triangular SCARA-Tau, by name in the issue
    let m = presets::get("tau-triangular").unwrap();
    let err = ik::solve_with(&m, [1.0, 0.0, 0.0], Method::Parallel, YawSeed::Reference);
    assert!(matches!(
        err,
        Err(IkError::NotApplicable {
            method: "parallel",
            ..
        })
    ));
}

#[test]
fn presets_every_method_agrees_on_the_radial_sweep() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        for method in others(&m) {
            let (worst, solved) = compare(&m, method, &radial_sweep(), true);
            assert_eq!(solved, 151, "{name}: {method} solves the whole sweep");
            assert!(worst <= BOUND_DEG, "{name}: {method}: {worst:e}");
        }
    }
}

#[test]
fn presets_every_method_agrees_on_random_poses() {
    for (n, name) in presets::names().enumerate() {
        let m = presets::get(name).unwrap();
        let poses = random_poses(0xA11 + n as u64, 150);
        for method in others(&m) {
            let (_, solved) = compare(&m, method, &poses, false);
            assert!(
                solved > 50,
                "{name}: {method}: only {solved} of 150 poses solved"
            );
        }
    }
}

#[test]
fn auto_is_the_chosen_method() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let chosen = m.applicability().auto();
        for tcp in random_poses(7, 40) {
            let a = ik::solve_with(&m, tcp, Method::Auto, YawSeed::Reference);
            let b = ik::solve_with(&m, tcp, chosen, YawSeed::Reference);
            assert_eq!(a, b, "{name} {tcp:?}");
        }
    }
}

/// Poses on a straight line from home towards a random target: home's
/// connected region, where every method must find home's branch.
fn line_from_home(m: &Manipulator, rng: &mut Rng) -> Vec<[f64; 3]> {
    let home = m.home().tcp;
    let s = m.scale();
    let target = [
        home[0] + rng.range(-0.4, 0.4) * s,
        home[1] + rng.range(-0.4, 0.4) * s,
        home[2] + rng.range(-0.2, 0.2) * s,
    ];
    (0..=16)
        .map(|k| {
            let t = k as f64 / 16.0;
            [
                home[0] + t * (target[0] - home[0]),
                home[1] + t * (target[1] - home[1]),
                home[2] + t * (target[2] - home[2]),
            ]
        })
        .collect()
}

#[test]
fn random_special_manipulators_every_method_agrees() {
    for special in SPECIALS {
        let method = match special {
            Special::TcpAtJoint => Method::TcpAtJoint,
            Special::Parallel => Method::Parallel,
            Special::Triangular => Method::Triangular,
        };
        for clustering in CLUSTERINGS {
            if special == Special::Parallel && clustering == Clustering::C411 {
                // The 4/1/1 coupled arm carries both parallelograms: made
                // parallel, they lie in parallel planes and would not keep
                // the platform level (the model rejects it).
                assert!(random_special(1, clustering, special, 1.0).is_none());
                continue;
            }
            let mut built = 0;
            let mut solved = 0;
            let mut seed = 0u64;
            while built < 10 && seed < 2000 {
                seed += 1;
                let scale = [0.3, 1.0, 4.0][(seed % 3) as usize];
                let Some(g) = random_special(seed, clustering, special, scale) else {
                    continue;
                };
                let m = &g.manipulator;
                assert_eq!(
                    m.applicability().applies(method),
                    Ok(()),
                    "{special:?} {clustering:?} seed {seed}"
                );
                built += 1;
                let mut rng = Rng(seed ^ 0x5EED);
                for _ in 0..2 {
                    let poses = line_from_home(m, &mut rng);
                    for other in others(m) {
                        let (_, n) = compare(m, other, &poses, true);
                        if other == method {
                            solved += n;
                        }
                    }
                }
                // the reshaped home is solved exactly by the special method
                let h = m.home();
                let sol = ik::solve_with(m, h.tcp, method, YawSeed::Reference).unwrap();
                assert!(config_diff(sol.q, sol.phi, h.q, h.phi) < 1e-11);
            }
            assert!(
                built >= 5,
                "{special:?} {clustering:?}: only {built} manipulators built"
            );
            assert!(
                solved >= built * 10,
                "{special:?} {clustering:?}: {solved} poses solved"
            );
        }
    }
}

#[test]
fn general_random_manipulators_admit_no_analytical_method() {
    let mut built = 0;
    for seed in 0..200u64 {
        let clustering = CLUSTERINGS[(seed % 3) as usize];
        let Some(g) = random_manipulator(seed, clustering, 1.0) else {
            continue;
        };
        built += 1;
        let a = g.manipulator.applicability();
        for method in ANALYTICAL {
            assert!(a.applies(method).is_err(), "seed {seed}: {method}");
        }
        assert_eq!(a.auto(), Method::SemiNumerical);
        // numerical always applies and agrees near home
        let mut rng = Rng(seed);
        let poses = line_from_home(&g.manipulator, &mut rng);
        compare(&g.manipulator, Method::Numerical, &poses, true);
    }
    assert!(built > 20);
}

/// Paper §II: the IK of the 4/1/1 variants is that of the 3/2/1 ones; here
/// the triangular 4/1/1 presets are solved by the triangular method, whose
/// coupled arm is the arm with two parallelograms.
#[test]
fn the_411_presets_are_solved_by_the_triangular_machinery() {
    for name in ["triangular-411-a", "triangular-411-b"] {
        let m = presets::get(name).unwrap();
        assert_eq!(m.structure().clustering(), "4/1/1");
        let coupled = m.structure().coupled_arm();
        assert_eq!(m.arms()[coupled].links.len(), 4);
        assert_eq!(m.applicability().auto(), Method::Triangular);
        let (worst, solved) = compare(&m, Method::Triangular, &radial_sweep(), true);
        assert_eq!(solved, 151);
        assert!(worst <= BOUND_DEG);
    }
}

#[test]
fn bad_input_is_an_error_for_every_method() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        for method in m.applicability().methods() {
            let err = ik::solve_with(&m, [f64::NAN, 0.0, 0.0], method, YawSeed::Reference);
            assert!(
                matches!(err, Err(IkError::NonFinite { .. })),
                "{name} {method}"
            );
            let err = ik::solve_with(&m, [50.0, 0.0, 0.0], method, YawSeed::Reference).unwrap_err();
            assert_eq!(err.status(), "unreachable", "{name} {method}: {err:?}");
            let sol = ik::solve_with(&m, [1.0, 0.1, 0.0], method, YawSeed::Near(f64::NAN));
            assert!(
                sol.is_ok(),
                "{name} {method}: a NaN seed falls back to the reference"
            );
        }
    }
}

/// Near a tangency of the closed forms (the edge of the workspace, where a
/// circle intersection or a triangle degenerates) rounding in their square
/// roots grows to ~√ε; the methods polish such candidates, so every ok
/// result still closes to 1e-10 m. Bisect each analytical method's reach
/// along radial lines and check the poses right at the edge.
#[test]
fn analytical_methods_close_at_the_edge_of_their_reach() {
    use axisym::ik::{solve_with, Method, YawSeed};
    let mut edges = 0;
    for name in axisym::presets::names() {
        let m = axisym::presets::get(name).unwrap();
        for method in [Method::TcpAtJoint, Method::Parallel, Method::Triangular] {
            if m.applicability().applies(method).is_err() {
                continue;
            }
            for (azimuth, z) in [(0.0f64, 0.0), (0.7, 0.1), (-1.9, -0.15)] {
                let at = |r: f64| [r * azimuth.cos(), r * azimuth.sin(), z];
                let ok = |r: f64| solve_with(&m, at(r), method, YawSeed::Reference).is_ok();
                for (mut inside, mut outside) in [(1.2, 3.0), (1.2, 0.05)] {
                    if !ok(inside) || ok(outside) {
                        continue;
                    }
                    for _ in 0..60 {
                        let mid = 0.5 * (inside + outside);
                        if ok(mid) {
                            inside = mid;
                        } else {
                            outside = mid;
                        }
                    }
                    edges += 1;
                    for k in 0..20 {
                        let r = inside + (inside - outside) * k as f64 * 1e-3;
                        if let Ok(s) = solve_with(&m, at(r), method, YawSeed::Reference) {
                            let e = m.max_closure_error(s.q, at(r), s.phi);
                            assert!(e <= 1e-10, "{name} {method} at r = {r}: closure {e:e}");
                        }
                    }
                }
            }
        }
    }
    assert!(edges >= 10, "only {edges} edges found");
}
