//! Physical validation of a model's parameter vector, in one place: every path into one (built-in
//! sets, TOML and BicycleParameters files, `--set`, each step of `--vary`, seated riders) goes
//! through [`check`]. Masses and radii must be positive, inertia tensors positive (semi)definite
//! with principal moments within the triangle inequality, or outside it by no more than a
//! measurement can be ([`TRIANGLE_TOLERANCE`]; [`warnings`] names such a tensor). Each component
//! checks its own geometry where the nominal pitch is known (`crate::components`).

use kane_runtime::{Body, ModelInfo, Rule};

use super::error::ParamError;

/// Largest parameter magnitude accepted, in SI units: far beyond any bicycle's (a mass of 1e30 kg
/// is a star's), and small enough that the equations' products of a few parameters stay finite.
const MAX_MAGNITUDE: f64 = 1e30;

/// Checks the physical rules on the parameter vector `p` of the model `info`: every value finite
/// and within [`MAX_MAGNITUDE`], masses not negative, the rules the model declares
/// (`ModelInfo::physics`), and each declared body's inertia.
pub fn check(info: &ModelInfo, p: &[f64]) -> Result<(), ParamError> {
    let name_of = |i: usize| info.parameters[i].name.to_string();
    let unphysical = |i: usize, rule: String| ParamError::Unphysical { name: name_of(i), value: p[i], rule };
    for (i, v) in info.parameters.iter().enumerate() {
        if !p[i].is_finite() {
            return Err(ParamError::NotFiniteValue { name: v.name.to_string() });
        }
        if p[i].abs() > MAX_MAGNITUDE {
            let rule = format!(
                "its magnitude is beyond {MAX_MAGNITUDE:e}, which no bicycle has and whose products overflow"
            );
            return Err(unphysical(i, rule));
        }
        if v.unit == "kg" && p[i] < 0.0 {
            return Err(unphysical(i, "a mass must not be negative".into()));
        }
    }
    for r in info.physics.rules {
        let x = p[r.parameter];
        let holds = match r.rule {
            Rule::Positive => x > 0.0,
            Rule::NonNegative => x >= 0.0,
            Rule::OneOf(values) => values.contains(&x),
        };
        if !holds {
            return Err(unphysical(r.parameter, r.why.into()));
        }
    }
    for body in info.physics.bodies {
        let tensor = principal_moments(body, p);
        let mut names: Vec<String> = body.inertia.iter().flatten().map(|&i| name_of(i)).collect();
        names.dedup();
        let broken = |why: String| ParamError::Inertia {
            body: format!("the {}", body.name),
            names: names.join(", "),
            moments: tensor.moments.map(crate::number::number).join(", "),
            why,
        };
        let definite = massive(info, body);
        let (smallest, slack) = (tensor.moments[0].min(tensor.moments[1]), 1e-12 * tensor.scale);
        if smallest < -slack || (definite && smallest <= 0.0) {
            let what = if definite {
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

/// Whether `body` must have mass (its mass is declared positive), and so a positive definite
/// inertia; a body whose mass may vanish (an extension's) may have a semidefinite one.
fn massive(info: &ModelInfo, body: &Body) -> bool {
    info.physics.rules_of(body.mass).any(|r| r.rule == Rule::Positive)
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
    info.physics
        .bodies
        .iter()
        .filter_map(|body| {
            let tensor = principal_moments(body, p);
            (tensor.excess > 0.0).then(|| {
                let [a, b, c] = tensor.moments.map(|m| format!("{m:.4}"));
                format!(
                    "the inertia of the {} (principal moments {a}, {b}, {c}) breaks the triangle inequality: \
                     its largest moment exceeds the sum of the other two by {}, as measured inertias \
                     can within their uncertainty; it is used as given",
                    body.name,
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

/// The principal moments of `body`'s inertia with the values `p`.
fn principal_moments(body: &Body, p: &[f64]) -> Principal {
    let [xx, yy, zz, xy, yz, zx] = body.inertia.map(|i| i.map_or(0.0, |i| p[i]));
    let mut moments = if xy == 0.0 && yz == 0.0 {
        // The bicycle's bodies are symmetric about their 1-3 plane: [[xx, 0, zx], [0, yy, 0], [zx, 0, zz]].
        let (mean, half) = (0.5 * (xx + zz), (0.25 * (xx - zz) * (xx - zz) + zx * zx).sqrt());
        [mean - half, yy, mean + half]
    } else {
        let m = nalgebra::Matrix3::new(xx, xy, zx, xy, yy, yz, zx, yz, zz);
        let e = m.symmetric_eigenvalues();
        [e[0], e[1], e[2]]
    };
    moments.sort_by(f64::total_cmp);
    let scale = moments.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let others = moments[0] + moments[1];
    let over = moments[2] - others - 1e-12 * scale;
    let excess = if over <= 0.0 { 0.0 } else { over / others.max(f64::MIN_POSITIVE) };
    Principal { moments, scale, excess }
}

/// `x` as a percentage, to a tenth below 10% (`0.0233` -> `2.3%`, `0.15` -> `15%`).
fn percent(x: f64) -> String {
    let p = 100.0 * x;
    let digits = if p >= 10.0 { 0 } else { 1 };
    format!("{p:.digits$}%")
}
