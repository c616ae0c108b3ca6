//! The stiffness and the vibration modes (issue 30) against independent
//! computations:
//!
//! * the 6×6 Cartesian stiffness against the elastic equilibrium solved
//!   numerically in all coordinates (platform 6, arm angles 3, each
//!   elastic arm's beam 6) under small wrenches, by minimising the
//!   nonlinear potential energy (gradient by complex steps, Newton), and
//!   differenced: random manipulators of every clustering, links of
//!   unequal stiffness, with and without elastic drives and beams;
//! * symmetry, positive definiteness, `K·C = I`;
//! * the closed form `Σ k w wᵀ` (`w = (e, r × e)`) with rigid drives and
//!   arms;
//! * the deflection against the nonlinear equilibrium: the difference is
//!   of second order;
//! * the frequencies with a rigid platform of mass m (massless links,
//!   rigid drives) against a static condensation of the massless tilt and
//!   an eigen-solve of `M^{-1/2} K M^{-1/2}`; the modes' residuals; the
//!   lowest frequency falls with mass and rises with stiffness.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap fails

mod common;

use axisym::analysis::Configuration;
use axisym::stiffness::{Stiffness, StiffnessError};
use axisym::{ArmBeam, Link, Manipulator, MassModel, PerArm, StiffnessModel};
use common::{random_manipulator, Rng, CLUSTERINGS};
use nalgebra::{Complex, DMatrix, DVector, Matrix3, Matrix4, Matrix6, SymmetricEigen, Vector3};
use proptest::prelude::*;

type C = Complex<f64>;

fn c(x: f64) -> C {
    C::new(x, 0.0)
}

/// `exp([θ]×) v − v` for a complex rotation vector θ, by the series of the
/// Rodrigues coefficients (|θ| is small).
fn rotate(theta: [C; 3], v: [C; 3]) -> [C; 3] {
    let a2 = theta[0] * theta[0] + theta[1] * theta[1] + theta[2] * theta[2];
    // sin α / α and (1 − cos α)/α², to α¹⁰
    let (mut sa, mut ca) = (c(0.0), c(0.0));
    let mut term = c(1.0);
    let mut k = 0;
    while k < 6 {
        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
        let f1: f64 = (1..=(2 * k + 1)).map(|i| i as f64).product();
        let f2: f64 = (1..=(2 * k + 2)).map(|i| i as f64).product();
        sa += term * (sign / f1);
        ca += term * (sign / f2);
        term *= a2;
        k += 1;
    }
    let cross = |a: [C; 3], b: [C; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let tv = cross(theta, v);
    let ttv = cross(theta, tv);
    // exp([θ]×) v − v: no cancellation against v
    [0, 1, 2].map(|i| sa * tv[i] + ca * ttv[i])
}

/// An arm's beam as the test sees it: its tip stiffness (the textbook
/// clamped–free Euler–Bernoulli element, inverted nowhere), its direction
/// from the arm angle, and each link's joint offset from the tip in the
/// beam's frame.
struct TestBeam {
    stiffness: Matrix6<f64>,
    beta: f64,
    offsets: Vec<Vector3<f64>>,
}

fn test_beam(beam: &ArmBeam, arm: usize, links: &[Link]) -> TestBeam {
    let joints: Vec<Vector3<f64>> = links
        .iter()
        .map(|l| Vector3::new(l.a * l.theta.cos(), l.a * l.theta.sin(), l.h))
        .collect();
    let tip = joints.iter().sum::<Vector3<f64>>() / joints.len() as f64;
    let beta = tip.y.atan2(tip.x);
    let len = beam.length.map_or(tip.x.hypot(tip.y), |v| v.of(arm));
    let (e, g, a, i, j) = (
        beam.e.of(arm),
        beam.g.of(arm),
        beam.area.of(arm),
        beam.i.of(arm),
        beam.j.of(arm),
    );
    let ei = e * i;
    let mut k = Matrix6::zeros();
    k[(0, 0)] = e * a / len;
    k[(3, 3)] = g * j / len;
    // (v, θz): [12EI/L³, −6EI/L²; −6EI/L², 4EI/L]
    k[(1, 1)] = 12.0 * ei / len.powi(3);
    k[(1, 5)] = -6.0 * ei / len.powi(2);
    k[(5, 1)] = k[(1, 5)];
    k[(5, 5)] = 4.0 * ei / len;
    // (w, θy) with θy = −dw/dx: [12EI/L³, 6EI/L²; 6EI/L², 4EI/L]
    k[(2, 2)] = k[(1, 1)];
    k[(2, 4)] = 6.0 * ei / len.powi(2);
    k[(4, 2)] = k[(2, 4)];
    k[(4, 4)] = k[(5, 5)];
    let (s, co) = beta.sin_cos();
    let offsets = joints
        .iter()
        .map(|u| {
            let d = u - tip;
            Vector3::new(co * d.x + s * d.y, -s * d.x + co * d.y, d.z)
        })
        .collect();
    TestBeam {
        stiffness: k,
        beta,
        offsets,
    }
}

/// The nonlinear potential energy of the structure about a pose, in the
/// coordinates (δt 3, θ 3, [δq 3 if the drives are elastic], [6 per arm
/// if the arms are elastic]), less the work of a dead wrench.
struct Reference<'a> {
    m: &'a Manipulator,
    conf: Configuration,
    /// Per link, arm by arm: (arm, stiffness EA/l, rest length).
    links: Vec<(usize, f64, f64)>,
    drive: Option<[f64; 3]>,
    beams: Option<Vec<TestBeam>>,
}

impl<'a> Reference<'a> {
    fn new(m: &'a Manipulator, conf: Configuration, model: &StiffnessModel) -> Self {
        let mut links = Vec::new();
        let mut index = 0;
        for (arm, a) in m.arms().iter().enumerate() {
            for link in &a.links {
                let ea = model
                    .link_ea_own
                    .get(index)
                    .copied()
                    .flatten()
                    .unwrap_or_else(|| model.link_ea.unwrap().of(arm));
                index += 1;
                let u = link.upper_joint(conf.q[arm]);
                let p = link.platform_joint(conf.tcp, conf.phi);
                let rest =
                    ((p[0] - u[0]).powi(2) + (p[1] - u[1]).powi(2) + (p[2] - u[2]).powi(2)).sqrt();
                links.push((arm, ea / link.l, rest));
            }
        }
        let beams = model.beam.as_ref().map(|b| {
            (0..3)
                .map(|k| test_beam(b, k, &m.arms()[k].links))
                .collect()
        });
        Reference {
            m,
            conf,
            links,
            drive: model.drive.map(|d| d.values()),
            beams,
        }
    }

    fn dimension(&self) -> usize {
        6 + if self.drive.is_some() { 3 } else { 0 } + if self.beams.is_some() { 18 } else { 0 }
    }

    /// The length scale of each coordinate (for steps and norms).
    fn unit(&self, i: usize) -> f64 {
        let s = self.m.scale();
        let beam0 = 6 + if self.drive.is_some() { 3 } else { 0 };
        if i < 3 || (i >= beam0 && (i - beam0) % 6 < 3) {
            1.0
        } else {
            1.0 / s
        }
    }

    fn energy(&self, u: &[C], wrench: &[f64; 6]) -> C {
        let conf = &self.conf;
        let t = [u[0], u[1], u[2]];
        let theta = [u[3], u[4], u[5]];
        let mut at = 6;
        let dq = match self.drive {
            Some(_) => {
                at += 3;
                [u[6], u[7], u[8]]
            }
            None => [c(0.0); 3],
        };
        let beam0 = at;
        let mut energy = c(0.0);
        let mut index = 0;
        let mut per_arm = [0usize; 3];
        for (arm, a) in self.m.arms().iter().enumerate() {
            let half = dq[arm] * 0.5;
            for link in &a.links {
                let (_, k, rest) = self.links[index];
                index += 1;
                // U's displacement: a (cos(ψ+δ) − cos ψ, sin(ψ+δ) − sin ψ, 0),
                // by the sum-to-product identities (no cancellation)
                let mid = c(conf.q[arm] + link.theta) + half;
                let chord = half.sin() * (2.0 * link.a);
                let mut du = [-(chord * mid.sin()), chord * mid.cos(), c(0.0)];
                if let Some(beams) = &self.beams {
                    let b = &beams[arm];
                    let w = &u[beam0 + 6 * arm..beam0 + 6 * arm + 6];
                    let d = b.offsets[per_arm[arm]];
                    // δ + ω × d in the beam's frame, turned to the base
                    let local = [
                        w[0] + w[4] * d.z - w[5] * d.y,
                        w[1] + w[5] * d.x - w[3] * d.z,
                        w[2] + w[3] * d.y - w[4] * d.x,
                    ];
                    let ang = c(conf.q[arm] + b.beta) + dq[arm];
                    let (s, co) = (ang.sin(), ang.cos());
                    du[0] += co * local[0] - s * local[1];
                    du[1] += s * local[0] + co * local[1];
                    du[2] += local[2];
                }
                per_arm[arm] += 1;
                let u0 = link.upper_joint(conf.q[arm]);
                let p0 = link.platform_joint(conf.tcp, conf.phi);
                let r = [0, 1, 2].map(|i| c(p0[i] - conf.tcp[i]));
                let dr = rotate(theta, r);
                // the link's vector at rest, and its change
                let d0 = [0, 1, 2].map(|i| p0[i] - u0[i]);
                let delta = [0, 1, 2].map(|i| t[i] + dr[i] - du[i]);
                let d = [0, 1, 2].map(|i| delta[i] + d0[i]);
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                // |d| − rest = (2 d0·Δ + Δ·Δ)/(|d| + rest), rest = |d0|
                let mut num = c(0.0);
                for i in 0..3 {
                    num += delta[i] * (2.0 * d0[i]) + delta[i] * delta[i];
                }
                let stretch = num / (len + c(rest));
                energy += stretch * stretch * (0.5 * k);
            }
        }
        if let Some(kd) = self.drive {
            for k in 0..3 {
                energy += dq[k] * dq[k] * (0.5 * kd[k]);
            }
        }
        if let Some(beams) = &self.beams {
            for (arm, b) in beams.iter().enumerate() {
                let w = &u[beam0 + 6 * arm..beam0 + 6 * arm + 6];
                for i in 0..6 {
                    for j in 0..6 {
                        energy += w[i] * w[j] * (0.5 * b.stiffness[(i, j)]);
                    }
                }
            }
        }
        for i in 0..6 {
            energy -= u[i] * wrench[i];
        }
        energy
    }

    /// ∇Π by complex steps (exact to rounding).
    fn gradient(&self, u: &DVector<f64>, wrench: &[f64; 6]) -> DVector<f64> {
        let n = self.dimension();
        let h = 1e-30;
        let mut z: Vec<C> = u.iter().map(|v| c(*v)).collect();
        DVector::from_fn(n, |i, _| {
            z[i].im = h;
            let g = self.energy(&z, wrench).im / h;
            z[i].im = 0.0;
            g
        })
    }

    /// The Hessian at rest by central differences of the gradient.
    fn hessian(&self) -> DMatrix<f64> {
        self.hessian_at(&DVector::zeros(self.dimension()), &[0.0; 6])
    }

    /// The Hessian at `u` by central differences of the gradient.
    fn hessian_at(&self, u: &DVector<f64>, wrench: &[f64; 6]) -> DMatrix<f64> {
        let n = self.dimension();
        let mut h = DMatrix::zeros(n, n);
        for j in 0..n {
            let step = 1e-6 * self.m.scale() * self.unit(j);
            let mut up = u.clone();
            up[j] += step;
            let g1 = self.gradient(&up, wrench);
            up[j] -= 2.0 * step;
            let g0 = self.gradient(&up, wrench);
            h.set_column(j, &((g1 - g0) / (2.0 * step)));
        }
        (&h + h.transpose()) * 0.5
    }

    /// The equilibrium under a large wrench: Newton, its Hessian fresh at
    /// every step, until the step is at rounding.
    fn nonlinear_equilibrium(&self, wrench: &[f64; 6]) -> DVector<f64> {
        let mut u = DVector::zeros(self.dimension());
        let mut last = f64::INFINITY;
        for _ in 0..30 {
            let h = self.hessian_at(&u, wrench);
            let step = h.lu().solve(&self.gradient(&u, wrench)).unwrap();
            u -= &step;
            let size = (0..u.len())
                .map(|i| (step[i] / self.unit(i)).abs())
                .fold(0.0, f64::max);
            let norm = (0..u.len())
                .map(|i| (u[i] / self.unit(i)).abs())
                .fold(0.0, f64::max);
            // converged, or down to rounding (the step no longer shrinks)
            if size <= 1e-16 * norm || (size > 0.9 * last && last < 1e-10 * norm) {
                return u;
            }
            last = size;
        }
        panic!("no convergence under {wrench:?}");
    }

    /// The equilibrium under a small wrench: Newton with the rest Hessian,
    /// until the step is at rounding.
    fn equilibrium(&self, h: &DMatrix<f64>, wrench: &[f64; 6]) -> DVector<f64> {
        let lu = h.clone().lu();
        let mut u = DVector::zeros(self.dimension());
        let mut last = f64::INFINITY;
        for iteration in 0..40 {
            let step = lu.solve(&self.gradient(&u, wrench)).unwrap();
            u -= &step;
            let size = (0..u.len())
                .map(|i| (step[i] / self.unit(i)).abs())
                .fold(0.0, f64::max);
            let norm = (0..u.len())
                .map(|i| (u[i] / self.unit(i)).abs())
                .fold(0.0, f64::max);
            // converged, or down to rounding (the step no longer shrinks)
            if size <= 1e-16 * norm || (iteration >= 3 && size > 0.9 * last) {
                return u;
            }
            last = size;
        }
        panic!("no convergence under {wrench:?}");
    }
}

/// Rotations (and moments) times the scale: one unit throughout.
fn scaled(k: &Matrix6<f64>, s: f64) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| {
        k[(i, j)] * if i >= 3 { 1.0 / s } else { 1.0 } * if j >= 3 { 1.0 / s } else { 1.0 }
    })
}

/// The compliance with rotations times the scale, moments divided by it.
fn scaled_compliance(c: &Matrix6<f64>, s: f64) -> Matrix6<f64> {
    Matrix6::from_fn(|i, j| c[(i, j)] * if i >= 3 { s } else { 1.0 } * if j >= 3 { s } else { 1.0 })
}

/// Away from singularities: the scaled stiffness's eigenvalues within
/// 1e6 of each other (nearer, the numerical references lose digits: their
/// rounding and truncation grow with the condition).
fn well_conditioned(k: &Matrix6<f64>, s: f64) -> bool {
    let e = SymmetricEigen::new(scaled(k, s)).eigenvalues;
    e.min() > 1e-6 * e.max()
}

/// A random stiffness model: links of unequal EA (each its own), and
/// elastic drives and arms or not.
fn random_model(rng: &mut Rng, m: &Manipulator, drives: bool, beams: bool) -> StiffnessModel {
    let links: usize = m.arms().iter().map(|a| a.links.len()).sum();
    let s = m.scale();
    StiffnessModel {
        link_ea: Some(PerArm::All(2.0e7)),
        link_ea_own: (0..links)
            .map(|_| Some(rng.range(0.3, 3.0) * 1.0e7))
            .collect(),
        drive: drives.then(|| PerArm::Each([0, 1, 2].map(|_| rng.range(0.5, 5.0) * 1.0e5 * s * s))),
        beam: beams.then(|| ArmBeam {
            e: PerArm::All(7.0e10),
            g: PerArm::All(2.6e10),
            area: PerArm::Each([0, 1, 2].map(|_| rng.range(0.5, 2.0) * 1.0e-3 * s * s)),
            i: PerArm::Each([0, 1, 2].map(|_| rng.range(0.5, 2.0) * 1.0e-6 * s.powi(4))),
            j: PerArm::All(2.0e-6 * s.powi(4)),
            length: None,
        }),
    }
}

/// The compliance by the equilibrium, differenced under ± small wrenches,
/// and its inverse.
fn reference_stiffness(reference: &Reference, compliance: &Matrix6<f64>) -> Matrix6<f64> {
    let s = reference.m.scale();
    let h = reference.hessian();
    // a load that moves the platform by ~1e-7 of the scale: the central
    // differences' truncation, relative ~(δ/s)², is at rounding; the
    // energy's rounding is relative to the displacements (the links'
    // stretch is computed from them, not from positions)
    let load = 1e-7 * s / scaled_compliance(compliance, s).norm();
    let mut compliance = Matrix6::zeros();
    for i in 0..6 {
        let mut w = [0.0; 6];
        w[i] = load * if i >= 3 { s } else { 1.0 };
        let up = reference.equilibrium(&h, &w);
        w[i] = -w[i];
        let down = reference.equilibrium(&h, &w);
        for r in 0..6 {
            compliance[(r, i)] = (up[r] - down[r]) / (2.0 * w[i].abs());
        }
    }
    compliance.try_inverse().unwrap()
}

fn check_against_equilibrium(seed: u64, drives: bool, beams: bool) -> Result<(), TestCaseError> {
    for clustering in CLUSTERINGS {
        let mut rng = Rng(seed ^ 0x5171);
        let scale = rng.range(0.5, 2.0);
        let Some(g) = random_manipulator(seed, clustering, scale) else {
            continue;
        };
        let m = &g.manipulator;
        let model = random_model(&mut rng, m, drives, beams);
        let s = Stiffness::with_model(m, &model).unwrap();
        let conf = Configuration::from(m.home());
        let k = match s.at(m, &conf) {
            Ok(k) => k,
            Err(StiffnessError::Singular { .. }) => continue,
            Err(e) => panic!("{e}"),
        };
        if !well_conditioned(&k.matrix, m.scale()) {
            continue;
        }
        let reference = Reference::new(m, conf, &model);
        let kr = reference_stiffness(&reference, &k.compliance);
        let (ks, krs) = (scaled(&k.matrix, m.scale()), scaled(&kr, m.scale()));
        let err = (ks - krs).norm() / ks.norm();
        prop_assert!(
            err <= 1e-6,
            "{clustering:?} drives {drives} beams {beams}: relative difference {err:.3e}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// The condensed 6×6 against the equilibrium in all coordinates: links
    /// alone, with elastic drives, with elastic drives and arms.
    #[test]
    fn stiffness_is_the_equilibrium_differenced(seed in any::<u64>()) {
        check_against_equilibrium(seed, false, false)?;
        check_against_equilibrium(seed, true, false)?;
        check_against_equilibrium(seed, true, true)?;
    }

    /// Symmetric to rounding, positive definite, `K·C = I`, the
    /// translational extremes ordered and their directions unit and
    /// orthogonal, at random reachable poses.
    #[test]
    fn stiffness_is_symmetric_positive_definite_and_inverts(seed in any::<u64>()) {
        for clustering in CLUSTERINGS {
            let mut rng = Rng(seed ^ 0xabc);
            let Some(g) = random_manipulator(seed, clustering, rng.range(0.5, 2.0)) else { continue };
            let m = &g.manipulator;
            let beams = rng.unit() < 0.5;
            let model = random_model(&mut rng, m, true, beams);
            let s = Stiffness::with_model(m, &model).unwrap();
            let h = m.home().tcp;
            let tcp = [0, 1, 2].map(|i| h[i] + rng.range(-0.05, 0.05) * m.scale());
            let k = match s.at_tcp(m, tcp) {
                Ok(k) => k,
                Err(e) => { prop_assert!(["unreachable", "singular"].contains(&e.status()) || e.status() != "invalid"); continue }
            };
            let ks = scaled(&k.matrix, m.scale());
            prop_assert!((ks - ks.transpose()).amax() <= 1e-14 * ks.amax());
            let eig = SymmetricEigen::new(ks).eigenvalues;
            prop_assert!(eig.iter().all(|l| *l > 0.0), "{eig:?}");
            let kc = k.matrix * k.compliance;
            prop_assert!((kc - Matrix6::identity()).amax() <= 1e-8, "{kc}");
            let [k1, k2, k3] = k.translational;
            prop_assert!(0.0 < k1 && k1 <= k2 && k2 <= k3);
            let d = Matrix3::from_fn(|r, c| k.directions[c][r]);
            prop_assert!((d.transpose() * d - Matrix3::identity()).amax() < 1e-12);
            // a force along k_min's direction gives 1/k_min along it
            let f = k.k_min_direction();
            let u = k.deflection([f[0], f[1], f[2], 0.0, 0.0, 0.0]).unwrap();
            let along = u.translation[0] * f[0] + u.translation[1] * f[1] + u.translation[2] * f[2];
            prop_assert!((along * k.k_min() - 1.0).abs() < 1e-9);
        }
    }
}

/// With rigid drives and arms only the links give: `K = Σ k w wᵀ`,
/// `w = (e, r × e)` (`e` the link's unit direction, `r` its platform
/// joint from the TCP; the columns of the wrench map).
#[test]
fn rigid_drives_and_arms_leave_the_links_closed_form() {
    for clustering in CLUSTERINGS {
        for seed in 0..20u64 {
            let Some(g) = random_manipulator(seed, clustering, 1.0) else {
                continue;
            };
            let m = &g.manipulator;
            let mut rng = Rng(seed);
            let model = random_model(&mut rng, m, false, false);
            let s = Stiffness::with_model(m, &model).unwrap();
            let c = Configuration::from(m.home());
            let Ok(k) = s.at(m, &c) else { continue };
            let mut closed = Matrix6::zeros();
            let mut index = 0;
            for (arm, a) in m.arms().iter().enumerate() {
                for link in &a.links {
                    let u = Vector3::from(link.upper_joint(c.q[arm]));
                    let p = Vector3::from(link.platform_joint(c.tcp, c.phi));
                    let e = (p - u).normalize();
                    let r = p - Vector3::from(c.tcp);
                    let rxe = r.cross(&e);
                    let w = nalgebra::Vector6::new(e.x, e.y, e.z, rxe.x, rxe.y, rxe.z);
                    let kl = model.link_ea_own[index].unwrap() / link.l;
                    closed += w * w.transpose() * kl;
                    index += 1;
                }
            }
            let err = (scaled(&k.matrix, m.scale()) - scaled(&closed, m.scale())).norm()
                / scaled(&closed, m.scale()).norm();
            assert!(err < 1e-12, "{clustering:?} {seed}: {err:e}");
            // stiff drives approach it
            let mut stiff = model.clone();
            stiff.drive = Some(PerArm::All(1e16));
            let ks = Stiffness::with_model(m, &stiff).unwrap().at(m, &c).unwrap();
            let err = (scaled(&ks.matrix, m.scale()) - scaled(&closed, m.scale())).norm()
                / scaled(&closed, m.scale()).norm();
            assert!(err < 1e-6, "{clustering:?} {seed}: {err:e}");
        }
    }
}

/// The first-order deflection against the nonlinear equilibrium on a
/// preset: the relative difference falls in proportion to the load (the
/// geometric part of the response) and is ≤ 1e-4 at 0.01 N; at 100 N it is
/// the guide's figure (a few per cent).
#[test]
fn deflection_is_the_nonlinear_equilibrium_to_first_order() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let model = StiffnessModel {
        link_ea: Some(PerArm::Each([2.0e7, 2.0e7, 1.5e7])),
        drive: Some(PerArm::All(2.0e5)),
        beam: Some(ArmBeam::uniform(7.0e10, 2.6e10, 8.0e-4, 4.0e-7, 8.0e-7)),
        ..Default::default()
    };
    let s = Stiffness::with_model(&m, &model).unwrap();
    let tcp = [1.1, 0.2, -0.1];
    let sol = axisym::ik::solve(&m, tcp).unwrap();
    let conf = Configuration::new(tcp, sol);
    let k = s.at(&m, &conf).unwrap();
    let reference = Reference::new(&m, conf, &model);
    // a force with a moment, direction fixed
    let direction = [0.3, -0.5, -0.8, 0.05, -0.02, 0.04];
    let difference = |load: f64| {
        let w = direction.map(|v| v * load);
        let linear = k.deflection(w).unwrap();
        let u = reference.nonlinear_equilibrium(&w);
        let lin = [
            linear.translation[0],
            linear.translation[1],
            linear.translation[2],
            linear.rotation[0] * m.scale(),
            linear.rotation[1] * m.scale(),
            linear.rotation[2] * m.scale(),
        ];
        let mut diff = 0.0_f64;
        let mut norm = 0.0_f64;
        for i in 0..6 {
            let nl = u[i] * if i >= 3 { m.scale() } else { 1.0 };
            diff += (nl - lin[i]).powi(2);
            norm += lin[i].powi(2);
        }
        (diff / norm).sqrt()
    };
    assert!(difference(0.01) <= 1e-4);
    let loads = [0.01, 0.1, 1.0, 10.0];
    let diffs = loads.map(difference);
    for pair in diffs.windows(2) {
        let ratio = pair[1] / pair[0];
        assert!((8.0..12.0).contains(&ratio), "{diffs:?}");
    }
    // the guide's figure: the geometric part at 100 N is a few per cent
    let at_100 = difference(100.0);
    assert!((0.01..0.1).contains(&at_100), "at 100 N: {at_100:e}");
    println!("tau-triangular at {tcp:?}: geometric part at 100 N {at_100:.3e}");
}

/// A model with a rigid platform of mass m (no tilt inertia: its tilt is
/// massless), massless links and rigid drives: the frequencies are
/// `√λ/2π` of `K_red u = λ M_a u` with the massless tilt condensed out of
/// the closed-form `K` (Guyan, exact for massless coordinates), computed
/// with `M_a^{-1/2}` and a symmetric eigen-solve.
#[test]
fn frequencies_of_a_rigid_platform_are_the_generalized_eigenvalues() {
    for clustering in CLUSTERINGS {
        for seed in 0..12u64 {
            let Some(g) = random_manipulator(seed, clustering, 1.0) else {
                continue;
            };
            let m = &g.manipulator;
            let mut rng = Rng(seed + 7);
            let model = random_model(&mut rng, m, false, false);
            let s = Stiffness::with_model(m, &model).unwrap();
            let c = Configuration::from(m.home());
            let Ok(k) = s.at(m, &c) else { continue };
            if !well_conditioned(&k.matrix, m.scale()) {
                continue;
            }
            let (mass, iz) = (rng.range(1.0, 5.0), rng.range(0.01, 0.2));
            let model_mass = MassModel {
                platform_mass: mass,
                platform_inertia_z: iz,
                ..Default::default()
            };
            let modes = s.modes(m, &c, &model_mass).unwrap();
            // independent: condense rx, ry; M_a = diag(m, m, m, I_z) on x, y, z, rz
            let a = [0usize, 1, 2, 5];
            let b = [3usize, 4];
            let kk = k.matrix;
            let kaa = Matrix4::from_fn(|i, j| kk[(a[i], a[j])]);
            let kab = nalgebra::Matrix4x2::from_fn(|i, j| kk[(a[i], b[j])]);
            let kbb = nalgebra::Matrix2::from_fn(|i, j| kk[(b[i], b[j])]);
            let kred = kaa - kab * kbb.try_inverse().unwrap() * kab.transpose();
            let w = nalgebra::Vector4::new(mass, mass, mass, iz).map(|v| 1.0 / v.sqrt());
            let reduced = Matrix4::from_fn(|i, j| kred[(i, j)] * w[i] * w[j]);
            let mut lambda: Vec<f64> = SymmetricEigen::new(reduced)
                .eigenvalues
                .iter()
                .copied()
                .collect();
            lambda.sort_by(f64::total_cmp);
            let expected: Vec<f64> = lambda
                .iter()
                .map(|l| l.sqrt() / std::f64::consts::TAU)
                .collect();
            assert_eq!(modes.frequencies().len(), 4, "{clustering:?} {seed}");
            for (f, e) in modes.frequencies().iter().zip(&expected) {
                assert!(
                    (f - e).abs() <= 1e-9 * e,
                    "{clustering:?} {seed}: {f} vs {e}"
                );
            }
        }
    }
}

/// Every mode solves `K u = ω² M u` in the 9 coordinates (elastic drives,
/// elastic arms, massive links, an offset centre of mass and a payload),
/// and the lowest frequency falls as mass is added and rises with
/// stiffness.
#[test]
fn modes_solve_the_eigenproblem_and_move_with_mass_and_stiffness() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let model = StiffnessModel {
        link_ea: Some(PerArm::All(2.0e7)),
        drive: Some(PerArm::All(2.0e5)),
        beam: Some(ArmBeam::uniform(7.0e10, 2.6e10, 8.0e-4, 4.0e-7, 8.0e-7)),
        ..Default::default()
    };
    let mass = MassModel {
        arm_inertia: [0.05, 0.06, 0.04],
        link_mass: vec![0.3],
        platform_mass: 2.0,
        platform_com: [0.02, -0.01, 0.05],
        platform_inertia_z: 0.02,
        payload: 0.5,
        ..Default::default()
    };
    let s = Stiffness::with_model(&m, &model).unwrap();
    let tcp = [1.1, 0.2, -0.1];
    let c = Configuration::new(tcp, axisym::ik::solve(&m, tcp).unwrap());
    let modes = s.modes(&m, &c, &mass).unwrap();
    let kk = s.joint_matrix(&m, &c).unwrap();
    let mm = s.mass_matrix(&m, &c, &mass).unwrap();
    assert!(modes.frequencies().len() >= 7);
    for (i, f) in modes.frequencies().iter().enumerate() {
        let u = nalgebra::SVector::<f64, 9>::from(modes.shape(i).unwrap());
        let w2 = (std::f64::consts::TAU * f).powi(2);
        let ku = kk * u;
        let residual = (ku - mm * u * w2).norm() / ku.norm();
        assert!(residual < 1e-8, "mode {i}: {residual:e}");
        assert!(((u.transpose() * mm * u)[0] - 1.0).abs() < 1e-9);
    }
    let f1 = modes.lowest().unwrap();
    let heavier = MassModel {
        payload: 2.0,
        ..mass.clone()
    };
    assert!(s.modes(&m, &c, &heavier).unwrap().lowest().unwrap() < f1);
    let mut stiffer = model.clone();
    stiffer.link_ea = Some(PerArm::All(4.0e7));
    stiffer.drive = Some(PerArm::All(4.0e5));
    let s2 = Stiffness::with_model(&m, &stiffer).unwrap();
    assert!(s2.modes(&m, &c, &mass).unwrap().lowest().unwrap() > f1);
    // nothing with mass: no modes
    let none = s.modes(&m, &c, &MassModel::default()).unwrap();
    assert!(none.frequencies().is_empty() && none.lowest().is_none());
}

/// Bad models are refused naming the field; a singular pose is an error
/// with the status `singular`, never a NaN.
#[test]
fn bad_models_name_the_field_and_singular_poses_say_so() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let cases: [(StiffnessModel, &str); 4] = [
        (
            StiffnessModel {
                link_ea: Some(PerArm::All(f64::NAN)),
                ..Default::default()
            },
            "link_ea",
        ),
        (
            StiffnessModel {
                link_ea: Some(PerArm::All(1e7)),
                drive: Some(PerArm::Each([1e5, 0.0, 1e5])),
                ..Default::default()
            },
            "drive",
        ),
        (StiffnessModel::default(), "no axial stiffness"),
        (
            StiffnessModel {
                link_ea: Some(PerArm::All(1e7)),
                beam: Some(ArmBeam::uniform(7e10, -1.0, 1e-3, 1e-7, 1e-7)),
                ..Default::default()
            },
            "beam.g",
        ),
    ];
    for (model, field) in cases {
        let err = Stiffness::with_model(&m, &model).unwrap_err();
        assert!(err.to_string().contains(field), "{err}");
    }
    let model = StiffnessModel {
        link_ea: Some(PerArm::All(1e7)),
        ..Default::default()
    };
    let s = Stiffness::with_model(&m, &model).unwrap();
    let home = Configuration::from(m.home());
    let err = Stiffness::new(&m).unwrap_err();
    assert!(matches!(err, StiffnessError::NoStiffnessModel));
    let bad = s
        .at(
            &m,
            &Configuration {
                phi: f64::NAN,
                ..home
            },
        )
        .unwrap_err();
    assert_eq!(bad.status(), "invalid");
}

/// A TCP of tau-triangular at a direct singularity: the smallest `|det A|`
/// of a coarse scan, refined by golden sections in r and z in turn (|det|
/// is V-shaped across the singular surface).
fn direct_singular_tcp(m: &Manipulator) -> [f64; 3] {
    let det = |r: f64, z: f64| {
        let tcp = [r, 0.0, z];
        axisym::ik::solve(m, tcp)
            .ok()
            .and_then(|sol| {
                axisym::analysis::singularities::report(m, &Configuration::new(tcp, sol)).ok()
            })
            .map_or(f64::INFINITY, |rep| rep.direct_det)
    };
    let b = axisym::analysis::workspace::Bounds::of(m);
    let n = 40;
    let (dr, dz) = ((b.r[1] - b.r[0]) / n as f64, (b.z[1] - b.z[0]) / n as f64);
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for j in 0..n {
        for i in 0..n {
            let (r, z) = (
                b.r[0] + (i as f64 + 0.5) * dr,
                b.z[0] + (j as f64 + 0.5) * dz,
            );
            let d = det(r, z);
            if d < best.0 {
                best = (d, r, z);
            }
        }
    }
    let (_, mut r, mut z) = best;
    let golden = |f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64| {
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..80 {
            let (x1, x2) = (b - g * (b - a), a + g * (b - a));
            if f(x1) < f(x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        0.5 * (a + b)
    };
    for _ in 0..4 {
        r = golden(&|x| det(x, z), r - dr, r + dr);
        z = golden(&|x| det(r, x), z - dz, z + dz);
    }
    // the IK refuses poses nearer than DIRECT_SINGULAR (1e-9): just outside
    assert!(det(r, z) < 1e-8, "{}", det(r, z));
    [r, 0.0, z]
}

/// At a direct singularity the structure has no finite stiffness: the
/// status is `singular`, with no NaN anywhere.
#[test]
fn a_direct_singularity_is_singular_not_nan() {
    let m = axisym::presets::get("tau-triangular").unwrap();
    let model = StiffnessModel {
        link_ea: Some(PerArm::All(2.0e7)),
        drive: Some(PerArm::All(2.0e5)),
        ..Default::default()
    };
    let s = Stiffness::with_model(&m, &model).unwrap();
    let tcp = direct_singular_tcp(&m);
    let err = s.at_tcp(&m, tcp).unwrap_err();
    assert_eq!(err.status(), "singular", "{err}");
    let c = Configuration::new(tcp, axisym::ik::solve(&m, tcp).unwrap());
    let mass = MassModel {
        platform_mass: 2.0,
        ..Default::default()
    };
    assert_eq!(s.modes(&m, &c, &mass).unwrap_err().status(), "singular");
    // a little away, finite and positive
    let near = s.at_tcp(&m, [tcp[0] - 0.05, 0.0, tcp[2]]).unwrap();
    assert!(near.k_min() > 0.0 && near.matrix.iter().all(|v| v.is_finite()));
    // out of reach: unreachable
    assert_eq!(
        s.at_tcp(&m, [9.0, 0.0, 0.0]).unwrap_err().status(),
        "unreachable"
    );
}
