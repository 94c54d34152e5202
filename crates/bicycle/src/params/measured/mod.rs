//! Benchmark parameters from BicycleParameters' raw measurements (`RawData/<Bike>Measured.txt`),
//! computed as BicycleParameters 1.5 computes them (`main.calculate_benchmark_from_measured`), with
//! first-order uncertainties and their correlations as its `uncertainties` arithmetic gives them.
//! The facts (formulas and quirks) are from moorepants/BicycleParameters@e061bc9, which for this
//! computation is 1.5.2; the research brief `docs/research/bicycleparameters-raw-measurements.md`
//! lists them.
//!
//! The chain: the geometry ([`geometry`]: radii from rolled distances, the steer axis tilt, wheelbase
//! and trail), the mass centres from the pendulum axes of each hanging orientation ([`com`]), the
//! moments of inertia from compound and torsional pendulum periods ([`inertia`]), and, where the
//! front frame was measured as fork `S` and handlebar `G` separately (the Davis Rigid), the front
//! frame from its parts by the parallel axis theorem. A flywheel measured together with the front
//! wheel (the Gyro's `D`) is the difference of the two.
//!
//! ```
//! use bicycle::params::benchmark_from_measured;
//!
//! let text = std::fs::read_to_string("data/bicycles/BrowserMeasured.txt").unwrap();
//! let bike = benchmark_from_measured(&text, "BrowserMeasured.txt").unwrap();
//! let lam = bike.get("lam").unwrap();
//! assert!((lam.value() - 0.399680398707).abs() < 1e-11);
//! assert!((lam.std_dev() - 0.00349065850399).abs() < 1e-13);
//! assert!((bike.benchmark().w - 1.121).abs() < 1e-15);
//! ```

mod com;
mod file;
mod geometry;
mod inertia;
mod uncertain;

pub use file::{is_known, Measurement, Measurements, NAMES};
pub use uncertain::Uncertain;

use com::{com_line, mass_centre, Line};
use inertia::{compound_pendulum, in_plane_tensor, parallel_axis, rod_stiffness, torsional};

use super::benchmark::{check_benchmark_value, Benchmark, BENCHMARK_NAMES, CONVERSION};
use super::error::{ParamError, Problem};
use super::set::ParameterSet;

/// The benchmark parameters computed from a raw measurement file, each with its uncertainty.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredBenchmark {
    /// `(name, value)` in BicycleParameters' order: the 26 benchmark parameters, the lateral-force
    /// point `xcl, zcl` if the file gives it, a flywheel's `mD, IDxx, IDyy`, and a split front
    /// frame's fork `S` and handlebar `G` (`mS, xS, zS, ISxx, ISyy, ISzz, ISxz`, the same for `G`).
    pub values: Vec<(&'static str, Uncertain)>,
    /// What the file gives that the computation does not use, one sentence each (BicycleParameters
    /// ignores the same silently).
    pub warnings: Vec<String>,
}

impl MeasuredBenchmark {
    /// The value named `name`, if computed.
    pub fn get(&self, name: &str) -> Option<&Uncertain> {
        self.values.iter().find(|(n, _)| *n == name).map(|(_, v)| v)
    }

    /// The Whipple model's parameters in Moore form (and the lateral-force point's, where the file
    /// gives it), each with its uncertainty: [`benchmark_to_moore`](super::benchmark_to_moore) in
    /// [`Uncertain`] arithmetic, so the correlations between them are kept.
    pub fn moore(&self) -> ParameterSet {
        let mut set = ParameterSet::new("converted", CONVERSION);
        super::benchmark::convert(
            |name| self.get(name).cloned(),
            |name, value| match value.is_exact() {
                true => set.set(name, value.value()),
                false => set.set_uncertain(name, value),
            },
        );
        set
    }

    /// The nominal values as a [`Benchmark`] (with the lateral-force point, if given).
    pub fn benchmark(&self) -> Benchmark {
        let value = |name: &str| self.get(name).map(Uncertain::value);
        let mut b = Benchmark::from_values(BENCHMARK_NAMES.map(|n| value(n).expect("every benchmark value")));
        b.xcl = value("xcl");
        b.zcl = value("zcl");
        b
    }
}

/// Computes the benchmark parameters from the text of a raw measurement file; `file` names it in
/// errors. See [`from_measurements`].
pub fn benchmark_from_measured(text: &str, file: &str) -> Result<MeasuredBenchmark, ParamError> {
    from_measurements(&Measurements::parse(text, file)?)
}

/// Computes the benchmark parameters from parsed measurements. A quantity the computation needs
/// and the file lacks, a body hung in fewer than three orientations, and a result that breaks a
/// benchmark file's rules ([`check_benchmark_value`]) are errors naming the file.
#[allow(non_snake_case)]
pub fn from_measurements(m: &Measurements) -> Result<MeasuredBenchmark, ParamError> {
    // The measurements themselves first: a period, and a mass or a wheelbase as measured.
    for e in &m.entries {
        let (name, value) = (e.name.clone(), e.value.value());
        let rule = match check_benchmark_value(&name, value) {
            Err(rule) => rule,
            Ok(()) if is_period(&name) && value <= 0.0 => "a pendulum's period must be positive".into(),
            Ok(()) => continue,
        };
        return Err(m.error(&e.name, Problem::Unphysical { name, value, rule }));
    }
    let g = m.get("g")?;
    let geo = geometry::geometry(m)?;
    let mut out: Vec<(&'static str, Uncertain)> = Vec::new();
    let mut put = |name: &'static str, value: Uncertain| out.push((name, value));
    put("rF", geo.rF.clone());
    put("rR", geo.rR.clone());
    put("lam", geo.lam.clone());
    put("w", geo.w.clone());
    put("c", geo.c.clone());
    for name in ["xcl", "zcl"] {
        if m.has(name) {
            put(name, m.get(name)?.clone());
        }
    }
    for name in ["mB", "mF", "mR"] {
        put(name, m.get(name)?.clone());
    }
    put("g", g.clone());

    // The torsional pendulum's stiffness, from the calibration rod; the wheels.
    let k = rod_stiffness(m.get("mP")?, m.get("lP")?, m.get("dP")?, m.get("TtP1")?);
    let IFxx = torsional(&k, m.get("TtF1")?);
    let IFyy = compound_pendulum(m.get("TcF1")?, m.get("mF")?, g, m.get("lF")?);
    put("IRxx", torsional(&k, m.get("TtR1")?));
    put("IRyy", compound_pendulum(m.get("TcR1")?, m.get("mR")?, g, m.get("lR")?));
    if m.has("mD") {
        // The flywheel was measured on the front wheel: `mD` and the `D` periods are of both.
        put("mD", m.get("mD")? - m.get("mF")?);
        put("IDxx", torsional(&k, m.get("TtD1")?) - &IFxx);
        put("IDyy", compound_pendulum(m.get("TcD1")?, m.get("mD")?, g, m.get("lF")?) - &IFyy);
    }
    put("IFxx", IFxx);
    put("IFyy", IFyy);

    let body = |part: char, x0: &Uncertain, z0: &Uncertain| Body::measure(m, part, &geo.lam, g, &k, x0, z0);
    let rear = body('B', &Uncertain::exact(0.0), &-&geo.rR)?;
    rear.put('B', &mut put);
    let front_axle = (geo.w.clone(), -&geo.rF);
    if is_fork_split(m) {
        let (u1, u2) = geometry::handlebar_reference(m, &geo.lam)?;
        let handlebar = body('G', &(&geo.w - &u1), &(-&geo.rF - &u2))?;
        let fork = body('S', &front_axle.0, &front_axle.1)?;
        let front = Body::combine(&handlebar, &fork);
        front.put('H', &mut put);
        fork.put('S', &mut put);
        handlebar.put('G', &mut put);
    } else {
        body('H', &front_axle.0, &front_axle.1)?.put('H', &mut put);
    }

    let measured = MeasuredBenchmark { values: out, warnings: ignored(m) };
    // Every value and its uncertainty finite; the mass centres (from the hanging angles and arms
    // alone), then the inertia tensors (which also rest on them), then every value by the
    // benchmark's rules.
    if let Some((name, _)) =
        measured.values.iter().find(|(_, u)| !(u.value().is_finite() && u.std_dev().is_finite()))
    {
        let problem = Problem::NotFiniteResult { name: name.to_string() };
        return Err(ParamError::InFile { file: crate::limits::clip(&m.file), problem });
    }
    for part in ['B', 'H', 'S', 'G'] {
        let name = format!("z{part}");
        let Some(z) = measured.get(&name).map(Uncertain::value) else { continue };
        if z >= 0.0 {
            let from = format!("alpha{part}1");
            let rule =
                format!("part `{part}`'s mass centre must be above the ground, where z (down) is negative");
            let problem =
                Problem::ComputedUnphysical { name, value: z, from: from.clone(), rule: rule.into() };
            return Err(m.error(&from, problem));
        }
    }
    for part in ['B', 'H', 'S', 'G'] {
        let get = |what: &str| measured.get(&format!("I{part}{what}")).map(Uncertain::value);
        let (Some(xx), Some(yy), Some(zz), Some(xz)) = (get("xx"), get("yy"), get("zz"), get("xz")) else {
            continue;
        };
        if !(xx > 0.0 && zz > 0.0 && xx * zz - xz * xz > 0.0 && yy > 0.0) {
            let periods = format!("Tt{part}1");
            return Err(
                m.error(&periods, Problem::NotPositiveDefinite { part: part.to_string(), xx, yy, zz, xz })
            );
        }
    }
    for (name, value) in &measured.values {
        check_benchmark_value(name, value.value()).map_err(|rule| {
            let (name, value) = (name.to_string(), value.value());
            match origin(name.as_str()) {
                Some(from) if !m.has(&name) => {
                    m.error(from, Problem::ComputedUnphysical { name, value, from: from.to_string(), rule })
                }
                _ => m.error(&name.clone(), Problem::Unphysical { name, value, rule }),
            }
        })?;
    }
    Ok(measured)
}

/// The quantities of `m` that the computation does not read: names that are not raw measurements,
/// and numbered ones with no hanging angle of that number (`aB4` without `alphaB4`) or a compound
/// period of another orientation than the first (`TcB2`). The accelerometer location (`ds1`,
/// `ds3`), which raw files carry and nothing uses, is not named.
fn ignored(m: &Measurements) -> Vec<String> {
    let mut warnings = Vec::new();
    for e in &m.entries {
        let name = e.name.as_str();
        let numbered = ["alpha", "a", "Tt", "Tc"].iter().find_map(|prefix| {
            let rest = name.strip_prefix(prefix)?;
            let part = rest.chars().next()?;
            let n = &rest[part.len_utf8()..];
            (!n.is_empty() && n.chars().all(|c| c.is_ascii_digit())).then_some((*prefix, part, n))
        });
        let why = if !is_known(name) {
            "is not one of BicycleParameters' raw measurements".to_string()
        } else if let Some(("Tc", part, n)) = numbered.filter(|&(_, _, n)| n != "1") {
            format!("is ignored: the compound pendulum's period is `Tc{part}1`, of the first orientation (`{n}` is not)")
        } else if let Some((_, part, n)) = numbered.filter(|&(p, part, _)| p != "Tc" && "BHSG".contains(part))
        {
            if m.has(&format!("alpha{part}{n}")) {
                continue;
            }
            format!("is ignored: there is no hanging angle `alpha{part}{n}` beside it")
        } else {
            continue;
        };
        warnings.push(format!("{} line {}: `{name}` {why}", crate::limits::clip(&m.file), e.line));
    }
    warnings
}

/// Whether `name` is a pendulum period: `Tc` (compound) or `Tt` (torsional), a part letter, an
/// orientation number (`TcB1`, `TtP1`).
fn is_period(name: &str) -> bool {
    let rest = name.strip_prefix("Tc").or_else(|| name.strip_prefix("Tt"));
    rest.is_some_and(|r| r.len() >= 2 && r.starts_with(|c: char| c.is_ascii_uppercase()))
}

/// The measurement a computed value chiefly comes from, whose line a message about it names.
fn origin(name: &str) -> Option<&'static str> {
    Some(match name {
        "rR" => "dR",
        "rF" => "dF",
        "IRxx" => "TtR1",
        "IRyy" => "TcR1",
        "IFxx" => "TtF1",
        "IFyy" => "TcF1",
        "IDxx" => "TtD1",
        "IDyy" => "TcD1",
        "xB" | "zB" => "alphaB1",
        "xH" | "zH" => "alphaH1",
        "xS" | "zS" => "alphaS1",
        "xG" | "zG" => "alphaG1",
        "IByy" => "TcB1",
        "IHyy" => "TcH1",
        "ISyy" => "TcS1",
        "IGyy" => "TcG1",
        "IBxx" | "IBzz" | "IBxz" => "TtB1",
        "IHxx" | "IHzz" | "IHxz" => "TtH1",
        "ISxx" | "ISzz" | "ISxz" => "TtS1",
        "IGxx" | "IGzz" | "IGxz" => "TtG1",
        "lam" | "w" | "c" => "gamma",
        "mD" => "mD",
        _ => return None,
    })
}

/// Whether the front frame was measured as two parts, fork `S` and handlebar `G`: BicycleParameters'
/// `is_fork_split`, true if any name has `S` as its first or second character (`mS`, `aS1`).
fn is_fork_split(m: &Measurements) -> bool {
    m.entries.iter().any(|e| e.name.chars().take(2).any(|c| c == 'S'))
}

/// A body's mass, mass centre and inertia about it, in the benchmark frame.
struct Body {
    m: Uncertain,
    x: Uncertain,
    z: Uncertain,
    /// `[Ixx, Iyy, Izz, Ixz]`.
    inertia: [Uncertain; 4],
}

impl Body {
    /// The body `part` (`B`, `H`, `S` or `G`) from its hanging orientations (`alpha<part><n>`,
    /// `a<part><n>`, `Tt<part><n>`) and its compound pendulum period `Tc<part>1` about its reference
    /// point `(x0, z0)`.
    fn measure(
        m: &Measurements,
        part: char,
        lam: &Uncertain,
        g: &Uncertain,
        k: &Uncertain,
        x0: &Uncertain,
        z0: &Uncertain,
    ) -> Result<Body, ParamError> {
        // BicycleParameters sorts the `alpha` names as strings.
        let prefix = format!("alpha{part}");
        let mut orientations: Vec<&str> = m
            .entries
            .iter()
            .filter_map(|e| e.name.strip_prefix(&prefix))
            .filter(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
            .collect();
        orientations.sort_unstable();
        if orientations.len() < 3 {
            let problem = Problem::TooFewOrientations { part: part.to_string(), found: orientations.len() };
            return Err(m.error(&format!("alpha{part}1"), problem));
        }
        let mut lines: Vec<Line> = Vec::new();
        let mut moments = Vec::new();
        for n in &orientations {
            let alpha = m.get(&format!("alpha{part}{n}"))?;
            let a = m.get(&format!("a{part}{n}"))?;
            lines.push(com_line(lam, alpha, a, x0, z0));
            moments.push(torsional(k, m.get(&format!("Tt{part}{n}"))?));
        }
        let (x, z) = mass_centre(&lines);
        let mass = m.get(&format!("m{part}"))?.clone();
        let pivot = ((&x - x0).squared() + (&z - z0).squared()).sqrt();
        let yy = compound_pendulum(m.get(&format!("Tc{part}1"))?, &mass, g, &pivot);
        let [xx, xz, zz] = in_plane_tensor(&lines, &moments);
        Ok(Body { m: mass, x, z, inertia: [xx, yy, zz, xz] })
    }

    /// Two bodies as one, about their common mass centre.
    fn combine(a: &Body, b: &Body) -> Body {
        let m = &a.m + &b.m;
        let x = (&a.m * &a.x + &b.m * &b.x) / &m;
        let z = (&a.m * &a.z + &b.m * &b.z) / &m;
        let moved = |p: &Body| parallel_axis(&p.inertia, &p.m, &(&p.x - &x), &(&p.z - &z));
        let (ia, ib) = (moved(a), moved(b));
        let inertia = std::array::from_fn(|i| &ia[i] + &ib[i]);
        Body { m, x, z, inertia }
    }

    /// Puts the body's values under the names of `part`: `m<part>`, `x<part>`, ..., `I<part>xz`.
    fn put(&self, part: char, put: &mut impl FnMut(&'static str, Uncertain)) {
        let names: [&'static str; 7] = match part {
            'B' => ["mB", "xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"],
            'H' => ["mH", "xH", "zH", "IHxx", "IHyy", "IHzz", "IHxz"],
            'S' => ["mS", "xS", "zS", "ISxx", "ISyy", "ISzz", "ISxz"],
            _ => ["mG", "xG", "zG", "IGxx", "IGyy", "IGzz", "IGxz"],
        };
        let [xx, yy, zz, xz] = &self.inertia;
        let values = [&self.m, &self.x, &self.z, xx, yy, zz, xz];
        for (name, value) in names.into_iter().zip(values) {
            // The rear frame's mass came with the wheels'; the others' are new here.
            if name != "mB" {
                put(name, value.clone());
            }
        }
    }
}
