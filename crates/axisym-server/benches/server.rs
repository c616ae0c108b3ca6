//! The explorer's server-side times: a pose request through the router
//! (`GET /api/ik`: parsing, IK, analysis, scene, JSON; what the page asks
//! for on every drag step), the same pose without HTTP, and the 200 × 200
//! workspace map (scan and JSON, as on a cache miss).
//!
//! ```sh
//! cargo bench -p axisym-server --bench server -- --warm-up-time 1 --measurement-time 3
//! ```
#![allow(clippy::unwrap_used, missing_docs)] // a bench; criterion's macros make undocumented items

use axisym_server::api::{map, pose};
use axisym_server::{router, Explorer, Robot};
use axum::body::Body;
use axum::http::Request;
use criterion::{criterion_group, criterion_main, Criterion};
use http_body_util::BodyExt;
use std::hint::black_box;
use tower::ServiceExt;

fn robot() -> Robot {
    Robot::preset("tau-triangular").unwrap()
}

fn pose_request(c: &mut Criterion) {
    let runtime = tokio::runtime::Builder::new_current_thread()
        .build()
        .unwrap();
    let app = router(Explorer::new(robot()));
    c.bench_function("GET /api/ik (router, tau-triangular)", |b| {
        b.iter(|| {
            runtime.block_on(async {
                let request = Request::get("/api/ik?x=1.2&y=0.1&z=0.05")
                    .body(Body::empty())
                    .unwrap();
                let response = app.clone().oneshot(request).await.unwrap();
                black_box(
                    response
                        .into_body()
                        .collect()
                        .await
                        .unwrap()
                        .to_bytes()
                        .len(),
                )
            })
        });
    });
    let robot = robot();
    c.bench_function("pose without HTTP (IK, analysis, scene, JSON)", |b| {
        b.iter(|| {
            let p = pose::inverse(&robot, black_box([1.2, 0.1, 0.05]));
            black_box(serde_json::to_string(&p).unwrap().len())
        });
    });
}

fn workspace_map(c: &mut Criterion) {
    let robot = robot();
    let mut group = c.benchmark_group("map");
    group.sample_size(10);
    group.bench_function("200x200 scan + JSON (tau-triangular)", |b| {
        b.iter(|| {
            let m = map::scan(&robot, 200);
            black_box(serde_json::to_string(&m).unwrap().len())
        });
    });
    group.finish();
}

criterion_group!(benches, pose_request, workspace_map);
criterion_main!(benches);
