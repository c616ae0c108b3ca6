//! The connections: hyper's HTTP/1 server over tokio, so that no stalled
//! client can hold the server.
//!
//! | limit | value | what happens |
//! |---|---|---|
//! | [`HEADER_TIMEOUT`] | 5 s | a connection that sends nothing that long after it opens, a request's head (line and headers) not complete that long after its first byte, and a connection kept alive idle that long between two requests are closed (the last two are hyper's `header_read_timeout`, which runs from the moment the connection waits for a request's head) |
//! | [`BODY_TIMEOUT`] | 10 s | a body (a robot file, an edit) not complete within it is answered 408 and its connection closed; one announced larger than [`crate::MAX_BODY`] is answered 413 at once |
//! | [`MAX_CONNECTIONS`] | 128 | a connection beyond it is closed as soon as it is accepted |
//!
//! A connection is handed to hyper (which gives it its buffers, 8 KiB to
//! read) only once its first byte has arrived: a flood of idle connections
//! costs a small task each, and the memory comes back when they are closed.
//!
//! A request that does not read its body (every route but `POST /api/robot`
//! and `POST /api/robot/edit`) is answered, and a body that has not arrived
//! by then closes the connection (hyper does not wait for it).

use crate::access::Access;
use crate::Explorer;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::service::TowerToHyperService;
use std::sync::Arc;
use std::time::Duration;
use tokio::net::TcpListener;
use tokio::sync::Semaphore;

/// How long a connection may take to send a request's head, or stay idle.
pub const HEADER_TIMEOUT: Duration = Duration::from_secs(5);
/// How long a request's body may take to arrive.
pub const BODY_TIMEOUT: Duration = Duration::from_secs(10);
/// The most connections open at once.
pub const MAX_CONNECTIONS: usize = 128;

/// Serves [`crate::app`] on a bound listener until the process ends: each
/// connection within [`HEADER_TIMEOUT`], at most [`MAX_CONNECTIONS`] at
/// once.
///
/// # Errors
///
/// None in practice: an error of `accept` (a connection reset before it
/// was taken, no file descriptor left) is waited out and the loop goes on.
pub async fn serve(
    listener: TcpListener,
    explorer: Arc<Explorer>,
    access: Access,
) -> std::io::Result<()> {
    let app = crate::app(explorer, access);
    let slots = Arc::new(Semaphore::new(MAX_CONNECTIONS));
    let mut http = hyper::server::conn::http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(HEADER_TIMEOUT);
    loop {
        let stream = match listener.accept().await {
            Ok((stream, _)) => stream,
            Err(e) => {
                // a connection gone before it was taken costs nothing;
                // anything else (EMFILE) is waited out as axum::serve does
                if !matches!(
                    e.kind(),
                    std::io::ErrorKind::ConnectionAborted | std::io::ErrorKind::ConnectionReset
                ) {
                    tokio::time::sleep(Duration::from_millis(100)).await;
                }
                continue;
            }
        };
        let Ok(slot) = Arc::clone(&slots).try_acquire_owned() else {
            drop(stream);
            continue;
        };
        let _ = stream.set_nodelay(true);
        let (http, app) = (http.clone(), app.clone());
        tokio::spawn(async move {
            let _slot = slot;
            // hyper gets the connection (and allocates its buffers) only
            // once a byte has come: an idle flood costs a small task each
            if tokio::time::timeout(HEADER_TIMEOUT, stream.readable())
                .await
                .is_err()
            {
                return;
            }
            let connection = Box::pin(
                http.serve_connection(TokioIo::new(stream), TowerToHyperService::new(app)),
            );
            // a client's error (a timeout, a reset) ends its connection only
            let _ = connection.await;
        });
    }
}
