//! Numerical edge cases, one test each (issue 6): the axis, the exact reach
//! limit, just outside it, merging yaw roots, φ = ±π, millimetre and
//! 100-metre robots, 1e300, NaN and ±∞ in every input, degenerate robot
//! files.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use axisym::analysis::{singularities, Configuration};
use axisym::arm::wrap;
use axisym::fk::{self, FkSeed};
use axisym::ik::{self, polynomial, IkSolution, Method, YawSeed};
use axisym::{
    Arm, FkError, Home, IkError, Link, LinkField, Manipulator, ManipulatorSpec, ModelError,
    WorkingMode,
};
use common::{random_manipulator, Clustering};
use std::f64::consts::PI;

fn presets() -> Vec<Manipulator> {
    axisym::presets::names()
        .map(|n| axisym::presets::get(n).unwrap())
        .collect()
}

/// Every method that applies to `m` (auto included).
fn methods(m: &Manipulator) -> Vec<Method> {
    Method::ALL
        .into_iter()
        .filter(|&method| method.resolve(m).is_ok())
        .collect()
}

/// An `Ok` must be finite and close all six links to `tol` × scale.
fn assert_closes(m: &Manipulator, what: &str, tcp: [f64; 3], sol: &IkSolution, tol: f64) {
    assert!(
        sol.q.iter().all(|v| v.is_finite()) && sol.phi.is_finite(),
        "{what} on {} at {tcp:?}: {sol:?}",
        m.name()
    );
    let err = m.max_closure_error(sol.q, tcp, sol.phi);
    assert!(
        err <= tol * m.scale(),
        "{what} on {} at {tcp:?}: closure {err:e} m",
        m.name()
    );
}

/// Every applicable method at a TCP: `Ok` closes, `Err` has one of the
/// allowed statuses. Returns the semi-numerical result.
fn every_method(m: &Manipulator, tcp: [f64; 3], allowed: &[&str]) -> Result<IkSolution, IkError> {
    for method in methods(m) {
        match ik::solve_with(m, tcp, method, YawSeed::Reference) {
            Ok(sol) => assert_closes(m, method.name(), tcp, &sol, 1e-9),
            Err(e) => assert!(
                allowed.contains(&e.status()),
                "{} on {} at {tcp:?}: {e}",
                method.name(),
                m.name()
            ),
        }
    }
    if let Ok(all) = polynomial::solve_all(m, tcp) {
        for s in all.iter() {
            assert!(m.max_closure_error(s.q, tcp, s.phi) <= 1e-9 * m.scale());
        }
    }
    ik::solve_with(m, tcp, Method::SemiNumerical, YawSeed::Reference)
}

#[test]
fn accuracy_on_metre_scale_presets_is_1e_10() {
    // The accuracy promise (README, docs/guide/performance.md), on a grid around every preset's home.
    for m in presets() {
        let h = m.home().tcp;
        let mut solved = 0;
        for i in -4..=4 {
            for j in -4..=4 {
                let tcp = [h[0] + 0.1 * i as f64, h[1] + 0.1 * j as f64, h[2]];
                for method in methods(&m) {
                    if let Ok(sol) = ik::solve_with(&m, tcp, method, YawSeed::Reference) {
                        assert_closes(&m, method.name(), tcp, &sol, 1e-10);
                        solved += 1;
                    }
                }
            }
        }
        assert!(solved > 50, "{}: {solved}", m.name());
    }
}

#[test]
fn tcp_on_the_axis() {
    for m in presets() {
        for z in [-0.5, -0.2, 0.0, 0.1, 0.4] {
            let tcp = [0.0, 0.0, z * m.scale()];
            let _ = every_method(&m, tcp, &["unreachable", "singular"]);
            // -0.0 and the smallest offsets from the axis behave alike
            for tcp in [
                [-0.0, 0.0, tcp[2]],
                [1e-300, -1e-300, tcp[2]],
                [0.0, 5e-324, tcp[2]],
            ] {
                let _ = every_method(&m, tcp, &["unreachable", "singular"]);
            }
        }
    }
}

/// Bisects between a solvable radius and an unsolvable one along the ray
/// `(cos a, sin a) r` at height z: the last solvable and first unsolvable
/// radii, 60 halvings apart (≈ 1e-18 of the interval).
fn bisect(
    m: &Manipulator,
    a: f64,
    z: f64,
    mut ok: f64,
    mut bad: f64,
    method: Method,
) -> (f64, f64) {
    let at = |r: f64| [r * a.cos(), r * a.sin(), z];
    for _ in 0..60 {
        let mid = 0.5 * (ok + bad);
        if ik::solve_with(m, at(mid), method, YawSeed::Reference).is_ok() {
            ok = mid;
        } else {
            bad = mid;
        }
    }
    (ok, bad)
}

#[test]
fn tcp_at_the_exact_reach_limit() {
    // The outer boundary of the reachable set along a radial line through
    // home: there an arm and its link become collinear (acos argument ±1).
    let mut collinear = 0;
    for m in presets() {
        let h = m.home().tcp;
        let a = h[1].atan2(h[0]);
        let r_home = h[0].hypot(h[1]);
        let at = |r: f64| [r * a.cos(), r * a.sin(), h[2]];
        let mut r_out = r_home;
        while ik::solve(&m, at(r_out)).is_ok() {
            r_out += 0.01 * m.scale();
        }
        let (ok, bad) = bisect(&m, a, h[2], r_home, r_out, Method::SemiNumerical);
        let sol = ik::solve_with(&m, at(ok), Method::SemiNumerical, YawSeed::Reference).unwrap();
        let report = singularities::report(&m, &Configuration::new(at(ok), sol)).unwrap();
        if report.arm_link.sin_qd < 1e-4 {
            collinear += 1;
        }
        // at and around the boundary, within a few ulps: ok or singular or
        // unreachable, never NaN, every method
        for k in -4..=4 {
            let r = ok * (1.0 + k as f64 * f64::EPSILON);
            let _ = every_method(&m, at(r), &["unreachable", "singular"]);
        }
        let _ = every_method(&m, at(bad), &["unreachable", "singular"]);
    }
    assert!(
        collinear >= 4,
        "only {collinear} presets end at an arm–link boundary"
    );
}

#[test]
fn poses_just_outside_reach_are_unreachable() {
    for m in presets() {
        let h = m.home().tcp;
        let a = h[1].atan2(h[0]);
        let at = |r: f64| [r * a.cos(), r * a.sin(), h[2]];
        let mut r_out = h[0].hypot(h[1]);
        while ik::solve(&m, at(r_out)).is_ok() {
            r_out += 0.01 * m.scale();
        }
        let (ok, _) = bisect(&m, a, h[2], h[0].hypot(h[1]), r_out, Method::SemiNumerical);
        for r in [ok * (1.0 + 1e-6), ok + 1e-3 * m.scale(), 3.0 * m.scale()] {
            for method in methods(&m) {
                let e = ik::solve_with(&m, at(r), method, YawSeed::Reference).unwrap_err();
                assert_eq!(
                    e.status(),
                    "unreachable",
                    "{} {method} at r = {r}: {e}",
                    m.name()
                );
            }
        }
    }
}

#[test]
fn yaw_roots_merging_is_singular_or_unreachable_never_wrong() {
    // Where the semi-numerical solve switches from ok to "no yaw" along a
    // ray, two yaw roots merge (a tangent root). Bisect to it and check both
    // sides: the ok side closes and is home's branch, as the all-solutions
    // solver tags it; the other side is singular or unreachable.
    let mut boundaries = 0;
    let mut tangent = 0;
    for m in presets() {
        for iz in -6..=6 {
            let z = iz as f64 * 0.1 * m.scale();
            let a = 0.3_f64.atan();
            let at = |r: f64| [r * a.cos(), r * a.sin(), z];
            let mut prev: Option<(f64, bool)> = None;
            for ir in 0..=150 {
                let r = ir as f64 / 50.0 * m.scale();
                let res = ik::solve_with(&m, at(r), Method::SemiNumerical, YawSeed::Reference);
                let no_yaw = matches!(res, Err(IkError::NoYaw { .. }));
                if let Some((r0, was_ok)) = prev {
                    if was_ok && no_yaw {
                        boundaries += 1;
                        let (ok, bad) = bisect(&m, a, z, r0, r, Method::SemiNumerical);
                        let sol = every_method(&m, at(ok), &["unreachable", "singular"]).unwrap();
                        // one of the all-solutions solver's roots …
                        let all = polynomial::solve_all(&m, at(ok)).unwrap();
                        assert!(
                            all.iter()
                                .any(|s| common::config_diff(s.q, s.phi, sol.q, sol.phi) < 1e-6),
                            "{} at {:?}: {sol:?} not among {:?}",
                            m.name(),
                            at(ok),
                            all.iter().collect::<Vec<_>>()
                        );
                        // … and the one reached by continuation along the ray
                        // from the solvable grid point: not another branch
                        let mut path = ik::PathIk::new(&m);
                        for t in 0..64 {
                            let rt = r0 + (ok - r0) * t as f64 / 64.0;
                            let step = path.solve(at(rt));
                            assert!(step.is_ok(), "{} {:?}: {step:?}", m.name(), at(rt));
                        }
                        // at the boundary itself the continuation may sit
                        // on the threshold of a singularity; if it is ok,
                        // it is the same solution
                        match path.solve(at(ok)) {
                            Ok(cont) => {
                                let d = common::config_diff(cont.q, cont.phi, sol.q, sol.phi);
                                assert!(d < 1e-6, "{}: {sol:?} vs {cont:?}", m.name());
                            }
                            Err(e) => assert_eq!(e.status(), "singular", "{}: {e}", m.name()),
                        }
                        let report =
                            singularities::report(&m, &Configuration::new(at(ok), sol)).unwrap();
                        if report.yaw_slope.abs() < 1e-3 {
                            tangent += 1;
                        }
                        let _ = every_method(&m, at(bad), &["unreachable", "singular"]);
                    }
                }
                prev = Some((r, res.is_ok()));
            }
        }
    }
    assert!(boundaries >= 5, "{boundaries} ok → no-yaw boundaries found");
    assert!(
        tangent >= 1,
        "no tangent root among {boundaries} boundaries"
    );
}

/// A random SCARA-Tau whose home yaw is exactly π (the platform frame
/// rotated, as in tests/polynomial.rs).
fn yaw_pi_manipulator() -> (Manipulator, [f64; 3]) {
    for seed in 0..200u64 {
        let Some(g) = random_manipulator(seed, Clustering::C321, 1.0) else {
            continue;
        };
        let mut spec = g.manipulator.spec().clone();
        let (s, c) = (PI - g.phi).sin_cos();
        for arm in spec.arms.iter_mut() {
            for link in arm.links.iter_mut() {
                let [x, y, z] = link.p;
                link.p = [c * x + s * y, -s * x + c * y, z];
            }
        }
        spec.home.yaw = PI;
        if let Ok(m) = Manipulator::new(spec) {
            return (m, g.tcp);
        }
    }
    panic!("no manipulator built");
}

#[test]
fn yaw_of_exactly_pi() {
    let (m, tcp) = yaw_pi_manipulator();
    assert!(wrap(m.home().phi - PI).abs() < 1e-12);
    for method in methods(&m) {
        for seed in [YawSeed::Reference, YawSeed::Near(PI), YawSeed::Near(-PI)] {
            let sol = ik::solve_with(&m, tcp, method, seed).unwrap();
            assert_closes(&m, method.name(), tcp, &sol, 1e-10);
            assert!(wrap(sol.phi - PI).abs() < 1e-9, "{method}: {}", sol.phi);
            assert!(
                sol.phi > -PI && sol.phi <= PI,
                "{method}: not wrapped: {}",
                sol.phi
            );
        }
    }
    let f = fk::solve(&m, m.home().q, FkSeed::Home).unwrap();
    assert!(wrap(f.phi - PI).abs() < 1e-9);
    assert!((0..3).all(|i| (f.tcp[i] - tcp[i]).abs() < 1e-9));
}

/// A preset with every length multiplied by `k`.
fn scaled(name: &str, k: f64) -> Manipulator {
    let mut spec = axisym::presets::spec(name).unwrap();
    for arm in spec.arms.iter_mut() {
        for link in arm.links.iter_mut() {
            link.a *= k;
            link.h *= k;
            link.l *= k;
            link.p = link.p.map(|v| v * k);
        }
    }
    spec.home.tcp = spec.home.tcp.map(|v| v * k);
    Manipulator::new(spec).unwrap()
}

#[test]
fn millimetre_and_100_metre_robots_scale_exactly() {
    for name in axisym::presets::names() {
        let one = axisym::presets::get(name).unwrap();
        let h = one.home().tcp;
        for k in [1e-3, 100.0] {
            let m = scaled(name, k);
            assert!((m.scale() - k * one.scale()).abs() <= 1e-15 * m.scale());
            for i in -3..=3 {
                for j in -3..=3 {
                    let tcp = [h[0] + 0.15 * i as f64, h[1] + 0.15 * j as f64, h[2] - 0.1];
                    let tcp_k = tcp.map(|v| v * k);
                    for method in methods(&one) {
                        let a = ik::solve_with(&one, tcp, method, YawSeed::Reference);
                        let b = ik::solve_with(&m, tcp_k, method, YawSeed::Reference);
                        match (a, b) {
                            (Ok(a), Ok(b)) => {
                                assert_closes(&m, method.name(), tcp_k, &b, 1e-10);
                                let d = common::config_diff(a.q, a.phi, b.q, b.phi);
                                assert!(d < 1e-9, "{name} ×{k} {method} at {tcp:?}: Δ {d:e} rad");
                            }
                            (Err(a), Err(b)) => assert_eq!(a.status(), b.status()),
                            (a, b) => panic!("{name} ×{k} {method} at {tcp:?}: {a:?} vs {b:?}"),
                        }
                    }
                    if let Ok(sol) = ik::solve(&one, tcp) {
                        let f1 = fk::solve(&one, sol.q, FkSeed::Home).unwrap();
                        let fk_ = fk::solve(&m, sol.q, FkSeed::Home).unwrap();
                        assert!(wrap(f1.phi - fk_.phi).abs() < 1e-9);
                        for c in 0..3 {
                            assert!(
                                (fk_.tcp[c] - k * f1.tcp[c]).abs() <= 1e-9 * m.scale(),
                                "{name} ×{k}: {:?} vs {:?}",
                                fk_.tcp,
                                f1.tcp
                            );
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn coordinates_of_1e300() {
    for m in presets() {
        let h = m.home().tcp;
        for big in [1e300, -1e300, f64::MAX, -f64::MAX, 1e154, 1e200] {
            for tcp in [
                [big, h[1], h[2]],
                [h[0], big, h[2]],
                [h[0], h[1], big],
                [big, big, big],
                [big, -big, 0.0],
            ] {
                for method in methods(&m) {
                    let e = ik::solve_with(&m, tcp, method, YawSeed::Reference).unwrap_err();
                    // every method checks the crude reach first, before any
                    // formula could overflow
                    assert_eq!(
                        e.status(),
                        "unreachable",
                        "{} {method} at {tcp:?}: {e}",
                        m.name()
                    );
                }
                assert!(polynomial::solve_all(&m, tcp).map_or(true, |s| s.is_empty()));
                assert!(axisym::analysis::analyze(&m, tcp).is_err());
            }
            // huge joint angles are angles like any other: FK is periodic
            let q = m.home().q;
            for q_big in [[big, q[1], q[2]], [big; 3]] {
                if let Ok(f) = fk::solve(&m, q_big, FkSeed::Home) {
                    assert!(f.tcp.iter().all(|v| v.is_finite()) && f.phi.is_finite());
                    assert!(m.max_closure_error(q_big, f.tcp, f.phi) <= 1e-9 * m.scale());
                }
            }
        }
    }
}

#[test]
fn nan_and_infinity_in_every_input_field() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -f64::NAN];
    for m in presets() {
        let h = m.home();
        for v in bad {
            for (c, name) in ["x", "y", "z"].into_iter().enumerate() {
                let mut tcp = h.tcp;
                tcp[c] = v;
                for method in methods(&m) {
                    let e = ik::solve_with(&m, tcp, method, YawSeed::Reference).unwrap_err();
                    assert_eq!(e, IkError::NonFinite { coordinate: name }, "{method}");
                }
                assert_eq!(
                    polynomial::solve_all(&m, tcp).unwrap_err(),
                    IkError::NonFinite { coordinate: name }
                );
                assert!(axisym::analysis::analyze(&m, tcp).is_err());
                let mut q = h.q;
                q[c] = v;
                assert_eq!(
                    fk::solve(&m, q, FkSeed::Home).unwrap_err(),
                    FkError::NonFinite { arm: c + 1 }
                );
            }
            // a non-finite seed falls back to the reference seed
            let sol = ik::solve_with(&m, h.tcp, Method::SemiNumerical, YawSeed::Near(v)).unwrap();
            assert!(wrap(sol.phi - h.phi).abs() < 1e-9);
            let near = FkSeed::Near {
                q: [v; 3],
                pose: fk::FkSolution {
                    tcp: [v; 3],
                    phi: v,
                },
            };
            let f = fk::solve(&m, h.q, near).unwrap();
            assert!(wrap(f.phi - h.phi).abs() < 1e-9);
        }
    }
    // robot-file numbers: every field of every link, and home
    let text = axisym::robot_file::to_toml(&axisym::presets::spec("tau-triangular").unwrap());
    for (word, fields) in [
        ("a = ", LinkField::A),
        ("h = ", LinkField::H),
        ("l = ", LinkField::L),
    ] {
        for v in ["nan", "inf", "-inf"] {
            let line = text.lines().position(|l| l.starts_with(word)).unwrap();
            let broken: String = text
                .lines()
                .enumerate()
                .map(|(n, l)| {
                    if n == line {
                        format!("{word}{v}\n")
                    } else {
                        format!("{l}\n")
                    }
                })
                .collect();
            let e = axisym::robot_file::parse(&broken).err().unwrap();
            assert_eq!(
                e.model,
                Some(ModelError::NonFinite {
                    arm: 1,
                    link: 1,
                    field: fields
                }),
                "{e}"
            );
            assert_eq!(e.line, line + 1, "{e}");
            assert!(e.field.ends_with(fields.name()), "{e}");
        }
    }
    for (from, to, expect) in [
        (
            "yaw = 0.0",
            "yaw = nan",
            ModelError::NonFiniteHome { field: "yaw" },
        ),
        (
            "tcp = [1.2, 0.0, 0.0]",
            "tcp = [1.2, inf, 0.0]",
            ModelError::NonFiniteHome { field: "tcp" },
        ),
    ] {
        assert!(text.contains(from), "{text}");
        let e = axisym::robot_file::parse(&text.replacen(from, to, 1))
            .err()
            .unwrap();
        assert_eq!(e.model, Some(expect), "{e}");
        assert!(e.field.starts_with("home"), "{e}");
    }
}

/// A link closing at a given configuration: upper joint (a, h, θ) on an arm
/// at angle q, platform joint p (tool frame) with the TCP at `tcp`, yaw 0.
fn closing(tcp: [f64; 3], q: f64, a: f64, h: f64, p: [f64; 3]) -> Link {
    let pf = [tcp[0] + p[0], tcp[1] + p[1], tcp[2] + p[2]];
    let u = [a * q.cos(), a * q.sin(), h];
    let l = ((pf[0] - u[0]).powi(2) + (pf[1] - u[1]).powi(2) + (pf[2] - u[2]).powi(2)).sqrt();
    Link {
        a,
        h,
        l,
        p,
        theta: 0.0,
    }
}

fn mode_of(tcp: [f64; 3], q: f64, p: [f64; 3]) -> WorkingMode {
    let pf = [tcp[0] + p[0], tcp[1] + p[1]];
    if q.cos() * pf[1] - q.sin() * pf[0] > 0.0 {
        WorkingMode::Right
    } else {
        WorkingMode::Left
    }
}

#[test]
fn degenerate_robot_files_give_the_specific_error() {
    let base = axisym::presets::spec("tau-triangular").unwrap();
    let check = |spec: &ManipulatorSpec, what: &str| -> ModelError {
        let direct = Manipulator::new(spec.clone()).unwrap_err();
        // through a robot file too: the same error, with a line and a field
        let e = axisym::robot_file::parse(&axisym::robot_file::to_toml(spec))
            .err()
            .unwrap();
        assert_eq!(e.model.as_ref(), Some(&direct), "{what}");
        assert!(e.line > 1 && !e.field.is_empty(), "{what}: {e}");
        direct
    };
    // a zero-length link, a zero upper-arm distance
    for field in [LinkField::L, LinkField::A] {
        let mut spec = base.clone();
        match field {
            LinkField::L => spec.arms[1].links[0].l = 0.0,
            _ => spec.arms[1].links[0].a = 0.0,
        }
        assert_eq!(
            check(&spec, "zero"),
            ModelError::NonPositive {
                arm: 2,
                link: 1,
                field,
                value: 0.0
            }
        );
    }
    // two identical links
    let mut spec = base.clone();
    let first = spec.arms[2].links[0];
    spec.arms[2].links.push(first);
    assert_eq!(
        check(&spec, "duplicate"),
        ModelError::DuplicateLink {
            arm: 3,
            first: 1,
            second: 2
        }
    );
    // the same horizontal projection, a vertical offset on the arm but not
    // on the platform: not a parallelogram
    let mut spec = base.clone();
    let mut other = first;
    other.h += 0.2;
    spec.arms[2].links.push(other);
    assert!(matches!(
        check(&spec, "not a parallelogram"),
        ModelError::NotAParallelogram {
            arm: 3,
            first: 1,
            second: 2,
            ..
        }
    ));
    // same joints, different lengths
    let mut spec = base.clone();
    let mut other = first;
    other.l += 0.1;
    spec.arms[2].links.push(other);
    assert!(matches!(
        check(&spec, "lengths"),
        ModelError::NotAParallelogram {
            arm: 3,
            first: 1,
            second: 2,
            ..
        }
    ));
    // parallelograms in parallel planes: a 3/2/1 built so that both
    // parallelograms' links have the same horizontal direction at home
    let tcp = [1.2, 0.0, 0.0];
    let (q1, q2, q3): (f64, f64, f64) = (0.9, -0.9, 2.4);
    let p1 = [0.1, 0.15, -0.6];
    let u1 = [q1.cos(), q1.sin()];
    let d = [tcp[0] + p1[0] - u1[0], tcp[1] + p1[1] - u1[1]];
    let u2 = [0.9 * q2.cos(), 0.9 * q2.sin()];
    // P2 − U2 parallel to P1 − U1
    let p2 = [
        u2[0] + 0.8 * d[0] - tcp[0],
        u2[1] + 0.8 * d[1] - tcp[1],
        -0.5,
    ];
    let p1b = [p1[0], p1[1], p1[2] + 0.3];
    let p2b = [p2[0], p2[1], p2[2] + 0.3];
    let p_single1 = [-0.1, -0.1, -0.6];
    let p3 = [-0.1, 0.12, -0.6];
    let arms = vec![
        Arm {
            mode: mode_of(tcp, q1, p1),
            offset: 0.0,
            links: vec![
                closing(tcp, q1, 1.0, 0.0, p1),
                closing(tcp, q1, 1.0, 0.3, p1b),
                closing(tcp, q1, 0.8, 0.0, p_single1),
            ],
        },
        Arm {
            mode: mode_of(tcp, q2, p2),
            offset: 0.0,
            links: vec![
                closing(tcp, q2, 0.9, 0.1, p2),
                closing(tcp, q2, 0.9, 0.4, p2b),
            ],
        },
        Arm {
            mode: mode_of(tcp, q3, p3),
            offset: 0.0,
            links: vec![closing(tcp, q3, 1.0, 0.0, p3)],
        },
    ];
    // the coupled arm's links must share its mode
    assert_eq!(mode_of(tcp, q1, p_single1), arms[0].mode);
    let spec = ManipulatorSpec {
        name: "parallel-planes".into(),
        description: String::new(),
        home: Home {
            tcp,
            yaw: 0.0,
            q: None,
        },
        arms,
        limits: Default::default(),
        drives: Default::default(),
        mass: None,
        stiffness: None,
    };
    assert_eq!(
        check(&spec, "parallel planes"),
        ModelError::ParallelParallelograms {
            first_arm: 1,
            second_arm: 2
        }
    );
    // and the same robot with the second parallelogram turned is valid
    let mut spec = spec;
    let p2 = [0.15, -0.1, -0.5];
    let p2b = [p2[0], p2[1], p2[2] + 0.3];
    spec.arms[1] = Arm {
        mode: mode_of(tcp, q2, p2),
        offset: 0.0,
        links: vec![
            closing(tcp, q2, 0.9, 0.1, p2),
            closing(tcp, q2, 0.9, 0.4, p2b),
        ],
    };
    Manipulator::new(spec).unwrap();
}
