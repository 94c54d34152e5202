//! Seated riders against the numbers BicycleParameters, HumanControl and the gyrobike repository
//! published. Those were computed in 2011 (and 2013) with yeadon 0.95 and the 2011 seating rules;
//! with `Emulation::Yeadon095` and `Seating::bicycleparameters_2011` they are reproduced to the
//! tolerance of the 2011 arm fit (scipy `fmin`, 1e-4 on the angles). Today's model and rules give
//! different numbers, explained term by term below.

use yeadon::{Emulation, Options};

use crate::params::{benchmark_to_moore, builtin, Benchmark};
use crate::rider::{seat, seat_with, BicycleGeometry, Contacts, Rider, Seated, Seating};

/// Each `(name, got)` against `(name, expected)` within `rel` relative error (absolute below 1).
fn check(got: &[(&str, f64)], expected: &[(&str, f64)], rel: f64) {
    for ((name, g), (n, e)) in got.iter().zip(expected) {
        assert_eq!(name, n);
        let error = (g - e).abs() / e.abs().max(1.0);
        assert!(error <= rel, "{name}: got {g:.12}, expected {e:.12}, error {error:.2e} > {rel:.0e}");
    }
}

fn rider_values(s: &Seated) -> Vec<(&'static str, f64)> {
    let r = &s.rider;
    vec![
        ("IBxx", r.IBxx),
        ("IBxz", r.IBxz),
        ("IByy", r.IByy),
        ("IBzz", r.IBzz),
        ("mB", r.mB),
        ("xB", r.xB),
        ("yB", r.yB),
        ("zB", r.zB),
    ]
}

fn rear_values(b: &Benchmark) -> Vec<(&'static str, f64)> {
    vec![
        ("mB", b.mB),
        ("xB", b.xB),
        ("zB", b.zB),
        ("IBxx", b.IBxx),
        ("IByy", b.IByy),
        ("IBzz", b.IBzz),
        ("IBxz", b.IBxz),
    ]
}

fn seated_2011(rider: &str, bicycle: &str) -> Seated {
    let options = Options { emulation: Emulation::Yeadon095, ..Options::default() };
    let rider = Rider::builtin(rider).unwrap().with_options(options);
    seat_with(&rider, &BicycleGeometry::builtin(bicycle).unwrap(), &Seating::bicycleparameters_2011())
        .unwrap()
}

/// moorepants/BicycleParameters@e061bc9:data/riders/Jason/Parameters/JasonRigidBenchmark.txt
/// (2011-12-14).
const JASON_RIGID: [(&str, f64); 8] = [
    ("IBxx", 9.57707087143),
    ("IBxz", -1.02983731033),
    ("IByy", 9.71438946103),
    ("IBzz", 2.16361764694),
    ("mB", 83.5),
    ("xB", 0.352471843075),
    ("yB", 2.77335755173e-08),
    ("zB", -1.10674939861),
];

#[test]
fn jason_on_rigid_by_the_2011_rules_is_jason_rigid_benchmark() {
    // Agreement: IBxx 3.6e-6, IBxz 5.5e-6, IByy 8.6e-7, IBzz 1.6e-5 relative; xB 7e-7, zB 3e-7. The
    // 2011 code fitted the arm angles with scipy fmin (default tolerance 1e-4), which moves the
    // inertia by ~1e-5 kg m^2 per 1e-4 rad; yB = 2.8e-8 there is that fit's left-right mismatch.
    check(&rider_values(&seated_2011("jason", "rigid")), &JASON_RIGID, 4e-5);
}

#[test]
fn jason_on_rigid_today_differs_by_the_model_and_the_seating_rules() {
    let s = seat(&Rider::builtin("jason").unwrap(), &BicycleGeometry::builtin("rigid").unwrap()).unwrap();
    let today = rider_values(&s);
    check(
        &today,
        &[
            ("IBxx", 10.496906554545),
            ("IBxz", -0.927792530774),
            ("IByy", 10.684704213823),
            ("IBzz", 2.009651967165),
            ("mB", 83.5),
            ("xB", 0.349451627462),
            ("yB", 0.0),
            ("zB", -1.094203661258),
        ],
        1e-10,
    );
    // Against the 2011 file (kg m^2, m): IBxx +0.920 (+9.6%), IBxz +0.102, IByy +0.970 (+10.0%),
    // IBzz -0.154 (-7.1%), xB -3.0 mm, zB +12.5 mm (lower). Of that, the model (acromion 0.57 not
    // 0.6, exact circle-to-stadium solids, the corrected x moment) gives IBxx +0.229, IByy +0.247,
    // IBxz -0.009; the 2014 seating rules give the rest, chiefly the heel instead of the arch on the
    // bottom bracket (IBxx +0.79, IByy +0.68) and the horizontal elbow hinge instead of no shoulder
    // rotation (IBzz -0.11).
    let differences: Vec<f64> = today.iter().zip(&JASON_RIGID).map(|((_, a), (_, b))| a - b).collect();
    let expected = [0.9198, 0.1021, 0.9703, -0.1540, 0.0, -0.0030, 0.0, 0.0125];
    for (d, e) in differences.iter().zip(expected) {
        assert!((d - e).abs() < 1e-3, "{differences:?}");
    }
}

/// moorepants/HumanControl@37107d2:parameters/RigidJasonPar.txt, the rear frame.
const RIGID_JASON: [(&str, f64); 7] = [
    ("mB", 106.4),
    ("xB", 0.348677983105),
    ("zB", -1.02687467288),
    ("IBxx", 14.6897962407),
    ("IByy", 16.4719778305),
    ("IBzz", 4.11198028556),
    ("IBxz", -0.2587197992),
];

#[test]
fn rigid_plus_jason_by_the_2011_rules_is_rigid_jason_par() {
    let s = seated_2011("jason", "rigid");
    check(&rear_values(&s.combined), &RIGID_JASON, 1e-5);
    // Everything but the rear frame is the bicycle's.
    let rigid = BicycleGeometry::builtin("rigid").unwrap().benchmark;
    assert_eq!(Benchmark { mB: rigid.mB, xB: rigid.xB, zB: rigid.zB, ..s.combined }.xH, rigid.xH);
    assert_eq!((s.combined.w, s.combined.IHxz, s.combined.xcl), (rigid.w, rigid.IHxz, rigid.xcl));
}

#[test]
fn rigidcl_plus_charlie_by_the_2011_rules_is_rigid_charlie_par() {
    // moorepants/HumanControl@37107d2:parameters/RigidclCharliePar.txt (the CSV's "RigidCharlie"):
    // this also checks the rear frame derived for Rigidcl (data/bicycles/rigidcl.toml).
    let expected = [
        ("mB", 101.7421332),
        ("xB", 0.324852427675),
        ("zB", -1.02079031039),
        ("IBxx", 14.4623896415),
        ("IByy", 16.281147054),
        ("IBzz", 4.00227424204),
        ("IBxz", -0.862570452732),
    ];
    check(&rear_values(&seated_2011("charlie", "rigidcl").combined), &expected, 1e-5);
}

/// The GyroBike with the child, moorepants/gyrobike@c2e56a9:src/matlab/gyrobike_constants_with_rider.txt,
/// in Moore form.
const GYRO_CHILD: [(&str, f64); 7] = [
    ("mc", 21.99906888),
    ("l1", 0.31752109098),
    ("l2", -0.299684967462),
    ("ic11", 0.844047309673),
    ("ic22", 0.919659350575),
    ("ic33", 0.19978486096),
    ("ic31", 0.120262519773),
];

fn moore_rear(s: &Seated) -> Vec<(&'static str, f64)> {
    let m = benchmark_to_moore(&s.combined);
    GYRO_CHILD.iter().map(|(n, _)| (*n, m.get(n).unwrap())).collect()
}

#[test]
fn gyrobike_with_the_child_is_not_reproduced() {
    // The shipped set (committed 2013-11-18) matches no combination of model and seating rules
    // tried (2011, 2013 and 2014 yeadon arithmetic; knuckles or thumb base; arch or heel; either
    // arm rule). Its child alone (rear frame minus the bicycle) sits 2.4 mm further forward and
    // 5.5 mm higher than by the 2011 rules (2.4 mm and 15 mm than by today's), with a yaw moment of
    // 0.145 kg m^2 where the variants give 0.165-0.186. By the 2011 rule (no shoulder
    // rotation) the child's hands cannot reach the GyroBike's grips at all (they stay 94.8 mm short,
    // see `warnings`), so what the 2011 fmin fit settled on is unknowable; the set may come from
    // such a fit or from unpublished code. Today's rules reach the grips.
    let today = seat(&Rider::builtin("child").unwrap(), &BicycleGeometry::builtin("gyro").unwrap()).unwrap();
    assert!(today.warnings.is_empty());
    check(
        &moore_rear(&today),
        &[
            ("mc", 21.99906888),
            ("l1", 0.311810279),
            ("l2", -0.287812924),
            ("ic11", 0.884737541),
            ("ic22", 0.923693721),
            ("ic33", 0.227706398),
            ("ic31", 0.118344714),
        ],
        1e-8,
    );
    let old = seated_2011("child", "gyro");
    assert_eq!(old.warnings.len(), 2, "{:?}", old.warnings);
    assert!(old.warnings[0].contains("94.8 mm"), "{}", old.warnings[0]);
    // Today's and the 2011 rules' numbers relative to the shipped ones: l1 -1.8% / -1.0%, l2 (its
    // magnitude) -4.0% / -1.3%, ic11 +4.8% / +0.4%, ic22 +0.4% / -4.3%, ic33 +14% / +16%, ic31
    // -1.6% / -15%.
    for (s, bounds) in
        [(&today, [0.02, 0.041, 0.05, 0.005, 0.15, 0.02]), (&old, [0.011, 0.014, 0.005, 0.044, 0.17, 0.15])]
    {
        for ((&(_, got), (name, want)), bound) in moore_rear(s).iter().zip(GYRO_CHILD).skip(1).zip(bounds) {
            let error = (got - want).abs() / want.abs();
            assert!(error < bound && error > 0.002, "{name}: {got} vs {want} ({error:.3})");
        }
    }
    // The bicycle itself is the shipped one: every parameter but the rear frame's agrees.
    let shipped = builtin("gyrobike-child").unwrap();
    let m = benchmark_to_moore(&today.combined);
    for name in ["rf", "rr", "d1", "d2", "d3", "l3", "l4", "md", "me", "mf", "ie11", "ie33", "ie31", "if22"] {
        let (a, b) = (m.get(name).unwrap(), shipped.get(name).unwrap());
        assert!((a - b).abs() <= 1e-10 * b.abs().max(1e-3), "{name}: {a} vs {b}");
    }
}

#[test]
fn the_leaning_riders_hinge_is_jasons_seat_on_the_browser() {
    // rider_lean_browser_jason (moorepants/dissertation@1a33a44 riderlean.py): the lean hinge line is
    // 1.011421527346159 m above the ground; that is the Browser's seat height from BrowserMeasured.txt
    // (hbb + (lst + lsp) sin lamst), to 1.1e-10 m.
    let browser = BicycleGeometry::builtin("browser").unwrap();
    let contacts = Contacts::of(&browser).unwrap();
    assert!((-contacts.seat.z - 1.011421527346159).abs() < 2e-10, "{}", contacts.seat.z);
    // The rest of that set (upper body G: 48.816 kg, mass centre 0.2312 m ahead of the rear contact
    // and 1.2830 m high, for a 72 kg Jason) came from Moore's earlier inertia model of Jason, not
    // Yeadon: Yeadon's Jason scaled to 72 kg and seated on the Browser puts 42.1 kg above the seat,
    // 0.262 m ahead and 1.329 m high.
    let mut jason = Rider::builtin_for("jason", Some("browser")).unwrap();
    jason.measurements.total_mass = Some(72.0);
    let s = seat(&jason, &browser).unwrap();
    use yeadon::SegmentId::*;
    let upper = s.contacts.mass_to_benchmark(&s.human.combine(&[P, T, C, A1, A2, B1, B2]));
    assert!((upper.mass - 42.105).abs() < 1e-3 && (upper.center.x - 0.2624).abs() < 1e-4);
    assert!((-upper.center.z - 1.3290).abs() < 1e-4);
    // With the hunch of the 2011 file (0.1239 rad) today's rule cannot reach the grips; that is why
    // BicycleParameters raised it to 0.175 in 2014 ("for computation's sake", its issue 19).
    jason.configuration.set("somersault", 0.123918377).unwrap();
    let err = seat(&jason, &browser).unwrap_err().to_string();
    assert_eq!(
        err,
        "rider `jason` cannot reach the grips of bicycle `browser`: it is 0.6248 m away and the arm reaches 0.6130 m"
    );
}
