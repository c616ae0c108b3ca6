//! A bounded connection flood on loopback: 1,000 idle connections opened at
//! once to a real server (this process's, on 127.0.0.1 only). Each is closed
//! within the header timeout, or refused at once beyond the cap; meanwhile
//! a client on a kept-alive connection (as the page's browser holds one)
//! asks `/api/ik` every 5 ms, and its p99 is printed; afterwards a new
//! connection is answered and the resident memory is within 20 % of its
//! start. Its own test binary, so that no other test's memory is counted.
//!
//! ```sh
//! cargo test -p axisym-server --test flood -- --nocapture
//! ```

mod common;

use axisym_server::serving::{HEADER_TIMEOUT, MAX_CONNECTIONS};
use common::{closed_within, connect, get, rss_kb, start, status_kb};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

const FLOOD: usize = 1000;
const SLACK: Duration = Duration::from_millis(2500);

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
    let rss_start = rss_kb();
    let anon_start = status_kb("RssAnon");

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

    let t0 = Instant::now();
    let mut flood: Vec<_> = (0..FLOOD)
        .map(|_| (connect(server), Instant::now()))
        .collect();
    let opened = t0.elapsed();
    let anon_peak = status_kb("RssAnon");
    // beyond the cap: closed as soon as accepted
    std::thread::sleep(Duration::from_millis(200));
    let refused = flood
        .iter_mut()
        .filter(|(s, _)| {
            let mut s = s.try_clone().expect("a handle");
            closed_within(&mut s, Duration::from_millis(1)).is_some()
        })
        .count();
    // each of the others within the header timeout of its opening
    let mut held = Duration::ZERO;
    for (s, at) in &mut flood {
        let left = (HEADER_TIMEOUT + SLACK).saturating_sub(at.elapsed());
        closed_within(s, left).expect("a flood connection still open after the header timeout");
        held = held.max(at.elapsed());
    }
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
         {refused} refused at once, the others held at most {held:.2?} each \
         (header timeout {HEADER_TIMEOUT:?}), the last closed {last_close:.2?} after the first opened\n\
         /api/ik on a kept-alive connection during the flood: {} requests, \
         p50 {p50:.2?}, p99 {p99:.2?}, max {max:.2?}\n\
         RSS {rss_start:?} kB before, {rss_end:?} kB after (of which the heap, RssAnon: \
         {anon_start:?} kB before, {anon_peak:?} kB with the flood open, {anon_end:?} kB after); \
         load average {}",
        times.len(),
        load.split_whitespace().next().unwrap_or("?")
    );
    assert!(times.len() > 100, "too few poses measured: {}", times.len());
    assert!(held <= HEADER_TIMEOUT + SLACK);
    assert!(refused >= FLOOD - MAX_CONNECTIONS - 50, "{refused} refused");
    if let (Some(a), Some(b)) = (rss_start, rss_end) {
        assert!(b as f64 <= 1.2 * a as f64, "RSS {a} kB → {b} kB");
    }
    // the issue's bound, judged unless other jobs hold the machine (a load
    // above twice its cores), as the explorer's frame rate is
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
    let busy = load
        .split_whitespace()
        .next()
        .and_then(|l| l.parse::<f64>().ok())
        .is_some_and(|l| l > 2.0 * cores);
    if busy && std::env::var("AXISYM_FLOOD_STRICT").as_deref() != Ok("1") {
        println!("machine loaded by other jobs: the 50 ms p99 is not judged");
    } else {
        assert!(p99 < Duration::from_millis(50), "p99 {p99:?}");
    }
}
