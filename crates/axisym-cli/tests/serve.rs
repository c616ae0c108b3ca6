//! `axisym serve`: it says where it listens once it answers, and its
//! `/api/ik` gives the numbers of `axisym ik` (a real socket, a real
//! process); off loopback it needs `--allow-remote`; with the token
//! required it prints the URL with the token, and the API answers only with
//! it. One test binds every address (`--bind 0.0.0.0 --allow-remote`), for
//! the moment it takes to read the warning and ask three requests, with
//! the token required on every API route; the others listen on loopback
//! only.
#![allow(clippy::unwrap_used)] // a failed unwrap is a failed test

use assert_cmd::Command;
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Stdio};

const BIN: &str = env!("CARGO_BIN_EXE_axisym");

/// The server, ended when dropped.
struct Server {
    child: Child,
    port: u16,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Starts `axisym serve ARGS --port 0`: the server and the rest of its
/// first line after the port (`/?token=…` when the token is required).
fn serve_with(args: &[&str]) -> (Server, String) {
    let mut child = std::process::Command::new(BIN)
        .arg("serve")
        .args(args)
        .args(["--port", "0"])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let rest = line
        .trim_end()
        .strip_prefix("listening on http://127.0.0.1:")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"));
    let digits = rest
        .find(|c: char| !c.is_ascii_digit())
        .unwrap_or(rest.len());
    let port = rest[..digits].parse().unwrap();
    (Server { child, port }, rest[digits..].to_owned())
}

fn serve(args: &[&str]) -> Server {
    let (server, rest) = serve_with(args);
    assert_eq!(rest, "", "on loopback the URL has no token");
    server
}

/// A GET over HTTP/1.1: (status code, body).
fn get(port: u16, path: &str) -> (u16, String) {
    get_with(port, path, "")
}

/// A GET with more header lines (each ending in CRLF).
fn get_with(port: u16, path: &str, headers: &str) -> (u16, String) {
    let mut s = TcpStream::connect(("127.0.0.1", port)).unwrap();
    write!(
        s,
        "GET {path} HTTP/1.1\r\nHost: localhost:{port}\r\n{headers}Connection: close\r\n\r\n"
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    let code = text[9..12].parse().unwrap();
    let body = text.split_once("\r\n\r\n").unwrap().1.to_owned();
    (code, body)
}

/// The numbers of a JSON array field, parsed exactly.
fn field(body: &str, name: &str) -> Vec<f64> {
    let key = format!("\"{name}\":");
    let rest = &body[body.find(&key).unwrap() + key.len()..];
    let text = match rest.strip_prefix('[') {
        Some(array) => &array[..array.find(']').unwrap()],
        None => &rest[..rest.find([',', '}']).unwrap()],
    };
    text.split(',').map(|v| v.parse().unwrap()).collect()
}

#[test]
fn serve_prints_where_it_listens_and_answers_the_ik_of_axisym_ik() {
    let server = serve(&["--robot", "tau-triangular"]);
    let tcps = [[1.2, 0.1, 0.0], [0.8, -0.5, 0.2], [1.6, 0.2, -0.15]];
    for tcp in tcps {
        let csv = format!("x,y,z\n{},{},{}\n", tcp[0], tcp[1], tcp[2]);
        let out = Command::new(BIN)
            .args(["ik", "--robot", "tau-triangular"])
            .write_stdin(csv)
            .output()
            .unwrap();
        let out = String::from_utf8(out.stdout).unwrap();
        let row: Vec<&str> = out.lines().nth(1).unwrap().split(',').collect();
        assert_eq!(row[7], "ok");
        let cli: Vec<f64> = row[3..7].iter().map(|v| v.parse().unwrap()).collect();
        let (code, body) = get(
            server.port,
            &format!("/api/ik?x={}&y={}&z={}", tcp[0], tcp[1], tcp[2]),
        );
        assert_eq!(code, 200, "{body}");
        assert!(body.contains("\"status\":\"ok\""), "{body}");
        let mut api = field(&body, "q");
        api.extend(field(&body, "phi"));
        for (a, b) in api.iter().zip(&cli) {
            assert!((a - b).abs() <= 1e-12, "{tcp:?}: {api:?} vs {cli:?}");
        }
    }
    // a bad request is a 400 with the message, and the server goes on
    let (code, body) = get(server.port, "/api/ik?x=nan&y=0&z=0");
    assert_eq!(code, 400);
    assert!(body.contains("`nan` is not a finite number"), "{body}");
    assert_eq!(get(server.port, "/api/ik?x=1.2&y=0&z=0").0, 200);
}

#[test]
fn serve_refuses_an_unknown_robot_as_every_command_does() {
    let out = Command::new(BIN)
        .args(["serve", "--robot", "no-such-robot", "--port", "0"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("`no-such-robot` is neither a preset nor a robot file"),
        "{err}"
    );
}

#[test]
fn serve_off_loopback_needs_allow_remote() {
    // refused before anything is bound
    for bind in ["0.0.0.0", "::", "192.0.2.1"] {
        let out = Command::new(BIN)
            .args(["serve", "--bind", bind, "--port", "0"])
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{bind}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains("is not a loopback address") && err.contains("--allow-remote"),
            "{err}"
        );
    }
}

#[test]
fn serve_off_loopback_with_allow_remote_warns_and_needs_the_token() {
    let mut child = std::process::Command::new(BIN)
        .args([
            "serve",
            "--bind",
            "0.0.0.0",
            "--allow-remote",
            "--port",
            "0",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    // the warning is written before the URL
    let mut warning = String::new();
    BufReader::new(child.stderr.take().unwrap())
        .read_line(&mut warning)
        .unwrap();
    let rest = line
        .trim_end()
        .strip_prefix("listening on http://127.0.0.1:")
        .unwrap_or_else(|| panic!("unexpected first line {line:?}"));
    let (port, token) = rest.split_once("/?token=").unwrap();
    let server = Server {
        child,
        port: port.parse().unwrap(),
    };
    assert!(
        warning.starts_with("WARNING: axisym serve listens on 0.0.0.0:")
            && warning.contains("not on loopback")
            && warning.contains(&format!("/?token={token}")),
        "{warning}"
    );
    assert_eq!(token.len(), 64, "{rest}");
    let spec = "/api/robot/spec";
    assert_eq!(get(server.port, spec).0, 401);
    let wrong = format!("X-Axisym-Token: {}\r\n", "0".repeat(64));
    assert_eq!(get_with(server.port, spec, &wrong).0, 403);
    let right = format!("X-Axisym-Token: {token}\r\n");
    assert_eq!(get_with(server.port, spec, &right).0, 200);
}

#[test]
fn serve_with_the_token_required_prints_it_and_the_api_needs_it() {
    let (server, rest) = serve_with(&["--require-token"]);
    let token = rest.strip_prefix("/?token=").unwrap();
    assert_eq!(token.len(), 64, "{rest}");
    let ik = "/api/ik?x=1.2&y=0&z=0";
    let (code, body) = get(server.port, ik);
    assert_eq!(code, 401, "{body}");
    let wrong = format!("Authorization: Bearer {}\r\n", "0".repeat(64));
    assert_eq!(get_with(server.port, ik, &wrong).0, 403);
    let right = format!("Authorization: Bearer {token}\r\n");
    assert_eq!(get_with(server.port, ik, &right).0, 200);
    // the printed URL sets the cookie, which then serves
    let mut s = TcpStream::connect(("127.0.0.1", server.port)).unwrap();
    write!(
        s,
        "GET {rest} HTTP/1.1\r\nHost: 127.0.0.1:{}\r\nConnection: close\r\n\r\n",
        server.port
    )
    .unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    assert!(text.starts_with("HTTP/1.1 303"), "{text}");
    let cookie = text
        .lines()
        .find_map(|l| l.strip_prefix("set-cookie: "))
        .unwrap();
    let pair = cookie.split(';').next().unwrap();
    let cookie = format!("Cookie: {pair}\r\n");
    assert_eq!(get_with(server.port, ik, &cookie).0, 200);
    // another start, another token
    let (_other, rest2) = serve_with(&["--require-token"]);
    assert_ne!(rest, rest2);
}
