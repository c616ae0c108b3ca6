//! A real server on a loopback port (`axisym_server::serve` on its own
//! runtime), and HTTP/1.1 spoken by hand over std sockets, so that a test
//! can stall, trickle and flood as a hostile client would.
#![allow(dead_code)] // each test file uses a part

use axisym_server::{serve, Access, Explorer, Robot, Token};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

/// Starts the explorer on 127.0.0.1 (a port the system chooses) on a
/// runtime of two worker threads; it runs until the test process ends.
pub fn start() -> SocketAddr {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(2)
        .enable_all()
        .build()
        .expect("a runtime");
    let listener = runtime
        .block_on(tokio::net::TcpListener::bind("127.0.0.1:0"))
        .expect("a loopback port");
    let address = listener.local_addr().expect("its address");
    let access = Access::new(address, Token::random().expect("a token"));
    let explorer = Explorer::new(Robot::preset("tau-triangular").expect("a preset"));
    std::thread::spawn(move || runtime.block_on(serve(listener, explorer, access)));
    address
}

/// A connection to it.
pub fn connect(address: SocketAddr) -> TcpStream {
    let s = TcpStream::connect(address).expect("a connection");
    s.set_nodelay(true).expect("no delay");
    s
}

/// One answer on a kept-alive connection: (status, body).
pub fn answer(s: &mut TcpStream) -> (u16, String) {
    let mut head = Vec::new();
    let mut byte = [0_u8; 1];
    while !head.ends_with(b"\r\n\r\n") {
        assert_eq!(
            s.read(&mut byte).expect("the answer's head"),
            1,
            "closed mid-head: {:?}",
            String::from_utf8_lossy(&head)
        );
        head.push(byte[0]);
    }
    let head = String::from_utf8(head).expect("a text head");
    let status = head[9..12].parse().expect("a status");
    let length: usize = head
        .lines()
        .find_map(|l| {
            l.to_ascii_lowercase()
                .strip_prefix("content-length:")
                .map(|v| v.trim().parse().expect("a length"))
        })
        .unwrap_or(0);
    let mut body = vec![0_u8; length];
    s.read_exact(&mut body).expect("the body");
    (status, String::from_utf8_lossy(&body).into_owned())
}

/// `GET path` on a kept-alive connection.
pub fn get(s: &mut TcpStream, host: &str, path: &str) -> (u16, String) {
    write!(s, "GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n").expect("a request");
    answer(s)
}

/// How long until the server closes `s` (reading and discarding what it
/// sends), at most `limit`; `None` when it is still open then.
pub fn closed_within(s: &mut TcpStream, limit: Duration) -> Option<Duration> {
    let t0 = Instant::now();
    let mut buf = [0_u8; 4096];
    loop {
        let left = limit.checked_sub(t0.elapsed())?;
        s.set_read_timeout(Some(left.max(Duration::from_millis(1))))
            .expect("a timeout");
        match s.read(&mut buf) {
            Ok(0) => return Some(t0.elapsed()),
            Ok(_) => {}
            Err(e)
                if matches!(
                    e.kind(),
                    std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                ) =>
            {
                return None
            }
            // reset by the server: closed
            Err(_) => return Some(t0.elapsed()),
        }
    }
}

/// A field of /proc/self/status in kB (`VmRSS`, `RssAnon`, `RssFile`).
pub fn status_kb(field: &str) -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status
        .lines()
        .find(|l| l.strip_prefix(field).is_some_and(|r| r.starts_with(':')))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The resident memory of this process (kB).
pub fn rss_kb() -> Option<u64> {
    status_kb("VmRSS")
}
