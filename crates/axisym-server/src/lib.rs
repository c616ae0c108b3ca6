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
//! solution, a new robot) run on tokio's blocking pool, at most
//! [`HEAVY_AT_ONCE`] at a time, each within [`HEAVY_TIMEOUT`]. A refusal is
//! a 4xx JSON body `{"error": …, "status": "invalid"}`.
//!
//! ```
//! use axisym_server::{router, Explorer, Robot};
//! let robot = Robot::preset("tau-triangular").unwrap();
//! let app = router(Explorer::new(robot));
//! # let _ = app;
//! ```

pub mod api;
mod assets;
pub mod error;
pub mod params;
pub mod robot;
pub mod scene;

pub use error::ApiError;
pub use robot::{Edit, Robot};

use axum::body::Bytes;
use axum::extract::DefaultBodyLimit;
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
/// The largest request body (bytes): a robot file or an edit.
pub const MAX_BODY: usize = robot::MAX_ROBOT_FILE;

/// The server's state: the current robot (replaced whole; a request works
/// on the robot it started with), the cached map, the heavy-work gate.
#[derive(Debug)]
pub struct Explorer {
    robot: RwLock<(u64, Arc<Robot>)>,
    map: Mutex<Option<(u64, usize, Bytes)>>,
    heavy: Arc<Semaphore>,
}

impl Explorer {
    /// A server state for a robot.
    pub fn new(robot: Robot) -> Arc<Self> {
        Arc::new(Explorer {
            robot: RwLock::new((0, Arc::new(robot))),
            map: Mutex::new(None),
            heavy: Arc::new(Semaphore::new(HEAVY_AT_ONCE)),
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
        let permit =
            tokio::time::timeout(HEAVY_QUEUE_WAIT, Arc::clone(&self.heavy).acquire_owned())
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

/// The application: the page and the API over `explorer`'s robot.
pub fn router(explorer: Arc<Explorer>) -> Router {
    Router::new()
        .route("/api/ik", get(api::ik))
        .route("/api/fk", get(api::fk))
        .route("/api/ik/all", get(api::ik_all))
        .route("/api/fk/all", get(api::fk_all))
        .route("/api/map", get(api::map))
        .route("/api/sweep", get(api::sweep))
        .route("/api/design", post(api::design))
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

/// Serves the application on a bound listener until the process ends.
///
/// # Errors
///
/// The listener's I/O error.
pub async fn serve(
    listener: tokio::net::TcpListener,
    explorer: Arc<Explorer>,
) -> std::io::Result<()> {
    axum::serve(listener, router(explorer)).await
}
