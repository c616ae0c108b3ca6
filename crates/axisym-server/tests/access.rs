//! Who may ask, through the whole application (`axisym_server::app`, tower's
//! `oneshot`, no socket): a foreign Host gets a 403 on every route, the
//! cross-site requests that changed the robot (issue 29) are refused and the
//! robot is kept, off loopback every API route needs the token, and every
//! answer carries the security headers.

use axisym_server::{app, asset_paths, Access, Explorer, Robot, Token};
use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use axum::Router;
use http_body_util::BodyExt;
use std::sync::Arc;
use tower::ServiceExt;

/// Every route of the API: (method, path with a valid query, body, content type).
const API: [(&str, &str, &str, &str); 14] = [
    ("GET", "/api/ik?x=1.2&y=0.1&z=0", "", ""),
    ("GET", "/api/fk?q1=0.1&q2=0.2&q3=0.3", "", ""),
    ("GET", "/api/ik/all?x=1.2&y=0.1&z=0", "", ""),
    ("GET", "/api/fk/all?q1=0.1&q2=0.2&q3=0.3", "", ""),
    ("GET", "/api/map?n=4", "", ""),
    ("GET", "/api/sweep?z=0&azimuth=0&n=5", "", ""),
    ("POST", "/api/design?evaluations=5", "", ""),
    (
        "POST",
        "/api/program",
        r#"{"program":"G21 G91\nG1 X1 F600\n","velocity":[3,3,3],"acceleration":[30,30,30]}"#,
        "application/json",
    ),
    ("GET", "/api/robot", "", ""),
    ("GET", "/api/robot/spec", "", ""),
    (
        "POST",
        "/api/robot/edit",
        r#"{"arm":1,"link":1,"field":"h","value":0.0}"#,
        "application/json",
    ),
    ("POST", "/api/robot/preset?name=tau-triangular", "", ""),
    ("GET", "/api/presets", "", ""),
    ("POST", "/api/robot", "", "application/toml"),
];

fn served(bound: &str) -> (Arc<Explorer>, Access) {
    let explorer = Explorer::new(Robot::preset("tau-triangular").expect("a preset"));
    let access = Access::new(
        bound.parse().expect("an address"),
        Token::random().expect("a token"),
    );
    (explorer, access)
}

fn request(method: &str, uri: &str, headers: &[(&str, &str)], body: &str) -> Request<Body> {
    let mut r = Request::builder().method(method).uri(uri);
    for (k, v) in headers {
        r = r.header(*k, *v);
    }
    r.body(Body::from(body.to_owned())).expect("a request")
}

async fn send(app: &Router, r: Request<Body>) -> (StatusCode, axum::http::HeaderMap, String) {
    let response = app.clone().oneshot(r).await.expect("an answer");
    let status = response.status();
    let headers = response.headers().clone();
    let bytes = response
        .into_body()
        .collect()
        .await
        .expect("a body")
        .to_bytes();
    (
        status,
        headers,
        String::from_utf8_lossy(&bytes).into_owned(),
    )
}

async fn robot_file(app: &Router) -> String {
    let (status, _, text) = send(
        app,
        request("GET", "/api/robot", &[("host", "127.0.0.1:8080")], ""),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    text
}

#[tokio::test]
async fn a_foreign_host_gets_403_on_every_route_page_and_api() {
    let (explorer, access) = served("127.0.0.1:8080");
    let app = app(explorer, access);
    let pages: Vec<&str> = asset_paths().chain(["/nope", "/api/nope"]).collect();
    let routes = API
        .iter()
        .map(|(m, p, _, _)| (*m, *p))
        .chain(pages.iter().map(|p| ("GET", *p)));
    for (method, path) in routes {
        for host in [
            "evil.example:8080",
            "evil.example",
            "localhost.evil.example:8080",
            "127.0.0.1:8081",
            "[::1]:9",
        ] {
            let (status, headers, body) =
                send(&app, request(method, path, &[("host", host)], "")).await;
            assert_eq!(
                status,
                StatusCode::FORBIDDEN,
                "{method} {path} Host {host}: {body}"
            );
            assert!(body.contains("is not this server's"), "{body}");
            assert_eq!(headers[header::X_CONTENT_TYPE_OPTIONS], "nosniff");
        }
        // no Host at all
        let (status, _, _) = send(&app, request(method, path, &[], "")).await;
        assert_eq!(
            status,
            StatusCode::FORBIDDEN,
            "{method} {path} without Host"
        );
    }
    // the allowed names answer (with the port)
    for host in ["localhost:8080", "127.0.0.1:8080", "[::1]:8080"] {
        let (status, _, _) = send(&app, request("GET", "/", &[("host", host)], "")).await;
        assert_eq!(status, StatusCode::OK, "{host}");
    }
}

#[tokio::test]
async fn allow_host_adds_a_name() {
    let (explorer, access) = served("127.0.0.1:8080");
    let app = app(explorer, access.allow_host("robot.lab").expect("a name"));
    let (status, _, _) = send(
        &app,
        request("GET", "/api/robot/spec", &[("host", "robot.lab:8080")], ""),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    let (status, _, _) = send(
        &app,
        request(
            "GET",
            "/api/robot/spec",
            &[("host", "robot.lab.evil:8080")],
            "",
        ),
    )
    .await;
    assert_eq!(status, StatusCode::FORBIDDEN);
}

/// The three requests of issue 29, as a browser sends them cross-site
/// (simple requests: no preflight), and their variants from a page of
/// another port on the same machine, a sandboxed page (`Origin: null`), and
/// a form's content types; each on every route that changes something.
#[tokio::test]
async fn cross_site_requests_are_refused_and_the_robot_is_kept() {
    let (explorer, access) = served("127.0.0.1:8080");
    let app = app(Arc::clone(&explorer), access);
    let before = robot_file(&app).await;
    let mut edited = before.clone();
    edited.push_str("\n# edited by another site\n");
    let edit = r#"{"arm":1,"field":"home.x","value":1.3,"rehome":"tcp"}"#;
    let host = ("host", "127.0.0.1:8080");
    // the issue's three, verbatim
    let issue = [
        ("/api/robot", "text/plain", edited.as_str()),
        (
            "/api/robot/preset?name=tau-parallel",
            "application/x-www-form-urlencoded",
            "",
        ),
        ("/api/robot/edit", "text/plain", edit),
    ];
    for (path, kind, body) in issue {
        let h = [
            host,
            ("origin", "http://evil.example"),
            ("content-type", kind),
        ];
        let (status, _, text) = send(&app, request("POST", path, &h, body)).await;
        assert_eq!(status, StatusCode::FORBIDDEN, "{path}: {text}");
        assert!(text.contains("another site"), "{text}");
    }
    let posts = [
        "/api/robot",
        "/api/robot/edit",
        "/api/robot/preset?name=tau-parallel",
        "/api/design?evaluations=5",
        "/api/program",
    ];
    for path in posts {
        let body = if path == "/api/robot" {
            edited.as_str()
        } else {
            edit
        };
        for origin in [
            "http://evil.example",
            "http://127.0.0.1:8000",
            "http://localhost:8081",
            "null",
            "https://127.0.0.1:8080",
            "file://",
        ] {
            for kind in [
                "text/plain",
                "application/x-www-form-urlencoded",
                "multipart/form-data; boundary=x",
                "application/json",
            ] {
                let h = [host, ("origin", origin), ("content-type", kind)];
                let (status, _, text) = send(&app, request("POST", path, &h, body)).await;
                assert_eq!(
                    status,
                    StatusCode::FORBIDDEN,
                    "{path} from {origin} as {kind}: {text}"
                );
            }
        }
        // a page of the same site (another port) that sends no Origin but
        // says where it is from
        let h = [
            host,
            ("sec-fetch-site", "same-site"),
            ("content-type", "text/plain"),
        ];
        assert_eq!(
            send(&app, request("POST", path, &h, body)).await.0,
            StatusCode::FORBIDDEN,
            "{path}"
        );
        // a form's content type with no Origin at all (an old browser): 415
        for kind in [
            "text/plain",
            "application/x-www-form-urlencoded",
            "multipart/form-data; boundary=x",
        ] {
            let h = [host, ("content-type", kind)];
            let (status, _, text) = send(&app, request("POST", path, &h, body)).await;
            assert_eq!(
                status,
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "{path} as {kind}: {text}"
            );
        }
        // a preflight from another site is refused too
        let h = [
            host,
            ("origin", "http://evil.example"),
            ("access-control-request-method", "POST"),
        ];
        let (status, headers, _) = send(&app, request("OPTIONS", path, &h, "")).await;
        assert_eq!(status, StatusCode::FORBIDDEN, "{path}");
        assert!(headers.get(header::ACCESS_CONTROL_ALLOW_ORIGIN).is_none());
    }
    assert_eq!(robot_file(&app).await, before, "the robot is unchanged");
    assert_eq!(explorer.current().0, 0, "no replacement at all");
    // the page's own requests still change it
    let h = [
        host,
        ("origin", "http://127.0.0.1:8080"),
        ("sec-fetch-site", "same-origin"),
        ("content-type", "application/json"),
    ];
    let (status, _, text) = send(&app, request("POST", "/api/robot/edit", &h, edit)).await;
    assert_eq!(status, StatusCode::OK, "{text}");
    let h = [
        host,
        ("origin", "http://localhost:8080"),
        ("content-type", "application/toml; charset=utf-8"),
    ];
    let (status, _, text) = send(&app, request("POST", "/api/robot", &h, &before)).await;
    assert_eq!(status, StatusCode::OK, "{text}");
    assert_eq!(explorer.current().0, 2);
}

#[tokio::test]
async fn off_loopback_every_api_route_needs_the_token() {
    let (explorer, access) = served("0.0.0.0:8080");
    assert!(access.token_required());
    let token = access.token().as_str().to_owned();
    let cookie = format!("{}={token}", access.cookie_name());
    let app = app(explorer, access);
    let host = ("host", "192.0.2.7:8080");
    for (method, path, body, kind) in API {
        let mut h = vec![host];
        if !kind.is_empty() {
            h.push(("content-type", kind));
        }
        let (status, _, text) = send(&app, request(method, path, &h, body)).await;
        assert_eq!(status, StatusCode::UNAUTHORIZED, "{method} {path}: {text}");
        assert!(text.contains("needs its token"), "{text}");
        for wrong in [
            format!("Bearer {}", "0".repeat(64)),
            "Bearer ".to_owned(),
            format!("Bearer {token}x"),
        ] {
            let mut w = h.clone();
            w.push(("authorization", &wrong));
            assert_eq!(
                send(&app, request(method, path, &w, body)).await.0,
                StatusCode::FORBIDDEN,
                "{method} {path}"
            );
        }
        let mut w = h.clone();
        w.push(("cookie", "axisym-token-8080=nope"));
        assert_eq!(
            send(&app, request(method, path, &w, body)).await.0,
            StatusCode::FORBIDDEN
        );
        // the token another port's server would have is not this one's
        let mut w = h.clone();
        let other = format!("axisym-token-8081={token}");
        w.push(("cookie", &other));
        assert_eq!(
            send(&app, request(method, path, &w, body)).await.0,
            StatusCode::UNAUTHORIZED
        );
        let bearer = format!("Bearer {token}");
        for given in [
            ("authorization", bearer.as_str()),
            ("x-axisym-token", token.as_str()),
            ("cookie", cookie.as_str()),
        ] {
            let mut w = h.clone();
            w.push(given);
            let (status, _, text) = send(&app, request(method, path, &w, body)).await;
            assert!(
                status != StatusCode::UNAUTHORIZED && status != StatusCode::FORBIDDEN,
                "{method} {path} with {}: {status} {text}",
                given.0
            );
        }
    }
    // the page itself is static and needs no token; a foreign name still gets 403
    assert_eq!(
        send(&app, request("GET", "/", &[host], "")).await.0,
        StatusCode::OK
    );
    assert_eq!(
        send(
            &app,
            request("GET", "/", &[("host", "evil.example:8080")], "")
        )
        .await
        .0,
        StatusCode::FORBIDDEN
    );
}

#[tokio::test]
async fn the_printed_url_sets_the_cookie_and_leaves_the_address_bar() {
    let (explorer, access) = served("127.0.0.1:8080");
    let access = access.require_token(true);
    let url = access.url();
    let token = access.token().as_str().to_owned();
    assert_eq!(url, format!("http://127.0.0.1:8080/?token={token}"));
    let app = app(explorer, access);
    let host = ("host", "127.0.0.1:8080");
    let (status, headers, _) = send(
        &app,
        request("GET", &format!("/?token={token}"), &[host], ""),
    )
    .await;
    assert_eq!(status, StatusCode::SEE_OTHER);
    assert_eq!(headers[header::LOCATION], "/");
    let cookie = headers[header::SET_COOKIE].to_str().expect("text");
    assert_eq!(
        cookie,
        format!("axisym-token-8080={token}; HttpOnly; SameSite=Strict; Path=/")
    );
    let (status, _, _) = send(&app, request("GET", "/?token=wrong", &[host], "")).await;
    assert_eq!(status, StatusCode::FORBIDDEN);
    let pair = cookie.split(';').next().expect("a pair");
    let (status, _, _) = send(
        &app,
        request("GET", "/api/robot/spec", &[host, ("cookie", pair)], ""),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
    assert_eq!(
        send(&app, request("GET", "/api/robot/spec", &[host], ""))
            .await
            .0,
        StatusCode::UNAUTHORIZED
    );
}

#[tokio::test]
async fn on_loopback_the_token_is_not_needed_by_default() {
    let (explorer, access) = served("127.0.0.1:8080");
    assert!(!access.token_required());
    assert_eq!(access.url(), "http://127.0.0.1:8080");
    let app = app(explorer, access);
    let (status, _, _) = send(
        &app,
        request("GET", "/api/robot/spec", &[("host", "localhost:8080")], ""),
    )
    .await;
    assert_eq!(status, StatusCode::OK);
}

#[tokio::test]
async fn every_answer_has_the_security_headers() {
    let (explorer, access) = served("127.0.0.1:8080");
    let app = app(explorer, access);
    let host = ("host", "127.0.0.1:8080");
    for (path, host) in [
        ("/", host),
        ("/explorer.js", host),
        ("/api/ik?x=1.2&y=0&z=0", host),
        ("/api/ik?x=nan", host),
        ("/", ("host", "evil.example")),
    ] {
        let (_, headers, _) = send(&app, request("GET", path, &[host], "")).await;
        let csp = headers[header::CONTENT_SECURITY_POLICY]
            .to_str()
            .expect("text");
        assert!(
            csp.contains("frame-ancestors 'none'") && csp.contains("script-src 'self'"),
            "{csp}"
        );
        assert!(
            !csp.contains("unsafe-inline") && !csp.contains("unsafe-eval"),
            "{csp}"
        );
        assert_eq!(headers[header::X_CONTENT_TYPE_OPTIONS], "nosniff", "{path}");
        assert_eq!(headers[header::REFERRER_POLICY], "no-referrer", "{path}");
        assert_eq!(
            headers["cross-origin-resource-policy"], "same-origin",
            "{path}"
        );
    }
}

#[test]
fn the_page_has_no_inline_script() {
    let html = include_str!("../static/index.html");
    for (k, _) in html.match_indices("<script") {
        let tag = &html[k..k + html[k..].find('>').expect("a tag end")];
        assert!(tag.contains("src="), "an inline script: {tag}");
    }
    // no inline event handler (` onclick="…"`): the CSP would block it
    for (k, _) in html.match_indices(" on") {
        let name: String = html[k + 1..]
            .chars()
            .take_while(char::is_ascii_alphabetic)
            .collect();
        assert!(
            !html[k + 1 + name.len()..].starts_with('='),
            "an inline handler: {name}"
        );
    }
}
