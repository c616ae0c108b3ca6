//! The SIMD batch path (`axisym::ik::lanes`, `axisym::batch::ik`) against
//! the scalar semi-numerical solver from the reference seed: every lane's q
//! and φ within 1e-12 rad, identical statuses, on every preset, on random
//! manipulators, and with hostile lanes (NaN, ±∞, ±1e300) mixed with good
//! ones; bit-identical across runs and thread counts. The same from a
//! seed near the solution (`try4_near`, the motion planner's samples).

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use axisym::ik::lanes::{self, Backend};
use axisym::ik::{semi_numerical, IkSolution, YawSeed};
use axisym::{IkError, Manipulator};
use common::{config_diff, random_manipulator, Rng, CLUSTERINGS};
use proptest::prelude::*;

/// Largest difference (rad) allowed between a lane and the scalar solver.
const AGREE: f64 = 1e-12;

/// The backends this machine runs (the portable one always; AVX2 + FMA
/// where the CPU has them).
fn backends() -> Vec<Backend> {
    Backend::ALL
        .into_iter()
        .filter(|b| b.is_available())
        .collect()
}

/// [`compare_on`] on every backend this machine runs; returns how many poses
/// the lanes themselves solved on the last (the fastest).
fn compare(m: &Manipulator, tcps: &[[f64; 3]]) -> Result<usize, TestCaseError> {
    let mut in_lanes = 0;
    for backend in backends() {
        in_lanes = compare_on(backend, m, tcps)?;
    }
    Ok(in_lanes)
}

/// Compares the lanes on `backend` (through `solve_slice_on`) with the
/// scalar solver pose by pose; returns how many poses the lanes themselves
/// solved.
fn compare_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]],
) -> Result<usize, TestCaseError> {
    let mut out = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
    lanes::solve_slice_on(backend, m, tcps, &mut out);
    for (tcp, got) in tcps.iter().zip(&out) {
        let want = semi_numerical::solve(m, *tcp, YawSeed::Reference);
        match (got, &want) {
            (Ok(a), Ok(b)) => {
                let d = config_diff(a.q, a.phi, b.q, b.phi);
                prop_assert!(d <= AGREE, "{backend:?}, {tcp:?}: {a:?} vs {b:?} ({d:e})");
            }
            (Err(a), Err(b)) => prop_assert_eq!(a, b, "{:?}", tcp),
            _ => prop_assert!(false, "{backend:?}, {tcp:?}: {got:?} vs scalar {want:?}"),
        }
    }
    let mut in_lanes = 0;
    for group in tcps.chunks_exact(lanes::LANES) {
        let four: [[f64; 3]; lanes::LANES] = group.try_into().unwrap();
        for (tcp, lane) in group.iter().zip(lanes::try4_on(backend, m, &four)) {
            if let Some(a) = lane {
                let b = semi_numerical::solve(m, *tcp, YawSeed::Reference);
                let Ok(b) = b else {
                    return Err(TestCaseError::fail(format!(
                        "{tcp:?}: lane solved, scalar {b:?}"
                    )));
                };
                prop_assert!(config_diff(a.q, a.phi, b.q, b.phi) <= AGREE);
                in_lanes += 1;
            }
        }
    }
    compare_near_on(backend, m, tcps)?;
    Ok(in_lanes)
}

/// The lanes from a seed near the solution (a path tracker's predicted
/// yaw, `try4_near_on`) against the scalar solver from the same seed, four
/// poses at a time; a few seeds far off (another root may be the nearest)
/// and a few not finite (never a lane's). Returns how many poses had a
/// close seed (within 0.02 rad) and how many of those the lanes solved.
fn compare_near_on(
    backend: Backend,
    m: &Manipulator,
    tcps: &[[f64; 3]],
) -> Result<(usize, usize), TestCaseError> {
    let mut rng = Rng(0x9e37 ^ tcps.len() as u64);
    // poses with a close seed that the scalar solver solves, and how many
    // of them the lanes solved
    let (mut close, mut close_in_lanes) = (0, 0);
    for group in tcps.chunks_exact(lanes::LANES) {
        let four: [[f64; 3]; lanes::LANES] = group.try_into().unwrap();
        let exact = four.map(|tcp| semi_numerical::solve(m, tcp, YawSeed::Reference));
        let near: [f64; lanes::LANES] = core::array::from_fn(|i| {
            let phi = exact[i].as_ref().map_or(0.3, |s| s.phi);
            match rng.below(8) {
                0 => f64::NAN,
                1 => phi + rng.range(-1.5, 1.5),
                _ => phi + rng.range(-0.02, 0.02),
            }
        });
        let solved = lanes::try4_near_on(backend, m, &four, &near);
        for i in 0..lanes::LANES {
            if let Ok(e) = &exact[i] {
                if (near[i] - e.phi).abs() <= 0.02 {
                    close += 1;
                    close_in_lanes += usize::from(solved[i].is_some());
                }
            }
        }
        for ((tcp, seed), lane) in four.iter().zip(&near).zip(solved) {
            let Some(a) = lane else { continue };
            prop_assert!(seed.is_finite(), "{tcp:?}: a lane from a seed {seed}");
            let b = semi_numerical::solve(m, *tcp, YawSeed::Near(*seed));
            let Ok(b) = b else {
                return Err(TestCaseError::fail(format!(
                    "{tcp:?} from {seed}: lane solved, scalar {b:?}"
                )));
            };
            let d = config_diff(a.q, a.phi, b.q, b.phi);
            prop_assert!(
                d <= AGREE,
                "{backend:?}, {tcp:?} from {seed}: {a:?} vs {b:?} ({d:e})"
            );
        }
    }
    Ok((close, close_in_lanes))
}

/// Poses around home: mostly reachable, some out of reach.
fn poses(m: &Manipulator, rng: &mut Rng, n: usize, spread: f64) -> Vec<[f64; 3]> {
    let h = m.home().tcp;
    let s = m.scale() * spread;
    (0..n)
        .map(|_| {
            [
                h[0] + rng.range(-s, s),
                h[1] + rng.range(-s, s),
                h[2] + rng.range(-0.3 * s, 0.3 * s),
            ]
        })
        .collect()
}

const HOSTILE: [f64; 7] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    -1e300,
    f64::MAX,
    1e-300,
];

/// Replaces a random coordinate of every `every`-th pose with a hostile
/// number.
fn poison(tcps: &mut [[f64; 3]], rng: &mut Rng, every: usize) {
    for tcp in tcps.iter_mut().step_by(every) {
        tcp[rng.below(3)] = HOSTILE[rng.below(HOSTILE.len())];
    }
}

#[test]
fn presets_agree_with_the_scalar_solver() {
    let mut rng = Rng(7);
    for name in axisym::presets::names() {
        let m = axisym::presets::get(name).unwrap();
        let mut tcps = poses(&m, &mut rng, 2000, 0.4);
        let in_lanes = compare(&m, &tcps).unwrap();
        let solved = tcps
            .iter()
            .filter(|t| semi_numerical::solve(&m, **t, YawSeed::Reference).is_ok())
            .count();
        // the lanes do the bulk of the work (the fallback is the exception),
        // from the reference seed and from a close one
        assert!(
            in_lanes * 10 >= solved * 9,
            "{name}: {in_lanes} of {solved} in lanes"
        );
        let (close, close_in_lanes) = compare_near_on(Backend::detect(), &m, &tcps).unwrap();
        assert!(
            close_in_lanes * 10 >= close * 9,
            "{name}: {close_in_lanes} of {close} close seeds in lanes"
        );
        poison(&mut tcps, &mut rng, 3);
        compare(&m, &tcps).unwrap();
    }
}

#[test]
fn hostile_lanes_mixed_with_good_ones() {
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let h = m.home().tcp;
    for (i, bad) in HOSTILE.iter().enumerate() {
        for coordinate in 0..3 {
            let mut b = h;
            b[coordinate] = *bad;
            let mut four = [h; 4];
            four[i % 4] = b;
            for backend in backends() {
                let lane = lanes::try4_on(backend, &m, &four);
                assert!(lane[i % 4].is_none() || bad.abs() < 1.0);
                let out = lanes::solve4_on(backend, &m, &four);
                for (tcp, r) in four.iter().zip(&out) {
                    assert_eq!(
                        r.as_ref().err(),
                        semi_numerical::solve(&m, *tcp, YawSeed::Reference)
                            .as_ref()
                            .err(),
                        "{backend:?}"
                    );
                }
            }
        }
    }
}

/// A root φ that is ill-conditioned against the rounding of `E(φ)`: before
/// the lanes checked `YAW_NOISE`, their φ here was 1.25e-12 rad from the
/// scalar solver's (found by a sweep of 1.4 M poses on 3,600 random
/// manipulators); now the pose runs on the scalar path.
#[test]
fn ill_conditioned_yaw_goes_to_the_scalar_path() {
    let g = random_manipulator(200, CLUSTERINGS[0], 1e-3).unwrap();
    let m = &g.manipulator;
    let tcp = [
        0.000_609_256_662_778_078_5,
        -0.001_050_653_576_737_458_5,
        -0.000_145_468_134_561_128_65,
    ];
    assert!(semi_numerical::solve(m, tcp, YawSeed::Reference).is_ok());
    let h = m.home().tcp;
    compare(m, &[tcp, h, tcp, h]).unwrap();
}

fn bits(r: &[Result<IkSolution, IkError>]) -> Vec<Result<[u64; 4], IkError>> {
    r.iter()
        .map(|r| {
            r.as_ref()
                .map(|s| {
                    [
                        s.q[0].to_bits(),
                        s.q[1].to_bits(),
                        s.q[2].to_bits(),
                        s.phi.to_bits(),
                    ]
                })
                .map_err(|e| e.clone())
        })
        .collect()
}

#[test]
fn bit_identical_across_runs_and_thread_counts() {
    let m = axisym::presets::get("symmetric-quadrilateral").unwrap();
    let mut rng = Rng(11);
    let mut tcps = poses(&m, &mut rng, 5 * axisym::batch::CHUNK + 7, 0.4);
    poison(&mut tcps, &mut rng, 17);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        let mut out = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
        pool.install(|| axisym::batch::ik(&m, &tcps, &mut out).unwrap());
        bits(&out)
    };
    let one = run(1);
    assert_eq!(one, run(1));
    for threads in [2, 3] {
        assert_eq!(one, run(threads));
    }
    // and the same as the lanes on the whole slice at once, on the backend
    // the batch chose; every backend the same from run to run
    let mut out = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
    lanes::solve_slice(&m, &tcps, &mut out);
    assert_eq!(one, bits(&out));
    lanes::solve_slice_on(Backend::detect(), &m, &tcps, &mut out);
    assert_eq!(one, bits(&out));
    for backend in backends() {
        let mut again = out.clone();
        lanes::solve_slice_on(backend, &m, &tcps, &mut out);
        lanes::solve_slice_on(backend, &m, &tcps, &mut again);
        assert_eq!(bits(&out), bits(&again), "{backend:?}");
    }
}

/// Lanes do not mix: a pose's result is the same wherever it sits in the
/// slice (in an interleaved pair of groups, a lone group, the scalar tail)
/// and whatever poses share its vector, to the bit, on every backend.
#[test]
fn a_pose_is_solved_the_same_in_any_company() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let mut rng = Rng(23);
    let mut tcps = poses(&m, &mut rng, 45, 0.4);
    poison(&mut tcps, &mut rng, 7);
    let h = m.home().tcp;
    for backend in backends() {
        let mut out = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
        lanes::solve_slice_on(backend, &m, &tcps, &mut out);
        let mut reversed: Vec<[f64; 3]> = tcps.clone();
        reversed.reverse();
        let mut out_reversed = out.clone();
        lanes::solve_slice_on(backend, &m, &reversed, &mut out_reversed);
        out_reversed.reverse();
        for (i, tcp) in tcps.iter().enumerate() {
            for lane in 0..lanes::LANES {
                let mut four = [h, [h[0] + 0.01, h[1], h[2]], [f64::NAN; 3], h];
                four[lane] = *tcp;
                let alone = lanes::solve4_on(backend, &m, &four);
                assert_eq!(
                    bits(&out[i..=i]),
                    bits(&alone[lane..=lane]),
                    "{backend:?}, pose {i} in lane {lane}"
                );
            }
            assert_eq!(
                bits(&out[i..=i]),
                bits(&out_reversed[i..=i]),
                "{backend:?}, pose {i}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Random manipulators of every clustering and size: the lanes agree
    /// with the scalar solver, good and hostile lanes mixed.
    #[test]
    fn random_manipulators_agree_with_the_scalar_solver(
        seed in any::<u64>(),
        c in 0..3usize,
        scale in prop_oneof![Just(1.0), Just(1e-3), Just(1e3)],
        spread in prop_oneof![Just(0.05), Just(0.3), Just(1.0)],
    ) {
        let Some(g) = random_manipulator(seed, CLUSTERINGS[c], scale) else { return Ok(()) };
        let m = &g.manipulator;
        let mut rng = Rng(seed ^ 0x5eed);
        let mut tcps = poses(m, &mut rng, 64, spread);
        compare(m, &tcps)?;
        poison(&mut tcps, &mut rng, 5);
        compare(m, &tcps)?;
    }
}

/// The measured agreement bound, a longer sweep than the property tests:
/// every preset (100,000 poses each) and 2,000 random manipulators (every
/// clustering and size, 200 poses each), on every backend; prints the
/// largest difference between a lane and the scalar solver and fails above
/// [`AGREE`]. Run with
/// `cargo test --release -p axisym --test simd -- --ignored --nocapture`.
#[test]
#[ignore = "a sweep of about 1.4 M poses; run it on purpose"]
fn agreement_sweep() {
    let worst = |backend: Backend, m: &Manipulator, tcps: &[[f64; 3]]| {
        let mut out = vec![Err(IkError::NoYaw { arm: 0 }); tcps.len()];
        lanes::solve_slice_on(backend, m, tcps, &mut out);
        let mut worst = 0.0_f64;
        for (tcp, got) in tcps.iter().zip(&out) {
            let want = semi_numerical::solve(m, *tcp, YawSeed::Reference);
            match (got, &want) {
                (Ok(a), Ok(b)) => worst = worst.max(config_diff(a.q, a.phi, b.q, b.phi)),
                (Err(a), Err(b)) => assert_eq!(a, b, "{tcp:?}"),
                _ => panic!("{backend:?}, {tcp:?}: {got:?} vs scalar {want:?}"),
            }
        }
        worst
    };
    for backend in backends() {
        let mut rng = Rng(99);
        let mut presets = 0.0_f64;
        for name in axisym::presets::names() {
            let m = axisym::presets::get(name).unwrap();
            presets = presets.max(worst(backend, &m, &poses(&m, &mut rng, 100_000, 0.5)));
        }
        let mut random = 0.0_f64;
        for seed in 0..2000u64 {
            let scale = [1.0, 1e-3, 1e3][(seed % 3) as usize];
            let clustering = CLUSTERINGS[(seed / 3 % 3) as usize];
            let Some(g) = random_manipulator(seed, clustering, scale) else {
                continue;
            };
            let m = &g.manipulator;
            random = random.max(worst(backend, m, &poses(m, &mut rng, 200, 0.5)));
        }
        println!("{backend:?}: presets {presets:.2e} rad, random manipulators {random:.2e} rad");
        assert!(presets <= AGREE && random <= AGREE);
    }
}
