//! Kinematic analysis: Jacobians against finite differences, singularities
//! constructed on purpose, the parasitic yaw and the workspace.

mod common;

use axisym::analysis::jacobian::{fk_jacobian, ik_jacobian};
use axisym::analysis::merit::ParasiticYaw;
use axisym::analysis::singularities::report;
use axisym::analysis::workspace::{CellStatus, Workspace, WorkspaceOptions};
use axisym::analysis::{self, AnalysisError, Configuration};
use axisym::fk::{self, FkSeed, FkSolution};
use axisym::ik::{self, semi_numerical, YawSeed};
use axisym::{arm, presets, IkError, Limits, Manipulator, Singularity, SingularityKind};
use common::{paper_f, platform_joint, random_manipulator, Clustering, Rng, CLUSTERINGS};
use nalgebra::{Matrix3, RowVector3};
use proptest::prelude::*;

/// Largest |a − b| relative to the largest |a|.
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    diff / scale
}

/// The five-point central difference `(−f(2h) + 8 f(h) − 8 f(−h) + f(−2h)) / 12h`
/// of a vector function of one offset, error O(h⁴).
fn five_point<const N: usize>(
    h: f64,
    mut f: impl FnMut(f64) -> Option<[f64; N]>,
    reference: [f64; N],
) -> Option<[f64; N]> {
    let [p2, p1, m1, m2] = [f(2.0 * h)?, f(h)?, f(-h)?, f(-2.0 * h)?];
    // angles: differences taken relative to the reference, wrapped
    let d = |v: [f64; N], i: usize| arm::wrap(v[i] - reference[i]);
    let mut out = [0.0; N];
    for (i, o) in out.iter_mut().enumerate() {
        *o = (-d(p2, i) + 8.0 * d(p1, i) - 8.0 * d(m1, i) + d(m2, i)) / (12.0 * h);
    }
    Some(out)
}

/// Finite differences of the IK (following the pose's yaw branch):
/// ∂q/∂(x, y, z) and ∂φ/∂(x, y, z).
fn ik_differences(
    m: &Manipulator,
    c: &Configuration,
    h: f64,
) -> Option<(Matrix3<f64>, RowVector3<f64>)> {
    let mut dq = Matrix3::zeros();
    let mut dphi = RowVector3::zeros();
    for k in 0..3 {
        let column = five_point(
            h,
            |t| {
                let mut tcp = c.tcp;
                tcp[k] += t;
                let s = semi_numerical::solve(m, tcp, YawSeed::Near(c.phi)).ok()?;
                Some([s.q[0], s.q[1], s.q[2], s.phi])
            },
            [c.q[0], c.q[1], c.q[2], c.phi],
        )?;
        for i in 0..3 {
            dq[(i, k)] = column[i];
        }
        dphi[k] = column[3];
    }
    Some((dq, dphi))
}

/// Two Newton steps on the four length equations at fixed q.
fn polish(m: &Manipulator, mut c: Configuration) -> Configuration {
    for _ in 0..2 {
        let d = axisym::analysis::jacobian::differentials(m, &c);
        if let Some(dx) = d.pose.lu().solve(&(-d.residual)) {
            c.tcp = [c.tcp[0] + dx[0], c.tcp[1] + dx[1], c.tcp[2] + dx[2]];
            c.phi += dx[3];
        }
    }
    c
}

/// Finite differences of the FK (seeded with the configuration):
/// ∂(x, y, z)/∂q and ∂φ/∂q.
fn fk_differences(
    m: &Manipulator,
    c: &Configuration,
    h: f64,
) -> Option<(Matrix3<f64>, RowVector3<f64>)> {
    let seed = FkSeed::Near {
        q: c.q,
        pose: FkSolution {
            tcp: c.tcp,
            phi: c.phi,
        },
    };
    let mut dx = Matrix3::zeros();
    let mut dphi = RowVector3::zeros();
    for i in 0..3 {
        let column = five_point(
            h,
            |t| {
                let mut q = c.q;
                q[i] += t;
                let s = fk::solve(m, q, seed).ok()?;
                let p = polish(
                    m,
                    Configuration {
                        tcp: s.tcp,
                        phi: s.phi,
                        q,
                    },
                );
                Some([p.tcp[0], p.tcp[1], p.tcp[2], p.phi])
            },
            [c.tcp[0], c.tcp[1], c.tcp[2], c.phi],
        )?;
        for k in 0..3 {
            dx[(k, i)] = column[k];
        }
        dphi[i] = column[3];
    }
    Some((dx, dphi))
}

/// Checks both Jacobians at a regular pose against finite differences;
/// `false` when the pose is too near a singularity to test or a difference
/// step fails.
fn check_jacobians(m: &Manipulator, tcp: [f64; 3]) -> bool {
    let Ok(a) = analysis::analyze(m, tcp) else {
        return false;
    };
    if a.singularity.nearest() < 1e-2 {
        return false;
    }
    let c = a.configuration;
    // The derivatives vary on the scale of the distance to the nearest
    // singularity: take steps well inside it (five-point stencil, O(h⁴)).
    // That scale is only an estimate, so a second, four times smaller step
    // is tried too, and the better of the two differences is compared: a
    // correct Jacobian is approached by one of them.
    let step = 1e-3 * a.singularity.nearest();
    let differences = |step: f64| match (
        ik_differences(m, &c, step * m.scale()),
        fk_differences(m, &c, step),
    ) {
        (Some(ik), Some(fk)) => Some((ik, fk)),
        _ => None,
    };
    let (Some(((dq, dphi), (dx, dphi_q))), Some(((dq4, dphi4), (dx4, dphi_q4)))) =
        (differences(step), differences(0.25 * step))
    else {
        return false;
    };
    let relative = |analytic: &[f64], coarse: &[f64], fine: &[f64]| {
        relative(analytic, coarse).min(relative(analytic, fine))
    };
    let fk = a.fk.expect("regular pose");
    let e = relative(a.ik.dq_dx.as_slice(), dq.as_slice(), dq4.as_slice());
    assert!(
        e <= 1e-6,
        "{}: ∂q/∂x at {tcp:?}: relative error {e:.2e}",
        m.name()
    );
    let e = relative(a.ik.dphi_dx.as_slice(), dphi.as_slice(), dphi4.as_slice());
    assert!(
        e <= 1e-6,
        "{}: ∂φ/∂x at {tcp:?}: relative error {e:.2e}",
        m.name()
    );
    let e = relative(fk.dx_dq.as_slice(), dx.as_slice(), dx4.as_slice());
    assert!(
        e <= 1e-6,
        "{}: ∂x/∂q at {tcp:?}: relative error {e:.2e}",
        m.name()
    );
    let e = relative(fk.dphi_dq.as_slice(), dphi_q.as_slice(), dphi_q4.as_slice());
    assert!(
        e <= 1e-6,
        "{}: ∂φ/∂q at {tcp:?}: relative error {e:.2e}",
        m.name()
    );
    // and the two are inverses
    let e = (fk.dx_dq * a.ik.dq_dx - Matrix3::identity()).amax();
    assert!(e < 1e-9, "{}: J_fk·J_ik − I = {e:.2e}", m.name());
    true
}

#[test]
fn jacobians_match_central_differences_on_the_presets() {
    let mut rng = Rng(5);
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let h = m.home().tcp;
        let mut tested = 0;
        for _ in 0..40 {
            let alpha = rng.range(-3.0, 3.0);
            let r = rng.range(0.6, 1.9);
            let z = h[2] + rng.range(-0.3, 0.3);
            if check_jacobians(&m, [r * alpha.cos(), r * alpha.sin(), z]) {
                tested += 1;
            }
        }
        assert!(tested >= 20, "{name}: only {tested} poses tested");
    }
}

fn clustering() -> impl Strategy<Value = Clustering> {
    prop::sample::select(CLUSTERINGS.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, max_global_rejects: 100_000, ..ProptestConfig::default() })]

    /// Both Jacobians match central differences of the IK and the FK on
    /// random manipulators of every clustering, at random poses near home.
    #[test]
    fn jacobians_match_central_differences_on_random_manipulators(
        seed in any::<u64>(), c in clustering(),
        offset in prop::array::uniform3(-0.2f64..0.2),
        scale in 0.2f64..5.0,
    ) {
        let g = random_manipulator(seed, c, scale);
        prop_assume!(g.is_some(), "degenerate draw");
        let g = g.unwrap();
        let tcp = [
            g.tcp[0] + offset[0] * scale,
            g.tcp[1] + offset[1] * scale,
            g.tcp[2] + offset[2] * scale,
        ];
        // every accepted case compares both Jacobians (rejected: unsolvable
        // or within 1e-3 of a singularity)
        prop_assume!(check_jacobians(&g.manipulator, tcp), "not testable");
    }
}

/// Bisection on IK success along a line from home; the last solvable TCP and
/// the first failure.
fn reach_limit(m: &Manipulator, direction: [f64; 3]) -> ([f64; 3], IkError) {
    let h = m.home().tcp;
    let at = |t: f64| {
        [
            h[0] + t * direction[0],
            h[1] + t * direction[1],
            h[2] + t * direction[2],
        ]
    };
    let step = 0.01 * m.scale();
    let mut t = 0.0;
    while ik::solve(m, at(t + step)).is_ok() && t < 4.0 * m.scale() {
        t += step;
    }
    let (mut lo, mut hi) = (t, t + step);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if ik::solve(m, at(mid)).is_ok() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let err = ik::solve(m, at(hi)).expect_err("past the limit");
    (at(lo), err)
}

const DIRECTIONS: [[f64; 3]; 8] = [
    [1.0, 0.0, 0.0],
    [-1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0],
    [0.0, 0.0, -1.0],
    [0.6, 0.0, 0.8],
    [-0.6, 0.0, 0.8],
    [0.6, 0.0, -0.8],
    [-0.6, 0.0, -0.8],
];

/// At the reach limit of an arm with one link, the arm and its link become
/// collinear: snapping the arm onto the line through the platform joint gives
/// an exactly singular configuration, which the analysis classifies as an
/// inverse arm–link singularity; the IK there says `singular`.
#[test]
fn arm_link_singularity_at_the_reach_limit_is_detected() {
    let mut found = 0;
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let coupled = m.structure().coupled_arm() + 1;
        for direction in DIRECTIONS {
            let (tcp, err) = reach_limit(&m, direction);
            let IkError::Singular(Singularity::ArmLinkCollinear { arm, .. }) = err else {
                continue;
            };
            if arm == coupled {
                continue; // not a singularity of the mechanism: see below
            }
            let sol = ik::solve(&m, tcp).unwrap();
            let c = Configuration::new(tcp, sol);
            // approaching: the scaled distance is already small
            let near = report(&m, &c).unwrap();
            assert!(near.inverse < 1e-5, "{name}: {near:?}");
            assert_eq!(near.arm_link.arm, arm);
            // snap the arm onto the line through the platform joint
            let link = m.arms()[arm - 1].links[near.arm_link.link - 1];
            let (s, co) = c.phi.sin_cos();
            let p = [
                tcp[0] + co * link.p[0] - s * link.p[1],
                tcp[1] + s * link.p[0] + co * link.p[1],
            ];
            let q_m = p[1].atan2(p[0]);
            let psi = c.q[arm - 1] + link.theta;
            let stretched = (psi - q_m).cos() > 0.0;
            let mut snapped = c;
            snapped.q[arm - 1] =
                q_m + if stretched { 0.0 } else { std::f64::consts::PI } - link.theta;
            let closure = m.max_closure_error(snapped.q, snapped.tcp, snapped.phi);
            assert!(closure < 1e-9 * m.scale(), "{name}: closure {closure:.2e}");
            let r = report(&m, &snapped).unwrap();
            assert_eq!(r.kind(), Some(SingularityKind::Inverse), "{name}: {r:?}");
            assert!(
                r.inverse < 1e-7 && r.arm_link.sin_qd < 1e-12,
                "{name}: {r:?}"
            );
            assert!(
                matches!(r.singularities(), [Some(Singularity::ArmLinkCollinear { arm: a, .. }), None] if a == arm),
                "{name}: {r:?}"
            );
            assert!(matches!(
                ik_jacobian(&m, &snapped),
                Err(AnalysisError::Singular(
                    Singularity::ArmLinkCollinear { .. }
                ))
            ));
            // the platform is still held: the forward Jacobian exists
            assert!(fk_jacobian(&m, &snapped).is_ok(), "{name}");
            found += 1;
        }
    }
    assert!(found >= 8, "only {found} arm–link reach limits found");
}

/// The configuration at a TCP and a yaw that is not necessarily a root: the
/// arm angles from each arm's first independent link in its working mode.
fn configuration_at(m: &Manipulator, tcp: [f64; 3], phi: f64) -> Option<Configuration> {
    let s = m.structure();
    let [j, _] = s.coupled_links();
    let [(a1, l1), (a2, l2)] = s.single_arms();
    let mut q = [0.0; 3];
    for (arm_index, link_index) in [(s.coupled_arm(), j), (a1, l1), (a2, l2)] {
        let arm = &m.arms()[arm_index];
        let link = &arm.links[link_index];
        let p = platform_joint(link, tcp, phi);
        q[arm_index] = arm::geometric(link, p).angle(arm.mode)?;
    }
    Some(Configuration { tcp, phi, q })
}

/// Where the coupled arm's yaw roots merge, the analysis finds an inverse
/// singularity of the yaw-merge kind: the yaw is found by bisection on the
/// sign of the coupled arm's 2×2 determinant at the last solvable TCP of a
/// line that ends because the roots vanish; f of eq. (14)/(15) then has a
/// double root there.
#[test]
fn yaw_merge_singularity_found_by_bisection_on_the_slope() {
    let mut found = 0;
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        for direction in DIRECTIONS {
            let (tcp, err) = reach_limit(&m, direction);
            if !matches!(
                err,
                IkError::Singular(Singularity::YawRootsMerge { .. }) | IkError::NoYaw { .. }
            ) {
                continue;
            }
            let sol = ik::solve(&m, tcp).unwrap();
            let merge = |phi: f64| {
                configuration_at(&m, tcp, phi)
                    .and_then(|c| report(&m, &c).ok())
                    .map(|r| r.yaw_merge)
            };
            let Some(m0) = merge(sol.phi) else { continue };
            // walk away from the root until the sign flips, in both directions
            let mut bracket = None;
            'search: for sign in [1.0, -1.0] {
                let mut delta = 1e-7;
                while delta < 0.05 {
                    match merge(sol.phi + sign * delta) {
                        Some(v) if v * m0 <= 0.0 => {
                            bracket = Some((sol.phi, sol.phi + sign * delta));
                            break 'search;
                        }
                        Some(_) => delta *= 1.5,
                        None => break,
                    }
                }
            }
            let Some((mut lo, mut hi)) = bracket else {
                continue;
            };
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if merge(mid).is_some_and(|v| v * m0 > 0.0) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let phi = 0.5 * (lo + hi);
            let c = configuration_at(&m, tcp, phi).unwrap();
            let f = |phi| paper_f(&m, tcp, phi);
            let closure = m.max_closure_error(c.q, c.tcp, c.phi);
            if closure > 1e-9 * m.scale() || f(phi - 1e-4).is_none() || f(phi + 1e-4).is_none() {
                // the roots vanished because a coupled link ran out of reach
                // (collinear with the arm), not by merging: not this test
                continue;
            }
            let r = report(&m, &c).unwrap();
            assert_eq!(r.kind(), Some(SingularityKind::Inverse), "{name}: {r:?}");
            assert!(
                matches!(
                    r.singularities(),
                    [Some(Singularity::YawRootsMerge { .. }), None]
                ),
                "{name}: {r:?}"
            );
            assert!(r.yaw_slope.abs() < 1e-6, "{name}: {r:?}");
            assert!(matches!(
                ik_jacobian(&m, &c),
                Err(AnalysisError::Singular(Singularity::YawRootsMerge { .. }))
            ));
            assert!(fk_jacobian(&m, &c).is_ok(), "{name}: direct is regular");
            // independently: f has a double root here (an extremum at ~0)
            let f = |phi| f(phi).expect("the coupled links reach");
            let (f0, before, after) = (f(phi), f(phi - 1e-4), f(phi + 1e-4));
            assert!(f0.abs() < 1e-9, "{name}: f = {f0:.2e}");
            assert!(
                before * after > 0.0 && before.abs() > f0.abs() && after.abs() > f0.abs(),
                "{name}: f = {before:.2e}, {f0:.2e}, {after:.2e}"
            );
            found += 1;
        }
    }
    assert!(found >= 2, "only {found} yaw merges found");
}

/// Lifting the TCP until every link is horizontal makes the vertical motion
/// free with the arms locked: a direct singularity, not an inverse one.
#[test]
fn direct_singularity_where_the_links_are_horizontal() {
    let mut found = 0;
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let (tcp, err) = reach_limit(&m, [0.0, 0.0, 1.0]);
        if !matches!(err, IkError::Singular(Singularity::Direct { .. })) {
            continue;
        }
        let c = Configuration::new(tcp, ik::solve(&m, tcp).unwrap());
        let r = report(&m, &c).unwrap();
        assert!(r.direct < 1e-8 && r.inverse > 1e-3, "{name}: {r:?}");
        // the exact singular pose: every presets' links drop 0.6 m, so at
        // z = home + 0.6 they are horizontal
        let lifted = [tcp[0], tcp[1], m.home().tcp[2] + 0.6];
        let sol = axisym::ik::semi_numerical::solve(&m, lifted, YawSeed::Near(c.phi));
        assert!(
            matches!(sol, Err(IkError::Singular(Singularity::Direct { .. }))),
            "{name}: {sol:?}"
        );
        found += 1;
    }
    assert!(found >= 6, "only {found} presets");
}

/// Random solvable poses are regular.
#[test]
fn regular_random_poses_are_not_flagged() {
    let mut rng = Rng(17);
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let h = m.home().tcp;
        let mut solved = 0;
        for _ in 0..200 {
            let alpha = rng.range(-3.1, 3.1);
            let r = rng.range(0.3, 2.3);
            let tcp = [
                r * alpha.cos(),
                r * alpha.sin(),
                h[2] + rng.range(-0.6, 0.6),
            ];
            let Ok(sol) = ik::solve(&m, tcp) else {
                continue;
            };
            solved += 1;
            let c = Configuration::new(tcp, sol);
            let r = report(&m, &c).unwrap();
            assert_eq!(r.kind(), None, "{name} at {tcp:?}: {r:?}");
            assert_eq!(r.singularities(), [None, None]);
            assert!(r.nearest() > 0.0 && r.nearest() <= 1.0);
            assert!(ik_jacobian(&m, &c).is_ok() && fk_jacobian(&m, &c).is_ok());
        }
        assert!(solved > 50, "{name}: {solved}");
    }
}

#[test]
fn non_finite_configurations_are_errors_not_nan() {
    let m = presets::get("tau-triangular").unwrap();
    let mut c = Configuration::from(m.home());
    c.phi = f64::NAN;
    assert!(matches!(
        ik_jacobian(&m, &c),
        Err(AnalysisError::NonFinite { what: "phi" })
    ));
    assert!(report(&m, &c).is_err() && fk_jacobian(&m, &c).is_err());
    let err = analysis::analyze(&m, [f64::INFINITY, 0.0, 0.0]).unwrap_err();
    assert_eq!(err.status(), "invalid");
    let err = analysis::analyze(&m, [9.0, 0.0, 0.0]).unwrap_err();
    assert_eq!(err.status(), "unreachable");
}

fn scan(m: &Manipulator, resolution: usize, limits: Option<Limits>) -> Workspace {
    Workspace::scan(
        m,
        &WorkspaceOptions {
            resolution,
            limits,
            ..WorkspaceOptions::default()
        },
    )
}

/// φ_m is the mean of φ − atan2(y, x) over the reachable half-plane, so φ_p
/// averages to zero there; φ_p is the same in every half-plane.
#[test]
fn parasitic_yaw_decomposition_of_eq_13() {
    for name in [
        "tau-quadrilateral",
        "symmetric-parallel",
        "triangular-411-b",
    ] {
        let m = presets::get(name).unwrap();
        let w = scan(&m, 40, None);
        let yaw = ParasiticYaw::from_workspace(&w).unwrap();
        let (sum, n) = w
            .cells()
            .iter()
            .filter(|c| c.status == CellStatus::Reachable)
            .filter_map(|c| c.figures)
            .fold((0.0, 0), |(s, n), f| (s + f.phi_p, n + 1));
        assert!(n > 100);
        assert!(
            (sum / n as f64).abs() < 1e-9,
            "{name}: mean φ_p {}",
            sum / n as f64
        );
        // cell figures agree with ParasiticYaw
        let (i, j) = (w.resolution() / 2, w.resolution() / 3);
        if let Some(f) = w.cell(i, j).figures {
            let tcp = [w.r(i), 0.0, w.z(j)];
            assert!((yaw.phi_p(tcp, f.phi) - f.phi_p).abs() < 1e-12);
        }
        // axis symmetry: φ_p at a rotated TCP is the same
        let mut rng = Rng(3);
        for _ in 0..20 {
            let tcp = [rng.range(0.7, 1.7), 0.0, rng.range(-0.2, 0.2)];
            let Ok(a) = ik::solve(&m, tcp) else { continue };
            let alpha = rng.range(-3.1, 3.1);
            let rotated = [tcp[0] * alpha.cos(), tcp[0] * alpha.sin(), tcp[2]];
            let b = ik::solve(&m, rotated).unwrap();
            let d = yaw.phi_p(tcp, a.phi) - yaw.phi_p(rotated, b.phi);
            assert!(arm::wrap(d).abs() < 1e-9, "{name}: {d:.2e}");
        }
    }
}

#[test]
fn workspace_contains_home_and_respects_the_limits() {
    let m = presets::get("tau-triangular").unwrap();
    let free = scan(&m, 40, None);
    let s = free.summary();
    assert!(s.reachable > 0 && s.area > 0.0);
    assert!((s.area - s.reachable as f64 * free.dr() * free.dz()).abs() < 1e-12);
    let cond = s.condition.unwrap();
    assert!(cond.min >= 1.0 && cond.max >= cond.min);
    let h = m.home().tcp;
    let (i, j) = free.index_of(h[0].hypot(h[1]), h[2]).unwrap();
    assert_eq!(free.cell(i, j).status, CellStatus::Reachable);
    // every reachable cell really solves, with the figures it reports
    for (k, cell) in free.cells().iter().enumerate().step_by(7) {
        if let (CellStatus::Reachable, Some(f)) = (cell.status, cell.figures) {
            let n = free.resolution();
            let tcp = [free.r(k % n), 0.0, free.z(k / n)];
            let sol = ik::solve(&m, tcp).unwrap();
            assert!((sol.phi - f.phi).abs() < 1e-12);
            let a = analysis::analyze(&m, tcp).unwrap();
            assert!((a.conditioning.condition - f.condition).abs() < 1e-9 * f.condition);
        }
    }

    // a base column of 0.45 m removes the smallest radii
    let column = Limits {
        column_radius: Some(0.45),
        joint_cone: None,
    };
    let w = scan(&m, 40, Some(column));
    let collisions = w
        .cells()
        .iter()
        .filter(|c| c.status == CellStatus::Collision)
        .count();
    assert!(collisions > 0);
    assert!(w.summary().area < s.area);
    for (k, cell) in w.cells().iter().enumerate() {
        let n = w.resolution();
        if cell.status == CellStatus::Reachable {
            assert!(w.r(k % n) > 0.45 - w.dr(), "reachable inside the column");
        }
    }

    // joints limited to ±90° from the vertical: no platform joint above its
    // upper joint. The presets' links drop 0.6 m at z = 0, so nothing is
    // reachable above z ≈ 0.6 − (the smallest platform-joint height).
    let cone = Limits {
        column_radius: None,
        joint_cone: Some(std::f64::consts::FRAC_PI_2),
    };
    let w = scan(&m, 40, Some(cone));
    assert!(w.cells().iter().any(|c| c.status == CellStatus::JointLimit));
    for (k, cell) in w.cells().iter().enumerate() {
        if cell.status == CellStatus::Reachable {
            assert!(w.z(k / w.resolution()) < 0.6 + w.dz());
        }
    }

    // a robot file's [limits] are used by default
    let mut spec = m.spec().clone();
    spec.limits = column;
    let limited = Manipulator::new(spec).unwrap();
    assert_eq!(scan(&limited, 40, None).summary(), w_summary(&m, column));
}

/// Every cell of every preset has the status the scalar solver gives its
/// centre, and the same angles within 1e-12 rad (the bound a scan in SIMD
/// lanes has to keep).
#[test]
fn workspace_cells_agree_with_the_scalar_solver() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let w = scan(&m, 41, None);
        let n = w.resolution();
        let mut solved = 0;
        for (k, cell) in w.cells().iter().enumerate() {
            let tcp = [w.r(k % n), 0.0, w.z(k / n)];
            match (ik::solve(&m, tcp), cell.figures) {
                (Ok(sol), Some(f)) => {
                    let d = common::config_diff(sol.q, sol.phi, f.q, f.phi);
                    assert!(d <= 1e-12, "{name}: cell {k}: {d:e} rad");
                    solved += 1;
                }
                (Err(e), None) => {
                    let want = if e.status() == "singular" {
                        CellStatus::Singular
                    } else {
                        CellStatus::Unreachable
                    };
                    assert_eq!(cell.status, want, "{name}: cell {k}: {e}");
                }
                // solved, but the analysis finds it singular
                (Ok(_), None) => assert_eq!(cell.status, CellStatus::Singular, "{name}: {k}"),
                (Err(e), Some(_)) => panic!("{name}: cell {k}: scalar {e}, scan solved it"),
            }
        }
        assert!(solved > n * n / 10, "{name}: {solved} cells solved");
    }
}

fn w_summary(m: &Manipulator, limits: Limits) -> axisym::analysis::workspace::Summary {
    scan(m, 40, Some(limits)).summary()
}

#[test]
fn invalid_limits_are_rejected_by_the_model() {
    let mut spec = presets::spec("tau-triangular").unwrap();
    spec.limits.joint_cone = Some(4.0);
    let err = Manipulator::new(spec.clone()).unwrap_err();
    assert!(matches!(
        err,
        axisym::ModelError::InvalidLimit {
            field: "joint_cone",
            ..
        }
    ));
    spec.limits = Limits {
        column_radius: Some(f64::NAN),
        joint_cone: None,
    };
    assert!(Manipulator::new(spec).is_err());
}
