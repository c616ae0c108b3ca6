//! The JSON API through the router (tower's `oneshot`, no socket): the
//! answers equal the library's, hostile requests get 4xx JSON and the
//! server keeps answering, sizes are capped, a rejected robot is kept.

use axisym::ik::{self, Method, YawSeed};
use axisym_server::{router, Explorer, Robot};
use axum::body::Body;
use axum::http::{Request, StatusCode};
use axum::Router;
use http_body_util::BodyExt;
use serde_json::Value;
use std::sync::Arc;
use tower::ServiceExt;

fn explorer() -> Arc<Explorer> {
    Explorer::new(Robot::preset("tau-triangular").expect("a preset"))
}

async fn call(app: &Router, method: &str, uri: &str, body: Vec<u8>) -> (StatusCode, String) {
    let request = Request::builder()
        .method(method)
        .uri(uri)
        .body(Body::from(body))
        .expect("a request");
    let response = app.clone().oneshot(request).await.expect("an answer");
    let status = response.status();
    let bytes = response
        .into_body()
        .collect()
        .await
        .expect("a body")
        .to_bytes();
    (status, String::from_utf8_lossy(&bytes).into_owned())
}

async fn get_json(app: &Router, uri: &str) -> (StatusCode, Value) {
    let (status, text) = call(app, "GET", uri, Vec::new()).await;
    (status, serde_json::from_str(&text).expect("JSON"))
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

#[tokio::test]
async fn ik_answers_the_librarys_numbers_exactly() {
    let app = router(explorer());
    let m = axisym::presets::get("tau-triangular").expect("a preset");
    let method = Method::Auto.resolve(&m).expect("auto applies");
    for tcp in [
        [1.2, 0.1, 0.0],
        [0.9, -0.4, 0.15],
        [1.5, 0.3, -0.1],
        [1.05, 0.0, 0.05],
    ] {
        let uri = format!("/api/ik?x={}&y={}&z={}", tcp[0], tcp[1], tcp[2]);
        let (status, v) = get_json(&app, &uri).await;
        assert_eq!(status, StatusCode::OK);
        let sol = ik::solve_with(&m, tcp, method, YawSeed::Reference).expect("reachable");
        assert_eq!(v["status"], "ok", "{tcp:?}");
        assert_eq!(numbers(&v["q"]), sol.q.to_vec(), "{tcp:?}");
        assert_eq!(v["phi"].as_f64(), Some(sol.phi), "{tcp:?}");
        assert!(v["condition"].as_f64().expect("a condition") >= 1.0);
        let nearest = v["singularity"]["nearest"].as_f64().expect("a distance");
        assert!(nearest > 0.0 && nearest <= 1.0);
        // six links to draw, each from an elbow at distance a from the axis
        let arms = v["scene"]["arms"].as_array().expect("arms");
        assert_eq!(
            arms.iter()
                .map(|a| a.as_array().map_or(0, Vec::len))
                .sum::<usize>(),
            6
        );
        assert_eq!(
            v["scene"]["platform"]["joints"].as_array().map(Vec::len),
            Some(6)
        );
    }
}

#[tokio::test]
async fn fk_of_the_iks_readings_gives_the_tcp_back() {
    let app = router(explorer());
    let (_, pose) = get_json(&app, "/api/ik?x=1.1&y=0.2&z=0.05").await;
    let q = numbers(&pose["q"]);
    let (status, v) = get_json(
        &app,
        &format!("/api/fk?q1={}&q2={}&q3={}", q[0], q[1], q[2]),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(v["status"], "ok");
    for (a, b) in numbers(&v["tcp"]).iter().zip([1.1, 0.2, 0.05]) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
}

#[tokio::test]
async fn unreachable_pose_is_an_answer_with_its_reason() {
    let app = router(explorer());
    let (status, v) = get_json(&app, "/api/ik?x=5&y=0&z=0").await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(v["status"], "unreachable");
    assert!(v["reason"]
        .as_str()
        .expect("a reason")
        .contains("cannot reach"));
    assert!(v["q"].is_null());
}

#[tokio::test]
async fn every_solution_and_every_assembly() {
    let app = router(explorer());
    let (status, v) = get_json(&app, "/api/ik/all?x=1.2&y=0.1&z=0").await;
    assert_eq!(status, StatusCode::OK);
    let all = v["solutions"].as_array().expect("solutions");
    assert!(all.iter().filter(|s| s["branch"] == "home").count() == 1);
    let home = all.iter().find(|s| s["branch"] == "home").expect("home's");
    let (_, one) = get_json(&app, "/api/ik?x=1.2&y=0.1&z=0").await;
    for (a, b) in numbers(&home["q"]).iter().zip(numbers(&one["q"])) {
        assert!((a - b).abs() < 1e-9);
    }
    let q = numbers(&one["q"]);
    let (status, v) = get_json(
        &app,
        &format!("/api/fk/all?q1={}&q2={}&q3={}", q[0], q[1], q[2]),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    assert!(v["solutions"]
        .as_array()
        .expect("assemblies")
        .iter()
        .any(|s| s["branch"] == "home"));
}

#[tokio::test]
async fn the_map_is_the_workspace_grid_and_its_size_is_capped() {
    let app = router(explorer());
    let (status, v) = get_json(&app, "/api/map?n=50").await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(v["resolution"], 50);
    assert_eq!(v["status"].as_array().map(Vec::len), Some(2500));
    assert_eq!(v["condition"].as_array().map(Vec::len), Some(2500));
    assert!(v["reachable"].as_u64().expect("a count") > 100);
    for n in ["401", "100000000000000000000", "-1", "1", "x"] {
        let (status, v) = get_json(&app, &format!("/api/map?n={n}")).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "n={n}");
        assert!(
            v["error"].as_str().expect("a message").contains("`n`"),
            "{v}"
        );
    }
    let (_, v) = get_json(&app, "/api/map?n=401").await;
    assert_eq!(
        v["error"],
        "parameter `n`: 401 is too large: at most 400 cells per side"
    );
}

#[tokio::test]
async fn the_sweep_follows_the_radial_line() {
    let app = router(explorer());
    let (status, v) = get_json(&app, "/api/sweep?z=0&azimuth=0&n=151&r0=0.5&r1=2").await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(v["r"].as_array().map(Vec::len), Some(151));
    let m = axisym::presets::get("tau-triangular").expect("a preset");
    let sol = ik::solve(&m, [1.0, 0.0, 0.0]).expect("reachable");
    let phi = v["phi"][50].as_f64().expect("solved at r = 1");
    assert!((phi - sol.phi).abs() < 1e-12);
    let (status, _) = get_json(&app, "/api/sweep?n=2001").await;
    assert_eq!(status, StatusCode::BAD_REQUEST);
}

#[tokio::test]
async fn hostile_requests_get_4xx_json_and_the_server_keeps_answering() {
    let app = router(explorer());
    let long = "x".repeat(5000);
    let huge_body = vec![b'#'; 200_000];
    let cases: Vec<(&str, String, Vec<u8>)> = vec![
        ("GET", "/api/ik".into(), vec![]),
        ("GET", "/api/ik?x=1&y=0".into(), vec![]),
        ("GET", "/api/ik?x=nan&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=NaN&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=inf&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=-infinity&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=1e308&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=1e999&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=1&y=0&z=0&x=2".into(), vec![]),
        ("GET", "/api/ik?x=%FF%FE&y=0&z=0".into(), vec![]),
        ("GET", "/api/ik?x=1,2&y=0&z=0".into(), vec![]),
        ("GET", format!("/api/ik?x=1&y=0&z=0&pad={long}"), vec![]),
        ("GET", "/api/fk?q1=1&q2=nan&q3=0".into(), vec![]),
        ("GET", "/api/fk?q1=1e12&q2=0&q3=0".into(), vec![]),
        ("GET", "/api/ik/all?x=inf&y=0&z=0".into(), vec![]),
        ("GET", "/api/fk/all?q1=1".into(), vec![]),
        ("GET", "/api/map?n=2000".into(), vec![]),
        ("GET", "/api/map?n=4000000000".into(), vec![]),
        ("GET", "/api/sweep?n=100000".into(), vec![]),
        ("GET", "/api/sweep?r0=2&r1=1".into(), vec![]),
        ("GET", "/api/sweep?z=nan".into(), vec![]),
        (
            "POST",
            "/api/robot/preset?name=no-such-robot".into(),
            vec![],
        ),
        ("POST", "/api/robot/preset".into(), vec![]),
        (
            "POST",
            "/api/robot".into(),
            b"this is not toml [[[".to_vec(),
        ),
        ("POST", "/api/robot".into(), vec![0xff, 0xfe, 0x00]),
        ("POST", "/api/robot".into(), huge_body.clone()),
        ("POST", "/api/robot/edit".into(), b"{not json".to_vec()),
        ("POST", "/api/robot/edit".into(), huge_body),
        (
            "POST",
            "/api/robot/edit".into(),
            br#"{"arm": 9, "link": 1, "field": "l", "value": 1}"#.to_vec(),
        ),
        (
            "POST",
            "/api/robot/edit".into(),
            br#"{"arm": 1, "link": 1, "field": "l", "value": 1e400}"#.to_vec(),
        ),
        (
            "POST",
            "/api/robot/edit".into(),
            br#"{"arm": 1, "link": 1, "field": "zz", "value": 1}"#.to_vec(),
        ),
        (
            "POST",
            "/api/robot/edit".into(),
            br#"{"arm": 1, "link": 1, "field": "l", "value": -1}"#.to_vec(),
        ),
        (
            "POST",
            "/api/robot/edit".into(),
            br#"{"arm": 1, "field": "mode", "value": "up"}"#.to_vec(),
        ),
        ("GET", "/api/nothing-here".into(), vec![]),
        ("DELETE", "/api/ik?x=1&y=0&z=0".into(), vec![]),
        ("PUT", "/api/robot".into(), b"name = 1".to_vec()),
        ("GET", "/api/design".into(), vec![]),
        ("GET", "/../../etc/passwd".into(), vec![]),
    ];
    let before = call(&app, "GET", "/api/robot", vec![]).await.1;
    for (method, uri, body) in cases {
        let shown: String = uri.chars().take(60).collect();
        let (status, text) = call(&app, method, &uri, body).await;
        assert!(
            status.is_client_error(),
            "{method} {shown}: {status} {text}"
        );
        let v: Value =
            serde_json::from_str(&text).unwrap_or_else(|_| panic!("{shown}: not JSON: {text}"));
        assert!(
            v["error"].as_str().is_some_and(|e| !e.is_empty()),
            "{shown}: {text}"
        );
        // and the server still answers
        let (status, v) = get_json(&app, "/api/ik?x=1.2&y=0&z=0").await;
        assert_eq!((status, v["status"].as_str()), (StatusCode::OK, Some("ok")));
    }
    assert_eq!(
        call(&app, "GET", "/api/robot", vec![]).await.1,
        before,
        "the robot is kept"
    );
}

#[tokio::test]
async fn the_messages_are_the_command_lines() {
    let app = router(explorer());
    let (_, v) = get_json(&app, "/api/ik?x=nan&y=0&z=0").await;
    assert_eq!(v["error"], "parameter `x`: `nan` is not a finite number");
    let (status, v) = call(&app, "POST", "/api/robot/preset?name=nope", vec![]).await;
    assert_eq!(status, StatusCode::NOT_FOUND);
    assert!(
        v.contains("unknown preset `nope`; the presets are: tau-triangular"),
        "{v}"
    );
}

#[tokio::test]
async fn a_robot_file_that_breaks_home_is_refused_with_its_error_and_the_robot_kept() {
    let app = router(explorer());
    let (_, before) = call(&app, "GET", "/api/robot", vec![]).await;
    let (_, pose_before) = get_json(&app, "/api/ik?x=1.2&y=0.1&z=0").await;
    // the coupled arm's third link 5 cm longer: home no longer closes
    let mut spec = axisym::presets::spec("tau-triangular").expect("a preset");
    spec.arms[0].links[2].l += 0.05;
    let broken = axisym::robot_file::to_toml(&spec);
    let file_error = axisym::robot_file::parse(&broken).expect_err("home is broken");
    let (status, text) = call(&app, "POST", "/api/robot", broken.into_bytes()).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    let v: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["error"].as_str(), Some(file_error.to_string().as_str()));
    assert!(
        text.contains("home does not close: arm 1, link 3 misses"),
        "{text}"
    );
    assert_eq!(call(&app, "GET", "/api/robot", vec![]).await.1, before);
    assert_eq!(
        get_json(&app, "/api/ik?x=1.2&y=0.1&z=0").await.1,
        pose_before
    );

    // the same as an edit of one value
    let edit = br#"{"arm": 1, "link": 3, "field": "l", "value": 1.6}"#.to_vec();
    let (status, text) = call(&app, "POST", "/api/robot/edit", edit).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY);
    assert!(
        text.contains("home does not close: arm 1, link 3 misses"),
        "{text}"
    );
    assert_eq!(call(&app, "GET", "/api/robot", vec![]).await.1, before);

    // with home solved again it is accepted, and the robot changes
    let edit = br#"{"arm": 1, "link": 3, "field": "l", "value": 1.53, "rehome": "tcp"}"#.to_vec();
    let (status, text) = call(&app, "POST", "/api/robot/edit", edit).await;
    assert_eq!(status, StatusCode::OK, "{text}");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    assert_eq!(v["spec"]["arm"][0]["link"][2]["l"], 1.53);
    assert_ne!(call(&app, "GET", "/api/robot", vec![]).await.1, before);
}

#[tokio::test]
async fn a_valid_robot_file_or_a_preset_replaces_the_robot() {
    let app = router(explorer());
    let text = axisym::robot_file::to_toml(
        &axisym::presets::spec("symmetric-parallel").expect("a preset"),
    );
    let (status, body) = call(&app, "POST", "/api/robot", text.clone().into_bytes()).await;
    assert_eq!(status, StatusCode::OK, "{body}");
    assert_eq!(call(&app, "GET", "/api/robot", vec![]).await.1, text);
    let (_, v) = get_json(&app, "/api/robot/spec").await;
    assert_eq!(v["spec"]["name"], "symmetric-parallel");
    let (status, _) = call(
        &app,
        "POST",
        "/api/robot/preset?name=tau-quadrilateral",
        vec![],
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    let (_, v) = get_json(&app, "/api/robot/spec").await;
    assert_eq!(v["spec"]["name"], "tau-quadrilateral");
    let (_, v) = get_json(&app, "/api/presets").await;
    assert_eq!(
        v.as_array().map(Vec::len),
        Some(axisym::presets::names().count())
    );
}

#[tokio::test]
async fn the_page_and_three_js_are_served_from_the_binary() {
    let app = router(explorer());
    let (status, html) = call(&app, "GET", "/", vec![]).await;
    assert_eq!(status, StatusCode::OK);
    for id in [
        "tcp-x",
        "tcp-y",
        "tcp-z",
        "\"q1\"",
        "\"q2\"",
        "\"q3\"",
        "\"phi\"",
        "\"status\"",
    ] {
        assert!(html.contains(id), "{id}");
    }
    for path in axisym_server::asset_paths() {
        let (status, body) = call(&app, "GET", path, vec![]).await;
        assert_eq!(status, StatusCode::OK, "{path}");
        assert!(!body.is_empty(), "{path}");
    }
    let (_, licence) = call(&app, "GET", "/vendor/three-LICENSE", vec![]).await;
    assert!(licence.contains("MIT"));
}

#[tokio::test]
async fn a_design_over_the_sweep_lowers_the_yaw_span_and_keeps_the_robot() {
    let app = router(explorer());
    let before = call(&app, "GET", "/api/robot", vec![]).await.1;
    let (status, text) = call(
        &app,
        "POST",
        "/api/design?r0=0.9&r1=1.5&z=0&evaluations=20",
        vec![],
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{text}");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    let span = |f: &Value| f["yaw_span"].as_f64().expect("a span");
    assert!(span(&v["after"]) <= span(&v["before"]), "{text}");
    let file = v["robot_file"].as_str().expect("a robot file");
    assert!(axisym::robot_file::parse(file).is_ok());
    assert_eq!(call(&app, "GET", "/api/robot", vec![]).await.1, before);
    for query in ["evaluations=0", "evaluations=100000", "r0=2&r1=1", "z=inf"] {
        let (status, text) = call(&app, "POST", &format!("/api/design?{query}"), vec![]).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{query}: {text}");
    }
}

/// `/api/design`'s yaw figures: `yaw_span` in radians (as every angle of
/// the API), `yaw_span_deg` in degrees (the number `axisym design`
/// prints), both against the span of the yaw the IK gives along the sweep.
#[tokio::test]
async fn design_yaw_span_is_in_radians_and_yaw_span_deg_in_degrees() {
    let app = router(explorer());
    let (status, text) = call(
        &app,
        "POST",
        "/api/design?r0=0.9&r1=1.5&z=0&evaluations=20",
        vec![],
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{text}");
    let v: Value = serde_json::from_str(&text).expect("JSON");
    let m = axisym::presets::get("tau-triangular").expect("a preset");
    let phis: Vec<f64> = (0..=2000)
        .filter_map(|k| {
            let r = 0.9 + 0.6 * f64::from(k) / 2000.0;
            ik::solve(&m, [r, 0.0, 0.0]).ok().map(|s| s.phi)
        })
        .collect();
    assert_eq!(phis.len(), 2001);
    let span = phis.iter().copied().fold(f64::NEG_INFINITY, f64::max)
        - phis.iter().copied().fold(f64::INFINITY, f64::min);
    let before = &v["before"];
    let rad = before["yaw_span"].as_f64().expect("yaw_span");
    let deg = before["yaw_span_deg"].as_f64().expect("yaw_span_deg");
    assert!(span > 1e-4, "{span}");
    assert!((rad / span - 1.0).abs() < 0.01, "{rad} against {span} rad");
    assert!(
        (deg / span.to_degrees() - 1.0).abs() < 0.01,
        "{deg} against {} degrees",
        span.to_degrees()
    );
    assert!(before["yaw_rms_deg"].as_f64().is_some(), "{text}");
}

async fn post_json(app: &Router, uri: &str, body: Value) -> (StatusCode, Value) {
    let (status, text) = call(app, "POST", uri, body.to_string().into_bytes()).await;
    (status, serde_json::from_str(&text).expect("JSON"))
}

fn triples(v: &Value) -> Vec<[f64; 3]> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| {
            let n = numbers(x);
            [n[0], n[1], n[2]]
        })
        .collect()
}

const PICK_PLACE: &str = include_str!("../../../examples/pick-place.ngc");
const PICK_PLACE_ORIGIN: [f64; 3] = [1.2, 0.0, -0.1];
const VELOCITY: [f64; 3] = [3.0; 3];
const ACCELERATION: [f64; 3] = [30.0; 3];

#[tokio::test]
async fn a_program_is_timed_as_the_library_times_it_bit_for_bit() {
    let app = router(explorer());
    let (status, v) = post_json(
        &app,
        "/api/program",
        serde_json::json!({ "program": PICK_PLACE, "origin": PICK_PLACE_ORIGIN,
                            "start": PICK_PLACE_ORIGIN, "velocity": VELOCITY,
                            "acceleration": ACCELERATION }),
    )
    .await;
    assert_eq!(status, StatusCode::OK, "{v}");
    // the library, as `axisym trajectory --gcode` calls it
    use axisym::motion::gcode::{self, GcodePath};
    use axisym::motion::{plan, MotionLimits, PlanOptions};
    let m = axisym::presets::get("tau-triangular").expect("a preset");
    let program = gcode::read(PICK_PLACE, PICK_PLACE_ORIGIN, PICK_PLACE_ORIGIN).expect("read");
    let path = GcodePath::new(&program, gcode::DEFAULT_BLEND).expect("a path");
    let limits = MotionLimits {
        velocity: Some(VELOCITY),
        acceleration: Some(ACCELERATION),
        ..MotionLimits::default()
    };
    let traj = plan(&m, &path.path, &limits, &PlanOptions::default(), None).expect("timed");
    let s = &traj.samples;
    assert!(s.len() > 1000);
    assert_eq!(numbers(&v["t"]), s.iter().map(|x| x.t).collect::<Vec<_>>());
    assert_eq!(numbers(&v["s"]), s.iter().map(|x| x.s).collect::<Vec<_>>());
    assert_eq!(
        numbers(&v["phi"]),
        s.iter().map(|x| x.phi).collect::<Vec<_>>()
    );
    assert_eq!(
        triples(&v["tcp"]),
        s.iter().map(|x| x.tcp).collect::<Vec<_>>()
    );
    assert_eq!(triples(&v["q"]), s.iter().map(|x| x.q).collect::<Vec<_>>());
    assert_eq!(
        triples(&v["qd"]),
        s.iter().map(|x| x.qd).collect::<Vec<_>>()
    );
    assert_eq!(v["duration"].as_f64(), Some(traj.summary.duration));
    assert_eq!(v["moves"].as_u64(), Some(program.moves.len() as u64));
    // a line per move, with what the joints allow on it
    let feeds = path.line_feeds(&m, &program, limits.velocity);
    let lines = v["lines"].as_array().expect("lines");
    assert_eq!(lines.len(), feeds.len());
    for (line, f) in lines.iter().zip(&feeds) {
        assert_eq!(line["line"].as_u64(), Some(f.line as u64));
        assert_eq!(line["code"].as_str(), Some(f.code));
        assert_eq!(line["allowed_feed"].as_f64(), f.allowed);
        assert_eq!(
            line["limited_by_arm"].as_u64(),
            f.limiting_arm.map(|a| a as u64)
        );
        assert_eq!(line["from"].as_f64(), Some(f.from));
    }
    for (line, f) in lines.iter().zip(&feeds) {
        assert_eq!(line["dwell"].as_f64(), f.dwell);
        assert_eq!(line["exact_stop"].as_bool(), Some(f.exact_stop));
    }
    assert_eq!(v["dwell_time"].as_f64(), Some(traj.summary.dwell_time));
    assert!(
        traj.summary.dwell_time > 0.0,
        "pick-place.ngc dwells at the pick"
    );
    assert_eq!(
        v["second_order_optimum"].as_f64(),
        Some(traj.summary.second_order_optimum)
    );
    assert!(v["jerk_cost"].is_null(), "no jerk limit given");
    assert_eq!(lines[1]["line"].as_u64(), Some(9), "N30 is on line 9");
    assert_eq!(
        lines[1]["programmed_feed"].as_f64(),
        Some(0.2),
        "F12000 mm/min"
    );
}

#[tokio::test]
async fn a_program_that_cannot_be_timed_is_refused_naming_why() {
    let app = router(explorer());
    let refused = |mut body: Value| {
        let app = app.clone();
        if body.get("velocity").is_none() && body.get("program").is_some() {
            body["velocity"] = serde_json::json!(VELOCITY);
            body["acceleration"] = serde_json::json!(ACCELERATION);
        }
        async move { post_json(&app, "/api/program", body).await }
    };
    // the reader's error names the line
    let (status, v) =
        refused(serde_json::json!({ "program": "G21 G90\nG1 X10 F600\nG18\n" })).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    let e = v["error"].as_str().expect("an error");
    assert!(e.contains("line 3") && e.contains("G18"), "{e}");
    // a motion with no feed ever given, as LinuxCNC refuses it
    let (status, v) = refused(serde_json::json!({ "program": "G21 G90\nG1 X10\n" })).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    assert!(
        v["error"].as_str().expect("an error").contains("line 2"),
        "{v}"
    );
    // a path out of reach says where
    let (status, v) = refused(serde_json::json!({ "program": "G21 G90\nG1 X9000 F6000\n" })).await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    assert!(
        v["error"].as_str().expect("an error").contains("s ="),
        "{v}"
    );
    // too many samples: refused naming the cap, before any is solved
    let (status, v) = refused(serde_json::json!({
        "program": "G21 G91\nG1 X200 F60\n", "period": 1e-4 }))
    .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    let e = v["error"].as_str().expect("an error");
    assert!(e.contains("100000") && e.contains("longer period"), "{e}");
    // options out of range, and fields it does not know
    for (body, name) in [
        (
            serde_json::json!({ "program": "G1 X1 F1", "period": 0.0 }),
            "period",
        ),
        (
            serde_json::json!({ "program": "G1 X1 F1", "blend": -1.0 }),
            "blend",
        ),
        (
            serde_json::json!({ "program": "G1 X1 F1", "origin": [0.0, 0.0, 1e9] }),
            "origin",
        ),
        (
            serde_json::json!({ "program": "G1 X1 F1", "speed": 2 }),
            "speed",
        ),
        (
            serde_json::json!({ "program": "G1 X1 F1", "velocity": [1.0, -1.0, 1.0] }),
            "velocity",
        ),
        (serde_json::json!({ "text": "G1 X1 F1" }), "program"),
    ] {
        let (status, v) = refused(body).await;
        assert_eq!(status, StatusCode::BAD_REQUEST, "{name}: {v}");
        assert!(
            v["error"].as_str().expect("an error").contains(name),
            "{name}: {v}"
        );
    }
    // no limits given, none in the robot file: said what to give
    let (status, v) = post_json(
        &app,
        "/api/program",
        serde_json::json!({ "program": "G21 G91\nG1 X10 F600\n" }),
    )
    .await;
    assert_eq!(status, StatusCode::UNPROCESSABLE_ENTITY, "{v}");
    assert!(
        v["error"]
            .as_str()
            .expect("an error")
            .contains("velocity and acceleration"),
        "{v}"
    );
    // the server still answers
    let (status, _) = get_json(&app, "/api/robot/spec").await;
    assert_eq!(status, StatusCode::OK);
}
