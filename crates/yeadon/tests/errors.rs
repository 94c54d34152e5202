//! Bad input: one sentence naming the file, the line and the measurement or angle.

use yeadon::{Configuration, Human, Measurements, Options};

const JASON: &str = include_str!("data/JasonYeadonMeas.txt");
const FILE: &str = "JasonYeadonMeas.txt";

/// Jason's file with the line `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    assert!(JASON.contains(from), "{from}");
    JASON.replacen(from, to, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.starts_with(needle)).unwrap() + 1
}

/// Parsing and building from `text` fails with exactly `message`.
fn check(text: &str, message: &str) {
    let err = Measurements::parse(text, FILE)
        .and_then(|m| Human::new(&m, &Configuration::zero(), &Options::default()))
        .unwrap_err();
    assert_eq!(err.to_string(), message);
}

#[test]
fn negative_or_zero_measurements() {
    let line = line_of(JASON, "Ls3p");
    check(&edited("Ls3p: 90.5", "Ls3p: -3"), &format!("{FILE} line {line}: `Ls3p` must be positive, got -3"));
    check(&edited("Ls3p: 90.5", "Ls3p: 0"), &format!("{FILE} line {line}: `Ls3p` must be positive, got 0"));
}

#[test]
fn missing_measurements_and_factor() {
    check(
        &edited("Ls3p: 90.5\n", ""),
        &format!("{FILE}: measurement `Ls3p` is missing (1 of the 95 are missing)"),
    );
    check(
        &edited("measurementconversionfactor :  .01\n", ""),
        &format!("{FILE}: `measurementconversionfactor` is missing (write 1 if the measurements are in metres, 0.01 for centimetres)"),
    );
}

#[test]
fn unknown_names_and_non_numbers() {
    let line = line_of(JASON, "Ls3p");
    check(
        &edited("Ls3p: 90.5", "Ls3P: 90.5"),
        &format!("{FILE} line {line}: `Ls3P` is not a Yeadon measurement (did you mean `Ls3p`?)"),
    );
    check(
        &edited("Ls3p: 90.5", "Ls3p: 90,5"),
        &format!("{FILE} line {line}: `Ls3p` is not a number, got `90,5`"),
    );
    let dup = edited("Ls3p: 90.5", "Ls3p: 90.5\nLs3p: 91");
    check(&dup, &format!("{FILE} line {}: `Ls3p` is given a second time (first on line {line})", line + 1));
}

#[test]
fn a_perimeter_that_cannot_wrap_its_width() {
    let line = line_of(JASON, "Ls1p");
    check(
        &edited("Ls1p: 86.5", "Ls1p: 60"),
        &format!("{FILE} line {line}: perimeter `Ls1p` (0.6 m) is not more than twice the width `Ls1w` (0.317 m), so no stadium fits it"),
    );
}

#[test]
fn lengths_out_of_order() {
    let line = line_of(JASON, "Ls3L");
    check(
        &edited("Ls3L: 38.8", "Ls3L: 20"),
        &format!("{FILE} line {line}: `Ls3L` must be greater than `Ls2L`, which it is measured beyond"),
    );
}

#[test]
fn a_stadium_made_a_circle_is_a_warning_naming_it() {
    let m = Measurements::parse(&edited("Ls1p: 86.5", "Ls1p: 105"), FILE).unwrap();
    let h = Human::new(&m, &Configuration::zero(), &Options::default()).unwrap();
    let warnings: Vec<String> = h.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(
        warnings,
        ["stadium `Ls1: umbilicus`: `Ls1p`/`Ls1w` = 3.312 is not between 2 and pi, so it was made a circle of the same perimeter"]
    );
    let m = Measurements::parse(JASON, FILE).unwrap();
    assert!(Human::new(&m, &Configuration::zero(), &Options::default()).unwrap().warnings().is_empty());
}

#[test]
fn configuration_errors_name_the_file_line_and_angle() {
    let cfg = include_str!("data/JasonRigidYeadonCFG.txt");
    let bad = cfg.replace("K1K2flexion: 0.0", "K1K2flexion: -0.2");
    let line = line_of(cfg, "K1K2flexion");
    assert_eq!(
        Configuration::parse(&bad, "JasonRigidYeadonCFG.txt").unwrap_err().to_string(),
        format!("JasonRigidYeadonCFG.txt line {line}: `K1K2flexion` = -0.2 rad is outside its range [0.0000, 3.1416] rad")
    );
    let bad = cfg.replace("tilt: 0.0", "tiltt: 0.0");
    assert_eq!(
        Configuration::parse(&bad, "JasonRigidYeadonCFG.txt").unwrap_err().to_string(),
        "JasonRigidYeadonCFG.txt line 2: `tiltt` is not a Yeadon joint angle (did you mean `tilt`?)"
    );
}

#[test]
fn files_that_cannot_be_read() {
    let err = Measurements::from_file("no/such/file.txt").unwrap_err().to_string();
    assert!(err.starts_with("cannot read no/such/file.txt: "), "{err}");
}
