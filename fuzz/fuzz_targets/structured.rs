//! Structured fuzzing: an arbitrary manipulator description (any number of
//! arms and links, any f64) and arbitrary poses and joint angles; every IK
//! method, the all-solutions solver, the SIMD lanes on every backend, FK
//! and the analysis. No panic; every `Ok` finite and closing all links to
//! 1e-9 × scale; the lanes' statuses those of the scalar solver.
#![no_main]

use axisym::fk::{self, FkSeed};
use axisym::ik::{self, polynomial, Method, YawSeed};
use axisym::{Arm, Home, Link, Manipulator, ManipulatorSpec, WorkingMode};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Debug, Arbitrary)]
struct FuzzLink {
    a: f64,
    h: f64,
    l: f64,
    p: [f64; 3],
    theta: f64,
}

#[derive(Debug, Arbitrary)]
struct Input {
    /// When set, start from this preset and overwrite one number.
    preset: Option<(u8, u8, u8, u8, f64)>,
    arms: Vec<(bool, f64, Vec<FuzzLink>)>,
    home: [f64; 4],
    poses: Vec<[f64; 3]>,
    angles: Vec<[f64; 3]>,
    seed: f64,
}

fn spec(input: &Input) -> ManipulatorSpec {
    if let Some((preset, arm, link, field, value)) = input.preset {
        let names: Vec<&str> = axisym::presets::names().collect();
        let mut spec = axisym::presets::spec(names[preset as usize % names.len()]).expect("preset");
        let links = &mut spec.arms[arm as usize % 3].links;
        let n = links.len();
        let l = &mut links[link as usize % n];
        match field % 7 {
            0 => l.a = value,
            1 => l.h = value,
            2 => l.l = value,
            3 => l.p[0] = value,
            4 => l.p[2] = value,
            5 => l.theta = value,
            _ => spec.home.yaw = value,
        }
        return spec;
    }
    ManipulatorSpec {
        name: "fuzz".into(),
        description: String::new(),
        home: Home {
            tcp: [input.home[0], input.home[1], input.home[2]],
            yaw: input.home[3],
            q: None,
        },
        arms: input
            .arms
            .iter()
            .map(|(left, offset, links)| Arm {
                mode: if *left { WorkingMode::Left } else { WorkingMode::Right },
                offset: *offset,
                links: links
                    .iter()
                    .map(|l| Link { a: l.a, h: l.h, l: l.l, p: l.p, theta: l.theta })
                    .collect(),
            })
            .collect(),
        limits: Default::default(),
        drives: Default::default(),
        mass: None,
        stiffness: None,
    }
}

fn check(m: &Manipulator, tcp: [f64; 3], q: [f64; 3], phi: f64) {
    assert!(q.iter().chain(&tcp).all(|v| v.is_finite()) && phi.is_finite());
    assert!(m.max_closure_error(q, tcp, phi) <= 1e-9 * m.scale());
}

fuzz_target!(|input: Input| {
    let Ok(m) = Manipulator::new(spec(&input)) else {
        return;
    };
    for &tcp in input.poses.iter().take(8) {
        for method in Method::ALL {
            for seed in [YawSeed::Reference, YawSeed::Near(input.seed)] {
                if let Ok(sol) = ik::solve_with(&m, tcp, method, seed) {
                    check(&m, tcp, sol.q, sol.phi);
                }
            }
        }
        if let Ok(all) = polynomial::solve_all(&m, tcp) {
            for s in all.iter() {
                check(&m, tcp, s.q, s.phi);
            }
        }
        let _ = axisym::analysis::analyze(&m, tcp);
    }
    let poses: Vec<[f64; 3]> = input.poses.iter().take(8).copied().collect();
    let mut out = vec![Err(axisym::IkError::OtherAssembly); poses.len()];
    for backend in ik::lanes::Backend::ALL {
        ik::lanes::solve_slice_on(backend, &m, &poses, &mut out);
        for (&tcp, got) in poses.iter().zip(&out) {
            let want = ik::semi_numerical::solve(&m, tcp, YawSeed::Reference);
            assert_eq!(got.as_ref().err(), want.as_ref().err(), "{backend:?} {tcp:?}");
            if let Ok(sol) = got {
                check(&m, tcp, sol.q, sol.phi);
            }
        }
    }
    for &q in input.angles.iter().take(8) {
        if let Ok(f) = fk::solve(&m, q, FkSeed::Home) {
            check(&m, f.tcp, q, f.phi);
        }
    }
});
