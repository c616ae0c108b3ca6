//! The instruction-count gate: every workload of `axisym_gate` once under
//! callgrind (gungraun), the fixture built in `setup` (not counted).
//!
//! ```sh
//! cargo install gungraun-runner --version 0.20.1 --locked
//! cargo bench -p axisym-gate --bench gate        # the counts
//! bash .ci/gate                                  # the counts against baseline.json
//! ```
#![allow(missing_docs)] // gungraun's macros make undocumented items

use axisym::ik::lanes::Backend;
use axisym::ik::Method;
use axisym_gate::{Fk, Floor, Identify, Ik, Inverse, Lanes, Map, Motion, Request};
use gungraun::{library_benchmark, library_benchmark_group, main};
use std::hint::black_box;

#[library_benchmark]
#[bench::semi_numerical_tau_triangular(args = (Method::SemiNumerical, "tau-triangular"), setup = Ik::cold)]
#[bench::semi_numerical_symmetric_parallel(args = (Method::SemiNumerical, "symmetric-parallel"), setup = Ik::cold)]
#[bench::semi_numerical_symmetric_quadrilateral(args = (Method::SemiNumerical, "symmetric-quadrilateral"), setup = Ik::cold)]
#[bench::tcp_at_joint_symmetric_quadrilateral(args = (Method::TcpAtJoint, "symmetric-quadrilateral"), setup = Ik::cold)]
#[bench::parallel_symmetric_parallel(args = (Method::Parallel, "symmetric-parallel"), setup = Ik::cold)]
#[bench::parallel_tau_parallel(args = (Method::Parallel, "tau-parallel"), setup = Ik::cold)]
#[bench::triangular_tau_triangular(args = (Method::Triangular, "tau-triangular"), setup = Ik::cold)]
#[bench::triangular_411_a(args = (Method::Triangular, "triangular-411-a"), setup = Ik::cold)]
#[bench::polynomial_tau_triangular(args = (Method::Polynomial, "tau-triangular"), setup = Ik::cold)]
#[bench::numerical_tau_triangular(args = (Method::Numerical, "tau-triangular"), setup = Ik::cold)]
#[bench::auto_symmetric_quadrilateral(args = (Method::Auto, "symmetric-quadrilateral"), setup = Ik::cold)]
fn ik_cold(w: Ik) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_triangular(setup = Floor::new)]
fn ik_floor(w: Floor) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_triangular(args = ("tau-triangular"), setup = Ik::warm)]
#[bench::symmetric_parallel(args = ("symmetric-parallel"), setup = Ik::warm)]
#[bench::symmetric_quadrilateral(args = ("symmetric-quadrilateral"), setup = Ik::warm)]
fn ik_warm(w: Ik) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_triangular(args = ("tau-triangular"), setup = Fk::cold)]
#[bench::symmetric_parallel(args = ("symmetric-parallel"), setup = Fk::cold)]
#[bench::symmetric_quadrilateral(args = ("symmetric-quadrilateral"), setup = Fk::cold)]
fn fk_cold(w: Fk) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_triangular(args = ("tau-triangular"), setup = Fk::warm)]
#[bench::symmetric_parallel(args = ("symmetric-parallel"), setup = Fk::warm)]
#[bench::symmetric_quadrilateral(args = ("symmetric-quadrilateral"), setup = Fk::warm)]
fn fk_warm(w: Fk) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::portable(args = (Backend::Portable), setup = Lanes::new)]
#[bench::avx2_fma(args = (Backend::Avx2Fma), setup = Lanes::new)]
fn lanes(w: Lanes) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_quadrilateral_64(args = ("tau-quadrilateral", 64), setup = Map::new)]
fn workspace_map(w: Map) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::pick_and_place(args = (false), setup = Motion::new)]
#[bench::pick_and_place_jerk(args = (true), setup = Motion::new)]
fn motion_plan(w: Motion) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_triangular_64(setup = Inverse::new)]
fn dynamics_inverse(w: Inverse) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::tau_quadrilateral_60(setup = Identify::new)]
fn calibration_identify(w: Identify) -> f64 {
    black_box(w.run())
}

#[library_benchmark]
#[bench::get_api_ik_8(setup = Request::new)]
fn explorer_request(w: Request) -> f64 {
    black_box(w.run())
}

library_benchmark_group!(
    name = kinematics;
    benchmarks = ik_floor, ik_cold, ik_warm, fk_cold, fk_warm, lanes
);

library_benchmark_group!(
    name = layers;
    benchmarks = workspace_map, motion_plan, dynamics_inverse, calibration_identify, explorer_request
);

main!(library_benchmark_groups = kinematics, layers);
