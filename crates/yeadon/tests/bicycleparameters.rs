//! Every rider that BicycleParameters ships (its `data/riders/*/RawData`, verbatim, here and in
//! `crates/bicycle/data/riders`): each measurement file builds a body, each configuration file
//! poses its rider.

use approx::relative_eq;
use std::path::PathBuf;

use yeadon::{Human, Measurements, Options};

/// A file of this crate's test data, or of the bicycle crate's riders.
fn path(file: &str) -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let local = here.join("tests/data").join(file);
    if local.exists() {
        local
    } else {
        here.join("../bicycle/data/riders").join(file)
    }
}

/// Each rider with its configuration files (none: the zero configuration only).
const RIDERS: [(&str, &[&str]); 7] = [
    ("Aurelia", &[]),
    ("Charlie", &["CharlieRigidclYeadonCFG.txt"]),
    ("Child", &["ChildGyroYeadonCFG.txt"]),
    ("Chris", &[]),
    (
        "Jason",
        &[
            "JasonBalanceassistv1YeadonCFG.txt",
            "JasonBrowserYeadonCFG.txt",
            "JasonBrowserinsYeadonCFG.txt",
            "JasonRigidYeadonCFG.txt",
            "JasonStratosYeadonCFG.txt",
        ],
    ),
    ("Luke", &["LukeRigidclYeadonCFG.txt"]),
    ("Mont", &[]),
];

#[test]
fn every_rider_and_configuration_loads() {
    for (rider, configurations) in RIDERS {
        let meas = path(&format!("{rider}YeadonMeas.txt"));
        let zero = Human::from_files(&meas, None, &Options::default()).unwrap_or_else(|e| panic!("{e}"));
        // Adults of 50-110 kg and a child; nothing of a body is zero or non-finite.
        let mass = zero.mass();
        assert!(mass.is_finite() && (15.0..120.0).contains(&mass), "{rider}: {mass} kg");
        for cfg in configurations {
            let posed = Human::from_files(&meas, Some(&path(cfg)), &Options::default())
                .unwrap_or_else(|e| panic!("{cfg}: {e}"));
            assert!(relative_eq!(posed.mass(), mass, max_relative = 1e-9), "{cfg}: posing keeps the mass");
        }
    }
}

#[test]
fn yeadons_no_total_mass_is_read_as_none() {
    // Aurelia's file says `totalmass: -1`, what the yeadon package writes when no mass was
    // measured (its default, kept by write_measurements); the package then scales nothing.
    let aurelia = Measurements::from_file(path("AureliaYeadonMeas.txt")).unwrap();
    assert_eq!(aurelia.total_mass, None);
    let text = std::fs::read_to_string(path("AureliaYeadonMeas.txt")).unwrap();
    let err = Measurements::parse(&text.replace("totalmass: -1", "totalmass: -2"), "a.txt").unwrap_err();
    assert_eq!(err.to_string(), "a.txt line 73: `totalmass` must be positive, got -2");
    let jason = Measurements::from_file(path("JasonYeadonMeas.txt")).unwrap();
    assert!(jason.total_mass.is_some_and(|m| m > 0.0));
}
