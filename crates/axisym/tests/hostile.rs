//! The stable-Rust fuzz harness (cargo-fuzz needs a nightly toolchain; see
//! docs/guide/performance.md, "Guarantees"): arbitrary robot-file text, arbitrary
//! manipulator descriptions and arbitrary poses, including zero, negative,
//! huge, tiny, NaN and infinite numbers. Nothing may panic; every `Ok` is
//! finite and closes all six links. The SIMD batch path (`ik::lanes`,
//! `batch::ik`) gets every hostile pose in each lane next to good ones: the
//! same statuses as the scalar path, the same angles within 1e-12 rad.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use axisym::analysis::{self, Configuration};
use axisym::fk::{self, FkSeed, FkSolution};
use axisym::ik::{self, lanes, polynomial, semi_numerical, IkSolution, Method, YawSeed};
use axisym::{Arm, Home, IkError, Link, Manipulator, ManipulatorSpec, WorkingMode};
use common::{config_diff, random_manipulator, CLUSTERINGS};
use proptest::prelude::*;

/// Closure an `Ok` result must reach, times the manipulator's scale.
const CLOSURE: f64 = 1e-9;

/// A hostile number: ordinary values most of the time, else the edges of f64.
fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -2.0..2.0_f64,
        1 => Just(0.0),
        1 => Just(-0.0),
        1 => Just(1e300),
        1 => Just(-1e300),
        1 => Just(1e-300),
        1 => Just(f64::MIN_POSITIVE / 4.0), // subnormal
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
        1 => any::<f64>(),
    ]
}

fn link() -> impl Strategy<Value = Link> {
    (
        hostile(),
        hostile(),
        hostile(),
        [hostile(), hostile(), hostile()],
        hostile(),
    )
        .prop_map(|(a, h, l, p, theta)| Link { a, h, l, p, theta })
}

fn mode() -> impl Strategy<Value = WorkingMode> {
    prop_oneof![Just(WorkingMode::Left), Just(WorkingMode::Right)]
}

fn spec() -> impl Strategy<Value = ManipulatorSpec> {
    (
        prop::collection::vec((mode(), prop::collection::vec(link(), 0..5)), 0..5),
        [hostile(), hostile(), hostile()],
        hostile(),
    )
        .prop_map(|(arms, tcp, yaw)| ManipulatorSpec {
            name: "fuzz".into(),
            description: String::new(),
            home: Home { tcp, yaw, q: None },
            arms: arms
                .into_iter()
                .map(|(mode, links)| Arm {
                    mode,
                    links,
                    offset: 0.0,
                })
                .collect(),
            limits: Default::default(),
            drives: Default::default(),
            mass: None,
            stiffness: None,
        })
}

/// A preset's description with one number replaced by a hostile one: close
/// enough to valid that validation gets deep.
fn perturbed_preset() -> impl Strategy<Value = ManipulatorSpec> {
    (0..8usize, 0..3usize, 0..4usize, 0..8usize, hostile()).prop_map(
        |(preset, arm, link, field, value)| {
            let names: Vec<&str> = axisym::presets::names().collect();
            let mut spec = axisym::presets::spec(names[preset % names.len()]).unwrap();
            let links = &mut spec.arms[arm].links;
            let n = links.len();
            let l = &mut links[link % n];
            match field {
                0 => l.a = value,
                1 => l.h = value,
                2 => l.l = value,
                3 => l.p[0] = value,
                4 => l.p[2] = value,
                5 => l.theta = value,
                6 => spec.home.tcp[1] = value,
                _ => spec.home.yaw = value,
            }
            spec
        },
    )
}

/// A valid manipulator: a preset, or a random one at millimetre, metre or
/// 100-metre scale.
fn manipulator(pick: u64) -> Manipulator {
    let names: Vec<&str> = axisym::presets::names().collect();
    if pick % 3 == 0 {
        return axisym::presets::get(names[(pick / 3) as usize % names.len()]).unwrap();
    }
    let scale = [1e-3, 1.0, 100.0][(pick / 3 % 3) as usize];
    for seed in pick.. {
        if let Some(g) = random_manipulator(seed, CLUSTERINGS[(pick % 3) as usize], scale) {
            return g.manipulator;
        }
    }
    unreachable!()
}

/// A hostile TCP for `m`: ordinary poses in and around the workspace, on
/// the axis, and the edges of f64.
fn tcp_of(m: &Manipulator, raw: [f64; 3], kind: u8) -> [f64; 3] {
    let s = m.scale();
    match kind % 4 {
        // in and around the workspace
        0 | 1 => raw.map(|v| {
            if v.is_finite() && v.abs() <= 2.0 {
                v * s
            } else {
                v
            }
        }),
        // on the axis
        2 => [0.0, 0.0, raw[2]],
        // near home
        _ => {
            let h = m.home().tcp;
            [0, 1, 2].map(|i| {
                if raw[i].is_finite() && raw[i].abs() <= 2.0 {
                    h[i] + 0.2 * raw[i] * s
                } else {
                    raw[i]
                }
            })
        }
    }
}

fn check_ok(m: &Manipulator, what: &str, tcp: [f64; 3], q: [f64; 3], phi: f64) {
    assert!(
        q.iter().chain(&tcp).all(|v| v.is_finite()) && phi.is_finite(),
        "{what} on {}: non-finite Ok at tcp {tcp:?}: q {q:?}, phi {phi}",
        m.name()
    );
    let err = m.max_closure_error(q, tcp, phi);
    assert!(
        err <= CLOSURE * m.scale(),
        "{what} on {}: Ok at tcp {tcp:?} misses closure by {err:e} m (scale {})",
        m.name(),
        m.scale()
    );
}

/// Every IK and FK entry point, and the analysis, at one TCP.
fn exercise(m: &Manipulator, tcp: [f64; 3], seed_phi: f64) {
    for seed in [YawSeed::Reference, YawSeed::Near(seed_phi)] {
        for method in Method::ALL {
            if let Ok(sol) = ik::solve_with(m, tcp, method, seed) {
                check_ok(m, method.name(), tcp, sol.q, sol.phi);
                // FK back from the IK's angles, seeded and not
                for fk_seed in [
                    FkSeed::Home,
                    FkSeed::Near {
                        q: sol.q,
                        pose: FkSolution { tcp, phi: sol.phi },
                    },
                ] {
                    if let Ok(f) = fk::solve(m, sol.q, fk_seed) {
                        check_ok(m, "fk", f.tcp, sol.q, f.phi);
                    }
                }
            }
        }
    }
    if let Ok(all) = polynomial::solve_all(m, tcp) {
        for s in all.iter() {
            check_ok(m, "solve_all", tcp, s.q, s.phi);
        }
    }
    if let Ok(sol) = ik::solve(m, tcp) {
        check_ok(m, "ik::solve", tcp, sol.q, sol.phi);
    }
    let mut path = ik::PathIk::new(m);
    for t in [tcp, m.home().tcp, tcp] {
        if let Ok(sol) = path.solve(t) {
            check_ok(m, "PathIk", t, sol.q, sol.phi);
        }
    }
    if let Ok(a) = analysis::analyze(m, tcp) {
        let c = a.configuration;
        check_ok(m, "analyze", c.tcp, c.q, c.phi);
        assert!(a.singularity.nearest().is_finite() || a.singularity.nearest().is_infinite());
    }
    simd_path(m, tcp);
}

/// Largest difference (rad) between a SIMD lane and the scalar solver.
const AGREE: f64 = 1e-12;

/// The SIMD result of `tcp` against the scalar solver's: the same status,
/// angles within [`AGREE`], and an `Ok` closes.
fn same_as_scalar(m: &Manipulator, what: &str, tcp: [f64; 3], got: &Result<IkSolution, IkError>) {
    let want = semi_numerical::solve(m, tcp, YawSeed::Reference);
    match (got, &want) {
        (Ok(a), Ok(b)) => {
            check_ok(m, what, tcp, a.q, a.phi);
            let d = config_diff(a.q, a.phi, b.q, b.phi);
            assert!(
                d <= AGREE,
                "{what} on {}: tcp {tcp:?}: {a:?} vs scalar {b:?} ({d:e} rad)",
                m.name()
            );
        }
        (Err(a), Err(b)) => assert_eq!(a, b, "{what} on {}: tcp {tcp:?}", m.name()),
        _ => panic!(
            "{what} on {}: tcp {tcp:?}: {got:?} vs scalar {want:?}",
            m.name()
        ),
    }
}

/// The hostile pose in each of the four lanes, the others good (home and
/// poses near it) or hostile too; and a batch of such groups plus a tail.
fn simd_path(m: &Manipulator, tcp: [f64; 3]) {
    let h = m.home().tcp;
    let s = 0.05 * m.scale();
    let good = [h, [h[0] + s, h[1], h[2]], [h[0], h[1] - s, h[2] + s], h];
    for backend in lanes::Backend::ALL {
        let what = format!("lanes on {backend:?}");
        for lane in 0..lanes::LANES {
            let mut four = good;
            four[lane] = tcp;
            let out = lanes::solve4_on(backend, m, &four);
            for (t, r) in four.iter().zip(&out) {
                same_as_scalar(m, &what, *t, r);
            }
            // a lane the SIMD code solved itself is the scalar solver's solution
            for (t, r) in four.iter().zip(lanes::try4_on(backend, m, &four)) {
                if let Some(sol) = r {
                    same_as_scalar(m, &what, *t, &Ok(sol));
                }
            }
        }
        // every lane hostile
        let out = lanes::solve4_on(backend, m, &[tcp; lanes::LANES]);
        for r in &out {
            same_as_scalar(m, &what, tcp, r);
        }
    }
    // through the batch: groups of four and a tail of three
    let tcps = [tcp, good[1], tcp, good[2], good[0], tcp, tcp];
    let mut out = vec![Err(IkError::OtherAssembly); tcps.len()];
    axisym::batch::ik(m, &tcps, &mut out).unwrap();
    for (t, r) in tcps.iter().zip(&out) {
        same_as_scalar(m, "batch::ik", *t, r);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Arbitrary bytes as a robot file: an error names a line and column
    /// inside the text.
    #[test]
    fn robot_file_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        if let Err(e) = axisym::robot_file::parse(&text) {
            prop_assert!(e.line >= 1 && e.column >= 1);
            prop_assert!(e.line <= text.matches('\n').count() + 1, "{e}");
            prop_assert!(!e.to_string().is_empty());
        }
    }

    /// Robot files built from TOML-ish fragments (so the parser gets past
    /// the syntax into the fields and the validation).
    #[test]
    fn robot_file_fragments_never_panic(
        parts in prop::collection::vec(prop::sample::select(vec![
            "name = \"x\"\n", "[home]\n", "tcp = [1.2, 0.0, 0.0]\n", "yaw = 0.5\n", "yaw = nan\n",
            "tcp = [inf, 0, 0]\n", "[[arm]]\n", "mode = \"right\"\n", "mode = \"left\"\n",
            "mode = \"up\"\n", "[[arm.link]]\n", "a = 0.9\n", "a = 0\n", "a = -1\n", "h = 0.0\n",
            "l = 1.0\n", "l = 1e300\n", "p = [0.1, 0.0, -0.6]\n", "p = [0.1, 0.0]\n",
            "theta = 0.1\n", "[limits]\n", "column_radius = -1\n", "joint_cone = 4\n",
            "x = 1\n", "a = \"one\"\n", "q = [-1.17, 1.42, 1.09]\n", "q = [nan, 0, 0]\n",
            "q = [0, 0, 0]\n", "\u{feff}", "\r\n", "#", "=", "[", "]", "\"",
        ]), 0..40),
    ) {
        let text: String = parts.concat();
        if let Err(e) = axisym::robot_file::parse(&text) {
            prop_assert!(e.line >= 1 && e.column >= 1, "{e}");
            prop_assert!(e.line <= text.matches('\n').count() + 1, "{e}");
        }
    }

    /// Presets with one hostile number and hostile home readings: home from
    /// the readings and both ways of re-homing return, never panic; what
    /// they return builds.
    #[test]
    fn home_readings_and_rehome_never_panic(
        spec in perturbed_preset(),
        q in [hostile(), hostile(), hostile()],
        by_readings in any::<bool>(),
    ) {
        let mut spec = spec;
        if by_readings {
            spec.home.q = Some(q);
        }
        let _ = Manipulator::new(spec.clone());
        let _ = axisym::rehome::assemblies(&spec, q);
        for keep in [axisym::rehome::Keep::Tcp, axisym::rehome::Keep::Readings] {
            if let Ok(fixed) = axisym::rehome::rehome(&spec, keep) {
                prop_assert!(Manipulator::new(fixed).is_ok());
            }
        }
    }

    /// Arbitrary manipulator descriptions: `new` returns, never panics.
    #[test]
    fn arbitrary_specs_never_panic(spec in spec()) {
        let _ = Manipulator::new(spec);
    }

    /// Presets with one hostile number: `new` returns, never panics; what it
    /// accepts, it can solve without panicking.
    #[test]
    fn perturbed_presets_never_panic(spec in perturbed_preset(), raw in [hostile(), hostile(), hostile()]) {
        if let Ok(m) = Manipulator::new(spec) {
            exercise(&m, tcp_of(&m, raw, 3), raw[0]);
        }
    }

    /// Valid manipulators at three scales, hostile poses: every method,
    /// FK and the analysis.
    #[test]
    fn hostile_poses_never_panic_and_ok_closes(
        pick in 0..60u64,
        raw in [hostile(), hostile(), hostile()],
        kind in any::<u8>(),
        seed_phi in hostile(),
    ) {
        let m = manipulator(pick);
        exercise(&m, tcp_of(&m, raw, kind), seed_phi);
    }

    /// Hostile joint angles and hostile FK seeds.
    #[test]
    fn hostile_joint_angles_never_panic(
        pick in 0..60u64,
        q in [hostile(), hostile(), hostile()],
        pose in [hostile(), hostile(), hostile(), hostile()],
    ) {
        let m = manipulator(pick);
        let home = m.home();
        let q = [0, 1, 2].map(|i| if q[i].is_finite() && q[i].abs() <= 2.0 { home.q[i] + 0.3 * q[i] } else { q[i] });
        for seed in [
            FkSeed::Home,
            FkSeed::Near { q: home.q, pose: FkSolution { tcp: home.tcp, phi: home.phi } },
            FkSeed::Near { q, pose: FkSolution { tcp: [pose[0], pose[1], pose[2]], phi: pose[3] } },
        ] {
            if let Ok(f) = fk::solve(&m, q, seed) {
                check_ok(&m, "fk", f.tcp, q, f.phi);
            }
        }
        let mut path = fk::PathFk::new(&m);
        if let Ok(f) = path.solve(q) {
            check_ok(&m, "PathFk", f.tcp, q, f.phi);
        }
        // the analysis of an arbitrary (not necessarily closing) configuration
        let c = Configuration { tcp: [pose[0], pose[1], pose[2]], phi: pose[3], q };
        let _ = analysis::analyze_configuration(&m, &c);
        let _ = analysis::jacobian::ik_jacobian(&m, &c);
        let _ = analysis::jacobian::fk_jacobian(&m, &c);
        let _ = analysis::singularities::report(&m, &c);
    }
}
