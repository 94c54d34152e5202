//! Riders seated on measured bicycles: against BicycleParameters' `add_rider` (today's rules, with
//! `@bicycleparameters`), with the default hunch where BicycleParameters has no configuration, on
//! bicycles from raw files and TOML, and the sentences for what cannot be seated.
//!
//! The references were computed with BicycleParameters 1.5.2 and yeadon 2.0.1 from PyPI (numpy
//! 2.4.6, scipy 1.17.1, uncertainties 3.2.3) on the data of moorepants/BicycleParameters@e061bc9
//! (`data/`, the same files as `data/bicycles` and `data/riders` here):
//! `b = Bicycle(bike, pathToData=data, forceRawCalc=True); b.add_rider(rider, reCalc=True)`, then
//! `b.riderPar['Benchmark']` (the rider) and `b.parameters['Benchmark']` (the bicycle with the rider
//! lumped into its rear frame), printed by `repr`. Its seating solve
//! (`scipy.optimize.fsolve`) ended with a largest residual of 6e-12 to 1.8e-10 m for the seven
//! pairs; for Jason on Stratos it did not converge (`ier = 4`, "not making good progress",
//! residual 8.1e-3 m) and left the elbows at A1A2extension = +0.0067 rad, outside yeadon's range
//! [-pi, 0] (it warns and goes on).

use bicycle::params::BicycleGeometry;
use bicycle::rider::{seat_with, Hunch, Rider, RiderError, Seated, Seating, DEFAULT_ELBOW_FLEXION};
use bicycle::system::load_parameters;
use yeadon::{Emulation, Options};

/// `(bicycle, rider, rider alone, bicycle with rider)`, each `[mB, xB, zB, IBxx, IBxz, IByy, IBzz]`.
type Pair = (&'static str, &'static str, [f64; 7], [f64; 7]);

/// BicycleParameters 1.5.2's `add_rider` for every pair it has a configuration file for.
const BICYCLEPARAMETERS: [Pair; 7] = [
    (
        "balanceassistv1",
        "jason",
        [
            83.50000000000001,
            0.3352609184222891,
            -1.1408922158792676,
            11.738504483083279,
            -1.5443190146856494,
            12.110105514155189,
            2.2823416202457913,
        ],
        [
            106.00000000000001,
            0.37430384487162016,
            -1.009365940238417,
            19.663439474356068,
            -3.5176015925879804,
            22.67542809114369,
            5.001000644019923,
        ],
    ),
    (
        "browser",
        "jason",
        [
            83.5,
            0.3157679154071398,
            -1.0989885659819265,
            10.985244511152874,
            -1.7021081054954874,
            11.257100519570441,
            2.2692214245607594,
        ],
        [
            93.36,
            0.31156277434955376,
            -1.0397244169145115,
            14.291736774539476,
            -1.6213588736205755,
            15.364340673706618,
            3.03998910442455,
        ],
    ),
    (
        "browserins",
        "jason",
        [
            83.5,
            0.31592307033375155,
            -1.0990432105275159,
            10.98882532860677,
            -1.700088507053379,
            11.26086093369326,
            2.2726122471564465,
        ],
        [
            98.21000000000001,
            0.30113542265213705,
            -1.0276381383431992,
            14.876324404879822,
            -1.224014014532134,
            16.628209733447697,
            4.24461182441851,
        ],
    ),
    (
        "rigid",
        "jason",
        [
            83.5,
            0.35113899458248465,
            -1.0895117284410751,
            10.705160030851657,
            -0.9395771300409074,
            10.892835142035437,
            2.0357880658489735,
        ],
        [
            106.4,
            0.3476319976804061,
            -1.0133469899952239,
            15.593290705956207,
            -0.18239688477766425,
            17.425016284189727,
            3.9833381713079943,
        ],
    ),
    (
        "gyro",
        "child",
        [
            18.960000000000004,
            0.2135401312060688,
            -0.5536981796289044,
            0.6496332532626644,
            -0.10153741215746141,
            0.6503383694063374,
            0.1753248831922859,
        ],
        [
            21.999068880000003,
            0.21563191537688317,
            -0.5144123963257243,
            0.8999331581764558,
            -0.10661448363189999,
            0.9288768312812912,
            0.21712599178012795,
        ],
    ),
    (
        "rigidcl",
        "charlie",
        [
            78.74500000000002,
            0.32805759129649736,
            -1.0880070542871572,
            10.799494409993812,
            -1.274561284617202,
            10.815398229423378,
            2.0472911318071083,
        ],
        [
            101.74213320000001,
            0.3259031461876219,
            -1.007342318096222,
            15.43706203101575,
            -0.6834345143464785,
            17.256908589516925,
            3.9495972957407512,
        ],
    ),
    (
        "rigidcl",
        "luke",
        [
            84.27300000000001,
            0.3270612608869286,
            -1.0706675620238693,
            10.168165605035782,
            -1.0904396393462013,
            10.220649057211702,
            2.094736168215415,
        ],
        [
            107.2701332,
            0.32523144029993195,
            -0.997877089149899,
            14.621686916431877,
            -0.5074993880837813,
            16.477812232595795,
            3.9967414570654496,
        ],
    ),
];

const NAMES: [&str; 7] = ["mB", "xB", "zB", "IBxx", "IBxz", "IByy", "IBzz"];

/// A rider as today's BicycleParameters builds it: yeadon 2.0.1's arithmetic.
fn as_bicycleparameters(rider: Rider) -> Rider {
    let options = Options { emulation: Emulation::Yeadon11To201, ..rider.options };
    rider.with_options(options)
}

fn seated(bicycle: &str, rider: &str, emulate: bool) -> Result<Seated, RiderError> {
    let geometry = BicycleGeometry::builtin(bicycle).unwrap();
    let mut rider = Rider::builtin_for(rider, Some(bicycle)).unwrap();
    if emulate {
        rider = as_bicycleparameters(rider);
    }
    seat_with(&rider, &geometry, &Seating::bicycleparameters())
}

fn values(s: &Seated) -> ([f64; 7], [f64; 7]) {
    let (r, c) = (&s.rider, &s.combined);
    ([r.mB, r.xB, r.zB, r.IBxx, r.IBxz, r.IByy, r.IBzz], [c.mB, c.xB, c.zB, c.IBxx, c.IBxz, c.IByy, c.IBzz])
}

/// The largest relative difference (absolute below 1) of `ours` from `theirs`.
fn worst(ours: &[f64; 7], theirs: &[f64; 7]) -> (f64, &'static str) {
    let mut worst = (0.0, "");
    for ((a, b), name) in ours.iter().zip(theirs).zip(NAMES) {
        let e = (a - b).abs() / b.abs().max(1.0);
        if e > worst.0 {
            worst = (e, name);
        }
    }
    worst
}

#[test]
fn with_its_arithmetic_every_pair_bicycleparameters_seats_is_its_add_rider() {
    for (bicycle, rider, alone, together) in BICYCLEPARAMETERS {
        let s = seated(bicycle, rider, true).unwrap();
        assert!(matches!(Rider::builtin_for(rider, Some(bicycle)).unwrap().hunch, Hunch::Configured(_)));
        let (ours_alone, ours_together) = values(&s);
        for (ours, theirs, what) in [(&ours_alone, &alone, "rider"), (&ours_together, &together, "combined")]
        {
            let (e, name) = worst(ours, theirs);
            assert!(e < 1e-9, "{rider} on {bicycle}, {what} {name}: relative difference {e:.1e}");
            eprintln!("{rider} on {bicycle}, {what}: largest relative difference {e:.1e} ({name})");
        }
    }
}

#[test]
fn the_exact_model_differs_from_bicycleparameters_by_yeadons_slips() {
    // Today's rules with the exact Yeadon model: the rider's inertia moves by up to a few percent,
    // the slips of yeadon 2.0.1 (the x moment, the acromion level, the stadium solids).
    let mut largest: f64 = 0.0;
    for (bicycle, rider, alone, _) in BICYCLEPARAMETERS {
        let (ours, _) = values(&seated(bicycle, rider, false).unwrap());
        assert!((ours[0] - alone[0]).abs() < 1e-12 * alone[0], "the mass is the measured mass");
        for i in [3, 5, 6] {
            largest = largest.max(((ours[i] - alone[i]) / alone[i]).abs());
        }
    }
    // 2.05% (IBxx of Jason on the Balance Assist, as README's 2.0% for the Rigid).
    assert!((largest - 0.0205).abs() < 5e-4, "largest relative difference {largest}");
    eprintln!("exact model against yeadon 2.0.1's arithmetic: largest relative difference {largest:.2e}");
}

#[test]
fn the_parameter_grammar_names_bicycleparameters_arithmetic() {
    let (_, together) = values(&seated("rigid", "jason", true).unwrap());
    let set = load_parameters("rigid+jason@bicycleparameters", None).unwrap();
    let combined = bicycle::params::moore_to_benchmark(&set).unwrap();
    let theirs =
        [combined.mB, combined.xB, combined.zB, combined.IBxx, combined.IBxz, combined.IByy, combined.IBzz];
    let (e, name) = worst(&theirs, &together);
    assert!(e < 1e-12, "{name}: {e:e}");
    assert!(set.source.contains("JasonRigidYeadonCFG.txt"), "{}", set.source);
}

#[test]
fn jason_on_stratos_cannot_reach_the_grips() {
    // BicycleParameters' solve does not converge here (see the top: it stretches the elbow past
    // straight); ours says why: with the Stratos file's hunch the grips are 26 mm beyond his reach.
    for emulate in [true, false] {
        let err = seated("stratos", "jason", emulate).unwrap_err().to_string();
        assert_eq!(
            err,
            "rider `jason` cannot reach the grips of bicycle `stratos`: it is 0.6388 m away and the arm \
             reaches 0.6130 m"
        );
    }
}

#[test]
fn without_a_configuration_file_the_hunch_bends_the_elbows_by_the_default() {
    for (bicycle, rider) in
        [("crescendo", "jason"), ("browser", "mont"), ("yellow", "aurelia"), ("rigid", "chris")]
    {
        assert_eq!(Rider::builtin_for(rider, Some(bicycle)).unwrap().hunch, Hunch::Default);
        let s = seated(bicycle, rider, false).unwrap();
        let flexion = -s.configuration.get("A1A2extension").unwrap();
        let hunch = s.configuration.get("somersault").unwrap();
        assert!((flexion - DEFAULT_ELBOW_FLEXION).abs() < 1e-9, "{rider} on {bicycle}: elbow {flexion}");
        assert!(hunch > 0.0 && hunch < 1.3, "{rider} on {bicycle}: hunch {hunch}");
    }
}

#[test]
fn a_bicycle_without_seating_measurements_gets_the_default_ones_with_a_warning() {
    let s = seated("fisher", "chris", false).unwrap();
    assert!(
        s.warnings.iter().any(|w| w.contains("`fisher` has no seating measurements")),
        "{:?}",
        s.warnings
    );
    let set = load_parameters("fisher+chris", None).unwrap();
    assert!(set.warnings().iter().any(|w| w.contains("default ones")), "{:?}", set.warnings());
}

#[test]
fn every_model_that_takes_a_rider_takes_one_on_a_measured_bicycle_from_files() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/data");
    let (bike, meas, cfg) = (
        format!("{dir}/bicycles/RigidMeasured.txt"),
        format!("{dir}/riders/JasonYeadonMeas.txt"),
        format!("{dir}/riders/JasonRigidYeadonCFG.txt"),
    );
    for model in ["whipple", "lean", "arms", "lateral+lean"] {
        // From the files, the rider's configuration named: the built-in pair, to the last bit.
        let files = bicycle::System::new(model, &format!("{bike}+{meas}+{cfg}"), &[]).unwrap();
        let builtin = bicycle::System::new(model, "rigid+jason", &[]).unwrap();
        assert_eq!(files.p(), builtin.p(), "{model}");
    }
    // Without the configuration file the rider's file takes the default hunch.
    let set = load_parameters(&format!("{bike}+{meas}"), None).unwrap();
    assert!(set.source.contains("the default hunch"), "{}", set.source);
}

#[test]
fn what_a_raw_file_gives_and_nothing_uses_is_named_in_a_warning() {
    let text = include_str!("../data/bicycles/GyroMeasured.txt");
    let gyro = BicycleGeometry::from_measured_text(text, "GyroMeasured.txt", "gyro", "a test").unwrap();
    let line = text.lines().position(|l| l.starts_with("aB4")).unwrap() + 1;
    let typo =
        BicycleGeometry::from_measured_text(&format!("{text}TcB2 = 1.0\nmassB = 3\n"), "mine.txt", "x", "x")
            .unwrap();
    assert_eq!(
        gyro.moore_set().warnings(),
        [format!(
            "GyroMeasured.txt line {line}: `aB4` is ignored: there is no hanging angle `alphaB4` beside it"
        )]
    );
    let n = text.lines().count();
    assert_eq!(
        typo.moore_set().warnings()[1..],
        [
            format!(
                "mine.txt line {}: `TcB2` is ignored: the compound pendulum's period is `TcB1`, of the first \
                 orientation (`2` is not)",
                n + 1
            ),
            format!("mine.txt line {}: `massB` is not one of BicycleParameters' raw measurements", n + 2),
        ]
    );
    // The built-in Gyro is the same numbers, without the warning (its README says so).
    assert!(BicycleGeometry::builtin("gyro").unwrap().moore_set().warnings().is_empty());
}

/// The lumped rear frame's uncertainties are BicycleParameters' (1.5.2, `add_rider(reCalc=True)` on
/// the raw Rigid with Jason, `forceRawCalc=True`, printed with `repr`): the rider exact, the
/// bicycle frame's deviations carried through the parallel-axis sums. To 1e-6 of each deviation
/// (the nominal values differ by up to 1.6e-10, which moves the deviations by about as much).
#[test]
fn the_lumped_rear_frame_keeps_bicycleparameters_uncertainties() {
    let bp = [
        ("mB", 0.01),
        ("xB", 0.0014854657966601587),
        ("zB", 0.0010259531395554174),
        ("IBxx", 0.0634411991068685),
        ("IByy", 0.05538365967871407),
        ("IBzz", 0.02101113824792293),
        ("IBxz", 0.04216483359476312),
    ];
    let s = seated("rigid", "jason", true).unwrap();
    let geometry = BicycleGeometry::builtin("rigid").unwrap();
    let measured = geometry.measured.as_ref().unwrap();
    let rear = bicycle::rider::REAR_FRAME.map(|n| measured.get(n).unwrap().clone());
    let part = s.contacts.mass_to_benchmark(s.human.mass_properties());
    let lumped = bicycle::rider::lump_uncertain(&rear, &part);
    for ((name, want), got) in bp.iter().zip(&lumped) {
        let nominal = match *name {
            "mB" => s.combined.mB,
            "xB" => s.combined.xB,
            "zB" => s.combined.zB,
            "IBxx" => s.combined.IBxx,
            "IByy" => s.combined.IByy,
            "IBzz" => s.combined.IBzz,
            _ => s.combined.IBxz,
        };
        assert!(
            (got.value() - nominal).abs() < 1e-12 * nominal.abs().max(1.0),
            "{name}: {} vs {nominal}",
            got.value()
        );
        assert!(
            (got.std_dev() / want - 1.0).abs() < 1e-6,
            "{name}: {} vs BicycleParameters' {want}",
            got.std_dev()
        );
    }
}
