//! The JSON API: one module per kind of answer, and the handlers that read
//! the request, take the current robot and answer.
//!
//! | endpoint | answer |
//! |---|---|
//! | `GET /api/ik?x=&y=&z=` | [`pose::Pose`] |
//! | `GET /api/fk?q1=&q2=&q3=` | [`pose::Pose`] |
//! | `GET /api/ik/all?x=&y=&z=` | [`solutions::Solutions`] |
//! | `GET /api/fk/all?q1=&q2=&q3=` | [`solutions::Solutions`] |
//! | `GET /api/map?n=` | [`map::Map`] |
//! | `GET /api/sweep?z=&azimuth=&n=&r0=&r1=` | [`sweep::Sweep`] |
//! | `POST /api/design?r0=&r1=&z=&evaluations=` | [`design::Design`]: least yaw span over a radial sweep |
//! | `POST /api/program` ([`program::ProgramRequest`] as JSON) | [`program::ProgramTiming`]: a G-code program timed, its samples and lines |
//! | `GET /api/robot` | the robot file (TOML) |
//! | `GET /api/robot/spec` | [`RobotInfo`] |
//! | `POST /api/robot` (a robot file) | [`RobotInfo`], or 422 with the file's error |
//! | `POST /api/robot/edit` ([`crate::robot::Edit`] as JSON) | [`RobotInfo`], or 422 |
//! | `POST /api/robot/preset?name=` | [`RobotInfo`], or 404 |
//! | `GET /api/presets` | the built-in robots' names and descriptions |

pub mod design;
pub mod map;
pub mod pose;
pub mod program;
pub mod solutions;
pub mod sweep;

use crate::error::ApiError;
use crate::params::Params;
use crate::robot::{Edit, Robot, MAX_ROBOT_FILE};
use crate::serving::BODY_TIMEOUT;
use crate::Explorer;
use axisym::analysis::workspace::Bounds;
use axisym::{presets, ManipulatorSpec};
use axum::body::{Body, Bytes};
use axum::extract::{RawQuery, State};
use axum::http::header;
use axum::response::{IntoResponse, Response};
use axum::Json;
use serde::Serialize;
use std::sync::Arc;

/// The server's shared state, as the handlers receive it.
pub type Shared = State<Arc<Explorer>>;

fn params(query: Option<String>) -> Result<Params, ApiError> {
    Params::parse(query.as_deref())
}

/// A request whose answer takes longer than a pose: `solve` on the current
/// robot, on the blocking pool (bounded as [`Explorer::heavy`]), as JSON.
async fn on_blocking_pool<T>(
    ex: &Explorer,
    query: Option<String>,
    solve: fn(&Robot, &Params) -> Result<T, ApiError>,
) -> Result<Response, ApiError>
where
    T: Serialize + Send + 'static,
{
    let p = params(query)?;
    let robot = ex.robot();
    let answer = ex.heavy(move || solve(&robot, &p)).await??;
    Ok(Json(answer).into_response())
}

/// `GET /api/ik`.
pub async fn ik(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    let p = params(q)?;
    Ok(Json(pose::ik_request(&ex.robot(), &p)?).into_response())
}

/// `GET /api/fk`.
pub async fn fk(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    let p = params(q)?;
    Ok(Json(pose::fk_request(&ex.robot(), &p)?).into_response())
}

/// `GET /api/ik/all`.
pub async fn ik_all(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    on_blocking_pool(&ex, q, solutions::ik_all).await
}

/// `GET /api/fk/all`.
pub async fn fk_all(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    on_blocking_pool(&ex, q, solutions::fk_all).await
}

/// `GET /api/map`: scanned on the blocking pool, the answer cached per
/// robot and resolution.
pub async fn map(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    let n = map::resolution(&params(q)?)?;
    let (revision, robot) = ex.current();
    if let Some(json) = ex.cached_map(revision, n) {
        return Ok(json_bytes(json));
    }
    let json = ex
        .heavy(move || serde_json::to_vec(&map::scan(&robot, n)))
        .await?
        .map_err(|e| ApiError::BadRequest(format!("the map cannot be written: {e}")))?;
    let json = Bytes::from(json);
    ex.cache_map(revision, n, json.clone());
    Ok(json_bytes(json))
}

fn json_bytes(json: Bytes) -> Response {
    ([(header::CONTENT_TYPE, "application/json")], json).into_response()
}

/// `GET /api/sweep`.
pub async fn sweep(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    on_blocking_pool(&ex, q, sweep::sweep).await
}

/// `POST /api/design`: on the blocking pool, bounded by its evaluations.
pub async fn design(State(ex): Shared, RawQuery(q): RawQuery) -> Result<Response, ApiError> {
    on_blocking_pool(&ex, q, design::design).await
}

/// `POST /api/program`: a G-code program timed on the blocking pool.
pub async fn program(State(ex): Shared, body: Body) -> Result<Response, ApiError> {
    let request = program::request(&body_text(body).await?)?;
    let robot = ex.robot();
    let answer = ex.heavy(move || program::time(&robot, &request)).await??;
    Ok(Json(answer).into_response())
}

/// What the page needs of the robot: its description (the file's values),
/// home solved, the structure, the box of its workspace.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RobotInfo {
    /// The description, as the robot file says it.
    pub spec: ManipulatorSpec,
    /// The link clustering, e.g. `3/2/1`.
    pub clustering: String,
    /// The coupled arm (from 1).
    pub coupled_arm: usize,
    /// Home solved: TCP (m).
    pub home_tcp: [f64; 3],
    /// Home solved: yaw (rad).
    pub home_phi: f64,
    /// Home solved: readings (rad).
    pub home_q: [f64; 3],
    /// Home's scene.
    pub home_scene: crate::scene::Scene,
    /// `φ_m` (rad).
    pub phi_m: Option<f64>,
    /// The length scale (m): the longest link or upper-arm distance.
    pub scale: f64,
    /// A box of the half-plane (r, z) that holds every reachable TCP: `[r_min, r_max]`.
    pub r: [f64; 2],
    /// … and `[z_min, z_max]` (m).
    pub z: [f64; 2],
    /// The IK method `auto` uses.
    pub method: &'static str,
}

impl RobotInfo {
    /// Of a robot.
    pub fn of(robot: &Robot) -> Self {
        let m = &robot.manipulator;
        let h = m.home();
        let b = Bounds::of(m);
        RobotInfo {
            spec: m.spec().clone(),
            clustering: m.structure().clustering().to_string(),
            coupled_arm: m.structure().coupled_arm() + 1,
            home_tcp: h.tcp,
            home_phi: h.phi,
            home_q: h.q,
            home_scene: crate::scene::scene(m, h.q, h.tcp, h.phi),
            phi_m: robot.parasitic.map(|p| p.phi_m()),
            scale: m.scale(),
            r: b.r,
            z: b.z,
            method: m.applicability().auto().name(),
        }
    }
}

/// `GET /api/robot`: the robot file.
pub async fn robot_file(State(ex): Shared) -> Response {
    let robot = ex.robot();
    (
        [(header::CONTENT_TYPE, "application/toml; charset=utf-8")],
        robot.text.clone(),
    )
        .into_response()
}

/// `GET /api/robot/spec`.
pub async fn robot_spec(State(ex): Shared) -> Json<RobotInfo> {
    Json(RobotInfo::of(&ex.robot()))
}

/// Reads a body (a robot file, an edit, a program) of at most
/// [`MAX_ROBOT_FILE`] bytes as UTF-8, within
/// [`BODY_TIMEOUT`]; a larger `Content-Length` is refused before a byte is
/// read.
async fn body_text(body: Body) -> Result<String, ApiError> {
    let too_large = ApiError::TooLarge {
        limit: MAX_ROBOT_FILE,
    };
    if axum::body::HttpBody::size_hint(&body).lower() > MAX_ROBOT_FILE as u64 {
        return Err(too_large);
    }
    let bytes: Bytes =
        tokio::time::timeout(BODY_TIMEOUT, axum::body::to_bytes(body, MAX_ROBOT_FILE))
            .await
            .map_err(|_| ApiError::Timeout {
                seconds: BODY_TIMEOUT.as_secs(),
            })?
            .map_err(|_| too_large)?;
    String::from_utf8(bytes.to_vec())
        .map_err(|_| ApiError::BadRequest("the body is not UTF-8 text".to_owned()))
}

/// Builds a robot off the async threads (a robot's seed table and `φ_m`
/// take milliseconds) and makes it the server's.
async fn replace(
    ex: &Arc<Explorer>,
    build: impl FnOnce() -> Result<Robot, ApiError> + Send + 'static,
) -> Result<Json<RobotInfo>, ApiError> {
    let robot = ex.change(build).await??;
    let info = RobotInfo::of(&robot);
    ex.set_robot(robot);
    Ok(Json(info))
}

/// `POST /api/robot`: a robot file replaces the robot; on an error the
/// robot is kept and the answer (422) is the file's own error.
pub async fn robot_replace(State(ex): Shared, body: Body) -> Result<Json<RobotInfo>, ApiError> {
    let text = body_text(body).await?;
    replace(&ex, move || Robot::from_text(&text)).await
}

/// `POST /api/robot/edit`: one value of the description changed.
pub async fn robot_edit(State(ex): Shared, body: Body) -> Result<Json<RobotInfo>, ApiError> {
    let text = body_text(body).await?;
    let edit: Edit = serde_json::from_str(&text)
        .map_err(|e| ApiError::BadRequest(format!("bad JSON for an edit: {e}")))?;
    let current = ex.robot();
    replace(&ex, move || current.edited(&edit)).await
}

/// `POST /api/robot/preset?name=`: a built-in robot replaces the robot.
pub async fn robot_preset(
    State(ex): Shared,
    RawQuery(q): RawQuery,
) -> Result<Json<RobotInfo>, ApiError> {
    let p = params(q)?;
    let name = p
        .text("name")
        .ok_or(ApiError::Missing { name: "name" })?
        .to_owned();
    replace(&ex, move || Robot::preset(&name)).await
}

/// One built-in robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetInfo {
    /// Its name.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
}

/// `GET /api/presets`.
pub async fn preset_list() -> Json<Vec<PresetInfo>> {
    Json(
        presets::names()
            .map(|name| PresetInfo {
                name,
                description: presets::description(name).unwrap_or(""),
            })
            .collect(),
    )
}

/// Any other path under `/api`, or any other page.
pub async fn not_found(uri: axum::http::Uri) -> ApiError {
    ApiError::NotFound(crate::params::clip(uri.path()))
}

/// A known endpoint asked with another method (`DELETE /api/ik`).
pub async fn method_not_allowed(method: axum::http::Method, uri: axum::http::Uri) -> ApiError {
    ApiError::MethodNotAllowed {
        method: method.to_string(),
        path: crate::params::clip(uri.path()),
    }
}
