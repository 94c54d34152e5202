//! Physical validation of a model's parameter vector, in one place: every path into one (built-in
//! sets, TOML and BicycleParameters files, `--set`, each step of `--vary`, seated riders) goes
//! through [`check`]. Masses and radii must be positive, inertia tensors positive (semi)definite
//! with principal moments within the triangle inequality, or outside it by no more than a
//! measurement can be ([`TRIANGLE_TOLERANCE`]; [`warnings`] names such a tensor); the bicycle's
//! geometry (wheelbase, mass centres above the ground) is checked where the nominal pitch is known
//! (`crate::system`).

use kane_runtime::ModelInfo;

use super::error::ParamError;
use super::set::key;

/// An inertia tensor by the set keys of its `xx, yy, zz` moments and `zx` product (empty: zero),
/// what it belongs to, and whether it must be positive definite (a massive body) or may vanish (an
/// extension's body may be massless).
struct Tensor {
    keys: [&'static str; 4],
    body: &'static str,
    definite: bool,
}

const TENSORS: [Tensor; 12] = [
    Tensor { keys: ["ic11", "ic22", "ic33", "ic31"], body: "the rear frame", definite: true },
    Tensor { keys: ["id11", "id22", "id11", ""], body: "the rear wheel", definite: true },
    Tensor { keys: ["ie11", "ie22", "ie33", "ie31"], body: "the front frame", definite: true },
    Tensor { keys: ["if11", "if22", "if11", ""], body: "the front wheel", definite: true },
    Tensor { keys: ["gyro.ig11", "gyro.ig22", "gyro.ig11", ""], body: "the flywheel", definite: false },
    Tensor {
        keys: ["lean.ig11", "lean.ig22", "lean.ig33", "lean.ig31"],
        body: "the upper body",
        definite: false,
    },
    Tensor {
        keys: ["arms.ig11", "arms.ig11", "arms.ig33", ""],
        body: "the right upper arm",
        definite: false,
    },
    Tensor {
        keys: ["arms.ih11", "arms.ih11", "arms.ih33", ""],
        body: "the right lower arm",
        definite: false,
    },
    Tensor { keys: ["arms.ii11", "arms.ii11", "arms.ii33", ""], body: "the left upper arm", definite: false },
    Tensor { keys: ["arms.ij11", "arms.ij11", "arms.ij33", ""], body: "the left lower arm", definite: false },
    Tensor {
        keys: ["flexible_rider.ih11", "flexible_rider.ih22", "flexible_rider.ih33", "flexible_rider.ih31"],
        body: "the lower body",
        definite: false,
    },
    Tensor {
        keys: ["flexible_rider.ij11", "flexible_rider.ij22", "flexible_rider.ij33", "flexible_rider.ij31"],
        body: "the upper body",
        definite: false,
    },
];

/// Largest parameter magnitude accepted, in SI units: far beyond any bicycle's (a mass of 1e30 kg
/// is a star's), and small enough that the equations' products of a few parameters stay finite.
const MAX_MAGNITUDE: f64 = 1e30;

/// Parameters that must be positive, and why.
const POSITIVE: [(&str, &str); 6] = [
    ("rf", "a wheel radius must be positive"),
    ("rr", "a wheel radius must be positive"),
    ("mc", "a mass must be positive"),
    ("md", "a mass must be positive"),
    ("me", "a mass must be positive"),
    ("mf", "a mass must be positive"),
];

/// Parameters that choose between two models, 0 or 1 (values between mean nothing).
const SWITCHES: [(&str, &str); 1] =
    [("flexible_rider.bfr01", "it must be 0 (exact kinematics) or 1 (the 2007 model's kinematic slip)")];

/// Checks the physical rules on the parameter vector `p` of the model `info`.
pub fn check(info: &ModelInfo, p: &[f64]) -> Result<(), ParamError> {
    let keys: Vec<String> = (0..info.np()).map(|i| key(info, i)).collect();
    let get = |k: &str| keys.iter().position(|x| x == k).map(|i| p[i]);
    let name_of = |k: &str| {
        keys.iter().position(|x| x == k).map_or(k.to_string(), |i| info.parameters[i].name.to_string())
    };
    let unphysical =
        |k: &str, value: f64, rule: String| ParamError::Unphysical { name: name_of(k), value, rule };
    for (i, v) in info.parameters.iter().enumerate() {
        if !p[i].is_finite() {
            return Err(ParamError::NotFiniteValue { name: v.name.to_string() });
        }
        if p[i].abs() > MAX_MAGNITUDE {
            let rule = format!(
                "its magnitude is beyond {MAX_MAGNITUDE:e}, which no bicycle has and whose products overflow"
            );
            return Err(unphysical(&keys[i], p[i], rule));
        }
        if v.unit == "kg" && p[i] < 0.0 {
            return Err(unphysical(&keys[i], p[i], "a mass must not be negative".into()));
        }
    }
    for (k, rule) in POSITIVE {
        if let Some(x) = get(k) {
            if x <= 0.0 {
                return Err(unphysical(k, x, rule.into()));
            }
        }
    }
    for (k, rule) in SWITCHES {
        if let Some(x) = get(k) {
            if x != 0.0 && x != 1.0 {
                return Err(unphysical(k, x, rule.into()));
            }
        }
    }
    if let Some(g) = get("g") {
        if g < 0.0 {
            return Err(unphysical("g", g, "gravity must not be negative (n3 points down)".into()));
        }
    }
    for t in &TENSORS {
        let Some(tensor) = principal_moments(t, &get) else { continue };
        let names: Vec<String> = t.keys.iter().filter(|k| !k.is_empty()).map(|k| name_of(k)).collect();
        let mut names = names;
        names.dedup();
        let broken = |why: String| ParamError::Inertia {
            body: t.body.to_string(),
            names: names.join(", "),
            moments: tensor.moments.map(crate::report::number).join(", "),
            why,
        };
        let (smallest, slack) = (tensor.moments[0].min(tensor.moments[1]), 1e-12 * tensor.scale);
        if smallest < -slack || (t.definite && smallest <= 0.0) {
            let what = if t.definite {
                "its principal moments must be positive"
            } else {
                "its principal moments must not be negative"
            };
            return Err(broken(what.into()));
        }
        if tensor.excess > TRIANGLE_TOLERANCE {
            return Err(broken(format!(
                "its largest exceeds the sum of the other two by {}, more than the {} a measured \
                 inertia may (the triangle inequality)",
                percent(tensor.excess),
                percent(TRIANGLE_TOLERANCE)
            )));
        }
    }
    Ok(())
}

/// How far a measured inertia may break the triangle inequality, as a fraction of the sum of the
/// two smaller principal moments: BicycleParameters' pendulum measurements break it by 2.3% (the
/// Browser's rear frame), 1.6% and 2.4% (the Yellow's front frame, before and after its fork was
/// reversed), within their uncertainty; beyond a tenth, the tensor is no body's, measured or not.
pub const TRIANGLE_TOLERANCE: f64 = 0.1;

/// What the user should know about `p` that does not stop an analysis: each inertia tensor that is
/// positive definite but outside the triangle inequality (within [`TRIANGLE_TOLERANCE`]), naming
/// the body and by how much, one sentence each.
pub fn warnings(info: &ModelInfo, p: &[f64]) -> Vec<String> {
    let keys: Vec<String> = (0..info.np()).map(|i| key(info, i)).collect();
    let get = |k: &str| keys.iter().position(|x| x == k).map(|i| p[i]);
    TENSORS
        .iter()
        .filter_map(|t| {
            let tensor = principal_moments(t, &get)?;
            (tensor.excess > 0.0).then(|| {
                let [a, b, c] = tensor.moments.map(|m| format!("{m:.4}"));
                format!(
                    "the inertia of {} (principal moments {a}, {b}, {c}) breaks the triangle inequality: \
                     its largest moment exceeds the sum of the other two by {}, as measured inertias \
                     can within their uncertainty; it is used as given",
                    t.body,
                    percent(tensor.excess)
                )
            })
        })
        .collect()
}

/// A tensor's principal moments (sorted), their largest magnitude, and by how much the largest
/// exceeds the sum of the other two, relative to that sum (zero within the triangle inequality, up
/// to rounding).
struct Principal {
    moments: [f64; 3],
    scale: f64,
    excess: f64,
}

/// The principal moments of tensor `t` with its values from `get`, if the model has them.
fn principal_moments(t: &Tensor, get: &dyn Fn(&str) -> Option<f64>) -> Option<Principal> {
    let v: Vec<f64> =
        t.keys.iter().map(|k| if k.is_empty() { Some(0.0) } else { get(k) }).collect::<Option<_>>()?;
    let (xx, yy, zz, zx) = (v[0], v[1], v[2], v[3]);
    // Principal moments of [[xx, 0, zx], [0, yy, 0], [zx, 0, zz]].
    let (mean, half) = (0.5 * (xx + zz), (0.25 * (xx - zz) * (xx - zz) + zx * zx).sqrt());
    let mut moments = [mean - half, yy, mean + half];
    moments.sort_by(f64::total_cmp);
    let scale = moments.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let others = moments[0] + moments[1];
    let over = moments[2] - others - 1e-12 * scale;
    let excess = if over <= 0.0 { 0.0 } else { over / others.max(f64::MIN_POSITIVE) };
    Some(Principal { moments, scale, excess })
}

/// `x` as a percentage, to a tenth below 10% (`0.0233` -> `2.3%`, `0.15` -> `15%`).
fn percent(x: f64) -> String {
    let p = 100.0 * x;
    let digits = if p >= 10.0 { 0 } else { 1 };
    format!("{p:.digits$}%")
}

/// Checks the Whipple bicycle's geometry at its nominal pitch `pitch` (the steer axis tilt): the
/// tilt strictly between -pi/2 and pi/2, a positive wheelbase, and both frames' mass centres above
/// the ground. `get` gives a base parameter's value by name.
pub fn check_geometry(get: impl Fn(&str) -> f64, pitch: f64) -> Result<(), ParamError> {
    let broken = |why: String| Err(ParamError::Geometry { why });
    if !(pitch.is_finite() && pitch.abs() < std::f64::consts::FRAC_PI_2) {
        return broken(format!(
            "its steer axis tilt (the nominal pitch, from rr, rf, d1, d2, d3) is {pitch:.6} rad, \
             and it must be strictly between -pi/2 and pi/2"
        ));
    }
    let (sin, cos, tan) = (pitch.sin(), pitch.cos(), pitch.tan());
    let (rr, rf) = (get("rr"), get("rf"));
    let (d1, d3) = (get("d1"), get("d3"));
    let wheelbase = (d1 + d3) / cos + (rr - rf) * tan;
    // A wheelbase of zero computes to rounding noise of the lengths it cancels from.
    let noise = 1e-12 * ((d1.abs() + d3.abs()) / cos + (rr + rf) * tan.abs());
    if wheelbase <= noise {
        return broken(format!(
            "its wheelbase (from rr, rf, d1, d3 at the nominal pitch {pitch:.6} rad) is {wheelbase:.6} m, \
             and it must be positive"
        ));
    }
    // Heights along n3 (down): a mass centre above the ground has a negative one.
    let rear = -rr - get("l1") * sin + get("l2") * cos;
    let front = -rf - get("l3") * sin + get("l4") * cos;
    for (height, frame, names) in [(rear, "rear", "rr, l1, l2"), (front, "front", "rf, l3, l4")] {
        if height >= 0.0 {
            return broken(format!(
                "the {frame} frame's mass centre (from {names} at the nominal pitch {pitch:.6} rad) is \
                 {:.6} m below the ground, and it must be above it",
                height
            ));
        }
    }
    Ok(())
}
