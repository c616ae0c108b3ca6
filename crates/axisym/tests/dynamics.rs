//! Inverse dynamics: the energy balance `Σ τ_k q̇_k = d/dt (T + V)` along
//! timed trajectories, the velocity and acceleration maps against finite
//! differences of the forward kinematics, `M` against the kinetic energy,
//! the gravity torques against `∂V/∂q`, and the edge cases (zero mass,
//! rest, bad input), on the presets and on random manipulators.

#![allow(clippy::unwrap_used, clippy::float_cmp)] // tests: a failed unwrap fails; exact zeros and rest torques are the point

mod common;

use axisym::analysis::jacobian::{fk_jacobian, ik_jacobian};
use axisym::analysis::{AnalysisError, Configuration};
use axisym::dynamics::{platform_motion, Dynamics, DynamicsError};
use axisym::fk::{self, FkSeed, FkSolution};
use axisym::{presets, Manipulator, MassModel, ModelError, Singularity};
use common::{random_manipulator, Rng, CLUSTERINGS};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// A smooth timed trajectory in the joints, `q(t) = q0 + K (sin(ω t + p) − sin p)`
/// (one sinusoid per column of `K`), with its exact derivatives. `K` maps
/// a TCP motion of a few centimetres through the IK Jacobian at `q0`, so
/// the arms move the way the platform can follow.
#[derive(Clone, Copy)]
struct Trajectory {
    q0: [f64; 3],
    k: Matrix3<f64>,
    omega: [f64; 3],
    phase: [f64; 3],
}

impl Trajectory {
    /// A random trajectory through home moving the TCP by up to `reach`
    /// (m) along each axis.
    fn random(rng: &mut Rng, m: &Manipulator, reach: f64) -> Self {
        let c = Configuration::from(m.home());
        let j = ik_jacobian(m, &c).unwrap().dq_dx;
        let amplitude = Vector3::from([0; 3].map(|_| rng.range(0.3, 1.0) * reach));
        Trajectory {
            q0: c.q,
            k: j * Matrix3::from_diagonal(&amplitude),
            omega: [0; 3].map(|_| rng.range(1.0, 4.0)),
            phase: [0; 3].map(|_| rng.range(-3.0, 3.0)),
        }
    }

    fn along(&self, f: impl Fn(usize) -> f64) -> [f64; 3] {
        (self.k * Vector3::from([0, 1, 2].map(f))).into()
    }

    fn q(&self, t: f64) -> [f64; 3] {
        let d = self.along(|j| (self.omega[j] * t + self.phase[j]).sin() - self.phase[j].sin());
        [0, 1, 2].map(|k| self.q0[k] + d[k])
    }

    fn qd(&self, t: f64) -> [f64; 3] {
        self.along(|j| self.omega[j] * (self.omega[j] * t + self.phase[j]).cos())
    }

    fn qdd(&self, t: f64) -> [f64; 3] {
        self.along(|j| -self.omega[j] * self.omega[j] * (self.omega[j] * t + self.phase[j]).sin())
    }
}

/// The configurations along a trajectory at `t = 0, dt, …, steps·dt`, by
/// path-seeded FK from home's branch (`None` if the FK fails on the way).
fn walk(
    m: &Manipulator,
    traj: &Trajectory,
    dt: f64,
    steps: usize,
) -> Option<Vec<(f64, FkSolution)>> {
    let mut path = fk::PathFk::new(m);
    (0..=steps)
        .map(|i| {
            let t = i as f64 * dt;
            path.solve(traj.q(t)).ok().map(|sol| (t, sol))
        })
        .collect()
}

/// The configuration at `q`, seeded with a nearby solved pose.
fn near(m: &Manipulator, q: [f64; 3], from: ([f64; 3], FkSolution)) -> Configuration {
    let sol = fk::solve(
        m,
        q,
        FkSeed::Near {
            q: from.0,
            pose: from.1,
        },
    )
    .unwrap();
    Configuration {
        tcp: sol.tcp,
        phi: sol.phi,
        q,
    }
}

/// The five-point central difference of `f` at 0 with step `h`:
/// first derivative (error O(h⁴)).
fn d1<const N: usize>(f: impl Fn(f64) -> [f64; N], h: f64) -> [f64; N] {
    let (a, b, c, d) = (f(2.0 * h), f(h), f(-h), f(-2.0 * h));
    core::array::from_fn(|k| (-a[k] + 8.0 * b[k] - 8.0 * c[k] + d[k]) / (12.0 * h))
}

/// The five-point central second derivative (error O(h⁴)).
fn d2<const N: usize>(f: impl Fn(f64) -> [f64; N], h: f64) -> [f64; N] {
    let (a, b, o, c, d) = (f(2.0 * h), f(h), f(0.0), f(-h), f(-2.0 * h));
    core::array::from_fn(|k| {
        (-a[k] + 16.0 * b[k] - 30.0 * o[k] + 16.0 * c[k] - d[k]) / (12.0 * h * h)
    })
}

fn full_mass() -> MassModel {
    MassModel {
        gravity: 9.81,
        arm_inertia: [0.08, 0.05, 0.06],
        link_mass: vec![0.4, 0.35, 0.3, 0.45, 0.25, 0.5],
        platform_mass: 1.7,
        platform_com: [0.03, -0.02, 0.05],
        platform_inertia_z: 0.02,
        payload: 0.8,
    }
}

fn random_mass(rng: &mut Rng, links: usize, scale: f64) -> MassModel {
    MassModel {
        gravity: rng.range(5.0, 12.0),
        arm_inertia: [0; 3].map(|_| rng.range(0.0, 0.2) * scale * scale),
        link_mass: (0..links).map(|_| rng.range(0.05, 1.0)).collect(),
        platform_mass: rng.range(0.1, 3.0),
        platform_com: [0; 3].map(|_| rng.range(-0.1, 0.1) * scale),
        platform_inertia_z: rng.range(0.0, 0.05) * scale * scale,
        payload: rng.range(0.0, 2.0),
    }
}

/// The largest `|Σ τ q̇ − d/dt(T + V)|` along a trajectory relative to the
/// largest `Σ |τ_k q̇_k|`, over `samples` times of the walk.
fn energy_balance(m: &Manipulator, d: &Dynamics, traj: &Trajectory, samples: usize) -> f64 {
    let walked = walk(m, traj, 0.01, 100)
        .unwrap_or_else(|| panic!("{}: the trajectory is not solvable", m.name()));
    let mut worst = 0.0_f64;
    let mut scale = 0.0_f64;
    for s in 0..samples {
        let (t0, sol) = walked[5 + s * (90 / samples.max(1))];
        let base = (traj.q(t0), sol);
        let c = near(m, traj.q(t0), base);
        let (qd, qdd) = (traj.qd(t0), traj.qdd(t0));
        let tau = d.inverse(m, &c, qd, qdd).unwrap();
        let power: f64 = (0..3).map(|k| tau[k] * qd[k]).sum();
        let total = |dt: f64| {
            let t = t0 + dt;
            let c = near(m, traj.q(t), base);
            let (kinetic, potential) = d.energy(m, &c, traj.qd(t)).unwrap();
            [kinetic + potential]
        };
        // the five-point rate at h and h/2, extrapolated (Richardson): its
        // error is O(h⁶), where that of one five-point rate, O(h⁴), came
        // near the bound on a random manipulator of larger scale
        let (coarse, fine) = (d1(total, 1e-3)[0], d1(total, 0.5e-3)[0]);
        let rate = fine + (fine - coarse) / 15.0;
        worst = worst.max((power - rate).abs());
        scale = scale.max((0..3).map(|k| (tau[k] * qd[k]).abs()).sum());
    }
    worst / scale
}

#[test]
fn energy_balance_on_every_preset() {
    let mut rng = Rng(21);
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let d = Dynamics::with_mass(&m, &full_mass()).unwrap();
        let traj = Trajectory::random(&mut rng, &m, 0.1);
        let error = energy_balance(&m, &d, &traj, 6);
        assert!(error < 1e-8, "{name}: relative error {error:e}");
    }
}

/// The torques with the platform's and payload's masses only, at the TCP
/// without offsets: `τ = Jᵀ m (a + g e_z)` with the FK Jacobian and the
/// TCP's acceleration from finite differences — a second, cruder route.
#[test]
fn point_mass_at_the_tcp_is_jacobian_transpose_times_force() {
    let m = presets::get("tau-quadrilateral").unwrap();
    let mass = MassModel {
        payload: 2.5,
        ..Default::default()
    };
    let d = Dynamics::with_mass(&m, &mass).unwrap();
    let mut rng = Rng(3);
    let traj = Trajectory::random(&mut rng, &m, 0.1);
    let walked = walk(&m, &traj, 0.01, 50).unwrap();
    let (t0, sol) = walked[30];
    let base = (traj.q(t0), sol);
    let c = near(&m, traj.q(t0), base);
    let tcp = |dt: f64| near(&m, traj.q(t0 + dt), base).tcp;
    let acc = d2(tcp, 1e-3);
    let j = fk_jacobian(&m, &c).unwrap().dx_dq;
    let force = Vector3::new(acc[0], acc[1], acc[2] + 9.81) * 2.5;
    let expected = j.transpose() * force;
    let tau = d.inverse(&m, &c, traj.qd(t0), traj.qdd(t0)).unwrap();
    for k in 0..3 {
        assert!(
            (tau[k] - expected[k]).abs() < 1e-5 * expected.amax(),
            "{tau:?} vs {expected:?}"
        );
    }
}

#[test]
fn velocity_and_acceleration_maps_are_the_derivatives_of_the_fk() {
    let mut rng = Rng(5);
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let traj = Trajectory::random(&mut rng, &m, 0.15);
        let walked = walk(&m, &traj, 0.01, 60).unwrap_or_else(|| panic!("{name}: not solvable"));
        for &(t0, sol) in walked.iter().skip(10).step_by(25) {
            let base = (traj.q(t0), sol);
            let c = near(&m, traj.q(t0), base);
            let pose = |dt: f64| {
                let c = near(&m, traj.q(t0 + dt), base);
                let mut phi = c.phi - sol.phi;
                phi -= (phi / core::f64::consts::TAU).round() * core::f64::consts::TAU;
                [c.tcp[0], c.tcp[1], c.tcp[2], phi]
            };
            let motion = platform_motion(&m, &c, traj.qd(t0)).unwrap();
            let velocity = d1(pose, 1e-3);
            let acceleration = d2(pose, 1e-3);
            let exact = motion.acceleration(traj.qdd(t0));
            for k in 0..4 {
                let tol_v = 1e-7 * (1.0 + motion.velocity.amax());
                assert!(
                    (motion.velocity[k] - velocity[k]).abs() < tol_v,
                    "{name} t={t0}: velocity {k}: {} vs {}",
                    motion.velocity[k],
                    velocity[k]
                );
                let tol_a = 1e-5 * (1.0 + exact.iter().fold(0.0_f64, |a, v| a.max(v.abs())));
                assert!(
                    (exact[k] - acceleration[k]).abs() < tol_a,
                    "{name} t={t0}: acceleration {k}: {} vs {}",
                    exact[k],
                    acceleration[k]
                );
            }
        }
    }
}

/// `T = ½ q̇ᵀ M q̇` (M from the d'Alembert passes, T summed body by body),
/// M symmetric positive definite, and `τ = M q̈ + c + g`.
#[test]
fn mass_matrix_is_the_kinetic_energy_s_and_positive_definite() {
    let mut rng = Rng(8);
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let d = Dynamics::with_mass(&m, &full_mass()).unwrap();
        let c = Configuration::from(m.home());
        for _ in 0..5 {
            let qd = [0; 3].map(|_| rng.range(-2.0, 2.0));
            let qdd = [0; 3].map(|_| rng.range(-5.0, 5.0));
            let terms = d.terms(&m, &c, qd).unwrap();
            let mm = terms.mass_matrix;
            let v = Vector3::from(qd);
            let (kinetic, _) = d.energy(&m, &c, qd).unwrap();
            let quadratic = 0.5 * v.dot(&(mm * v));
            assert!(
                (kinetic - quadratic).abs() < 1e-12 * kinetic,
                "{name}: {kinetic} vs {quadratic}"
            );
            assert_eq!(mm, mm.transpose());
            assert!(mm.symmetric_eigenvalues().min() > 0.0, "{name}");
            let tau = d.inverse(&m, &c, qd, qdd).unwrap();
            let sum = mm * Vector3::from(qdd)
                + Vector3::from(terms.coriolis)
                + Vector3::from(terms.gravity);
            for k in 0..3 {
                assert!(
                    (sum[k] - tau[k]).abs() < 1e-12 * (1.0 + tau[k].abs()),
                    "{name}"
                );
            }
            // c is quadratic in q̇
            let doubled = d.terms(&m, &c, qd.map(|v| 2.0 * v)).unwrap().coriolis;
            for (two, one) in doubled.iter().zip(terms.coriolis) {
                assert!(
                    (two - 4.0 * one).abs() < 1e-12 * (1.0 + two.abs()),
                    "{name}"
                );
            }
        }
    }
}

/// The gravity torques are `∂V/∂q` (finite differences of V through the FK),
/// and at rest the torques are the gravity torques, to the bit.
#[test]
fn at_rest_the_torques_hold_the_weight() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let d = Dynamics::with_mass(&m, &full_mass()).unwrap();
        let h = m.home();
        let c = Configuration::from(h);
        let tau = d.inverse(&m, &c, [0.0; 3], [0.0; 3]).unwrap();
        let terms = d.terms(&m, &c, [0.0; 3]).unwrap();
        assert_eq!(tau, terms.gravity, "{name}");
        assert_eq!(terms.coriolis, [0.0; 3], "{name}");
        let base = (
            h.q,
            FkSolution {
                tcp: h.tcp,
                phi: h.phi,
            },
        );
        for k in 0..3 {
            let potential = |dq: f64| {
                let mut q = h.q;
                q[k] += dq;
                let c = near(&m, q, base);
                [d.energy(&m, &c, [0.0; 3]).unwrap().1]
            };
            let dv = d1(potential, 1e-4)[0];
            assert!(
                (dv - tau[k]).abs() < 1e-7 * (1.0 + tau[k].abs()),
                "{name} arm {k}: {dv} vs {}",
                tau[k]
            );
        }
    }
}

#[test]
fn zero_mass_gives_zero_torques_and_arm_inertia_alone_gives_j_qdd() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let c = Configuration::from(m.home());
        let zero = Dynamics::with_mass(&m, &MassModel::default()).unwrap();
        assert_eq!(
            zero.inverse(&m, &c, [1.0, -2.0, 3.0], [4.0, 5.0, -6.0])
                .unwrap(),
            [0.0; 3]
        );
        let mut mass = MassModel {
            gravity: 0.0,
            ..full_mass()
        };
        let d = Dynamics::with_mass(&m, &mass).unwrap();
        assert_eq!(d.terms(&m, &c, [0.0; 3]).unwrap().gravity, [0.0; 3]);
        mass = MassModel {
            arm_inertia: [0.1, 0.2, 0.3],
            ..Default::default()
        };
        let d = Dynamics::with_mass(&m, &mass).unwrap();
        let tau = d
            .inverse(&m, &c, [1.0, 1.0, 1.0], [1.0, -1.0, 2.0])
            .unwrap();
        assert_eq!(tau, [0.1, -0.2, 0.6]);
    }
}

/// The encoder offset shifts the angle, not the torque: the same robot with
/// offsets, driven in its readings, needs the same torques.
#[test]
fn encoder_offsets_do_not_change_the_torques() {
    let spec = presets::spec("tau-triangular").unwrap();
    let m = Manipulator::new(spec.clone()).unwrap();
    let mut shifted = spec;
    let offsets = [0.02, -0.03, 0.01];
    for (arm, o) in shifted.arms.iter_mut().zip(offsets) {
        arm.offset = o;
        for link in &mut arm.links {
            link.theta -= o;
        }
    }
    let n = Manipulator::new(shifted).unwrap();
    let c = Configuration::from(m.home());
    let dm = Dynamics::with_mass(&m, &full_mass()).unwrap();
    let dn = Dynamics::with_mass(&n, &full_mass()).unwrap();
    let (qd, qdd) = ([0.4, -0.2, 0.7], [1.0, 2.0, -1.5]);
    let a = dm.inverse(&m, &c, qd, qdd).unwrap();
    let b = dn.inverse(&n, &c, qd, qdd).unwrap();
    for k in 0..3 {
        assert!(
            (a[k] - b[k]).abs() < 1e-12 * (1.0 + a[k].abs()),
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn bad_input_is_an_error_naming_what_is_wrong() {
    let m = presets::get("symmetric-parallel").unwrap();
    assert_eq!(Dynamics::new(&m).unwrap_err(), DynamicsError::NoMassModel);
    let cases: [(MassModel, &str); 5] = [
        (
            MassModel {
                platform_mass: -1.0,
                ..Default::default()
            },
            "platform_mass",
        ),
        (
            MassModel {
                gravity: f64::NAN,
                ..Default::default()
            },
            "gravity",
        ),
        (
            MassModel {
                arm_inertia: [0.1, f64::INFINITY, 0.1],
                ..Default::default()
            },
            "arm_inertia",
        ),
        (
            MassModel {
                platform_com: [0.0, f64::NAN, 0.0],
                ..Default::default()
            },
            "platform_com",
        ),
        (
            MassModel {
                link_mass: vec![0.1, 0.2],
                ..Default::default()
            },
            "link_mass",
        ),
    ];
    for (mass, field) in cases {
        let err = Dynamics::with_mass(&m, &mass).unwrap_err();
        assert!(matches!(err, DynamicsError::InvalidMass(_)), "{err:?}");
        assert!(err.to_string().contains(field), "{field}: {err}");
    }
    assert!(matches!(
        Dynamics::with_mass(
            &m,
            &MassModel {
                link_mass: vec![0.1; 4],
                ..Default::default()
            }
        ),
        Err(DynamicsError::InvalidMass(ModelError::LinkMassCount {
            given: 4,
            links: 6
        }))
    ));
    let d = Dynamics::with_mass(&m, &full_mass()).unwrap();
    let c = Configuration::from(m.home());
    assert_eq!(
        d.inverse(&m, &c, [f64::NAN, 0.0, 0.0], [0.0; 3])
            .unwrap_err(),
        DynamicsError::NonFinite { what: "velocity" }
    );
    assert_eq!(
        d.inverse(&m, &c, [0.0; 3], [0.0, f64::INFINITY, 0.0])
            .unwrap_err(),
        DynamicsError::NonFinite {
            what: "acceleration"
        }
    );
    let mut bad = c;
    bad.tcp[0] = f64::NAN;
    assert!(matches!(
        d.inverse(&m, &bad, [0.0; 3], [0.0; 3]),
        Err(DynamicsError::Configuration(AnalysisError::NonFinite {
            what: "tcp"
        }))
    ));
    // another manipulator (4/1/1 has its own link count? no: check the guard)
    let other = presets::get("tau-triangular").unwrap();
    assert_eq!(
        other
            .spec()
            .arms
            .iter()
            .map(|a| a.links.len())
            .sum::<usize>(),
        6
    );
}

/// At a direct singularity (every link horizontal: A's z column vanishes)
/// the torques are an error carrying the singularity, never NaN.
#[test]
fn direct_singularity_is_reported() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let d = Dynamics::with_mass(&m, &full_mass()).unwrap();
        let h = m.home();
        // every preset's links drop 0.6 m at home
        let mut c = Configuration::from(h);
        c.tcp[2] += 0.6;
        match d.inverse(&m, &c, [0.1; 3], [0.1; 3]) {
            Err(DynamicsError::Configuration(AnalysisError::Singular(Singularity::Direct {
                det,
            }))) => {
                assert!(det < 1e-9, "{name}: {det}")
            }
            other => panic!("{name}: {other:?}"),
        }
        assert!(d.energy(&m, &c, [0.1; 3]).is_err());
        assert!(d.terms(&m, &c, [0.1; 3]).is_err());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// The energy balance on random manipulators of every clustering and
    /// size, with random mass models and trajectories.
    #[test]
    fn energy_balance_on_random_manipulators(seed in 0u64..1_000_000, which in 0usize..3, scale in 0.2f64..3.0) {
        let Some(g) = random_manipulator(seed, CLUSTERINGS[which], scale) else {
            return Ok(());
        };
        let m = g.manipulator;
        let mut rng = Rng(seed ^ 0x9e37);
        let links = m.spec().arms.iter().map(|a| a.links.len()).sum();
        let d = Dynamics::with_mass(&m, &random_mass(&mut rng, links, scale)).unwrap();
        let traj = Trajectory::random(&mut rng, &m, 0.05 * scale);
        let Some(walked) = walk(&m, &traj, 0.01, 100) else {
            return Ok(());
        };
        // stay clear of singularities: every sample's motion must exist
        let regular = walked.iter().all(|(t, sol)| {
            let c = Configuration { tcp: sol.tcp, phi: sol.phi, q: traj.q(*t) };
            axisym::analysis::singularities::report(&m, &c).is_ok_and(|r| r.direct > 1e-3 && r.inverse > 1e-3)
        });
        if !regular {
            return Ok(());
        }
        let error = energy_balance(&m, &d, &traj, 3);
        prop_assert!(error < 1e-8, "relative error {:e}", error);
    }
}

/// The link forces: massless links carry tension only, along their axis;
/// at rest the links together hold the platform and payload; a link's
/// forces at its two ends differ by its own weight at rest.
#[test]
fn link_forces_balance_the_platform() {
    for name in presets::names() {
        let m = presets::get(name).unwrap();
        let h = m.home();
        let c = Configuration::from(h);
        let massless = MassModel {
            platform_mass: 1.5,
            payload: 0.5,
            ..Default::default()
        };
        let d = Dynamics::with_mass(&m, &massless).unwrap();
        let f = d.link_forces(&m, &c, [0.0; 3], [0.0; 3]).unwrap();
        let lift: f64 = f.on_platform.iter().map(|v| v[2]).sum();
        assert!((lift - 2.0 * 9.81).abs() < 1e-9, "{name}: {lift}");
        let (s, co) = h.phi.sin_cos();
        let mut k = 0;
        for arm in m.arms() {
            for link in &arm.links {
                // P − U at home
                let (sp, cp) = (h.q[arm_index(&m, k)] + link.theta).sin_cos();
                let [mx, my, mz] = link.p;
                let d = [
                    h.tcp[0] + co * mx - s * my - link.a * cp,
                    h.tcp[1] + s * mx + co * my - link.a * sp,
                    h.tcp[2] + mz - link.h,
                ];
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let on_p = f.on_platform[k];
                // along the link, pulling P towards U by the tension
                for j in 0..3 {
                    assert!(
                        (on_p[j] + f.tension[k] * d[j] / l).abs() < 1e-9,
                        "{name} link {k}"
                    );
                    assert!((on_p[j] + f.on_arm[k][j]).abs() < 1e-9, "{name} link {k}");
                }
                k += 1;
            }
        }
        // with the links' own weight: each link's end forces differ by it
        let heavy = Dynamics::with_mass(&m, &full_mass()).unwrap();
        let f = heavy.link_forces(&m, &c, [0.0; 3], [0.0; 3]).unwrap();
        for (k, mass) in full_mass().link_mass.iter().enumerate() {
            // on the link: −on_platform − on_arm; gravity −m g
            let net_z = -f.on_platform[k][2] - f.on_arm[k][2] - mass * 9.81;
            assert!(net_z.abs() < 1e-9, "{name} link {k}: {net_z}");
        }
        let weight = 9.81 * (1.7 + 0.8 + full_mass().link_mass.iter().sum::<f64>());
        let held: f64 = f.on_arm.iter().map(|v| -v[2]).sum();
        assert!(
            (held - weight).abs() < 1e-9 * weight,
            "{name}: {held} vs {weight}"
        );
    }
}

/// The arm (from 0) of link `k` in the manipulator's link order.
fn arm_index(m: &Manipulator, k: usize) -> usize {
    let mut seen = 0;
    for (i, arm) in m.arms().iter().enumerate() {
        seen += arm.links.len();
        if k < seen {
            return i;
        }
    }
    unreachable!()
}
