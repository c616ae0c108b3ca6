//! The all-solutions forward kinematics against an independent reference:
//! a multi-start Levenberg–Marquardt search over the platform's six degrees
//! of freedom (TCP, roll, pitch, yaw) on every link equation, written here
//! with nalgebra and finite-difference Jacobians (nothing of the library's
//! elimination, Jacobians or classification is used). Its level solutions
//! (platform z axis vertical) are the assemblies `fk::solve_all` must find.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use axisym::arm::wrap;
use axisym::fk::{self, all::Assembly, FkSeed};
use axisym::{FkError, Manipulator};
use common::{random_manipulator, Clustering, Rng, CLUSTERINGS};
use nalgebra::{DMatrix, DVector, Matrix3};

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`.
fn rotation(roll: f64, pitch: f64, yaw: f64) -> Matrix3<f64> {
    let (sr, cr) = roll.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sy, cy) = yaw.sin_cos();
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// Every link's `(|P − U|² − l²) / (2 l)` for the pose
/// `v = (x, y, z, roll, pitch, yaw)`.
fn residuals6(m: &Manipulator, q: [f64; 3], v: &[f64; 6]) -> DVector<f64> {
    let r = rotation(v[3], v[4], v[5]);
    let mut out = Vec::new();
    for (i, arm) in m.arms().iter().enumerate() {
        for link in &arm.links {
            let p = r * nalgebra::Vector3::from(link.p) + nalgebra::Vector3::new(v[0], v[1], v[2]);
            let psi = q[i] + link.theta;
            let u = nalgebra::Vector3::new(link.a * psi.cos(), link.a * psi.sin(), link.h);
            out.push(((p - u).norm_squared() - link.l * link.l) / (2.0 * link.l));
        }
    }
    DVector::from_vec(out)
}

fn jacobian6(m: &Manipulator, q: [f64; 3], v: &[f64; 6]) -> DMatrix<f64> {
    let r0 = residuals6(m, q, v);
    let mut jac = DMatrix::zeros(r0.len(), 6);
    for c in 0..6 {
        let h = 1e-7 * (1.0 + v[c].abs());
        let (mut plus, mut minus) = (*v, *v);
        plus[c] += h;
        minus[c] -= h;
        let d = (residuals6(m, q, &plus) - residuals6(m, q, &minus)) / (2.0 * h);
        jac.set_column(c, &d);
    }
    jac
}

/// Levenberg–Marquardt from one start: the last iterate and its largest
/// link residual (m).
fn levenberg_marquardt(m: &Manipulator, q: [f64; 3], start: [f64; 6]) -> ([f64; 6], f64) {
    let scale = m.scale();
    let mut v = start;
    let mut r = residuals6(m, q, &v);
    let mut cost = r.norm_squared();
    let mut lambda = 1e-3;
    for _ in 0..80 {
        if r.amax() < 1e-13 * scale {
            break;
        }
        let jac = jacobian6(m, q, &v);
        let jtj = jac.transpose() * &jac;
        let g = jac.transpose() * &r;
        let mut improved = false;
        for _ in 0..8 {
            let mut a = jtj.clone();
            for d in 0..6 {
                a[(d, d)] += lambda * (jtj[(d, d)] + 1e-12);
            }
            let Some(step) = a.lu().solve(&(-&g)) else {
                lambda *= 10.0;
                continue;
            };
            let mut w = v;
            for d in 0..6 {
                w[d] += step[d];
            }
            let rw = residuals6(m, q, &w);
            let cw = rw.norm_squared();
            if cw < cost {
                v = w;
                r = rw;
                cost = cw;
                lambda = (lambda / 4.0).max(1e-12);
                improved = true;
                break;
            }
            lambda *= 8.0;
        }
        if !improved {
            break;
        }
    }
    (v, r.amax())
}

/// A reference assembly: a level platform.
#[derive(Debug, Clone, Copy)]
struct Reference {
    tcp: [f64; 3],
    phi: f64,
}

/// The reference search: `starts` random starts; returns the distinct level
/// solutions and the smallest largest-residual any start reached.
fn reference(m: &Manipulator, q: [f64; 3], starts: usize, seed: u64) -> (Vec<Reference>, f64) {
    let mut rng = Rng(seed);
    let links: Vec<_> = m.arms().iter().flat_map(|a| a.links.iter()).collect();
    let reach = links
        .iter()
        .map(|l| l.a + l.l + l.p[0].hypot(l.p[1]))
        .fold(0.0, f64::max);
    let z_lo = links
        .iter()
        .map(|l| l.h - l.l - l.p[2])
        .fold(f64::INFINITY, f64::min);
    let z_hi = links
        .iter()
        .map(|l| l.h + l.l - l.p[2])
        .fold(f64::NEG_INFINITY, f64::max);
    let mut found: Vec<Reference> = Vec::new();
    let mut best = f64::INFINITY;
    for n in 0..starts {
        let tilt = if n % 4 == 3 { 0.3 } else { 0.0 };
        let start = [
            rng.range(-reach, reach),
            rng.range(-reach, reach),
            rng.range(z_lo, z_hi),
            rng.range(-tilt, tilt),
            rng.range(-tilt, tilt),
            rng.range(-std::f64::consts::PI, std::f64::consts::PI),
        ];
        let (v, residual) = levenberg_marquardt(m, q, start);
        best = best.min(residual);
        if !(residual < 1e-11 * m.scale()) {
            continue;
        }
        let r = rotation(v[3], v[4], v[5]);
        if r[(2, 2)] < 1.0 - 1e-12 {
            continue; // a tilted (or upside-down) platform: not an assembly of the model
        }
        let phi = r[(1, 0)].atan2(r[(0, 0)]);
        let s = Reference {
            tcp: [v[0], v[1], v[2]],
            phi,
        };
        if !found
            .iter()
            .any(|f| close(f.tcp, f.phi, s.tcp, s.phi, 1e-7 * m.scale()))
        {
            found.push(s);
        }
    }
    (found, best)
}

fn close(t1: [f64; 3], p1: f64, t2: [f64; 3], p2: f64, tol: f64) -> bool {
    (0..3).all(|k| (t1[k] - t2[k]).abs() <= tol) && wrap(p1 - p2).abs() <= tol
}

/// One link per class of equal horizontal projection (the four independent
/// constraints), in arm order.
fn independent_links(m: &Manipulator) -> Vec<(usize, axisym::Link)> {
    let mut out: Vec<(usize, axisym::Link)> = Vec::new();
    for (i, arm) in m.arms().iter().enumerate() {
        for link in &arm.links {
            let same = out.iter().any(|(j, o)| {
                *j == i
                    && (o.a - link.a).abs() < 1e-9
                    && (o.theta - link.theta).abs() < 1e-9
                    && (o.p[0] - link.p[0]).abs() < 1e-9
                    && (o.p[1] - link.p[1]).abs() < 1e-9
            });
            if !same {
                out.push((i, *link));
            }
        }
    }
    out
}

/// The sign of the 4×4 forward Jacobian's determinant (unit link directions
/// and the yaw column), from the independent links, in this file's order.
fn det_sign(m: &Manipulator, q: [f64; 3], tcp: [f64; 3], phi: f64) -> f64 {
    let links = independent_links(m);
    assert_eq!(links.len(), 4);
    let (s, c) = phi.sin_cos();
    let mut jac = nalgebra::Matrix4::zeros();
    for (row, (i, link)) in links.iter().enumerate() {
        let rp = [c * link.p[0] - s * link.p[1], s * link.p[0] + c * link.p[1]];
        let psi = q[*i] + link.theta;
        let d = [
            tcp[0] + rp[0] - link.a * psi.cos(),
            tcp[1] + rp[1] - link.a * psi.sin(),
            tcp[2] + link.p[2] - link.h,
        ];
        jac[(row, 0)] = d[0];
        jac[(row, 1)] = d[1];
        jac[(row, 2)] = d[2];
        jac[(row, 3)] = (-d[0] * rp[1] + d[1] * rp[0]) / m.scale();
    }
    jac.determinant()
}

/// Some random manipulators of a clustering.
fn manipulators(clustering: Clustering, count: usize) -> Vec<Manipulator> {
    (0..400u64)
        .filter_map(|seed| random_manipulator(0xF0A1 + seed * 7919, clustering, 1.0))
        .map(|g| g.manipulator)
        .take(count)
        .collect()
}

/// Joint readings for a manipulator: home, the IK of TCPs near home, home
/// perturbed, and uniformly random angles (mostly without an assembly).
fn readings(m: &Manipulator, rng: &mut Rng) -> Vec<[f64; 3]> {
    let h = m.home();
    let mut out = vec![h.q];
    for _ in 0..8 {
        let tcp = [
            h.tcp[0] + rng.range(-0.3, 0.3),
            h.tcp[1] + rng.range(-0.3, 0.3),
            h.tcp[2] + rng.range(-0.2, 0.2),
        ];
        if let Ok(s) = axisym::ik::solve(m, tcp) {
            out.push(s.q);
            break;
        }
    }
    out.push(h.q.map(|q| q + rng.range(-0.4, 0.4)));
    out.push([(); 3].map(|_| rng.range(-3.1, 3.1)));
    out
}

#[test]
fn every_assembly_agrees_with_a_six_dof_multi_start_search() {
    let (mut compared, mut assemblies, mut unreachable) = (0, 0, 0);
    let mut rng = Rng(0x5EED);
    for clustering in CLUSTERINGS {
        for m in manipulators(clustering, 4) {
            for q in readings(&m, &mut rng) {
                let ours = fk::solve_all(&m, q).unwrap();
                // near a direct singularity two assemblies are too close to
                // count apart: not compared
                if ours.iter().any(|s| s.det.abs() < 1e-5) {
                    continue;
                }
                let (refs, best) = reference(&m, q, 240, rng.next_u64());
                let tol = 1e-9 * m.scale();
                for s in &ours {
                    assert!(
                        refs.iter().any(|r| close(r.tcp, r.phi, s.tcp, s.phi, tol)),
                        "{clustering:?} {} q={q:?}: ours {s:?} not in the reference {refs:?}",
                        m.name()
                    );
                    assert!(m.max_closure_error(q, s.tcp, s.phi) <= tol);
                }
                for r in &refs {
                    assert!(
                        ours.iter().any(|s| close(r.tcp, r.phi, s.tcp, s.phi, tol)),
                        "{clustering:?} {} q={q:?}: reference {r:?} missing from ours {:?}",
                        m.name(),
                        ours.as_slice()
                    );
                }
                assert_eq!(ours.len(), refs.len());
                let single = fk::solve(&m, q, FkSeed::Home);
                if ours.is_empty() {
                    // (the reference may close the links with a tilted
                    // platform, a skew "parallelogram": not an assembly of
                    // the model, whose platform stays level)
                    let _ = best;
                    assert_eq!(single, Err(FkError::Unreachable));
                    unreachable += 1;
                } else if ours.home().is_none() {
                    assert!(matches!(
                        single,
                        Err(FkError::OtherAssembly { .. }) | Err(FkError::Singular(_))
                    ));
                } else {
                    let pose = single.unwrap();
                    assert!(ours.iter().any(|s| s.assembly == Assembly::Home
                        && close(s.tcp, s.phi, pose.tcp, pose.phi, 1e-12)));
                }
                compared += 1;
                assemblies += ours.len();
            }
        }
    }
    // the comparison covered readings with several assemblies and without any
    assert!(compared >= 30, "{compared}");
    assert!(assemblies >= 2 * compared - unreachable, "{assemblies}");
    assert!(unreachable >= 3, "{unreachable}");
}

#[test]
fn q_zero_on_tau_quadrilateral_is_unreachable() {
    // the first case of the issue: no platform pose closes these links
    let m = axisym::presets::get("tau-quadrilateral").unwrap();
    let q = [0.0; 3];
    assert!(fk::solve_all(&m, q).unwrap().is_empty());
    assert_eq!(fk::solve(&m, q, FkSeed::Home), Err(FkError::Unreachable));
    assert_eq!(FkError::Unreachable.status(), "unreachable");
    let (refs, best) = reference(&m, q, 300, 7);
    // the best of 300 six-DOF starts leaves centimetres (5 cm on the
    // re-derived preset), nowhere near closure
    assert!(refs.is_empty() && best > 0.01, "{refs:?} {best}");
}

/// Whether every link is in its arm's declared working mode, from the
/// geometry: right ⇔ the platform joint is counter-clockwise of the upper
/// arm seen from above (as the generators build them); `None` within 1e-3
/// of the boundary.
fn declared_modes(m: &Manipulator, q: [f64; 3], tcp: [f64; 3], phi: f64) -> Option<bool> {
    let mut all = true;
    for (i, arm) in m.arms().iter().enumerate() {
        for link in &arm.links {
            let p = common::platform_joint(link, tcp, phi);
            let psi = q[i] + link.theta;
            let cross = (psi.cos() * p[1] - psi.sin() * p[0]) / p[0].hypot(p[1]);
            if cross.abs() < 1e-3 {
                return None;
            }
            all &= (cross > 0.0) == (arm.mode == axisym::WorkingMode::Right);
        }
    }
    Some(all)
}

/// Follows the assembly of home along joint-space lines (Gauss–Newton on
/// the six link equations with a level platform, in 0.01 rad steps, until
/// the assembly ends at a fold) and checks each configuration reached
/// against this file's own judgement of home's assembly (every link in its
/// declared mode, home's signs of the determinant and of df/dφ of eq.
/// (14)/(15), from `paper_f`): one judged home's must be
/// tagged home's by `solve_all`; one that has left it (across an inverse
/// singularity, where a link's mode changes, or a direct one) must be
/// found by `solve_all`, not tagged home's, and `fk` must say
/// `other-assembly` when no assembly there is home's. Returns how many
/// configurations had left home's assembly and how many of them `fk`
/// reported `other-assembly`.
fn crossings(m: &Manipulator, walks: usize, rng: &mut Rng) -> (usize, usize) {
    let h = m.home();
    let home_sign = det_sign(m, h.q, h.tcp, h.phi) > 0.0;
    // home's yaw branch: the sign of df/dφ of eq. (14)/(15) at the TCP
    let slope = |tcp: [f64; 3], phi: f64| -> Option<f64> {
        let e = 1e-6;
        Some((common::paper_f(m, tcp, phi + e)? - common::paper_f(m, tcp, phi - e)?) / (2.0 * e))
    };
    let home_slope = slope(h.tcp, h.phi).unwrap() > 0.0;
    let (mut crossed, mut other_assembly) = (0, 0);
    for _ in 0..walks {
        let mut dir = [0.0; 3].map(|_: f64| rng.range(-1.0, 1.0));
        let norm = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        dir = dir.map(|d| d / norm);
        let mut v = [h.tcp[0], h.tcp[1], h.tcp[2], 0.0, 0.0, h.phi];
        for step in 1..=150 {
            let t = 0.01 * step as f64;
            let q = [0, 1, 2].map(|i| h.q[i] + t * dir[i]);
            // Gauss–Newton in (x, y, z, yaw), roll = pitch = 0
            let mut ok = false;
            for _ in 0..30 {
                let r = residuals6(m, q, &v);
                if r.amax() < 1e-12 * m.scale() {
                    ok = true;
                    break;
                }
                let full = jacobian6(m, q, &v);
                let jac = DMatrix::from_fn(r.len(), 4, |i, c| full[(i, [0, 1, 2, 5][c])]);
                let Some(d) = (jac.transpose() * &jac)
                    .lu()
                    .solve(&(-(jac.transpose() * &r)))
                else {
                    break;
                };
                let size = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() + d[3].abs();
                let d = if size > 0.05 { d * (0.05 / size) } else { d };
                for (c, i) in [0, 1, 2, 5].into_iter().enumerate() {
                    v[i] += d[c];
                }
            }
            if !ok {
                break; // a fold: this assembly ends here
            }
            let (tcp, phi) = ([v[0], v[1], v[2]], v[5]);
            let det = det_sign(m, q, tcp, phi);
            let Some(modes) = declared_modes(m, q, tcp, phi) else {
                continue;
            };
            if det.abs() < 1e-3 {
                continue;
            }
            // (paper_f is taken in the declared modes)
            let home = if modes {
                let Some(df) = slope(tcp, phi).filter(|df| df.abs() > 1e-3) else {
                    continue;
                };
                (det > 0.0) == home_sign && (df > 0.0) == home_slope
            } else {
                false
            };
            let all = fk::solve_all(m, q).unwrap();
            let found = all
                .iter()
                .find(|s| close(s.tcp, s.phi, tcp, phi, 1e-9 * m.scale()));
            let found = found.unwrap_or_else(|| {
                panic!(
                    "{} q={q:?}: tracked {tcp:?} {phi} not in {:?}",
                    m.name(),
                    all.as_slice()
                )
            });
            if home {
                assert_eq!(found.assembly, Assembly::Home, "{} q={q:?}", m.name());
                continue;
            }
            assert_ne!(found.assembly, Assembly::Home, "{} q={q:?}", m.name());
            crossed += 1;
            if all.home().is_none() && all.iter().all(|s| s.assembly == Assembly::Other) {
                let e = fk::solve(m, q, FkSeed::Home).unwrap_err();
                assert_eq!(
                    e,
                    FkError::OtherAssembly { count: all.len() },
                    "{} q={q:?}",
                    m.name()
                );
                assert_eq!(e.status(), "other-assembly");
                other_assembly += 1;
            }
        }
    }
    (crossed, other_assembly)
}

// Along a joint-space path an assembly cannot pass a direct singularity
// (there the assembly folds back: two assemblies merge and end), so the
// configurations continuation reaches outside home's assembly are those
// where a link changed working mode or the coupled arm's yaw branch changed
// (inverse singularities, regular for the forward problem); configurations
// across a direct singularity are reached only by another assembly's
// continuation, and the multi-start comparison above covers them.
#[test]
fn a_411_joint_path_out_of_homes_assembly_reports_other_assembly() {
    // the second case of the issue: a 4/1/1 manipulator moved in joint space
    let mut rng = Rng(411);
    let m = axisym::presets::get("triangular-411-a").unwrap();
    let (crossed, other) = crossings(&m, 24, &mut rng);
    assert!(crossed >= 5 && other >= 1, "{crossed} {other}");
}

#[test]
fn continuation_out_of_homes_assembly_on_random_manipulators() {
    let mut rng = Rng(0xC0);
    let (mut crossed, mut other) = (0, 0);
    for clustering in CLUSTERINGS {
        for m in manipulators(clustering, 3) {
            let (c, o) = crossings(&m, 6, &mut rng);
            crossed += c;
            other += o;
        }
    }
    assert!(crossed >= 10 && other >= 3, "{crossed} {other}");
}

#[test]
fn every_ok_is_on_homes_assembly() {
    let mut rng = Rng(0x0C);
    let mut oks = 0;
    for clustering in CLUSTERINGS {
        for m in manipulators(clustering, 4) {
            let h = m.home();
            let home_sign = det_sign(&m, h.q, h.tcp, h.phi) > 0.0;
            let mut path = fk::PathFk::new(&m);
            for n in 0..200 {
                let spread = if n < 100 { 0.6 } else { 3.1 };
                let q = h.q.map(|q| q + rng.range(-spread, spread));
                for result in [fk::solve(&m, q, FkSeed::Home), path.solve(q)] {
                    let Ok(pose) = result else { continue };
                    assert!(m.max_closure_error(q, pose.tcp, pose.phi) <= 1e-9 * m.scale());
                    assert_eq!(det_sign(&m, q, pose.tcp, pose.phi) > 0.0, home_sign);
                    let all = fk::solve_all(&m, q).unwrap();
                    assert!(all.iter().any(|s| s.assembly == Assembly::Home
                        && close(s.tcp, s.phi, pose.tcp, pose.phi, 1e-9)));
                    oks += 1;
                }
                // no iteration decides existence any more
                assert!(!matches!(
                    fk::solve(&m, q, FkSeed::Home),
                    Err(FkError::NoAssembly { .. })
                ));
            }
        }
    }
    assert!(oks >= 200, "{oks}");
}
