//! The axisym explorer: a local web server (axum on tokio) that serves one
//! page — the robot in 3D, its TCP dragged or typed, the joint readings,
//! yaw, condition number and singularity distance beside it, the geometry
//! editable, the workspace map and the radial sweep — and the small JSON
//! API over the kinematics that the page (or a test, or a script) calls.
//! `axisym serve` runs it; the guide's chapter `docs/guide/explorer.md`
//! says what it shows and lists the endpoints ([`api`]).
//!
//! Every request is bounded: query strings and bodies have a size limit,
//! numbers must be finite and within [`params::MAX_MAGNITUDE`], grids within
//! [`api::map::MAX_MAP_RESOLUTION`]; the heavy answers (maps, sweeps, every
//! solution) run on tokio's blocking pool, at most [`HEAVY_AT_ONCE`] at a
//! time, each within [`HEAVY_TIMEOUT`]; a new robot is built there too,
//! behind a gate of its own, so that robot changes (and poses, which take
//! no gate) never wait behind a map or a design. A refusal is a 4xx JSON
//! body `{"error": …, "status": "invalid"}`.
//!
//! Who may ask is [`access`]'s (the Host allow-list, the cross-site checks,
//! the token, the security headers: [`app`]); how long a connection may
//! take and how many there are is [`serving`]'s ([`serve`]).
//!
//! | file | what |
//! |---|---|
//! | `lib.rs` | the state ([`Explorer`]), its gates, the router |
//! | `access.rs` | [`access`]: Host, Origin, content type, token, headers |
//! | `serving.rs` | [`serving`]: the connections, their timeouts and cap |
//! | `api/` | [`api`]: the JSON endpoints |
//! | `assets.rs` | the page's embedded files |
//! | `error.rs`, `params.rs`, `robot.rs`, `scene.rs` | refusals, query parameters, the robot, what to draw |
//!
//! ```
//! use axisym_server::{router, Explorer, Robot};
//! let robot = Robot::preset("tau-triangular").unwrap();
//! let app = router(Explorer::new(robot));
//! # let _ = app;
//! ```

pub mod access;
pub mod api;
mod assets;
pub mod error;
pub mod params;
pub mod robot;
pub mod scene;
pub mod serving;

pub use access::{Access, Token};
pub use serving::serve;

pub use error::ApiError;
pub use robot::{Edit, Robot};

use axum::body::Bytes;
use axum::extract::DefaultBodyLimit;
use axum::http::{header, HeaderValue};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;
use std::sync::{Arc, Mutex, RwLock};
use std::time::Duration;
use tokio::sync::Semaphore;

/// How many heavy computations run at once; more wait (up to
/// [`HEAVY_QUEUE_WAIT`]) and are then refused (503).
pub const HEAVY_AT_ONCE: usize = 2;
/// How long a heavy request waits for its turn.
pub const HEAVY_QUEUE_WAIT: Duration = Duration::from_secs(10);
/// How long a heavy computation may take before the answer is a 503.
pub const HEAVY_TIMEOUT: Duration = Duration::from_secs(20);
/// How many new robots (a file, an edit, a preset) are built at once, on
/// a gate of their own; more wait as heavy requests do.
pub const CHANGES_AT_ONCE: usize = 2;
/// The largest request body (bytes): a robot file, an edit or a program.
pub const MAX_BODY: usize = robot::MAX_ROBOT_FILE;

/// The server's state: the current robot (replaced whole; a request works
/// on the robot it started with), the cached map, the gates of the heavy
/// work and of the robot's changes.
#[derive(Debug)]
pub struct Explorer {
    robot: RwLock<(u64, Arc<Robot>)>,
    map: Mutex<Option<(u64, usize, Bytes)>>,
    heavy: Arc<Semaphore>,
    changes: Arc<Semaphore>,
}

impl Explorer {
    /// A server state for a robot.
    pub fn new(robot: Robot) -> Arc<Self> {
        Arc::new(Explorer {
            robot: RwLock::new((0, Arc::new(robot))),
            map: Mutex::new(None),
            heavy: Arc::new(Semaphore::new(HEAVY_AT_ONCE)),
            changes: Arc::new(Semaphore::new(CHANGES_AT_ONCE)),
        })
    }

    /// The current robot.
    pub fn robot(&self) -> Arc<Robot> {
        self.current().1
    }

    /// The current robot and its revision (0, then one more per replacement).
    pub fn current(&self) -> (u64, Arc<Robot>) {
        let guard = self.robot.read().unwrap_or_else(|e| e.into_inner());
        (guard.0, Arc::clone(&guard.1))
    }

    /// Makes `robot` the current one.
    pub fn set_robot(&self, robot: Robot) {
        let mut guard = self.robot.write().unwrap_or_else(|e| e.into_inner());
        *guard = (guard.0.wrapping_add(1), Arc::new(robot));
    }

    fn cached_map(&self, revision: u64, n: usize) -> Option<Bytes> {
        let guard = self.map.lock().unwrap_or_else(|e| e.into_inner());
        guard
            .as_ref()
            .filter(|(r, k, _)| *r == revision && *k == n)
            .map(|(_, _, json)| json.clone())
    }

    fn cache_map(&self, revision: u64, n: usize, json: Bytes) {
        let mut guard = self.map.lock().unwrap_or_else(|e| e.into_inner());
        *guard = Some((revision, n, json));
    }

    /// Runs `work` on the blocking pool, at most [`HEAVY_AT_ONCE`] at a
    /// time, within [`HEAVY_TIMEOUT`].
    ///
    /// # Errors
    ///
    /// [`ApiError::Busy`] when no turn came within [`HEAVY_QUEUE_WAIT`],
    /// the work took longer than [`HEAVY_TIMEOUT`], or it failed.
    pub async fn heavy<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> T + Send + 'static,
        T: Send + 'static,
    {
        on_gate(&self.heavy, work).await
    }

    /// Runs `work` (the building of a new robot) as [`Explorer::heavy`]
    /// does, on the gate of the robot's changes ([`CHANGES_AT_ONCE`]): a
    /// change never waits behind a map, a sweep or a design.
    ///
    /// # Errors
    ///
    /// As [`Explorer::heavy`].
    pub async fn change<T, F>(&self, work: F) -> Result<T, ApiError>
    where
        F: FnOnce() -> T + Send + 'static,
        T: Send + 'static,
    {
        on_gate(&self.changes, work).await
    }
}

/// Runs `work` on the blocking pool once `gate` gives a turn (within
/// [`HEAVY_QUEUE_WAIT`]), within [`HEAVY_TIMEOUT`].
async fn on_gate<T, F>(gate: &Arc<Semaphore>, work: F) -> Result<T, ApiError>
where
    F: FnOnce() -> T + Send + 'static,
    T: Send + 'static,
{
    let permit = tokio::time::timeout(HEAVY_QUEUE_WAIT, Arc::clone(gate).acquire_owned())
        .await
        .map_err(|_| ApiError::Busy("the server is busy: try again".to_owned()))?
        .map_err(|_| ApiError::Busy("the server is shutting down".to_owned()))?;
    let task = tokio::task::spawn_blocking(move || {
        let _permit = permit;
        work()
    });
    match tokio::time::timeout(HEAVY_TIMEOUT, task).await {
        Ok(Ok(value)) => Ok(value),
        Ok(Err(_)) => Err(ApiError::Busy("the computation failed".to_owned())),
        Err(_) => Err(ApiError::Busy(format!(
            "the computation took longer than {} s",
            HEAVY_TIMEOUT.as_secs()
        ))),
    }
}

/// The page's files, or a JSON 404.
async fn page(uri: axum::http::Uri) -> Response {
    match assets::response(uri.path()) {
        Some(response) => response,
        None => api::not_found(uri).await.into_response(),
    }
}

/// The paths of the page's embedded files (`/`, the script, the style,
/// three.js and its licence).
pub fn asset_paths() -> impl Iterator<Item = &'static str> {
    assets::paths()
}

/// The application: the page and the API over `explorer`'s robot, with no
/// access checks (for a test or a program that embeds it; [`app`] adds them).
pub fn router(explorer: Arc<Explorer>) -> Router {
    Router::new()
        .route("/api/ik", get(api::ik))
        .route("/api/fk", get(api::fk))
        .route("/api/ik/all", get(api::ik_all))
        .route("/api/fk/all", get(api::fk_all))
        .route("/api/map", get(api::map))
        .route("/api/sweep", get(api::sweep))
        .route("/api/design", post(api::design))
        .route("/api/program", post(api::program))
        .route("/api/robot", get(api::robot_file).post(api::robot_replace))
        .route("/api/robot/spec", get(api::robot_spec))
        .route("/api/robot/edit", post(api::robot_edit))
        .route("/api/robot/preset", post(api::robot_preset))
        .route("/api/presets", get(api::preset_list))
        .fallback(page)
        .method_not_allowed_fallback(api::method_not_allowed)
        .layer(DefaultBodyLimit::max(MAX_BODY))
        .with_state(explorer)
}

/// The application as [`serve`] answers: [`router`] behind
/// [`access::guard`] (Host, cross-site requests, token), every answer
/// (refusals too) with the security headers: the page's
/// [`access::CONTENT_SECURITY_POLICY`] (never framed),
/// `X-Content-Type-Options: nosniff`, `Referrer-Policy: no-referrer`,
/// `Cross-Origin-Resource-Policy: same-origin` and
/// `Cross-Origin-Opener-Policy: same-origin`.
///
/// ```
/// use axisym_server::{app, Access, Explorer, Robot, Token};
/// let access = Access::new("127.0.0.1:8080".parse().unwrap(), Token::random().unwrap());
/// let app = app(Explorer::new(Robot::preset("tau-triangular").unwrap()), access);
/// # let _ = app;
/// ```
pub fn app(explorer: Arc<Explorer>, access: Access) -> Router {
    use tower_http::set_header::SetResponseHeaderLayer;
    let headers = [
        (
            header::CONTENT_SECURITY_POLICY,
            access::CONTENT_SECURITY_POLICY,
        ),
        (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        (header::REFERRER_POLICY, "no-referrer"),
        (
            header::HeaderName::from_static("cross-origin-resource-policy"),
            "same-origin",
        ),
        (
            header::HeaderName::from_static("cross-origin-opener-policy"),
            "same-origin",
        ),
    ];
    let mut app = router(explorer).layer(axum::middleware::from_fn_with_state(
        Arc::new(access),
        access::guard,
    ));
    for (name, value) in headers {
        app = app.layer(SetResponseHeaderLayer::overriding(
            name,
            HeaderValue::from_static(value),
        ));
    }
    app
}
