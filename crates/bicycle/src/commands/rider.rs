//! `rider`: a rider's body from Yeadon's inertia model, alone (whole body and segments) or seated on
//! a bicycle (joint angles, the rider and the combined bicycle in benchmark form, the arms).

use crate::error::BicycleError;
use crate::params;
use crate::report::{Cell, Named, Report, Table};
use serde::Serialize;

/// Mass properties of a body or segment in the Yeadon frame.
#[derive(Clone, Debug, Serialize)]
pub struct MassReport {
    /// Mass [kg].
    pub mass: f64,
    /// Mass centre [m].
    pub com: [f64; 3],
    /// Inertia about the mass centre [kg m^2].
    pub inertia: [[f64; 3]; 3],
}

fn mass(p: &yeadon::MassProperties) -> MassReport {
    let i = &p.inertia;
    MassReport {
        mass: p.mass,
        com: [p.center.x, p.center.y, p.center.z],
        inertia: [0, 1, 2].map(|r| [0, 1, 2].map(|c| i[(r, c)])),
    }
}

/// `rider`: a body, or a body seated on a bicycle.
#[derive(Clone, Debug, Serialize)]
#[serde(untagged)]
pub enum RiderReport {
    /// The body alone: `{"mass", "com", "inertia", "segments"}`.
    Body {
        /// The rider's name.
        #[serde(skip)]
        name: String,
        /// The whole body.
        #[serde(flatten)]
        whole: MassReport,
        /// Each segment.
        segments: Named<MassReport>,
        /// Warnings about the measurements.
        #[serde(skip)]
        warnings: Vec<String>,
    },
    /// Seated: `{"configuration", "rider", "combined", "arms"}`.
    Seated {
        /// The rider's and bicycle's names.
        #[serde(skip)]
        name: String,
        /// The seated joint angles [rad].
        configuration: Named<f64>,
        /// The rider in the benchmark form.
        rider: Named<f64>,
        /// Bicycle and rider combined, benchmark form.
        combined: Named<f64>,
        /// The arms by the arms model's names.
        arms: Named<f64>,
        /// Warnings about the seating and measurements.
        #[serde(skip)]
        warnings: Vec<String>,
    },
}

/// `rider`: a rider's body from Yeadon's model (with `density`), alone or seated on `seat_on`.
pub fn rider(
    rider: &str,
    cfg: Option<&str>,
    density: yeadon::DensitySet,
    seat_on: Option<&str>,
) -> Result<RiderReport, BicycleError> {
    let geometry = seat_on.map(params::BicycleGeometry::load).transpose()?;
    let rider = crate::rider::Rider::load(rider, cfg, geometry.as_ref().map(|g| g.name.as_str()))?;
    let options = yeadon::Options { density, ..rider.options };
    let rider = rider.with_options(options);
    let Some(geometry) = geometry else {
        let human = yeadon::Human::new(&rider.measurements, &rider.configuration, &rider.options)
            .map_err(crate::rider::RiderError::from)?;
        let segments =
            Named(human.segments().iter().map(|s| (s.id.name().to_string(), mass(&s.global))).collect());
        return Ok(RiderReport::Body {
            name: rider.name.clone(),
            whole: mass(human.mass_properties()),
            segments,
            warnings: human.warnings().iter().map(|w| w.to_string()).collect(),
        });
    };
    let seated = crate::rider::seat(&rider, &geometry)?;
    let mut warnings: Vec<String> = seated.warnings.iter().map(|w| w.to_string()).collect();
    warnings.extend(seated.human.warnings().iter().map(|w| w.to_string()));
    let object =
        |pairs: Vec<(&str, f64)>| Named(pairs.into_iter().map(|(n, x)| (n.to_string(), x)).collect());
    Ok(RiderReport::Seated {
        name: format!("{} seated on {}", rider.name, geometry.name),
        configuration: object(seated.configuration.iter().collect()),
        rider: object(seated.rider.named().to_vec()),
        combined: object(params::BENCHMARK_NAMES.iter().copied().zip(seated.combined.values()).collect()),
        arms: object(
            crate::components::arms_parameters(&seated.arms, &geometry.benchmark)
                .into_iter()
                .map(|(n, x, _)| (n, x))
                .collect(),
        ),
        warnings,
    })
}

impl Report for RiderReport {
    fn command(&self) -> &'static str {
        "rider"
    }
    fn table(&self) -> Table {
        match self {
            RiderReport::Body { whole, segments, .. } => {
                let mut t =
                    Table::new(&["segment", "mass", "x", "y", "z", "Ixx", "Iyy", "Izz", "Ixy", "Iyz", "Izx"]);
                let row = |name: &str, p: &MassReport| {
                    let i = p.inertia;
                    let mut r = vec![Cell::from(name)];
                    r.extend(
                        [
                            p.mass, p.com[0], p.com[1], p.com[2], i[0][0], i[1][1], i[2][2], i[0][1],
                            i[1][2], i[2][0],
                        ]
                        .map(Cell::Number),
                    );
                    r
                };
                for (n, s) in &segments.0 {
                    t.row(row(n, s));
                }
                t.row(row("whole body", whole));
                t
            }
            RiderReport::Seated { configuration, rider, combined, arms, .. } => {
                let mut t = Table::new(&["group", "name", "value"]);
                for (group, values) in [
                    ("configuration", configuration),
                    ("rider", rider),
                    ("combined", combined),
                    ("arms", arms),
                ] {
                    for (n, x) in &values.0 {
                        t.row(vec![group.into(), n.as_str().into(), (*x).into()]);
                    }
                }
                t
            }
        }
    }
    fn notes(&self) -> Vec<String> {
        match self {
            RiderReport::Body { name, .. } => vec![format!("{name} in the Yeadon frame [kg, m, kg m^2]")],
            RiderReport::Seated { name, .. } => vec![format!(
                "{name} (benchmark frame: x forward, z down, from the rear contact) [kg, m, kg m^2, rad]"
            )],
        }
    }
    fn warnings(&self) -> Vec<String> {
        match self {
            RiderReport::Body { warnings, .. } | RiderReport::Seated { warnings, .. } => warnings.clone(),
        }
    }
}
