//! Benchmark parameters from BicycleParameters' raw measurement files (`params::measured`) against
//! BicycleParameters' own results.
//!
//! The raw files are `data/bicycles/<Bike>/RawData/<Bike>Measured.txt` of
//! moorepants/BicycleParameters@e061bc9 (copied verbatim into the crate's `data/bicycles/`, where
//! they are the built-in bicycles, which these tests check); for
//! this computation e061bc9 is BicycleParameters 1.5.2 (the research brief,
//! `docs/research/bicycleparameters-raw-measurements.md`, section 0.1). References:
//!
//! - the shipped `Parameters/<Bike>Benchmark.txt` files (`data/bicycleparameters/`), which 1.5.2
//!   reproduces from the raw files to their 12 significant digits (brief, section 4): Browser,
//!   Browserins, Crescendo, Fisher, Pista, Yellow, Yellowrev, Rigid, and Balanceassistv1, whose
//!   file is rounded by the `uncertainties` package's `str` (the uncertainty to one or two
//!   significant digits, the value to its last digit);
//! - for the bicycles without such a file (Gyro, Rigidcl, Stratos) and for Balanceassistv1 at full
//!   precision, the values BicycleParameters 1.5.2 (uncertainties 3.2.3, numpy 2.4.6) computes from
//!   the same raw files, at full precision (`data/bicycleparameters/computed-1.5.2.txt`: values and
//!   standard deviations as Python's `repr` prints them);
//! - correlations and covariances between results that 1.5.2 computes (`uncertainties`'
//!   `correlation_matrix`, `covariance_matrix`), brief section 3.9: correlations to 6 decimals,
//!   covariances to 7 significant digits.

use std::path::PathBuf;

use bicycle::params::{benchmark_from_measured, BicycleGeometry, MeasuredBenchmark};

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/bicycleparameters").join(name)
}

fn raw(bike: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(format!("data/bicycles/{bike}Measured.txt"))
}

/// The built-in bicycle `bike` (BicycleParameters' name), as computed from its raw file.
fn computed(bike: &str) -> MeasuredBenchmark {
    let builtin = BicycleGeometry::builtin(&bike.to_lowercase()).unwrap();
    builtin.measured.expect("a built-in computed from raw measurements")
}

/// A reference value: its name, nominal value and standard deviation as written.
struct Reference {
    name: String,
    value: String,
    std: String,
}

fn number(text: &str) -> f64 {
    text.trim().parse().unwrap_or_else(|_| panic!("`{text}` is not a number"))
}

/// `name = value+/-std` lines of a shipped benchmark file.
fn shipped(bike: &str) -> Vec<Reference> {
    let text = std::fs::read_to_string(data(&format!("{bike}Benchmark.txt"))).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let (name, rest) = line.split_once('=').unwrap();
            // Balanceassistv1's exact `g` has no uncertainty written.
            let (value, std) = rest.split_once("+/-").unwrap_or((rest, "0"));
            Reference { name: name.trim().into(), value: value.trim().into(), std: std.trim().into() }
        })
        .collect()
}

/// Relative difference, against the reference's magnitude.
fn relative(ours: f64, reference: f64) -> f64 {
    if reference == 0.0 {
        ours.abs()
    } else {
        ((ours - reference) / reference).abs()
    }
}

/// Checks every shipped value to `tolerance` relative, nominal and standard deviation, and that the
/// computation gives no value the file lacks but those in `extra`; returns the largest differences.
fn check_exact(bike: &str, extra: &[&str], tolerance: f64) -> (f64, f64) {
    let ours = computed(bike);
    let references = shipped(bike);
    let (mut worst_value, mut worst_std) = (0.0f64, 0.0f64);
    for r in &references {
        let x = ours.get(&r.name).unwrap_or_else(|| panic!("{bike}: no `{}` computed", r.name));
        let (dv, ds) = (relative(x.value(), number(&r.value)), relative(x.std_dev(), number(&r.std)));
        assert!(dv <= tolerance, "{bike} {}: {} vs {} ({dv:e})", r.name, x.value(), r.value);
        assert!(ds <= tolerance, "{bike} {} std: {} vs {} ({ds:e})", r.name, x.std_dev(), r.std);
        worst_value = worst_value.max(dv);
        worst_std = worst_std.max(ds);
    }
    for (name, _) in &ours.values {
        assert!(
            references.iter().any(|r| r.name == *name) || extra.contains(name),
            "{bike}: `{name}` is computed but not in the shipped file"
        );
    }
    (worst_value, worst_std)
}

/// The 12 significant digits of Python 2's `str`, which the 2011 files carry, round to 5e-12
/// relative; 1e-9 is the tolerance.
const TOLERANCE: f64 = 1e-9;

#[test]
fn delft_bicycles_reproduce_their_shipped_files() {
    for bike in ["Browser", "Browserins", "Crescendo", "Fisher", "Pista", "Yellow", "Yellowrev"] {
        let (value, std) = check_exact(bike, &[], TOLERANCE);
        eprintln!("{bike}: largest relative difference {value:.1e} (nominal), {std:.1e} (std)");
    }
}

#[test]
fn the_rigid_reproduces_its_shipped_file_with_fork_and_handlebar() {
    // The code has written the lateral-force point since 2011-11-17, after the file was made.
    let (value, std) = check_exact("Rigid", &["xcl", "zcl"], TOLERANCE);
    eprintln!("Rigid: largest relative difference {value:.1e} (nominal), {std:.1e} (std)");
    let rigid = computed("Rigid");
    assert_eq!(rigid.get("xcl").unwrap().value(), 0.1984375);
    assert_eq!(rigid.get("zcl").unwrap().std_dev(), 0.0);
}

/// Half a unit in the last decimal written in `text` (`-0.038` gives 0.0005), plus round-off.
fn half_last_digit(text: &str) -> f64 {
    let mantissa = text.split(['e', 'E']).next().unwrap();
    let exponent: i32 = text.split(['e', 'E']).nth(1).map_or(0, |e| e.parse().unwrap());
    let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len()) as i32;
    0.5 * 10f64.powi(exponent - decimals) * (1.0 + 1e-9)
}

#[test]
fn balanceassistv1_reproduces_its_rounded_shipped_file() {
    // Written in 2024 by `uncertainties`' `str`: the standard deviation rounded to one or two
    // significant digits and the value to the same decimal, so each must agree to half a unit in
    // the last digit written (7e-3 relative for IHxz = -0.038+/-0.007, the worst).
    let ours = computed("Balanceassistv1");
    for r in shipped("Balanceassistv1") {
        let x = ours.get(&r.name).unwrap();
        let (value, std) = (number(&r.value), number(&r.std));
        assert!(
            (x.value() - value).abs() <= half_last_digit(&r.value),
            "{}: {} vs {}",
            r.name,
            x.value(),
            r.value
        );
        assert!(
            (x.std_dev() - std).abs() <= half_last_digit(&r.std),
            "{} std: {} vs {}",
            r.name,
            x.std_dev(),
            r.std
        );
    }
    // Its `g` is written without an uncertainty: exact.
    assert_eq!(ours.get("g").unwrap().std_dev(), 0.0);
}

/// BicycleParameters 1.5.2's own results at full precision for the bicycles whose shipped files are
/// missing or rounded (`data/bicycleparameters/computed-1.5.2.txt`, which says how they were made).
const COMPUTED: &str = include_str!("data/bicycleparameters/computed-1.5.2.txt");

#[test]
fn the_other_bicycles_reproduce_bicycleparameters_to_full_precision() {
    let mut bikes = 0;
    for line in COMPUTED.lines().filter(|l| !l.starts_with('#')) {
        let (bike, values) = line.split_once(' ').unwrap();
        let ours = computed(bike);
        let mut names: Vec<&str> = Vec::new();
        let (mut worst_value, mut worst_std) = (0.0f64, 0.0f64);
        for item in values.split(' ') {
            let (name, rest) = item.split_once('=').unwrap();
            let (value, std) = rest.split_once('/').unwrap();
            let x = ours.get(name).unwrap_or_else(|| panic!("{bike}: no `{name}` computed"));
            let (dv, ds) = (relative(x.value(), number(value)), relative(x.std_dev(), number(std)));
            assert!(dv <= TOLERANCE, "{bike} {name}: {} vs {value} ({dv:e})", x.value());
            assert!(ds <= TOLERANCE, "{bike} {name} std: {} vs {std} ({ds:e})", x.std_dev());
            (worst_value, worst_std) = (worst_value.max(dv), worst_std.max(ds));
            names.push(name);
        }
        let mut ours_names: Vec<&str> = ours.values.iter().map(|(n, _)| *n).collect();
        ours_names.sort_unstable();
        names.sort_unstable();
        assert_eq!(ours_names, names, "{bike}: the same quantities");
        eprintln!("{bike}: largest relative difference {worst_value:.1e} (nominal), {worst_std:.1e} (std)");
        bikes += 1;
    }
    assert_eq!(bikes, 4);
}

/// Correlations and covariances from BicycleParameters 1.5.2 (brief, section 3.9).
const CORRELATIONS: &str = "
| Browser | xB, zB | -0.063951 | -5.250313e-07 |
| Browser | IBxx, IBxz | -0.796985 | -2.264603e-06 |
| Browser | IBxx, IBzz | 0.636118 | 5.202757e-06 |
| Browser | IBxx, IByy | -0.012266 | -1.216954e-07 |
| Browser | lam, c | 0.767283 | 4.538794e-06 |
| Browser | rF, c | 0.030517 | 6.331323e-09 |
| Browser | xH, zH | -0.291413 | -2.950890e-06 |
| Browser | IHxx, IHzz | 0.109776 | 1.027024e-07 |
| Browser | IFxx, IRxx | 0.999999 | 1.323519e-07 |
| Browser | IFyy, IRyy | 0.081516 | 1.407525e-07 |
| Browser | mB, IByy | 0.666253 | 5.340349e-05 |
| Rigid | lam, w | -0.005948 | -3.207260e-10 |
| Rigid | lam, rF | 0 | 0 |
| Rigid | lam, c | 0.798766 | 3.742577e-08 |
| Rigid | w, c | -0.539386 | -1.293672e-08 |
| Rigid | rF, rR | 0 | 0 |
| Rigid | xB, zB | 0.981355 | 3.227661e-05 |
| Rigid | IBxx, IBzz | -0.360160 | -7.790172e-05 |
| Rigid | xH, xG | 0.963618 | 2.619826e-06 |
| Rigid | IHxx, IGxx | 0.158874 | 8.317161e-08 |
| Rigid | mH, mG | 0.707107 | 1.000000e-04 |
| Gyro | xH, zH | -0.351658 | -3.858659e-07 |
| Gyro | IHxx, IHzz | -0.153399 | -1.379598e-09 |
| Gyro | IHxx, IHxz | 0.512445 | 7.454863e-09 |
| Balanceassistv1 | lam, w | -0.011401 | -2.321567e-06 |
| Balanceassistv1 | xB, zB | 0.026868 | 4.769937e-06 |
| Balanceassistv1 | IBxx, IBzz | -0.652955 | -3.474021e-04 |
| Balanceassistv1 | IFyy, IRyy | 0 (g exact) | 0 |
";

#[test]
fn correlations_are_kept_as_uncertainties_keeps_them() {
    for row in CORRELATIONS.lines().filter(|l| l.starts_with('|')) {
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        let bike = computed(cells[0]);
        let (a, b) = cells[1].split_once(", ").unwrap();
        let (x, y) = (bike.get(a).unwrap(), bike.get(b).unwrap());
        let correlation: f64 = number(cells[2].trim_end_matches(" (g exact)"));
        let covariance = number(cells[3]);
        let (ours_corr, ours_cov) = (x.correlation(y), x.covariance(y));
        // Correlations are written to 6 decimals, covariances to 7 significant digits.
        assert!((ours_corr - correlation).abs() <= 5.000001e-7, "{row}: correlation {ours_corr}");
        assert!(
            (ours_cov - covariance).abs() <= 5.000001e-7 * covariance.abs(),
            "{row}: covariance {ours_cov:e}"
        );
    }
}

#[test]
fn bad_measurements_are_one_sentence_naming_file_and_line() {
    let path = raw("Browser");
    let text = std::fs::read_to_string(&path).unwrap();
    let file = "BrowserMeasured.txt";

    let without_period: String =
        text.lines().filter(|l| !l.starts_with("TcH1")).map(|l| format!("{l}\n")).collect();
    let err = benchmark_from_measured(&without_period, file).unwrap_err();
    assert_eq!(err.to_string(), "BrowserMeasured.txt: required parameter `TcH1` is missing");

    let malformed = text.replace("mB = 9.86+/-0.02", "mB 9.86+/-0.02");
    let line = text.lines().position(|l| l.starts_with("mB =")).unwrap() + 1;
    let err = benchmark_from_measured(&malformed, file).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("BrowserMeasured.txt line {line}: `mB 9.86+/-0.02` is not of the form `Name = value`")
    );

    let negative = text.replace("mB = 9.86+/-0.02", "mB = -9.86+/-0.02");
    let err = benchmark_from_measured(&negative, file).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!("BrowserMeasured.txt line {line}: `mB = -9.86` is not physical: a mass must be positive")
    );

    let two: String = text.lines().filter(|l| !l.starts_with("alphaB3")).map(|l| format!("{l}\n")).collect();
    let err = benchmark_from_measured(&two, file).unwrap_err();
    let alpha = text.lines().position(|l| l.starts_with("alphaB1")).unwrap() + 1;
    assert_eq!(
        err.to_string(),
        format!(
            "BrowserMeasured.txt line {alpha}: part `B` hung in 2 orientation(s) (`alphaB1`, `alphaB2`, ...), \
             and its mass centre and in-plane inertia need at least 3"
        )
    );

    let line_of = |name: &str| text.lines().position(|l| l.starts_with(name)).unwrap() + 1;
    for period in ["TtB2 = 0+/-0.01", "TcB1 = -1.7+/-0.01"] {
        let name = period.split(' ').next().unwrap();
        let original = text.lines().find(|l| l.starts_with(name)).unwrap();
        let err = benchmark_from_measured(&text.replace(original, period), file).unwrap_err().to_string();
        let value = period.split(' ').nth(2).unwrap().split("+/-").next().unwrap();
        assert_eq!(
            err,
            format!(
                "BrowserMeasured.txt line {}: `{name} = {value}` is not physical: a pendulum's period must be positive",
                line_of(name)
            )
        );
    }

    // A torsional period far too long for the frame's other two: no inertia tensor fits them.
    let long = text.replace("TtB2 = 2.37671750273", "TtB2 = 9.0");
    let err = benchmark_from_measured(&long, file).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!(
            "BrowserMeasured.txt line {}: part `B`'s inertia tensor from its pendulum periods",
            line_of("TtB1")
        )) && err.contains("is not positive definite (Ixx = ")
            && err.ends_with("a period or an angle is wrong"),
        "{err}"
    );

    // Pendulum arms whose lines meet 0.2 m under the ground (0.3 m ahead of the rear contact).
    let low = text.replace("aB1 = 0.098", "aB1 = -0.6101").replace("aB2 = 0.169", "aB2 = 0.5055");
    let low = low.replace("aB3 = -0.294", "aB3 = 0.3467");
    let err = benchmark_from_measured(&low, file).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!(
            "BrowserMeasured.txt line {}: `zB` computed from `alphaB1`",
            line_of("alphaB1")
        )) && err.ends_with("part `B`'s mass centre must be above the ground, where z (down) is negative"),
        "{err}"
    );
}
