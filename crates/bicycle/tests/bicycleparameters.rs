//! Every benchmark file that BicycleParameters ships (`tests/data/bicycleparameters`, verbatim): the
//! measured bicycles load, with a warning where a measured inertia is a little outside the triangle
//! inequality; the extra bodies a file lists are understood; the one unphysical file is refused.

use bicycle::modes::eigenvalues_at;
use bicycle::params::ParameterSet;
use bicycle::System;

/// The path of a file of `tests/data/bicycleparameters`.
fn file(name: &str) -> String {
    format!("{}/tests/data/bicycleparameters/{name}", env!("CARGO_MANIFEST_DIR"))
}

/// The Whipple bicycle with the file `name`'s parameters, and its warnings.
fn whipple(name: &str) -> Result<(System, Vec<String>), String> {
    let system = System::new("whipple", &file(name), &[]).map_err(|e| e.to_string())?;
    let warnings = system.warnings();
    Ok((system, warnings))
}

/// The measured (and published) bicycles, each with the body whose inertia breaks the triangle
/// inequality and by how much, if one does.
const MEASURED: [(&str, Option<(&str, &str)>); 11] = [
    ("Balanceassistv1Benchmark.txt", None),
    ("BenchmarkBenchmark.txt", None),
    // Rear frame principal moments 0.481, 0.806, 1.316: 1.316 exceeds 1.287 by 2.3%.
    ("BrowserBenchmark.txt", Some(("the rear frame", "2.3%"))),
    ("BrowserinsBenchmark.txt", None),
    ("CrescendoBenchmark.txt", None),
    ("FisherBenchmark.txt", None),
    ("PistaBenchmark.txt", None),
    ("RigidBenchmark.txt", None),
    ("SilverBenchmark.txt", None),
    // Front frame principal moments 0.026, 0.120, 0.148: 0.148 exceeds 0.146 by 1.6%.
    ("YellowBenchmark.txt", Some(("the front frame", "1.6%"))),
    // Front frame principal moments 0.027, 0.120, 0.150: 0.150 exceeds 0.146 by 2.4%.
    ("YellowrevBenchmark.txt", Some(("the front frame", "2.4%"))),
];

#[test]
fn every_measured_bicycle_loads_and_is_analysed() {
    for (name, broken) in MEASURED {
        let (system, warnings) = whipple(name).unwrap_or_else(|e| panic!("{name} is refused: {e}"));
        match broken {
            None => assert!(warnings.is_empty(), "{name}: {warnings:?}"),
            Some((body, by)) => {
                assert_eq!(warnings.len(), 1, "{name}: {warnings:?}");
                let w = &warnings[0];
                assert!(w.starts_with(&format!("the inertia of {body} ")), "{name}: {w}");
                assert!(w.contains(&format!("exceeds the sum of the other two by {by}")), "{name}: {w}");
            }
        }
        let eigenvalues = eigenvalues_at(&system, 5.0).unwrap();
        assert_eq!(eigenvalues.len(), 4, "{name}");
        assert!(eigenvalues.iter().all(|z| z.re.is_finite() && z.im.is_finite()), "{name}");
    }
}

#[test]
fn the_unphysical_file_keeps_its_error() {
    let err = whipple("TmsBenchmark.txt").unwrap_err();
    let expected = format!(
        "{} line 5: `rR = 0` is not physical: a wheel radius must be positive",
        file("TmsBenchmark.txt")
    );
    assert_eq!(err, expected);
}

/// The Rigid's file with `edit` applied to its text, as a file of its own.
fn edited_rigid(name: &str, edit: impl Fn(&str) -> String) -> String {
    let text = edit(&std::fs::read_to_string(file("RigidBenchmark.txt")).unwrap());
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bicycleparameters");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn the_front_frame_parts_of_the_rigid_are_read_and_checked() {
    // The Rigid lists its front frame's fork S and handlebar G beside the front frame H they make:
    // read and used (no value of the file goes unused), and H must be what they make.
    let rigid = ParameterSet::load(&file("RigidBenchmark.txt")).unwrap();
    let without_parts = edited_rigid("RigidNoParts.txt", |text| {
        text.lines().filter(|l| !l.contains('G') && !l.contains('S')).map(|l| format!("{l}\n")).collect()
    });
    let plain = ParameterSet::load(&without_parts).unwrap();
    assert_eq!(rigid.iter().collect::<Vec<_>>(), plain.iter().collect::<Vec<_>>());

    let wrong = edited_rigid("RigidWrongHandlebar.txt", |text| text.replace("mG = 3.35", "mG = 3.45"));
    let err = ParameterSet::load(&wrong).unwrap_err().to_string();
    assert_eq!(
        err,
        format!(
            "{wrong} line 27: `mH = 5.4` is not the front frame that the file's fork (S) and handlebar \
             (G) make, which have 5.5"
        )
    );
    let wrong = edited_rigid("RigidWrongInertia.txt", |text| text.replace("IGxx = 0.0497", "IGxx = 0.0597"));
    let err = ParameterSet::load(&wrong).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{wrong} line 11: `IHxx = 0.343873849682` is not the front frame")),
        "{err}"
    );

    let partial = edited_rigid("RigidNoHandlebarMass.txt", |text| {
        text.lines().filter(|l| !l.starts_with("mS ")).map(|l| format!("{l}\n")).collect()
    });
    let err = ParameterSet::load(&partial).unwrap_err().to_string();
    assert_eq!(err, format!("{partial} line 7: `IGxx` is given without `mS`, and the one needs the other"));
}

#[test]
fn a_benchmark_bicycle_without_a_wheelbase_is_refused() {
    let zero = edited_rigid("RigidNoWheelbase.txt", |text| {
        text.replace("w = 1.06378677685+/-0.000166142163674", "w = 0.0+/-0.0")
    });
    let err = ParameterSet::load(&zero).unwrap_err().to_string();
    assert_eq!(err, format!("{zero} line 32: `w = 0` is not physical: the wheelbase must be positive"));
    let sunk = edited_rigid("RigidSunk.txt", |text| text.replace("zH = -0.98585673135", "zH = 0.2"));
    let err = ParameterSet::load(&sunk).unwrap_err().to_string();
    assert_eq!(
        err,
        format!(
            "{sunk} line 39: `zH = 0.2` is not physical: the front frame's mass centre must be above the ground, \
             where z (down) is negative"
        )
    );
}

#[test]
fn an_inertia_far_outside_the_triangle_inequality_is_refused() {
    // The Browser's rear frame with its largest moment 15% beyond the sum of the other two.
    let err = System::new("whipple", &file("BrowserBenchmark.txt"), &[("ic22".to_string(), 1.48)])
        .unwrap_err()
        .to_string();
    assert!(
        err.starts_with("the inertia of the rear frame (ic11, ic22, ic33, ic31) is not physical"),
        "{err}"
    );
    assert!(err.ends_with("its largest exceeds the sum of the other two by 15%, more than the 10% a measured inertia may (the triangle inequality)"), "{err}");
}

#[test]
fn a_riders_file_says_what_it_is_and_a_raw_measurement_file_is_its_bicycle() {
    let err = whipple("JasonRigidBenchmark.txt").unwrap_err();
    assert!(
        err.starts_with(&format!("{}: it holds only a rider's body", file("JasonRigidBenchmark.txt"))),
        "{err}"
    );
    let raw = format!("{}/data/bicycles/RigidMeasured.txt", env!("CARGO_MANIFEST_DIR"));
    let from_file = System::new("whipple", &raw, &[]).unwrap();
    assert_eq!(from_file.p(), System::new("whipple", "rigid", &[]).unwrap().p());
    // Silver's raw file holds only its seating measurements: no bicycle, and the sentence says why.
    let silver = format!("{}/data/bicycles/SilverMeasured.txt", env!("CARGO_MANIFEST_DIR"));
    let err = System::new("whipple", &silver, &[]).unwrap_err().to_string();
    // (A long path is clipped in the message, so only its sentence is compared.)
    assert!(err.contains(": it holds only seating measurements"), "{err}");
}
