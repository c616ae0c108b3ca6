//! The workloads of the instruction-count gate (`.ci/gate`): each hot path
//! of axisym as a fixture built once (not counted) and a `run` that does the
//! counted work, returning a checksum so that nothing is optimised away.
//!
//! `benches/gate.rs` runs every workload once under callgrind (gungraun);
//! `.ci/gate` compares each count with its baseline in `baseline.json`.
//! The workloads are also run natively by this crate's tests, so a fixture
//! that stops working (a pose that no longer solves, a changed route) fails
//! there first, with its message, rather than as a count.
//!
//! | workload | what it counts |
//! |---|---|
//! | [`Ik`] | single-pose IK, one method on one preset, over fixed poses (cold or warm along a path) |
//! | [`Fk`] | FK, cold (from home) or warm (seeded by the previous pose) |
//! | [`Lanes`] | the SIMD batch, four poses per call, on one backend |
//! | [`Map`] | a 64 × 64 workspace map on one thread |
//! | [`Motion`] | a short motion plan, with or without a jerk limit |
//! | [`Inverse`] | the inverse dynamics of 64 poses |
//! | [`Identify`] | one calibration identify from 60 measurements |
//! | [`Request`] | explorer requests through the server's router |
//!
//! With [`SLOW`] set in its environment, one workload ([`Ik`] with the
//! parallel method on symmetric-parallel) solves every eighth pose twice,
//! +12.5 %: the gate's own test (the end of `.ci/gate`) shows that the gate
//! fails on it, and on nothing else. (A variable read while the fixture is
//! built, not a feature: the test then needs no second build.)

use axisym::analysis::workspace::{Workspace, WorkspaceOptions};
use axisym::analysis::Configuration;
use axisym::calibration::{self, ErrorModel, Measurement};
use axisym::dynamics::Dynamics;
use axisym::fk::{self, FkSeed, FkSolution};
use axisym::ik::lanes::{self, Backend};
use axisym::ik::{self, Method};
use axisym::motion::{MotionLimits, Path, PlanOptions};
use axisym::{presets, IkError, IkSolution, Manipulator, MassModel, YawSeed};
use std::hint::black_box;

/// The environment variable that slows one workload (the gate's own test).
pub const SLOW: &str = "AXISYM_GATE_SLOW";

/// Poses per IK and FK workload.
pub const POSES: usize = 256;

fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    (*state >> 11) as f64 / (1u64 << 53) as f64
}

fn preset(name: &str) -> Manipulator {
    presets::get(name).unwrap_or_else(|| panic!("no preset {name}"))
}

/// Fixed pseudo-random TCPs over a preset's workspace (r = 0.4–2.1 m, all
/// azimuths, z = ±0.3 m) that `method` solves from the reference seed, as
/// in the criterion benchmarks.
fn poses(m: &Manipulator, method: Method, n: usize) -> Vec<[f64; 3]> {
    let mut state = 0x5eed_u64;
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let r = 0.4 + 1.7 * lcg(&mut state);
        let azimuth = std::f64::consts::TAU * lcg(&mut state);
        let p = [
            r * azimuth.cos(),
            r * azimuth.sin(),
            -0.3 + 0.6 * lcg(&mut state),
        ];
        if ik::solve_with(m, p, method, YawSeed::Reference).is_ok() && ik::solve(m, p).is_ok() {
            out.push(p);
        }
    }
    out
}

/// A smooth path: `n` points of a circle of radius 0.4 m around
/// (1.2, 0, 0), 1 mm apart, with their solutions.
fn path(m: &Manipulator, n: usize) -> (Vec<[f64; 3]>, Vec<IkSolution>) {
    let tcp: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 2513.0;
            [1.2 + 0.4 * a.cos(), 0.4 * a.sin(), 0.0]
        })
        .collect();
    let sol = tcp
        .iter()
        .map(|&t| ik::solve(m, t).unwrap_or_else(|e| panic!("{}: {t:?}: {e}", m.name())))
        .collect();
    (tcp, sol)
}

#[path = "../../axisym/benches/common/floor.rs"]
mod floor;

/// The floor of single-pose IK (`crates/axisym/benches/common/floor.rs`:
/// a `sin_cos`, a `sqrt`, three `atan2`, chained pose to pose) over the
/// [`POSES`] poses of [`Ik::cold`] on tau-triangular: each IK workload's
/// count is read as a multiple of it (BENCHMARKS.md).
pub struct Floor {
    tcp: Vec<[f64; 3]>,
}

impl Floor {
    /// The poses.
    pub fn new() -> Self {
        Floor {
            tcp: poses(&preset("tau-triangular"), Method::SemiNumerical, POSES),
        }
    }

    /// Every pose's floor, each from the last one's output.
    pub fn run(&self) -> f64 {
        let mut carry = 0.0;
        for &tcp in &self.tcp {
            carry = floor::floor_pose(black_box(tcp), carry);
        }
        carry
    }
}

impl Default for Floor {
    fn default() -> Self {
        Floor::new()
    }
}

/// Single-pose IK of one method on one preset.
pub struct Ik {
    m: Manipulator,
    method: Method,
    tcp: Vec<[f64; 3]>,
    /// The seeds: the reference (cold), or the previous pose's yaw (warm).
    seed: Vec<YawSeed>,
    slowed: bool,
}

impl Ik {
    /// [`POSES`] fixed poses solved cold (from the reference seed).
    pub fn cold(method: Method, robot: &str) -> Self {
        let m = preset(robot);
        let tcp = poses(&m, method, POSES);
        let seed = vec![YawSeed::Reference; tcp.len()];
        let slowed = std::env::var_os(SLOW).is_some()
            && method == Method::Parallel
            && robot == "symmetric-parallel";
        Ik {
            m,
            method,
            tcp,
            seed,
            slowed,
        }
    }

    /// The semi-numerical method warm along a path of [`POSES`] points,
    /// each seeded with the previous point's yaw.
    pub fn warm(robot: &str) -> Self {
        let m = preset(robot);
        let (tcp, sol) = path(&m, POSES + 1);
        let seed = sol[..POSES].iter().map(|s| YawSeed::Near(s.phi)).collect();
        Ik {
            m,
            method: Method::SemiNumerical,
            tcp: tcp[1..].to_vec(),
            seed,
            slowed: false,
        }
    }

    /// Solves every pose; the sum of the yaws.
    pub fn run(&self) -> f64 {
        let mut sum = 0.0;
        for (k, (&tcp, &seed)) in self.tcp.iter().zip(&self.seed).enumerate() {
            if let Ok(s) = ik::solve_with(&self.m, black_box(tcp), self.method, seed) {
                sum += s.phi;
            }
            if self.slowed && k % 8 == 0 {
                // the deliberately slowed copy (the gate's test)
                if let Ok(s) = ik::solve_with(&self.m, black_box(tcp), self.method, seed) {
                    sum += 0.0 * s.phi;
                }
            }
        }
        sum
    }
}

/// FK on one preset: cold (from home's configuration) or warm (seeded by
/// the previous pose along a path).
pub struct Fk {
    m: Manipulator,
    q: Vec<[f64; 3]>,
    seed: Vec<FkSeed>,
}

impl Fk {
    /// [`POSES`] fixed configurations, each from home's.
    pub fn cold(robot: &str) -> Self {
        let m = preset(robot);
        let q: Vec<[f64; 3]> = poses(&m, Method::Auto, POSES)
            .iter()
            .map(|&t| ik::solve(&m, t).map(|s| s.q).unwrap_or_default())
            .collect();
        let seed = vec![FkSeed::Home; q.len()];
        Fk { m, q, seed }
    }

    /// Along the path of [`Ik::warm`], each seeded with the previous pose.
    pub fn warm(robot: &str) -> Self {
        let m = preset(robot);
        let (tcp, sol) = path(&m, POSES + 1);
        let seed = (0..POSES)
            .map(|j| FkSeed::Near {
                q: sol[j].q,
                pose: FkSolution {
                    tcp: tcp[j],
                    phi: sol[j].phi,
                },
            })
            .collect();
        let q = sol[1..].iter().map(|s| s.q).collect();
        Fk { m, q, seed }
    }

    /// Solves every configuration; the sum of the TCPs' x.
    pub fn run(&self) -> f64 {
        let mut sum = 0.0;
        for (&q, &seed) in self.q.iter().zip(&self.seed) {
            if let Ok(s) = fk::solve(&self.m, black_box(q), seed) {
                sum += s.tcp[0];
            }
        }
        sum
    }
}

/// The SIMD batch (`lanes::solve_slice_on`) over [`POSES`] independent
/// poses of tau-triangular, on one backend.
pub struct Lanes {
    m: Manipulator,
    backend: Backend,
    tcp: Vec<[f64; 3]>,
}

impl Lanes {
    /// The fixture; `backend` falls back to the portable one where it is
    /// not available (then the count is the portable one's).
    pub fn new(backend: Backend) -> Self {
        let m = preset("tau-triangular");
        let tcp = poses(&m, Method::SemiNumerical, POSES);
        Lanes { m, backend, tcp }
    }

    /// Solves the slice; the sum of the yaws.
    pub fn run(&self) -> f64 {
        let mut out = [const { Err(IkError::NoYaw { arm: 1 }) }; POSES];
        lanes::solve_slice_on(self.backend, &self.m, black_box(&self.tcp), &mut out);
        out.iter().flatten().map(|s| s.phi).sum()
    }
}

/// A workspace map of `resolution`² cells on the calling thread only (a
/// one-thread rayon pool of which this thread is the worker, so that the
/// count is the whole scan's and no thread waits or spins).
pub struct Map {
    m: Manipulator,
    resolution: usize,
    pool: rayon::ThreadPool,
}

impl Map {
    /// The fixture.
    pub fn new(robot: &str, resolution: usize) -> Self {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .use_current_thread()
            .build()
            .unwrap_or_else(|e| panic!("thread pool: {e}"));
        Map {
            m: preset(robot),
            resolution,
            pool,
        }
    }

    /// Scans; the reachable area.
    pub fn run(&self) -> f64 {
        let options = WorkspaceOptions {
            resolution: self.resolution,
            ..WorkspaceOptions::default()
        };
        self.pool
            .install(|| Workspace::scan(&self.m, &options).summary().area)
    }
}

/// A short motion plan (pick and place, 4 waypoints blended) on
/// tau-triangular, with or without a jerk limit. Short enough to run on the
/// calling thread.
pub struct Motion {
    m: Manipulator,
    path: Path,
    limits: MotionLimits,
}

impl Motion {
    /// The fixture.
    pub fn new(jerk: bool) -> Self {
        let waypoints = [
            [1.0, -0.4, -0.2],
            [1.0, -0.4, -0.05],
            [1.4, 0.5, -0.05],
            [1.4, 0.5, -0.2],
        ];
        let limits = MotionLimits {
            velocity: Some([2.5, 3.0, 3.5]),
            acceleration: Some([25.0, 30.0, 35.0]),
            jerk: jerk.then_some([600.0; 3]),
            ..Default::default()
        };
        Motion {
            m: preset("tau-triangular"),
            path: Path::blended(&waypoints, 0.02).unwrap_or_else(|e| panic!("path: {e}")),
            limits,
        }
    }

    /// Plans; the duration.
    pub fn run(&self) -> f64 {
        match axisym::motion::plan(
            &self.m,
            black_box(&self.path),
            &self.limits,
            &PlanOptions::default(),
            None,
        ) {
            Ok(t) => t.summary.duration,
            Err(_) => f64::NAN,
        }
    }
}

/// `Dynamics::inverse` at 64 poses along a short path of tau-triangular.
pub struct Inverse {
    m: Manipulator,
    d: Dynamics,
    poses: Vec<Configuration>,
}

impl Inverse {
    /// The fixture (the mass model of the criterion benchmark).
    pub fn new() -> Self {
        let m = preset("tau-triangular");
        let mass = MassModel {
            arm_inertia: [0.08, 0.05, 0.06],
            link_mass: vec![0.4],
            platform_mass: 1.7,
            platform_com: [0.03, -0.02, 0.05],
            platform_inertia_z: 0.02,
            payload: 0.8,
            ..Default::default()
        };
        let d = Dynamics::with_mass(&m, &mass).unwrap_or_else(|e| panic!("mass: {e}"));
        let h = m.home().tcp;
        let mut path = ik::PathIk::new(&m);
        let poses = (0..64)
            .map(|i| {
                let t = i as f64 / 64.0;
                let tcp = [h[0] + 0.05 * t, h[1] + 0.04 * t, h[2] - 0.03 * t];
                let sol = path.solve(tcp).unwrap_or_else(|e| panic!("{tcp:?}: {e}"));
                Configuration::new(tcp, sol)
            })
            .collect();
        Inverse { m, d, poses }
    }

    /// The torques at every pose; their sum.
    pub fn run(&self) -> f64 {
        let (qd, qdd) = ([0.8, -0.5, 0.6], [3.0, -2.0, 4.0]);
        self.poses
            .iter()
            .filter_map(|c| self.d.inverse(&self.m, black_box(c), qd, qdd).ok())
            .map(|tau| tau.iter().sum::<f64>())
            .sum()
    }
}

impl Default for Inverse {
    fn default() -> Self {
        Self::new()
    }
}

/// One calibration identify: a perturbed tau-quadrilateral from 60
/// measurements (10 µm noise).
pub struct Identify {
    m: Manipulator,
    rows: Vec<Measurement>,
}

impl Identify {
    /// The fixture: build errors of 0.5 mm, 0.05° and offsets of 0.1°,
    /// measured at the poses of a plan.
    pub fn new() -> Self {
        let m = preset("tau-quadrilateral");
        let model = ErrorModel::new(&m);
        let mut v = model.values(m.spec());
        let mut s = 0xCA11_u64;
        for (i, p) in model.parameters().iter().enumerate() {
            let spread = match p.kind {
                calibration::Kind::Offset => 0.1_f64.to_radians(),
                calibration::Kind::Theta => 0.05_f64.to_radians(),
                _ => 0.5e-3,
            };
            v[i] += spread * 3f64.sqrt() * (2.0 * lcg(&mut s) - 1.0);
        }
        let spec = model
            .apply(&m, &v)
            .unwrap_or_else(|e| panic!("perturbed model: {e}"));
        let real = Manipulator::new(spec).unwrap_or_else(|e| panic!("perturbed model: {e}"));
        let options = calibration::PlanOptions {
            candidates: 500,
            ..Default::default()
        };
        let plan = calibration::plan(&m, 120, &options).unwrap_or_else(|e| panic!("plan: {e}"));
        let rows: Vec<Measurement> = plan
            .configurations
            .iter()
            .filter_map(|c| {
                let seed = FkSeed::Near {
                    q: c.q,
                    pose: FkSolution {
                        tcp: c.tcp,
                        phi: c.phi,
                    },
                };
                let x = fk::solve(&real, c.q, seed).ok()?.tcp;
                if (0..3).any(|k| (x[k] - c.tcp[k]).abs() > 0.05 * m.scale()) {
                    return None;
                }
                Some(Measurement {
                    q: c.q,
                    tcp: x.map(|xi| xi + 10e-6 * 3f64.sqrt() * (2.0 * lcg(&mut s) - 1.0)),
                })
            })
            .take(60)
            .collect();
        assert_eq!(rows.len(), 60, "measurements");
        Identify { m, rows }
    }

    /// Identifies; the fit's RMS residual.
    pub fn run(&self) -> f64 {
        match calibration::identify(
            &self.m,
            black_box(&self.rows),
            &calibration::Options::default(),
        ) {
            Ok(c) => c.after.rms,
            Err(_) => f64::NAN,
        }
    }
}

impl Default for Identify {
    fn default() -> Self {
        Self::new()
    }
}

/// Explorer requests through the server's router (`tower`'s `oneshot`,
/// on a current-thread runtime): the pose request the page sends on every
/// drag step, `GET /api/ik`.
pub struct Request {
    runtime: tokio::runtime::Runtime,
    app: axum::Router,
}

/// Requests per [`Request::run`].
pub const REQUESTS: usize = 8;

impl Request {
    /// The fixture: the router over tau-triangular, one request already
    /// answered (so that no first-call initialisation is counted).
    pub fn new() -> Self {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .build()
            .unwrap_or_else(|e| panic!("runtime: {e}"));
        let robot =
            axisym_server::Robot::preset("tau-triangular").unwrap_or_else(|e| panic!("robot: {e}"));
        let app = axisym_server::router(axisym_server::Explorer::new(robot));
        let r = Request { runtime, app };
        r.one(0);
        r
    }

    /// One request at the `k`-th of a few poses; the length of the answer.
    fn one(&self, k: usize) -> usize {
        use http_body_util::BodyExt;
        use tower::ServiceExt;
        let x = 1.2 + 0.01 * k as f64;
        self.runtime.block_on(async {
            let request = axum::http::Request::get(format!("/api/ik?x={x}&y=0.1&z=0.05"))
                .body(axum::body::Body::empty())
                .unwrap_or_else(|e| panic!("request: {e}"));
            let response = self
                .app
                .clone()
                .oneshot(request)
                .await
                .unwrap_or_else(|e| match e {});
            assert_eq!(response.status(), 200, "GET /api/ik");
            let body = response.into_body().collect().await;
            body.map(|b| b.to_bytes().len()).unwrap_or_default()
        })
    }

    /// [`REQUESTS`] requests; the total length of the answers.
    pub fn run(&self) -> f64 {
        (0..REQUESTS).map(|k| self.one(black_box(k))).sum::<usize>() as f64
    }
}

impl Default for Request {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every workload runs natively and computes something finite (the
    /// fixtures' poses solve, the plan and the identify succeed, the route
    /// answers 200).
    #[test]
    fn every_workload_runs() {
        let finite = |name: &str, v: f64| assert!(v.is_finite() && v != 0.0, "{name}: {v}");
        finite("ik", Ik::cold(Method::Parallel, "symmetric-parallel").run());
        finite("ik warm", Ik::warm("tau-triangular").run());
        finite("fk cold", Fk::cold("tau-triangular").run());
        finite("fk warm", Fk::warm("tau-triangular").run());
        for backend in Backend::ALL {
            finite("lanes", Lanes::new(backend).run());
        }
        finite("map", Map::new("tau-quadrilateral", 16).run());
        finite("motion", Motion::new(false).run());
        finite("motion jerk", Motion::new(true).run());
        finite("inverse", Inverse::new().run());
        finite("identify", Identify::new().run());
        finite("request", Request::new().run());
    }
}
