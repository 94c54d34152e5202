//! The BicycleParameters benchmark text form: one `Name = value` or `Name = value+/-uncertainty` per
//! line (the uncertainty is ignored), blank lines and `#` comments allowed.
//!
//! Besides the 26 required [`BENCHMARK_NAMES`] a file may give the lateral-force point `xcl, zcl`
//! (both or neither), the names BicycleParameters writes that the benchmark fixes: `yB`, `yH`
//! (must be zero, up to measurement noise: the model is laterally symmetric) and `IRzz`, `IFzz` (must
//! equal `IRxx`, `IFxx`: the wheels are axisymmetric), and the two parts of the front frame that
//! BicycleParameters measures separately on some bicycles (the Davis Rigid's fork `S` and handlebar
//! `G`: `mS, xS, zS, ISxx, ISyy, ISzz, ISxz` and the same for `G`), all or none, which must add up to
//! the front frame `H` the file gives.
//!
//! HumanControl's parameter files (`parameters/<Bike>Par.txt`, read there by MATLAB's `str2num`) are
//! the same form: their values may be products and quotients of numbers and `pi` (`lam=pi/10`), and
//! they also write `v` (a speed, which analyses take from the command line instead), read and
//! ignored, and `d1`, `d3` (Moore-form distances, rounded, that the benchmark values determine),
//! checked against them to 1%.

use super::benchmark::{check_benchmark_value, Benchmark, BENCHMARK_NAMES};
use super::error::{did_you_mean, ParamError, Problem};
use crate::limits::clip;

/// Largest `|yB|`, `|yH|` [m] accepted as zero (BicycleParameters writes e.g. `yB = 2.8e-08`).
const LATERAL_TOLERANCE: f64 = 1e-6;

/// Optional names: the lateral-force point, those the benchmark fixes, and the front frame's parts.
const OPTIONAL_NAMES: [&str; 20] = [
    "xcl", "zcl", "yB", "yH", "IRzz", "IFzz", "mG", "xG", "zG", "IGxx", "IGyy", "IGzz", "IGxz", "mS", "xS",
    "zS", "ISxx", "ISyy", "ISzz", "ISxz",
];

/// The front frame's values, in the order a part's follow (`mG, xG, zG, IGxx, IGyy, IGzz, IGxz`).
const FRONT_FRAME: [&str; 7] = ["mH", "xH", "zH", "IHxx", "IHyy", "IHzz", "IHxz"];

/// Names HumanControl's parameter files write that the benchmark values determine (checked) or the
/// model does not take (ignored).
const HUMANCONTROL_NAMES: [&str; 3] = ["v", "d1", "d3"];

/// The rear body's names: all that BicycleParameters' rider files (`<Rider><Bike>Benchmark.txt`) hold.
const RIDER_NAMES: [&str; 8] = ["mB", "xB", "yB", "zB", "IBxx", "IByy", "IBzz", "IBxz"];

/// Largest relative difference accepted between the front frame a file gives and the one its
/// parts make: BicycleParameters writes twelve digits, which its own sums meet to 5e-12.
const PARTS_TOLERANCE: f64 = 1e-9;

/// Whether `name` belongs to BicycleParameters' raw measurement form (`RawData/<Bike>Measured.txt`)
/// and to no benchmark file: rolled wheel distances, periods, hanging angles, the pendulum rod, the
/// table measurements, the seating geometry.
fn raw_only(name: &str) -> bool {
    super::measured::is_known(name)
        && !BENCHMARK_NAMES.contains(&name)
        && !OPTIONAL_NAMES.contains(&name)
        && !HUMANCONTROL_NAMES.contains(&name)
}

/// Whether `text` is a raw measurement file rather than a benchmark file: it gives a quantity only
/// raw measurement files have (see [`raw_only`]).
pub(crate) fn is_raw_measurement_text(text: &str) -> bool {
    assignments(text).any(|a| a.is_ok_and(|(_, name, _)| raw_only(name)))
}

/// The `Name = value` lines of BicycleParameters' text forms (benchmark and raw measurement files),
/// as `(line, name, value)`, blank lines and `#` comments skipped; a line that is not an assignment
/// is `(line, problem)`.
pub(crate) fn assignments(text: &str) -> impl Iterator<Item = Result<(usize, &str, &str), (usize, Problem)>> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    text.lines().enumerate().filter_map(|(index, raw)| {
        let line = index + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            return None;
        }
        let not_assignment = (line, Problem::NotAnAssignment { text: clip(content) });
        let Some((name, value)) = content.split_once('=') else { return Some(Err(not_assignment)) };
        let name = name.trim();
        if name.is_empty() || name.contains(char::is_whitespace) {
            return Some(Err(not_assignment));
        }
        Some(Ok((line, name, value)))
    })
}

/// One `Name = value` entry of a benchmark file, with its line.
pub(crate) struct Entry<'a> {
    /// The name.
    pub name: &'a str,
    /// The value (finite).
    pub value: f64,
    /// One-based line.
    pub line: usize,
}

/// The standard deviations a benchmark text file gives (`Name = value+/-std`), by name, for a text
/// [`parse_benchmark_text`] has accepted.
pub(crate) fn benchmark_text_std_devs(text: &str) -> Vec<(&str, f64)> {
    assignments(text)
        .filter_map(Result::ok)
        .filter_map(|(_, name, value)| Some((name, value.split_once("+/-")?.1.trim().parse().ok()?)))
        .collect()
}

/// Parses the benchmark text form. `file` names the file in error messages.
pub fn parse_benchmark_text(text: &str, file: &str) -> Result<Benchmark, ParamError> {
    let at = |line, problem| ParamError::AtLine { file: file.to_string(), line, problem };
    let mut entries: Vec<Entry> = Vec::new();
    let mut extras: Vec<Entry> = Vec::new();
    for assignment in assignments(text) {
        let (line, name, value) = assignment.map_err(|(line, problem)| at(line, problem))?;
        if raw_only(name) {
            let problem = Problem::RawMeasurements { name: name.to_string() };
            return Err(ParamError::AtLine { file: file.to_string(), line, problem });
        }
        let shown = clip(name);
        let (nominal, uncertainty) = match value.split_once("+/-") {
            Some((nominal, uncertainty)) => (nominal.trim(), Some(uncertainty.trim())),
            None => (value.trim(), None),
        };
        let value = finite(&shown, if nominal.is_empty() { value.trim() } else { nominal })
            .map_err(|p| at(line, p))?;
        if let Some(u) = uncertainty {
            let bad =
                |reason| at(line, Problem::BadUncertainty { name: shown.clone(), text: clip(u), reason });
            match finite(&shown, u) {
                Ok(x) if x < 0.0 => return Err(bad("it must not be negative")),
                Ok(_) => {}
                Err(_) if u.is_empty() => return Err(bad("nothing follows `+/-`")),
                Err(_) => return Err(bad("it is not a finite number")),
            }
        }
        if HUMANCONTROL_NAMES.contains(&name) {
            extras.push(Entry { name, value, line });
        } else {
            entries.push(Entry { name, value, line });
        }
    }
    let bicycle = benchmark_from_entries(&entries, file)?;
    humancontrol_distances(&bicycle, &extras).map_err(|(line, problem)| at(line, problem))?;
    Ok(bicycle)
}

/// Checks that the front frame's parts, if the file gives them, add up to its front frame: masses
/// summed, mass centres weighted, inertias moved to the joint mass centre (parallel axes) and
/// summed.
fn front_frame_parts(entries: &[Entry], file: &str) -> Result<(), ParamError> {
    let find = |name: &str| entries.iter().find(|e| e.name == name);
    let part = |body: char| FRONT_FRAME.map(|n| find(&n.replacen('H', &body.to_string(), 1)));
    let (fork, handlebar) = (part('G'), part('S'));
    let mut given: Vec<&Entry> = fork.iter().chain(&handlebar).flatten().copied().collect();
    given.sort_by_key(|e| e.line);
    if given.is_empty() {
        return Ok(());
    }
    if given.len() < 2 * FRONT_FRAME.len() {
        let missing = FRONT_FRAME
            .iter()
            .flat_map(|n| ['G', 'S'].map(|b| n.replacen('H', &b.to_string(), 1)))
            .find(|n| find(n).is_none())
            .unwrap_or_default();
        let problem = Problem::Unpaired { given: given[0].name.to_string(), missing };
        return Err(ParamError::AtLine { file: file.to_string(), line: given[0].line, problem });
    }
    let values = |p: [Option<&Entry>; 7]| p.map(|e| e.map_or(0.0, |e| e.value));
    let [mg, xg, zg, gxx, gyy, gzz, gxz] = values(fork);
    let [ms, xs, zs, sxx, syy, szz, sxz] = values(handlebar);
    let m = mg + ms;
    let (x, z) = ((mg * xg + ms * xs) / m, (mg * zg + ms * zs) / m);
    // Each part's inertia about the joint mass centre, from its offset (dx, 0, dz) there.
    let moved = |mass: f64, dx: f64, dz: f64, [xx, yy, zz, xz]: [f64; 4]| {
        [xx + mass * dz * dz, yy + mass * (dx * dx + dz * dz), zz + mass * dx * dx, xz - mass * dx * dz]
    };
    let g = moved(mg, xg - x, zg - z, [gxx, gyy, gzz, gxz]);
    let s = moved(ms, xs - x, zs - z, [sxx, syy, szz, sxz]);
    let made = [m, x, z, g[0] + s[0], g[1] + s[1], g[2] + s[2], g[3] + s[3]];
    let inertia_scale = made[3..].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for (i, (name, expected)) in FRONT_FRAME.iter().zip(made).enumerate() {
        let e = find(name).expect("the front frame's values are required");
        let scale = match i {
            0 => m,
            1 | 2 => x.abs().max(z.abs()),
            _ => inertia_scale,
        };
        if (e.value - expected).abs() > PARTS_TOLERANCE * scale {
            let problem = Problem::PartsDisagree { name: name.to_string(), value: e.value, expected };
            return Err(ParamError::AtLine { file: file.to_string(), line: e.line, problem });
        }
    }
    Ok(())
}

/// HumanControl's `d1`, `d3` must be Moore's distances of the bicycle (to 1%: they are written
/// rounded); `v` is not checked. A disagreeing value is an error at its line.
fn humancontrol_distances(bicycle: &Benchmark, extras: &[Entry]) -> Result<(), (usize, Problem)> {
    let moore = super::benchmark::benchmark_to_moore(bicycle);
    for e in extras.iter().filter(|e| e.name != "v") {
        let expected = moore.get(e.name).expect("d1 and d3 are Moore parameters");
        if (e.value - expected).abs() > 0.01 * expected.abs() {
            let why = format!(
                "they give Moore's `{}` = {} (HumanControl's files write it rounded, within 1%)",
                e.name,
                crate::number::number(expected)
            );
            return Err((e.line, Problem::Disagrees { name: e.name.to_string(), value: e.value, why }));
        }
    }
    Ok(())
}

/// The finite number `text` is, or why not (for the value of `name`).
fn finite(name: &str, text: &str) -> Result<f64, Problem> {
    let value =
        product(text).ok_or_else(|| Problem::NotANumber { name: name.to_string(), text: clip(text) })?;
    if !value.is_finite() {
        return Err(Problem::NotFinite { name: name.to_string(), text: clip(text) });
    }
    Ok(value)
}

/// A number, or a product and quotient of numbers and `pi` (`pi/10`, `-3*pi/20`), as HumanControl's
/// files write angles.
fn product(text: &str) -> Option<f64> {
    let factor = |t: &str| match t.trim() {
        "pi" => Some(std::f64::consts::PI),
        "-pi" => Some(-std::f64::consts::PI),
        t => t.parse().ok(),
    };
    let mut value = 1.0;
    let mut rest = text;
    let mut divide = false;
    loop {
        let end = rest.find(['*', '/']).unwrap_or(rest.len());
        let x = factor(&rest[..end])?;
        value = if divide { value / x } else { value * x };
        if end == rest.len() {
            return Some(value);
        }
        divide = rest.as_bytes()[end] == b'/';
        rest = &rest[end + 1..];
    }
}

/// A benchmark bicycle from named values (of a text file or a TOML `[benchmark]` table): every
/// name known, none twice, each physical, the required ones present, the optional ones consistent.
pub(crate) fn benchmark_from_entries(entries: &[Entry], file: &str) -> Result<Benchmark, ParamError> {
    let at = |line, problem| ParamError::AtLine { file: file.to_string(), line, problem };
    for (i, e) in entries.iter().enumerate() {
        let (name, value, line) = (e.name, e.value, e.line);
        if !BENCHMARK_NAMES.contains(&name) && !OPTIONAL_NAMES.contains(&name) {
            let hint = did_you_mean(name, BENCHMARK_NAMES.iter().chain(&OPTIONAL_NAMES).copied());
            return Err(at(line, Problem::UnknownName { name: clip(name), hint }));
        }
        if let Some(first) = entries[..i].iter().find(|e| e.name == name) {
            return Err(at(line, Problem::Duplicate { name: name.to_string(), first: first.line }));
        }
        check_benchmark_value(name, value)
            .map_err(|rule| at(line, Problem::Unphysical { name: name.to_string(), value, rule }))?;
    }

    let find = |name: &str| entries.iter().find(|e| e.name == name);
    let mut values = [0.0; 26];
    for (slot, name) in values.iter_mut().zip(BENCHMARK_NAMES) {
        let missing = || {
            let rider = !entries.is_empty() && entries.iter().all(|e| RIDER_NAMES.contains(&e.name));
            let problem =
                if rider { Problem::RiderOnly } else { Problem::MissingRequired { name: name.to_string() } };
            ParamError::InFile { file: file.to_string(), problem }
        };
        *slot = find(name).ok_or_else(missing)?.value;
    }
    let mut bicycle = Benchmark::from_values(values);

    for name in ["yB", "yH"] {
        if let Some(e) = find(name).filter(|e| e.value.abs() > LATERAL_TOLERANCE) {
            let rule = "the benchmark bicycle is laterally symmetric, so it must be zero (below 1e-6 m)";
            return Err(at(
                e.line,
                Problem::Unphysical { name: name.to_string(), value: e.value, rule: rule.into() },
            ));
        }
    }
    for (name, equal_to) in [("IRzz", bicycle.IRxx), ("IFzz", bicycle.IFxx)] {
        if let Some(e) = find(name).filter(|e| (e.value - equal_to).abs() > 1e-12 * equal_to.abs()) {
            let rule = "a benchmark wheel is axisymmetric, so it must equal the `xx` inertia";
            return Err(at(
                e.line,
                Problem::Unphysical { name: name.to_string(), value: e.value, rule: rule.into() },
            ));
        }
    }
    front_frame_parts(entries, file)?;
    match (find("xcl"), find("zcl")) {
        (Some(x), Some(z)) => (bicycle.xcl, bicycle.zcl) = (Some(x.value), Some(z.value)),
        (Some(e), None) | (None, Some(e)) => {
            let missing = if e.name == "xcl" { "zcl" } else { "xcl" };
            let problem = Problem::Unpaired { given: e.name.to_string(), missing: missing.to_string() };
            return Err(at(e.line, problem));
        }
        (None, None) => {}
    }
    Ok(bicycle)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// moorepants/BicycleParameters@e061bc9:data/bicycles/Benchmark/Parameters/BenchmarkBenchmark.txt,
    /// verbatim.
    const BENCHMARK_TXT: &str = include_str!("../../tests/data/bicycleparameters/BenchmarkBenchmark.txt");

    /// moorepants/BicycleParameters@e061bc9:data/riders/Jason/Parameters/JasonRigidBenchmark.txt, verbatim:
    /// the rider alone, so not a whole bicycle.
    const JASON_RIGID_TXT: &str = "IBxx = 9.57707087143\nIBxz = -1.02983731033\nIByy = 9.71438946103\n\
        IBzz = 2.16361764694\nmB = 83.5\nxB = 0.352471843075\nyB = 2.77335755173e-08\nzB = -1.10674939861\n";

    #[test]
    fn reads_the_benchmark_file() {
        let got = parse_benchmark_text(BENCHMARK_TXT, "BenchmarkBenchmark.txt").unwrap();
        let want = Benchmark::meijaard2007();
        // The file's 21-digit lam rounds to within an ulp of PI / 10.0.
        assert!((got.lam - want.lam).abs() <= 1e-16);
        assert_eq!(Benchmark { lam: want.lam, ..got }, want);
    }

    #[test]
    fn comments_blank_lines_and_optional_names() {
        let text = format!(
            "# Davis Rigid with a lateral-force point\n\n{BENCHMARK_TXT}xcl = 0.1984375 # seat\n\
             zcl = -0.942975\n  yB = 2.77335755173e-08\nyH = 0.0\nIRzz = 0.0603\nIFzz = 0.1405+/-0.001\n"
        );
        let got = parse_benchmark_text(&text, "bike.txt").unwrap();
        assert_eq!((got.xcl, got.zcl), (Some(0.1984375), Some(-0.942975)));
    }

    /// Replaces the line starting with `name =` in the benchmark file by `line` (or drops it if empty)
    /// and checks the parse error message.
    fn check_edit(name: &str, line: &str, expected: &str) {
        let text: Vec<&str> = BENCHMARK_TXT
            .lines()
            .map(|l| if l.starts_with(&format!("{name} =")) { line } else { l })
            .filter(|l| !l.is_empty())
            .collect();
        check(&text.join("\n"), expected);
    }

    fn check(text: &str, expected: &str) {
        let err = parse_benchmark_text(text, "bike.txt").unwrap_err();
        assert_eq!(err.to_string(), expected);
    }

    #[test]
    fn humancontrol_files_load_with_their_rounded_distances_checked() {
        // HumanControl's BrowserPar.txt writes d1 = 0.963149263488, d3 = 0.0705 beside the
        // benchmark values, and BenchmarkPar.txt `lam=pi/10`.
        let text = BENCHMARK_TXT.replace("lam = 0.314159265358979323846+/-0.0", "lam=pi/10");
        let b = parse_benchmark_text(&format!("{text}\nv=1\nd1 = 0.9534\nd3=0.0321"), "bike.txt").unwrap();
        assert_eq!(b.lam, std::f64::consts::PI / 10.0);
        check(
            &format!("{text}\nd1 = 0.9"),
            "bike.txt line 28: `d1 = 0.9` disagrees with the file's other values: they give Moore's `d1` = \
             0.9534570696121849 (HumanControl's files write it rounded, within 1%)",
        );
        assert_eq!(product("-3*pi/20"), Some(-3.0 * std::f64::consts::PI / 20.0));
        assert_eq!(product("pi/"), None);
    }

    #[test]
    fn malformed_lines() {
        check_edit("mR", "mR 2.0", "bike.txt line 6: `mR 2.0` is not of the form `Name = value`");
        check_edit("mR", "= 2.0", "bike.txt line 6: `= 2.0` is not of the form `Name = value`");
        check_edit("mR", "m R = 2.0", "bike.txt line 6: `m R = 2.0` is not of the form `Name = value`");
    }

    #[test]
    fn values_that_are_not_numbers() {
        check_edit("mB", "mB = abc", "bike.txt line 11: `mB = abc` is not a number");
        check_edit("mB", "mB = ", "bike.txt line 11: `mB = ` is not a number");
        check_edit("mB", "mB = 85.0+-0.1", "bike.txt line 11: `mB = 85.0+-0.1` is not a number");
        check_edit("mB", "mB = nan+/-0.0", "bike.txt line 11: `mB = nan` is not a finite number");
        check_edit("w", "w = inf", "bike.txt line 1: `w = inf` is not a finite number");
    }

    #[test]
    fn unknown_and_repeated_names() {
        check_edit("mB", "mb = 85.0", "bike.txt line 11: unknown parameter `mb` (did you mean `mB`?)");
        check_edit("mB", "q1 = 0.9", "bike.txt line 11: unknown parameter `q1`");
        check_edit("mB", "stiffness = 1", "bike.txt line 11: unknown parameter `stiffness`");
        check(
            &format!("{BENCHMARK_TXT}\n# again\nc = 0.09\n"),
            "bike.txt line 29: `c` is given a second time (first on line 2)",
        );
    }

    #[test]
    fn missing_names_name_the_first() {
        check_edit("IHxx", "", "bike.txt: required parameter `IHxx` is missing");
        check(
            JASON_RIGID_TXT,
            "bike.txt: it holds only a rider's body (`mB`, `xB`, `zB`, `IB..`, as BicycleParameters' \
             <Rider><Bike>Benchmark.txt files), not a bicycle: give the bicycle's benchmark file, or a \
             built-in bicycle and rider as BICYCLE+RIDER",
        );
        check(
            "dF = 21.0780313+/-0.001, 21.0859688+/-0.001\n",
            "bike.txt line 1: `dF` is a raw measurement (BicycleParameters' RawData/<Bike>Measured.txt \
             form) in a file of benchmark parameters: a raw measurement file also gives the pendulum \
             periods (`TcB1`, `TtB1`, ...), and a TOML bicycle keeps its seating measurements in \
             `[measured]`",
        );
        check("", "bike.txt: required parameter `w` is missing");
    }

    #[test]
    fn unphysical_values() {
        check_edit(
            "mB",
            "mB = -85.0",
            "bike.txt line 11: `mB = -85` is not physical: a mass must be positive",
        );
        check_edit("mF", "mF = 0", "bike.txt line 24: `mF = 0` is not physical: a mass must be positive");
        check_edit(
            "rR",
            "rR = 0.0+/-0.1",
            "bike.txt line 5: `rR = 0` is not physical: a wheel radius must be positive",
        );
        check_edit(
            "IHzz",
            "IHzz = -0.007",
            "bike.txt line 21: `IHzz = -0.007` is not physical: a moment of inertia must not be negative",
        );
        // Products of inertia and coordinates may have either sign; zero inertia is allowed.
        let text = BENCHMARK_TXT.replace("IBxz = 2.4", "IBxz = -2.4").replace("IRxx = 0.0603", "IRxx = 0");
        parse_benchmark_text(&text, "bike.txt").unwrap();
    }

    #[test]
    fn fixed_and_paired_names() {
        check(
            &format!("{BENCHMARK_TXT}yB = 0.01\n"),
            "bike.txt line 27: `yB = 0.01` is not physical: the benchmark bicycle is laterally symmetric, \
             so it must be zero (below 1e-6 m)",
        );
        check(
            &format!("{BENCHMARK_TXT}IFzz = 0.2\n"),
            "bike.txt line 27: `IFzz = 0.2` is not physical: a benchmark wheel is axisymmetric, so it must \
             equal the `xx` inertia",
        );
        check(
            &format!("{BENCHMARK_TXT}zcl = -1.0\n"),
            "bike.txt line 27: `zcl` is given without `xcl`, and the one needs the other",
        );
    }
}
