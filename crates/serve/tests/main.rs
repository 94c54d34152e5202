//! The explorer's HTTP API on a real server on 127.0.0.1 (an ephemeral port), through a small
//! HTTP/1.1 client: pages, views, edits, uploads, downloads, refusals with the command line's
//! sentences, and a bounded flood that leaves the server answering and its memory flat.

use serde_json::{json, Value};
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::sync::OnceLock;

/// One server for the whole test binary, on a port of its own.
fn server() -> SocketAddr {
    static ADDR: OnceLock<SocketAddr> = OnceLock::new();
    *ADDR.get_or_init(|| {
        let (send, receive) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let runtime = tokio::runtime::Runtime::new().expect("a runtime");
            runtime.block_on(async move {
                let listener = tokio::net::TcpListener::bind("127.0.0.1:0").await.expect("a port");
                send.send(listener.local_addr().expect("its address")).expect("the test waits");
                axum::serve(listener, bicycle_serve::router()).await.expect("serving");
            });
        });
        receive.recv().expect("the server starts")
    })
}

/// `(status, content type, body)` of one request.
fn http(method: &str, path: &str, body: Option<&[u8]>) -> (u16, String, Vec<u8>) {
    let mut stream = TcpStream::connect(server()).expect("the server accepts");
    let body = body.unwrap_or_default();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).unwrap();
    stream.write_all(body).unwrap();
    let mut raw = Vec::new();
    stream.read_to_end(&mut raw).unwrap();
    let split = raw.windows(4).position(|w| w == b"\r\n\r\n").expect("a head");
    let head = String::from_utf8_lossy(&raw[..split]).to_string();
    let status = head.split(' ').nth(1).and_then(|s| s.parse().ok()).expect("a status");
    let kind = head
        .lines()
        .find_map(|l| l.to_ascii_lowercase().strip_prefix("content-type: ").map(str::to_string))
        .unwrap_or_default();
    (status, kind, raw[split + 4..].to_vec())
}

fn view(request: Value) -> (u16, Value) {
    let (status, _, body) = http("POST", "/api/view", Some(request.to_string().as_bytes()));
    (status, serde_json::from_slice(&body).expect("JSON"))
}

fn data(name: &str) -> String {
    std::fs::read_to_string(format!("{}/../bicycle/data/{name}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

#[test]
fn the_page_and_its_scripts_are_served_from_the_binary() {
    let (status, kind, body) = http("GET", "/", None);
    assert_eq!((status, kind.as_str()), (200, "text/html; charset=utf-8"));
    assert!(String::from_utf8(body).unwrap().contains("<script src=\"/app.js\">"));
    let (status, kind, _) = http("GET", "/app.js", None);
    assert_eq!((status, kind.starts_with("text/javascript")), (200, true));
    let (_, _, body) = http("GET", "/api/catalogue", None);
    let catalogue: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!(catalogue["bicycles"].as_array().unwrap().len(), 13);
    assert!(catalogue["models"].as_array().unwrap().iter().any(|m| m["name"] == "gyro+lean"));
}

/// The default view is the benchmark bicycle: its weave speed the command line's, every plot drawn.
#[test]
fn the_default_view_is_the_benchmark_bicycle() {
    let (status, v) = view(json!({}));
    assert_eq!(status, 200, "{v}");
    let weave = v["critical"]["weave"].as_f64().unwrap();
    assert!((weave - 4.292382536341).abs() < 1e-9, "{weave}");
    for plot in bicycle_serve::plot::PLOTS {
        let drawn = v["plots"].get(plot).and_then(Value::as_str);
        if bicycle_serve::plot::DEFERRED.contains(&plot) {
            assert!(drawn.is_none(), "{plot} is asked for on its own");
        } else if bicycle_serve::plot::TYRE_PLOTS.contains(&plot) {
            assert!(drawn.is_none(), "{plot} is for a model on tyres");
        } else {
            assert!(drawn.unwrap().starts_with("<svg"), "{plot}");
        }
    }
    assert_eq!(v["inputs"], json!(["T4", "T7"]));
    let cli = bicycle::commands::control(
        &bicycle::System::new("whipple", "benchmark", &[]).unwrap(),
        &bicycle::control::Options::default(),
        &bicycle::commands::At::Speed(5.0),
    )
    .unwrap();
    assert_eq!(v["control"]["hqm_peak"].as_f64(), cli.points[0].hqm_peak);
    assert_eq!(v["eigenvalues"].as_array().unwrap().len(), 201);
    let rf = v["parameters"].as_array().unwrap().iter().find(|p| p["name"] == "rf").unwrap().clone();
    assert_eq!(rf["value"], 0.35);
    assert_eq!(rf["unit"], "m");
}

/// An edit changes the answer; a bad one gets the command line's sentence, beside its field.
#[test]
fn edits_and_their_refusals() {
    let (_, v) = view(json!({"set": {"rf": 0.4}}));
    let edited = v["critical"]["weave"].as_f64().unwrap();
    assert!((edited - 4.2923825).abs() > 0.1, "{edited}");
    let (status, v) = view(json!({"set": {"rf": -1.0}}));
    assert_eq!(status, 400);
    let cli = bicycle::System::new("whipple", "benchmark", &[("rf".into(), -1.0)]).unwrap_err().to_string();
    assert_eq!(v["error"], cli.as_str());
    assert_eq!(v["field"], "set.rf");
    // A name of a file on the server is not a parameter set here.
    let (status, v) = view(json!({"params": "/etc/passwd"}));
    assert_eq!((status, v["field"].as_str()), (400, Some("params")));
    assert!(v["error"].as_str().unwrap().contains("is not a built-in set"), "{v}");
    let (status, v) = view(json!({"speeds": [0, 10, 1_000_000]}));
    assert_eq!((status, v["field"].as_str()), (400, Some("speeds")));
    let (status, _, body) = http("POST", "/api/view", Some(b"{not json"));
    assert_eq!(status, 400, "{}", String::from_utf8_lossy(&body));
}

/// A model on tyres stands on its own tyre, or the one asked for; a model on knife edges takes none.
#[test]
fn a_model_on_tyres_takes_a_tyre() {
    let critical = |request: Value| {
        let (status, v) = view(request);
        assert_eq!(status, 200, "{v}");
        v["critical"]["capsize"].as_f64().unwrap()
    };
    let cli = |params: &str| {
        let system = bicycle::System::new("whipple+tyres", params, &[]).unwrap();
        bicycle::modes::critical_speeds(&system, 10.0).unwrap().capsize.unwrap()
    };
    let own = critical(json!({"model": "whipple+tyres", "params": "benchmark"}));
    assert_eq!(own, cli("benchmark+schwalbe-400kpa"));
    let soft = critical(json!({"model": "whipple+tyres", "params": "benchmark", "tyre": "schwalbe-300kpa"}));
    assert_eq!(soft, cli("benchmark+schwalbe-300kpa"));
    // The knife edge beside, drawn and downloaded as the command line's; not for a knife edge.
    let (_, v) = view(json!({"model": "whipple+tyres"}));
    assert!(v["plots"]["knife"].as_str().unwrap().contains("knife edge (whipple)"));
    let request = json!({"model": "whipple+tyres", "speeds": [0, 10, 21]}).to_string();
    let (status, _, body) = http("POST", "/api/plot/knife.csv", Some(request.as_bytes()));
    let system = bicycle::System::new("whipple", "benchmark", &[]).unwrap();
    let speeds: Vec<f64> = (0..21).map(|k| k as f64 * 0.5).collect();
    let report =
        bicycle::commands::eig(&system, &speeds, &Default::default(), None, &bicycle::progress::Silent)
            .unwrap();
    let cli = bicycle::report::render(&report, bicycle::report::Format::Csv).unwrap();
    assert_eq!((status, String::from_utf8(body).unwrap()), (200, cli));
    let (status, _, body) = http("POST", "/api/plot/knife.svg", Some(json!({}).to_string().as_bytes()));
    assert_eq!(status, 400, "{}", String::from_utf8_lossy(&body));
    let (status, v) = view(json!({"model": "whipple", "tyre": "schwalbe-300kpa"}));
    assert_eq!((status, v["field"].as_str()), (400, Some("tyre")), "{v}");
    let (status, v) = view(json!({"model": "whipple+tyres", "tyre": "slick"}));
    assert_eq!((status, v["field"].as_str()), (400, Some("tyre")), "{v}");
    assert!(v["error"].as_str().unwrap().contains("schwalbe-400kpa"), "{v}");
}

/// In benchmark form the bicycle is listed and edited as BicycleParameters' app shows it: the steer
/// axis tilt at full precision, an edit of the trail the command line's `with_values` of it.
#[test]
fn the_benchmark_form_lists_and_edits_benchmark_quantities() {
    let (status, v) = view(json!({"form": "benchmark", "set": {"c": 0.09}}));
    assert_eq!(status, 200, "{v}");
    let names: Vec<&str> =
        v["parameters"].as_array().unwrap().iter().map(|p| p["name"].as_str().unwrap()).collect();
    assert_eq!(names[..4], ["w", "c", "lam", "g"]);
    let lam = v["parameters"][2]["value"].as_f64().unwrap();
    assert!((lam - std::f64::consts::PI / 10.0).abs() < 1e-15, "{lam}");
    let expected = bicycle::System::new("whipple", "benchmark", &[])
        .unwrap()
        .with_values(&[("c".into(), 0.09)])
        .unwrap();
    let weave = bicycle::modes::critical_speeds(&expected, 10.0).unwrap().weave.unwrap();
    assert_eq!(v["critical"]["weave"].as_f64().unwrap(), weave);
    // A measured bicycle's benchmark values with their deviations, as BicycleParameters gives them.
    let (_, v) = view(json!({"form": "benchmark", "params": "rigid"}));
    let trail = v["parameters"].as_array().unwrap().iter().find(|p| p["name"] == "c").unwrap().clone();
    let rigid = bicycle::params::BicycleGeometry::builtin("rigid").unwrap();
    let measured = &rigid.measured.as_ref().unwrap().values;
    let c = &measured.iter().find(|(n, _)| *n == "c").unwrap().1;
    assert!((trail["std"].as_f64().unwrap() / c.std_dev() - 1.0).abs() < 1e-9, "{trail}");
}

/// A raw measurement file uploads (its uncertainties shown), and a rider sits on it; a file too
/// large is refused, and a body larger than the limit too.
#[test]
fn uploads_are_read_from_the_request_alone() {
    let raw = data("bicycles/RigidMeasured.txt");
    let (status, v) = view(json!({"bicycle_file": {"name": "RigidMeasured.txt", "text": raw}}));
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["set"], "Rigid");
    assert!(v["critical"]["std"]["weave"].as_f64().unwrap() > 0.0);
    let (status, v) =
        view(json!({"bicycle_file": {"name": "RigidMeasured.txt", "text": raw}, "rider": "jason"}));
    assert_eq!(status, 200, "{v}");
    assert_eq!(v["set"], "Rigid+jason");
    let rider = data("riders/JasonYeadonMeas.txt");
    let (status, v) = view(json!({"params": "fisher", "rider_file": {"name": "me.txt", "text": rider}}));
    assert_eq!(status, 200, "{v}");
    let (status, v) = view(json!({"bicycle_file": {"name": "big.txt", "text": "x".repeat((1 << 20) + 1)}}));
    assert_eq!((status, v["field"].as_str()), (400, Some("bicycle_file")));
    let huge = json!({"bicycle_file": {"name": "a.txt", "text": "x".repeat(3 << 20)}}).to_string();
    let (status, _, _) = http("POST", "/api/view", Some(huge.as_bytes()));
    assert_eq!(status, 413);
    let (status, v) = view(json!({"bicycle_file": {"name": "bad.txt", "text": "IBxx = two"}}));
    assert_eq!((status, v["field"].as_str()), (400, Some("bicycle_file")), "{v}");
}

/// Every plot downloads as SVG and PNG, and the edited set as TOML that loads back to the same values.
#[test]
fn plots_and_the_set_download() {
    let request = json!({"set": {"d1": 0.95}}).to_string();
    for plot in
        bicycle_serve::plot::PLOTS.into_iter().filter(|p| !bicycle_serve::plot::TYRE_PLOTS.contains(p))
    {
        let (status, kind, body) = http("POST", &format!("/api/plot/{plot}.png"), Some(request.as_bytes()));
        assert_eq!((status, kind.as_str()), (200, "image/png"), "{plot}");
        assert_eq!(&body[..4], b"\x89PNG");
        let (status, _, body) = http("POST", &format!("/api/plot/{plot}.svg"), Some(request.as_bytes()));
        assert_eq!(status, 200);
        assert!(body.starts_with(b"<svg"));
    }
    let (status, _, body) = http("POST", "/api/set.toml", Some(request.as_bytes()));
    assert_eq!(status, 200);
    let text = String::from_utf8(body).unwrap();
    let set = bicycle::params::ParameterSet::from_toml(&text, "downloaded.toml").unwrap();
    let system = bicycle::System::from_set("whipple", set, &[]).unwrap();
    let edited = bicycle::System::new("whipple", "benchmark", &[("d1".into(), 0.95)]).unwrap();
    assert_eq!(system.p(), edited.p());
    let (status, _, _) = http("POST", "/api/plot/eig.gif", Some(request.as_bytes()));
    assert_eq!(status, 400);
}

/// Every plot's numbers (and the critical speeds') download as CSV and JSON, the command line's
/// own output for the same request.
#[test]
fn every_plot_downloads_its_numbers() {
    let request = json!({"speeds": [0, 10, 21], "speed": 4.5}).to_string();
    for kind in bicycle_serve::plot::DATA.into_iter().filter(|p| !bicycle_serve::plot::TYRE_PLOTS.contains(p))
    {
        let (status, mime, body) = http("POST", &format!("/api/plot/{kind}.csv"), Some(request.as_bytes()));
        assert_eq!((status, mime.as_str()), (200, "text/csv; charset=utf-8"), "{kind}");
        let csv = String::from_utf8(body).unwrap();
        assert!(csv.lines().count() > 1, "{kind}: {csv}");
        let (status, mime, body) = http("POST", &format!("/api/plot/{kind}.json"), Some(request.as_bytes()));
        assert_eq!((status, mime.as_str()), (200, "application/json"), "{kind}");
        serde_json::from_slice::<Value>(&body).unwrap_or_else(|e| panic!("{kind}: {e}"));
    }
    let system = bicycle::System::new("whipple", "benchmark", &[]).unwrap();
    let speeds = bicycle::modes::linspace(0.0, 10.0, 21);
    let vectors = bicycle::commands::VectorRequest { vectors: false, phase: None };
    let eig = bicycle::commands::eig(&system, &speeds, &vectors, None, &bicycle::progress::Silent).unwrap();
    let expected = bicycle::report::render(&eig, bicycle::report::Format::Csv).unwrap();
    let (_, _, body) = http("POST", "/api/plot/eig.csv", Some(request.as_bytes()));
    assert_eq!(String::from_utf8(body).unwrap(), expected);
    // The side view's bodies: the benchmark bicycle's rear frame where Meijaard et al. put it.
    let (_, _, body) = http("POST", "/api/plot/side.json", Some(request.as_bytes()));
    let bodies: Value = serde_json::from_slice(&body).unwrap();
    let rear = bodies.as_array().unwrap().iter().find(|b| b["body"] == "rear frame").unwrap().clone();
    assert!((rear["x [m]"].as_f64().unwrap() - 0.3).abs() < 1e-12, "{rear}");
    assert_eq!(rear["mass [kg]"].as_f64(), Some(85.0));
    let (status, _, _) = http("POST", "/api/plot/nothing.csv", Some(request.as_bytes()));
    assert_eq!(status, 400);
}

/// The response is the one asked for, to the input asked for; the rider in the loop is shown where
/// the rules give a controller and its absence said where they do not.
#[test]
fn responses_and_the_rider_in_the_loop() {
    let (status, v) = view(json!({"response": "frequency", "input": "T7"}));
    assert_eq!(status, 200, "{v}");
    assert!(v["plots"]["response"].as_str().unwrap().contains("frequency"));
    let (status, v) = view(json!({"response": "step", "input": "nope"}));
    assert_eq!((status, v["field"].as_str()), (400, Some("input")), "{v}");
    let (status, v) = view(json!({"response": "ramp"}));
    assert_eq!((status, v["field"].as_str()), (400, Some("response")), "{v}");
    let (status, v) = view(json!({"control_input": "knee"}));
    assert_eq!((status, v["field"].as_str()), (400, Some("control_input")), "{v}");
    // The de Lorenzo rider: no kPhiDot gives the roll-rate loop its peak (the command line's words).
    let (status, v) = view(json!({"model": "flexible_rider", "params": "delorenzo"}));
    assert_eq!(status, 200, "{v}");
    assert!(v["control"].is_null());
    assert!(v["control_failure"].as_str().unwrap().contains("no controller at 5 m/s"), "{v}");
    for kind in bicycle_serve::plot::CONTROL_PLOTS {
        assert!(v["plots"].get(kind).is_none(), "{kind}");
    }
    // Nor at any speed of the sweep: the metric against speed is refused, not drawn empty.
    let request = json!({"model": "flexible_rider", "params": "delorenzo"}).to_string();
    let (status, _, body) = http("POST", "/api/plot/hqm.svg", Some(request.as_bytes()));
    let refusal: Value = serde_json::from_slice(&body).unwrap();
    assert_eq!((status, refusal["field"].as_str()), (400, Some("control")), "{refusal}");
    let (status, v) = view(json!({"control_input": "roll", "control_rule": "pole-placement"}));
    assert_eq!(status, 200, "{v}");
    assert!(v["control"]["gains"]["kDelta"].is_number());
}

/// The side view's toggles: without mass centres no markers, without ellipses no ellipses; the
/// eigenvalue plot without its stable band.
#[test]
fn the_toggles_take_things_off_the_plots() {
    let (_, all) = view(json!({}));
    let (_, bare) = view(json!({"centres": false, "ellipses": false, "stable_band": false}));
    let side = |v: &Value| v["plots"]["side"].as_str().unwrap().to_string();
    assert!(side(&all).contains("rear frame (85 kg)"));
    assert!(!side(&bare).contains("rear frame (85 kg)"));
    assert!(side(&bare).len() < side(&all).len());
    let eig = |v: &Value| v["plots"]["eig"].as_str().unwrap().to_string();
    assert!(eig(&all).contains("stable") && !eig(&bare).contains("stable"));
}

/// The side view's bodies come from the model's own poses, the seated rider whole among them: the
/// Whipple model's rear frame with the rider lumped in is the bicycle's rear frame and the rider
/// together (masses summed, mass centres weighted, inertias by the parallel-axis theorem); the
/// flexible rider's lower and upper bodies are drawn as bodies of their own.
#[test]
fn the_side_view_draws_every_body_and_the_rider() {
    let bodies = |request: Value| -> Vec<Value> {
        let (status, _, body) = http("POST", "/api/plot/side.json", Some(request.to_string().as_bytes()));
        assert_eq!(status, 200, "{}", String::from_utf8_lossy(&body));
        serde_json::from_slice::<Value>(&body).unwrap().as_array().unwrap().clone()
    };
    let find = |list: &[Value], name: &str| list.iter().find(|b| b["body"] == name).unwrap().clone();
    let seated = bodies(json!({"params": "rigid", "rider": "jason"}));
    let alone = bodies(json!({"params": "rigid"}));
    let (lumped, frame, rider) =
        (find(&seated, "rear frame"), find(&alone, "rear frame"), find(&seated, "rider as a whole"));
    let f = |b: &Value, key: &str| b[key].as_f64().unwrap();
    let (m1, m2) = (f(&frame, "mass [kg]"), f(&rider, "mass [kg]"));
    let m = f(&lumped, "mass [kg]");
    assert!((m - (m1 + m2)).abs() < 1e-12 * m, "{m} {m1} {m2}");
    let centre = |axis: &str| (m1 * f(&frame, axis) + m2 * f(&rider, axis)) / m;
    for axis in ["x [m]", "z [m]"] {
        assert!((f(&lumped, axis) - centre(axis)).abs() < 1e-12, "{axis}");
    }
    // The parallel-axis theorem in the side plane: I_xx about the lumped centre, and I_xz.
    let d = |b: &Value, axis: &str| f(b, axis) - f(&lumped, axis);
    let ixx = |b: &Value| f(b, "Ixx [kg m^2]") + f(b, "mass [kg]") * d(b, "z [m]").powi(2);
    let ixz = |b: &Value| f(b, "Ixz [kg m^2]") - f(b, "mass [kg]") * d(b, "x [m]") * d(b, "z [m]");
    assert!((f(&lumped, "Ixx [kg m^2]") - ixx(&frame) - ixx(&rider)).abs() < 1e-10);
    assert!((f(&lumped, "Ixz [kg m^2]") - ixz(&frame) - ixz(&rider)).abs() < 1e-10);
    let flexible = bodies(json!({"model": "flexible_rider", "params": "delorenzo"}));
    let names: Vec<&str> = flexible.iter().map(|b| b["body"].as_str().unwrap()).collect();
    assert!(names.contains(&"lower body") && names.contains(&"upper body"), "{names:?}");
}
