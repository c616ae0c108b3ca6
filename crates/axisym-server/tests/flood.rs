//! A bounded connection flood on loopback: 1,000 idle connections opened at
//! once to a real server (this process's, on 127.0.0.1 only). Each is closed
//! within the header timeout, or refused at once beyond the cap; meanwhile
//! a client on a kept-alive connection (as the page's browser holds one)
//! asks `/api/ik` every 5 ms and must get every answer; its p50, p99 and
//! maximum are printed (a measurement, not an assertion: the figures are in
//! BENCHMARKS.md with this command). Afterwards a new connection is answered
//! and the heap kept less than 4 KiB a connection. Its own test binary, so
//! that no other test's memory is counted.
//!
//! ```sh
//! cargo test -p axisym-server --test flood -- --nocapture
//! ```

mod common;

use axisym_server::serving::{HEADER_TIMEOUT, MAX_CONNECTIONS};
use common::{connect, get, rss_kb, start, status_kb};
use std::io::Read;
use std::net::TcpStream;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

const FLOOD: usize = 1000;
/// What a loaded machine may add to the header timeout before a close is
/// seen.
const SLACK: Duration = Duration::from_millis(2500);

/// Watches connections sent to it (each with when it opened) from another
/// thread: polls every open one without blocking every 5 ms, so that one
/// held long delays seeing no other close; once the channel is closed,
/// goes on until each is closed or `limit` after the last opened. Gives,
/// for each in the order sent, when it opened and when it was seen closed.
fn watch(
    opened: std::sync::mpsc::Receiver<(TcpStream, Instant)>,
    limit: Duration,
) -> std::thread::JoinHandle<Vec<(Instant, Option<Instant>)>> {
    std::thread::spawn(move || {
        let mut all: Vec<(TcpStream, Instant, Option<Instant>)> = Vec::with_capacity(FLOOD);
        let mut buf = [0_u8; 512];
        let mut sending = true;
        loop {
            while sending {
                match opened.try_recv() {
                    Ok((s, at)) => {
                        s.set_nonblocking(true).expect("non-blocking");
                        all.push((s, at, None));
                    }
                    Err(std::sync::mpsc::TryRecvError::Empty) => break,
                    Err(std::sync::mpsc::TryRecvError::Disconnected) => sending = false,
                }
            }
            let now = Instant::now();
            for (s, _, end) in all.iter_mut().filter(|(_, _, end)| end.is_none()) {
                match (&*s).read(&mut buf) {
                    Ok(0) => *end = Some(now),
                    Ok(_) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                    Err(_) => *end = Some(now),
                }
            }
            let last = all.iter().map(|(_, at, _)| *at).max();
            let open = all.iter().any(|(_, _, end)| end.is_none());
            if !sending && (!open || last.is_some_and(|l| now > l + limit)) {
                return all.into_iter().map(|(_, at, end)| (at, end)).collect();
            }
            std::thread::sleep(Duration::from_millis(5));
        }
    })
}

fn percentile(sorted: &[Duration], p: f64) -> Duration {
    let k = ((sorted.len() as f64 - 1.0) * p).round() as usize;
    sorted[k.min(sorted.len() - 1)]
}

#[test]
fn a_flood_of_idle_connections_is_shed_and_ik_keeps_answering() {
    let server = start();
    let host = server.to_string();
    let ik = "/api/ik?x=1.2&y=0.1&z=0";
    // warm up: the runtime's threads, the robot's first answers
    let mut page = connect(server);
    for _ in 0..200 {
        assert_eq!(get(&mut page, &host, ik).0, 200);
    }
    let flooding = Arc::new(AtomicBool::new(true));
    let measure = {
        let (flooding, host) = (Arc::clone(&flooding), host.clone());
        std::thread::spawn(move || {
            let mut times = Vec::new();
            while flooding.load(Ordering::Relaxed) {
                let t0 = Instant::now();
                let (status, body) = get(&mut page, &host, ik);
                times.push(t0.elapsed());
                assert_eq!(status, 200, "{body}");
                std::thread::sleep(Duration::from_millis(5));
            }
            times
        })
    };

    // the start: the server with its page's client asking, and the test's
    // own threads (the client's, the watcher's) started, so that their
    // stacks are not counted as the flood's
    let (send, opened_rx) = std::sync::mpsc::channel();
    let watcher = watch(opened_rx, HEADER_TIMEOUT + SLACK);
    let mut flood = Vec::with_capacity(FLOOD);
    std::thread::sleep(Duration::from_millis(300));
    let rss_start = rss_kb();
    let anon_start = status_kb("RssAnon");

    let t0 = Instant::now();
    for _ in 0..FLOOD {
        let s = connect(server);
        let at = Instant::now();
        send.send((s.try_clone().expect("a handle"), at))
            .expect("the watcher");
        flood.push(s);
    }
    let opened = t0.elapsed();
    let anon_peak = status_kb("RssAnon");
    drop(send);
    let seen = watcher.join().expect("the watcher");
    let mut held = Vec::new();
    for (at, end) in &seen {
        match end {
            Some(end) => held.push(end.duration_since(*at)),
            None => panic!(
                "a flood connection still open {:.2?} after it opened (header timeout {HEADER_TIMEOUT:?})",
                at.elapsed()
            ),
        }
    }
    // refused: closed long before any timeout could close it
    let refused = held.iter().filter(|h| **h < HEADER_TIMEOUT / 2).count();
    let held_max = held.iter().copied().max().unwrap_or_default();
    let refused_max = held
        .iter()
        .copied()
        .filter(|h| *h < HEADER_TIMEOUT / 2)
        .max()
        .unwrap_or_default();
    // at most the cap held at once (the measuring client holds one)
    let mut events: Vec<(Instant, isize)> = seen
        .iter()
        .filter(|(at, end)| end.expect("closed").duration_since(*at) >= HEADER_TIMEOUT / 2)
        .flat_map(|(at, end)| [(*at, 1), (end.expect("closed"), -1)])
        .collect();
    events.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(&b.1)));
    let (mut now, mut most) = (0_isize, 0_isize);
    for (_, d) in &events {
        now += d;
        most = most.max(now);
    }
    let most = most.unsigned_abs();
    let last_close = t0.elapsed();
    drop(flood);
    // the flood is over: a while more of poses on the kept connection
    std::thread::sleep(Duration::from_millis(300));
    flooding.store(false, Ordering::Relaxed);
    let mut times = measure.join().expect("the measuring client");
    times.sort();
    let (p50, p99, max) = (
        percentile(&times, 0.5),
        percentile(&times, 0.99),
        times[times.len() - 1],
    );

    // a new connection is answered
    let mut fresh = connect(server);
    assert_eq!(get(&mut fresh, &host, ik).0, 200);
    drop(fresh);
    std::thread::sleep(Duration::from_millis(200));
    let rss_end = rss_kb();
    let anon_end = status_kb("RssAnon");

    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "\n{FLOOD} idle connections opened in {opened:.2?} (cap {MAX_CONNECTIONS}): \
         {refused} refused at once (each closed within {refused_max:.2?} of its opening), the others \
         held at most {held_max:.2?} each (header timeout {HEADER_TIMEOUT:?}), at most {most} held at once \
         as the client saw them, the last closed {last_close:.2?} after the first opened\n\
         /api/ik on a kept-alive connection during the flood: {} requests, \
         p50 {p50:.2?}, p99 {p99:.2?}, max {max:.2?}\n\
         RSS {rss_start:?} kB before, {rss_end:?} kB after (of which the heap, RssAnon: \
         {anon_start:?} kB before, {anon_peak:?} kB with the flood open, {anon_end:?} kB after); \
         load average {}",
        times.len(),
        load.split_whitespace().next().unwrap_or("?")
    );
    assert!(times.len() > 100, "too few poses measured: {}", times.len());

    assert!(held_max <= HEADER_TIMEOUT + SLACK);
    // seen from the client, a close is seen up to a poll late: a few more
    // than the cap may seem to overlap
    assert!(
        most <= MAX_CONNECTIONS + 16,
        "{most} flood connections open at once"
    );
    assert!(refused > 0, "none refused at once beyond the cap");
    // what the flood left: less than 4 KiB a connection, half of the one
    // 8 KiB read buffer hyper would give each if it took them all (the
    // issue saw 13 KiB each kept after 36,000). This process is small
    // (about 11 MB), so a glibc arena's growth of 2 MB is 20 % of it: the
    // RSS figure of a real server is in BENCHMARKS.md.
    if let (Some(a), Some(b)) = (anon_start, anon_end) {
        let kept = b.saturating_sub(a) as f64 / FLOOD as f64;
        assert!(
            kept < 4.0,
            "the heap kept {kept:.1} kB a connection: {a} kB → {b} kB"
        );
    }
    // the p99 is a measurement, not a judgement (a loaded machine moves
    // it): printed above, and recorded in BENCHMARKS.md with this command
}
