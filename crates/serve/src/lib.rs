//! The web explorer (`bicycle serve`): one process serving a page and a JSON API over the `bicycle`
//! library, on 127.0.0.1 unless told otherwise. Every script, style and font is in the binary; the
//! plots are the library's own charts (SVG, and PNG through the bundled font), so the page draws
//! what `bicycle eig --plot` draws.
//!
//! Bounded: a request body is at most [`MAX_BODY`] (an upload at most 1 MiB, never written to
//! disk), a sweep at most [`view::MAX_SPEEDS`] speeds, and at most [`MAX_WORKING`] requests compute
//! at once (the others wait up to [`QUEUE_WAIT`], then get 503), each on the blocking pool.

pub mod plot;
pub mod side;
pub mod view;

use axum::body::Body;
use axum::extract::{DefaultBodyLimit, Path, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use bicycle::chart::ImageFormat;
use bicycle::report::Format;
use serde::Serialize;
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;
use tokio::sync::Semaphore;
use view::{Refusal, Request};

/// The largest request body: two 1 MiB uploads and the rest of the request.
pub const MAX_BODY: usize = 2 * view::MAX_UPLOAD + 64 * 1024;
/// Requests computing at once.
pub const MAX_WORKING: usize = 8;
/// How long a request waits for its turn before it is refused.
pub const QUEUE_WAIT: Duration = Duration::from_secs(10);

const INDEX: &str = include_str!("../assets/index.html");
const SCRIPT: &str = include_str!("../assets/app.js");
const STYLE: &str = include_str!("../assets/app.css");

/// The explorer's routes.
pub fn router() -> Router {
    let working = Arc::new(Semaphore::new(MAX_WORKING));
    Router::new()
        .route("/", get(|| async { page(INDEX, "text/html; charset=utf-8") }))
        .route("/app.js", get(|| async { page(SCRIPT, "text/javascript; charset=utf-8") }))
        .route("/app.css", get(|| async { page(STYLE, "text/css; charset=utf-8") }))
        .route("/api/catalogue", get(|| async { Json(catalogue()) }))
        .route("/api/view", post(view_handler))
        .route("/api/plot/{file}", post(plot_handler))
        .route("/api/set.toml", post(toml_handler))
        .layer(DefaultBodyLimit::max(MAX_BODY))
        .with_state(working)
}

fn page(text: &'static str, kind: &'static str) -> Response {
    ([(header::CONTENT_TYPE, kind), (header::CACHE_CONTROL, "no-cache")], text).into_response()
}

/// Serves the explorer on `addr` until the process ends, printing where.
pub fn run(addr: SocketAddr) -> std::io::Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread().enable_all().build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind(addr).await?;
        println!("bicycle explorer: http://{}/", listener.local_addr()?);
        axum::serve(listener, router()).await
    })
}

/// The models, sets, bicycles and riders the page offers.
#[derive(Serialize)]
struct Catalogue {
    models: Vec<ModelEntry>,
    sets: Vec<&'static str>,
    bicycles: Vec<&'static str>,
    riders: Vec<&'static str>,
    tyres: Vec<&'static str>,
}

#[derive(Serialize)]
struct ModelEntry {
    name: &'static str,
    doc: &'static str,
    /// Whether it rolls on tyres that slip (the page then offers a tyre).
    tyres: bool,
}

fn catalogue() -> Catalogue {
    Catalogue {
        models: bicycle::models::catalogue()
            .iter()
            .map(|m| ModelEntry {
                name: m.info().name,
                doc: m.info().doc,
                tyres: bicycle::components::contact(m.info()).is_some(),
            })
            .collect(),
        sets: bicycle::params::BUILTIN_NAMES.to_vec(),
        bicycles: bicycle::rider::BUILTIN_BICYCLES.to_vec(),
        riders: bicycle::rider::BUILTIN_RIDERS.to_vec(),
        tyres: bicycle::tyre::BUILTIN_TYRES.to_vec(),
    }
}

/// Runs `work` on the blocking pool once a place among [`MAX_WORKING`] is free.
async fn compute<T: Send + 'static>(
    working: Arc<Semaphore>,
    work: impl FnOnce() -> Result<T, Refusal> + Send + 'static,
) -> Result<T, Response> {
    let busy = || {
        (StatusCode::SERVICE_UNAVAILABLE, Json(refusal("server", "the server is busy: try again")))
            .into_response()
    };
    let permit = tokio::time::timeout(QUEUE_WAIT, working.acquire_owned())
        .await
        .map_err(|_| busy())?
        .map_err(|_| busy())?;
    let outcome = tokio::task::spawn_blocking(move || {
        let _permit = permit;
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(work))
    })
    .await;
    match outcome {
        Ok(Ok(Ok(value))) => Ok(value),
        Ok(Ok(Err(refused))) => Err((StatusCode::BAD_REQUEST, Json(refused)).into_response()),
        _ => Err((
            StatusCode::INTERNAL_SERVER_ERROR,
            Json(refusal("server", "internal error (a bug, please report it)")),
        )
            .into_response()),
    }
}

fn refusal(field: &str, error: &str) -> Refusal {
    Refusal { field: field.into(), error: error.into() }
}

/// A request body that is not a request: its sentence.
fn unreadable(e: axum::extract::rejection::JsonRejection) -> Response {
    // Its own status: 413 for a body over the limit, 400 or 415 for one that is not a request.
    let sentence = format!("the request is not one the explorer reads: {}", e.body_text());
    (e.status(), Json(refusal("request", &sentence))).into_response()
}

async fn view_handler(
    State(working): State<Arc<Semaphore>>,
    request: Result<Json<Request>, axum::extract::rejection::JsonRejection>,
) -> Response {
    let Json(request) = match request {
        Ok(r) => r,
        Err(e) => return unreadable(e),
    };
    let started = std::time::Instant::now();
    match compute(working, move || view::view(&request)).await {
        Ok(v) => {
            // How long the view took to make (waiting for a turn included), for the page to report.
            let timing = format!("view;dur={:.1}", 1e3 * started.elapsed().as_secs_f64());
            let mut response = Json(v).into_response();
            if let Ok(value) = HeaderValue::from_str(&timing) {
                response.headers_mut().insert("server-timing", value);
            }
            response
        }
        Err(response) => response,
    }
}

/// `POST /api/plot/eig.svg`: a plot ([`plot::PLOTS`]) as `.svg` or `.png`, or its numbers (or the
/// critical speeds', `critical`) as `.csv` or `.json`, as a file.
async fn plot_handler(
    State(working): State<Arc<Semaphore>>,
    Path(file): Path<String>,
    request: Result<Json<Request>, axum::extract::rejection::JsonRejection>,
) -> Response {
    let Json(request) = match request {
        Ok(r) => r,
        Err(e) => return unreadable(e),
    };
    let (kind, extension) = file.rsplit_once('.').unwrap_or((file.as_str(), ""));
    let (kind, name) = (kind.to_string(), file.clone());
    let (bytes, mime) = match extension {
        "svg" | "png" => {
            let format = if extension == "svg" { ImageFormat::Svg } else { ImageFormat::Png };
            let mime = if extension == "svg" { "image/svg+xml" } else { "image/png" };
            (compute(working, move || view::image(&request, &kind, format)).await, mime)
        }
        "csv" | "json" => {
            let (format, mime) = match extension {
                "csv" => (Format::Csv, "text/csv; charset=utf-8"),
                _ => (Format::Json, "application/json"),
            };
            let text = compute(working, move || view::data(&request, &kind, format)).await;
            (text.map(String::into_bytes), mime)
        }
        _ => {
            let sentence = "a plot is a .svg or a .png, its numbers a .csv or a .json";
            return (StatusCode::BAD_REQUEST, Json(refusal("plot", sentence))).into_response();
        }
    };
    match bytes {
        Ok(bytes) => download(bytes, mime, &name),
        Err(response) => response,
    }
}

/// `POST /api/set.toml`: the edited parameter set as Moore-form TOML.
async fn toml_handler(
    State(working): State<Arc<Semaphore>>,
    request: Result<Json<Request>, axum::extract::rejection::JsonRejection>,
) -> Response {
    let Json(request) = match request {
        Ok(r) => r,
        Err(e) => return unreadable(e),
    };
    match compute(working, move || view::toml(&request)).await {
        Ok(text) => download(text.into_bytes(), "application/toml", "parameters.toml"),
        Err(response) => response,
    }
}

fn download(bytes: Vec<u8>, kind: &'static str, name: &str) -> Response {
    let disposition = HeaderValue::from_str(&format!("attachment; filename=\"{name}\""))
        .unwrap_or(HeaderValue::from_static("attachment"));
    Response::builder()
        .header(header::CONTENT_TYPE, kind)
        .header(header::CONTENT_DISPOSITION, disposition)
        .body(Body::from(bytes))
        .unwrap_or_else(|_| StatusCode::INTERNAL_SERVER_ERROR.into_response())
}
