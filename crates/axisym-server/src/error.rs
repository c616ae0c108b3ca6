//! Why a request was refused: [`ApiError`], answered as a 4xx (or 503)
//! JSON body `{"error": message, "status": keyword}`.

use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use axum::Json;

/// A refused request. The messages are the command line's where the command
/// line has the same case (a robot file's errors, an unknown preset, a
/// resolution out of range).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ApiError {
    /// A required query parameter is absent.
    #[error("missing parameter `{name}`")]
    Missing {
        /// The parameter.
        name: &'static str,
    },
    /// A parameter is not a number, not finite, or out of its range.
    #[error("parameter `{name}`: {message}")]
    BadParameter {
        /// The parameter.
        name: String,
        /// What is wrong with it.
        message: String,
    },
    /// The query string or the body cannot be read.
    #[error("{0}")]
    BadRequest(String),
    /// The robot file (or an edit of it) was rejected; the robot is kept.
    #[error("{0}")]
    RobotFile(String),
    /// A G-code program the reader refuses (naming its line), or that the
    /// robot cannot run (saying where), or too long an answer.
    #[error("{0}")]
    Program(String),
    /// No such preset.
    #[error("unknown preset `{name}`; the presets are: {presets}")]
    UnknownPreset {
        /// The name asked for.
        name: String,
        /// The presets, comma-separated.
        presets: String,
    },
    /// No such page or endpoint.
    #[error("no such endpoint: {0}")]
    NotFound(String),
    /// The endpoint exists, not with this method.
    #[error("{method} is not an operation of {path}")]
    MethodNotAllowed {
        /// The request's method.
        method: String,
        /// The request's path.
        path: String,
    },
    /// The body is larger than allowed.
    #[error("the body is larger than {limit} bytes")]
    TooLarge {
        /// The most bytes accepted.
        limit: usize,
    },
    /// Too many heavy requests at once, or one took longer than allowed.
    #[error("{0}")]
    Busy(String),
    /// A foreign host name, a request from another site, or a wrong token.
    #[error("{0}")]
    Forbidden(String),
    /// The token is required and the request has none.
    #[error("{0}")]
    Unauthorized(String),
    /// A request that may change something, with a content type that a
    /// form or a cross-site request could send.
    #[error("the content type `{0}` is not accepted: send application/json or application/toml")]
    UnsupportedMediaType(String),
    /// The body did not arrive within its time.
    #[error("the body did not arrive within {seconds} s")]
    Timeout {
        /// The time allowed (s).
        seconds: u64,
    },
}

impl ApiError {
    /// The HTTP status of the answer.
    pub fn http_status(&self) -> StatusCode {
        match self {
            ApiError::Missing { .. } | ApiError::BadParameter { .. } | ApiError::BadRequest(_) => {
                StatusCode::BAD_REQUEST
            }
            ApiError::RobotFile(_) | ApiError::Program(_) => StatusCode::UNPROCESSABLE_ENTITY,
            ApiError::UnknownPreset { .. } | ApiError::NotFound(_) => StatusCode::NOT_FOUND,
            ApiError::MethodNotAllowed { .. } => StatusCode::METHOD_NOT_ALLOWED,
            ApiError::TooLarge { .. } => StatusCode::PAYLOAD_TOO_LARGE,
            ApiError::Busy(_) => StatusCode::SERVICE_UNAVAILABLE,
            ApiError::Forbidden(_) => StatusCode::FORBIDDEN,
            ApiError::Unauthorized(_) => StatusCode::UNAUTHORIZED,
            ApiError::UnsupportedMediaType(_) => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            ApiError::Timeout { .. } => StatusCode::REQUEST_TIMEOUT,
        }
    }

    /// The status keyword of the body: `invalid`, `busy`, or `forbidden`
    /// (a foreign host or site, a missing or wrong token).
    pub fn keyword(&self) -> &'static str {
        match self {
            ApiError::Busy(_) => "busy",
            ApiError::Forbidden(_) | ApiError::Unauthorized(_) => "forbidden",
            _ => "invalid",
        }
    }

    /// A bad parameter.
    pub fn parameter(name: &str, message: impl Into<String>) -> Self {
        ApiError::BadParameter {
            name: name.to_owned(),
            message: message.into(),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = serde_json::json!({ "error": self.to_string(), "status": self.keyword() });
        (self.http_status(), Json(body)).into_response()
    }
}
