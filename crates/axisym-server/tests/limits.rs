//! Stalled clients cannot hold the server (a real socket on loopback): a
//! head that stalls or trickles, an idle connection (before its first
//! request or kept alive after one) and a body that stalls are each closed
//! within their documented timeout; an announced body beyond the limit is
//! refused at once; robot changes and poses never wait behind the heavy
//! gate.

mod common;

use axisym_server::serving::{BODY_TIMEOUT, HEADER_TIMEOUT};
use axisym_server::{router, Explorer, Robot, HEAVY_AT_ONCE};
use common::{answer, closed_within, connect, get, start};
use std::io::Write;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What a loaded machine may add to a timeout before the close is seen.
const SLACK: Duration = Duration::from_millis(2500);

#[test]
fn a_stalled_head_is_closed_within_the_header_timeout() {
    let server = start();
    let mut s = connect(server);
    s.write_all(b"GET /api/ik?x=1.2&y=0&z=0 HTTP/1.1\r\nHost: 127.0")
        .expect("a part");
    let t = closed_within(&mut s, HEADER_TIMEOUT + SLACK).expect("closed");
    println!("stalled head closed after {t:.2?} (timeout {HEADER_TIMEOUT:?})");
}

#[test]
fn a_trickled_head_is_closed_within_the_header_timeout() {
    let server = start();
    let mut s = connect(server);
    let t0 = Instant::now();
    let head =
        b"GET /api/ik?x=1.2&y=0&z=0 HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: aaaaaaaaaaaaaaaaaaaa";
    // a byte every 700 ms: each arrives well within the timeout, the head never
    for b in head.iter() {
        if s.write_all(&[*b]).is_err() {
            break;
        }
        std::thread::sleep(Duration::from_millis(700));
        if t0.elapsed() > HEADER_TIMEOUT + SLACK {
            break;
        }
    }
    let t = t0.elapsed() + closed_within(&mut s, Duration::from_millis(100)).expect("closed");
    assert!(t <= HEADER_TIMEOUT + SLACK, "held {t:?}");
    println!("trickled head closed after {t:.2?}");
}

#[test]
fn idle_connections_are_closed_within_the_header_timeout() {
    let server = start();
    // never a request
    let mut idle = connect(server);
    // kept alive after one answer
    let mut kept = connect(server);
    let (status, _) = get(&mut kept, &server.to_string(), "/api/ik?x=1.2&y=0&z=0");
    assert_eq!(status, 200);
    for (name, s) in [("idle", &mut idle), ("kept alive", &mut kept)] {
        let t =
            closed_within(s, HEADER_TIMEOUT + SLACK).unwrap_or_else(|| panic!("{name} still open"));
        println!("{name} connection closed after {t:.2?}");
    }
}

#[test]
fn a_stalled_body_is_answered_408_and_closed_within_the_body_timeout() {
    let server = start();
    let host = server.to_string();
    for path in ["/api/robot", "/api/robot/edit"] {
        let mut s = connect(server);
        let kind = if path == "/api/robot" {
            "application/toml"
        } else {
            "application/json"
        };
        write!(s, "POST {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: {kind}\r\nContent-Length: 1000\r\n\r\n{{").expect("a part");
        let t0 = Instant::now();
        let (status, body) = answer(&mut s);
        let t = t0.elapsed();
        assert_eq!(status, 408, "{body}");
        assert!(body.contains("did not arrive within 10 s"), "{body}");
        assert!(t <= BODY_TIMEOUT + SLACK, "{t:?}");
        closed_within(&mut s, SLACK).expect("closed after the 408");
        println!("{path}: stalled body answered 408 and closed after {t:.2?}");
    }
}

#[test]
fn a_body_announced_too_large_is_refused_at_once() {
    let server = start();
    let mut s = connect(server);
    write!(
        s,
        "POST /api/robot HTTP/1.1\r\nHost: {server}\r\nContent-Type: application/toml\r\nContent-Length: 99999999999\r\n\r\nx"
    )
    .expect("a part");
    let (status, body) = answer(&mut s);
    assert_eq!(status, 413, "{body}");
    closed_within(&mut s, SLACK).expect("closed after the 413");
}

#[test]
fn a_body_that_a_route_does_not_read_does_not_hold_its_connection() {
    let server = start();
    let mut s = connect(server);
    write!(
        s,
        "POST /api/robot/preset?name=tau-triangular HTTP/1.1\r\nHost: {server}\r\nContent-Type: application/json\r\nContent-Length: 1000\r\n\r\n{{"
    )
    .expect("a part");
    let (status, body) = answer(&mut s);
    assert_eq!(status, 200, "{body}");
    closed_within(&mut s, SLACK).expect("closed after the answer");
}

/// Both heavy slots held (as by two long designs), a third heavy request
/// waiting: an edit, a preset, a robot file and poses are all answered
/// before any of them is let go.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn robot_changes_and_poses_do_not_wait_behind_heavy_work() {
    use axum::body::Body;
    use axum::http::{Request, StatusCode};
    use tower::ServiceExt;
    let explorer = Explorer::new(Robot::preset("tau-triangular").expect("a preset"));
    let app = router(Arc::clone(&explorer));
    let (started_tx, mut started) = tokio::sync::mpsc::unbounded_channel();
    let (release_tx, release) = std::sync::mpsc::channel::<()>();
    let release = Arc::new(std::sync::Mutex::new(release));
    let mut held = Vec::new();
    for _ in 0..HEAVY_AT_ONCE {
        let (ex, tx, rx) = (
            Arc::clone(&explorer),
            started_tx.clone(),
            Arc::clone(&release),
        );
        held.push(tokio::spawn(async move {
            ex.heavy(move || {
                let _ = tx.send(());
                let _ = rx.lock().map(|r| r.recv());
            })
            .await
        }));
    }
    for _ in 0..HEAVY_AT_ONCE {
        started.recv().await.expect("a heavy slot taken");
    }
    // a map now waits for a slot
    let waiting = tokio::spawn(
        app.clone().oneshot(
            Request::get("/api/map?n=4")
                .body(Body::empty())
                .expect("a request"),
        ),
    );
    let file = explorer.robot().text.clone();
    let requests = [
        (
            "POST",
            "/api/robot/edit",
            r#"{"arm":1,"link":1,"field":"h","value":0.0}"#.to_owned(),
        ),
        (
            "POST",
            "/api/robot/preset?name=tau-triangular",
            String::new(),
        ),
        ("POST", "/api/robot", file),
        ("GET", "/api/ik?x=1.2&y=0.1&z=0", String::new()),
        ("GET", "/api/fk?q1=0.1&q2=0.2&q3=0.3", String::new()),
    ];
    for (method, path, body) in requests {
        let r = Request::builder()
            .method(method)
            .uri(path)
            .body(Body::from(body))
            .expect("a request");
        let response = tokio::time::timeout(Duration::from_secs(5), app.clone().oneshot(r))
            .await
            .unwrap_or_else(|_| panic!("{method} {path} waited behind the heavy work"))
            .expect("an answer");
        assert_eq!(response.status(), StatusCode::OK, "{method} {path}");
    }
    assert!(!waiting.is_finished(), "the map waits for its slot");
    assert!(
        held.iter().all(|h| !h.is_finished()),
        "the heavy work still holds both slots"
    );
    for _ in 0..HEAVY_AT_ONCE {
        release_tx.send(()).expect("a release");
    }
    for h in held {
        h.await.expect("joined").expect("done");
    }
    let map = waiting.await.expect("joined").expect("an answer");
    assert_eq!(map.status(), StatusCode::OK);
}
