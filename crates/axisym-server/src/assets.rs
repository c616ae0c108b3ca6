//! The page: its HTML, scripts (`explorer.js`, the controls, importing
//! `state.js`, `api.js`, `view.js` the 3D view, `plots.js` the map and
//! the sweep, `program.js` the G-code program) and style, and three.js (vendored, MIT, with its licence), all
//! inside the binary.

use axum::http::header;
use axum::response::{IntoResponse, Response};

/// One embedded file.
struct Asset {
    path: &'static str,
    content_type: &'static str,
    body: &'static str,
}

const ASSETS: [Asset; 10] = [
    Asset {
        path: "/",
        content_type: "text/html; charset=utf-8",
        body: include_str!("../static/index.html"),
    },
    Asset {
        path: "/explorer.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/explorer.js"),
    },
    Asset {
        path: "/state.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/state.js"),
    },
    Asset {
        path: "/api.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/api.js"),
    },
    Asset {
        path: "/view.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/view.js"),
    },
    Asset {
        path: "/plots.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/plots.js"),
    },
    Asset {
        path: "/program.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/program.js"),
    },
    Asset {
        path: "/explorer.css",
        content_type: "text/css; charset=utf-8",
        body: include_str!("../static/explorer.css"),
    },
    Asset {
        path: "/vendor/three.module.min.js",
        content_type: "text/javascript; charset=utf-8",
        body: include_str!("../static/vendor/three.module.min.js"),
    },
    Asset {
        path: "/vendor/three-LICENSE",
        content_type: "text/plain; charset=utf-8",
        body: include_str!("../static/vendor/three-LICENSE"),
    },
];

/// The paths of the embedded files.
pub fn paths() -> impl Iterator<Item = &'static str> {
    ASSETS.iter().map(|a| a.path)
}

/// The embedded file at `path`, if any.
pub fn response(path: &str) -> Option<Response> {
    ASSETS.iter().find(|a| a.path == path).map(|a| {
        (
            [
                (header::CONTENT_TYPE, a.content_type),
                (header::CACHE_CONTROL, "no-cache"),
            ],
            a.body,
        )
            .into_response()
    })
}
