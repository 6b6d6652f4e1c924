//! `stablegrasp serve`: the browser explorer (issue 11). A local web server serving one page
//! (its HTML, JavaScript and CSS are built into the binary from `web/`, so it works offline)
//! and the JSON and SVG API of [`api`], which answers each request with the CLI's own report
//! and figure code.
//!
//! The server is axum on a tokio runtime; every computation runs on tokio's blocking pool
//! (`spawn_blocking`), so that a long map never holds up the requests behind it.

pub mod api;

use std::net::{IpAddr, Ipv4Addr, SocketAddr};

use axum::Router;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;

use api::{Reply, answer};

/// The address the server binds by default: the loopback interface only, so that nothing
/// outside this machine can reach it unless `--host` says otherwise.
pub const DEFAULT_HOST: IpAddr = IpAddr::V4(Ipv4Addr::LOCALHOST);

/// The port the server listens on by default.
pub const DEFAULT_PORT: u16 = 8731;

/// The page (`web/index.html`).
const INDEX_HTML: &str = include_str!("../../web/index.html");
/// The page's script (`web/app.js`).
const APP_JS: &str = include_str!("../../web/app.js");
/// The page's style sheet (`web/style.css`).
const STYLE_CSS: &str = include_str!("../../web/style.css");

/// The server's routes: the page and its assets, and `/api/...` answered by [`api::answer`].
pub fn router() -> Router {
    Router::new()
        .route("/", get(|| asset("text/html; charset=utf-8", INDEX_HTML)))
        .route(
            "/index.html",
            get(|| asset("text/html; charset=utf-8", INDEX_HTML)),
        )
        .route(
            "/app.js",
            get(|| asset("text/javascript; charset=utf-8", APP_JS)),
        )
        .route(
            "/style.css",
            get(|| asset("text/css; charset=utf-8", STYLE_CSS)),
        )
        .route("/api/{*endpoint}", get(api_request))
}

async fn asset(content_type: &'static str, text: &'static str) -> Response {
    ([(header::CONTENT_TYPE, content_type)], text).into_response()
}

/// One API request, computed on the blocking pool.
async fn api_request(
    Path(endpoint): Path<String>,
    query: std::result::Result<Query<Vec<(String, String)>>, QueryRejection>,
) -> Response {
    let reply = match query {
        Ok(Query(pairs)) => tokio::task::spawn_blocking(move || answer(&endpoint, &pairs))
            .await
            .unwrap_or_else(|e| Reply::error(500, &format!("the computation failed: {e}"))),
        Err(e) => Reply::error(400, &format!("malformed query: {e}")),
    };
    let status = StatusCode::from_u16(reply.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
    (
        status,
        [
            (header::CONTENT_TYPE, reply.content_type),
            (header::CACHE_CONTROL, "no-store"),
        ],
        reply.body,
    )
        .into_response()
}

/// Listen on `host:port` (port 0: any free port) and serve until the process ends. `ready` is
/// called with the page's URL once the socket is bound (the CLI prints it and may open a
/// browser).
pub fn run(host: IpAddr, port: u16, ready: impl FnOnce(&str)) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(SocketAddr::new(host, port)).await?;
        ready(&url(listener.local_addr()?));
        axum::serve(listener, router()).await
    })
}

/// The page's URL for a bound address (IPv6 in brackets).
pub fn url(addr: SocketAddr) -> String {
    format!("http://{addr}/")
}
