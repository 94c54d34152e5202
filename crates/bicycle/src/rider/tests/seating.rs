//! The seated pose does what it promises (hands on grips, feet on the bottom bracket, hinge
//! horizontal, torso as configured, right mirroring left), and bad input is one sentence.

use nalgebra::Vector3;
use yeadon::{Landmark, Options, SegmentId, Side};

use crate::rider::{
    seat, seat_with, yeadon_to_benchmark, BicycleGeometry, Contacts, FootPoint, HandPoint, Rider, RiderError,
    Seated, Seating,
};

fn seated(rider: &str, bicycle: &str, seating: &Seating) -> Seated {
    seat_with(&Rider::builtin(rider).unwrap(), &BicycleGeometry::builtin(bicycle).unwrap(), seating).unwrap()
}

/// Hands at the grips, feet (in the sagittal plane) at the bottom bracket, to 1e-12 m.
fn check_contacts(s: &Seated) {
    let (hand, foot) = match (s.seating.hands, s.seating.feet) {
        (HandPoint::ThumbBase, FootPoint::Heel) => {
            (Landmark::ThumbBase as fn(Side) -> Landmark, Landmark::Heel as fn(Side) -> Landmark)
        }
        (HandPoint::Knuckles, FootPoint::Arch) => {
            (Landmark::Knuckles as fn(Side) -> Landmark, Landmark::Arch as fn(Side) -> Landmark)
        }
        _ => unreachable!(),
    };
    let c = &s.contacts;
    for (side, grip) in [(Side::Left, c.left_grip), (Side::Right, c.right_grip)] {
        assert!((s.landmark(hand(side)) - grip).norm() < 1e-12, "{side:?} hand");
        let f = s.landmark(foot(side)) - c.bottom_bracket;
        assert!(f.x.abs() < 1e-12 && f.z.abs() < 1e-12, "{side:?} foot {f:?}");
    }
}

#[test]
fn todays_rules_put_the_hands_and_feet_in_place() {
    for (rider, bicycle) in [("jason", "rigid"), ("charlie", "rigidcl"), ("child", "gyro")] {
        let s = seated(rider, bicycle, &Seating::default());
        check_contacts(&s);
        for arm in [SegmentId::A1, SegmentId::B1] {
            let hinge = yeadon_to_benchmark() * s.human.segment(arm).orientation.column(0);
            assert!(hinge.z.abs() < 1e-12, "{rider}: {arm:?} hinge {hinge:?}");
        }
        assert!(s.warnings.is_empty());
    }
}

#[test]
fn the_2011_rules_put_knuckles_and_arches_in_place_without_shoulder_rotation() {
    let s = seated("jason", "rigid", &Seating::bicycleparameters_2011());
    check_contacts(&s);
    assert_eq!(
        (s.configuration.get("CA1rotation"), s.configuration.get("CB1rotation")),
        (Some(0.0), Some(0.0))
    );
}

#[test]
fn the_torso_is_the_configuration_files_and_the_right_side_mirrors_the_left() {
    let s = seated("jason", "rigid", &Seating::default());
    let c = &s.configuration;
    assert_eq!(c.get("somersault"), Some(0.284488668));
    for name in
        ["tilt", "twist", "PTsagittalFlexion", "PTbending", "TCspinalTorsion", "TCsagittalSpinalFlexion"]
    {
        assert_eq!(c.get(name), Some(0.0));
    }
    for (right, left, sign) in [
        ("PK1extension", "PJ1extension", 1.0),
        ("K1K2flexion", "J1J2flexion", 1.0),
        ("CB1extension", "CA1extension", 1.0),
        ("CB1abduction", "CA1adduction", -1.0),
        ("CB1rotation", "CA1rotation", -1.0),
        ("B1B2extension", "A1A2extension", 1.0),
    ] {
        assert_eq!(c.get(right), c.get(left).map(|v| sign * v), "{right}");
    }
    assert!(
        s.rider.yB.abs() < 1e-15
            && s.rider.inertia[(0, 1)].abs() < 1e-13
            && s.rider.inertia[(1, 2)].abs() < 1e-13
    );
}

#[test]
fn an_asymmetric_rider_gets_each_side_solved() {
    let jason =
        Rider::builtin("jason").unwrap().with_options(Options { symmetric: false, ..Options::default() });
    let s = seat(&jason, &BicycleGeometry::builtin("rigid").unwrap()).unwrap();
    check_contacts(&s);
    assert_ne!(s.configuration.get("CB1extension"), s.configuration.get("CA1extension"));
}

#[test]
fn the_rider_is_the_yeadon_body_moved_to_the_seat() {
    let s = seated("jason", "rigid", &Seating::default());
    let r = yeadon_to_benchmark();
    let h = &s.human;
    assert!(
        (Vector3::new(s.rider.xB, s.rider.yB, s.rider.zB) - (s.contacts.seat + r * h.center_of_mass()))
            .norm()
            < 1e-15
    );
    assert!((s.rider.inertia - r * h.inertia() * r.transpose()).abs().max() < 1e-14);
    // BicycleParameters' seat: behind and above the bottom bracket along the seat tube.
    let m = BicycleGeometry::builtin("rigid").unwrap().seat.unwrap();
    let tube = s.contacts.seat - s.contacts.bottom_bracket;
    assert!((tube.norm() - (m.lst + m.lsp)).abs() < 1e-15 && (tube.z / tube.x - m.lamst.tan()).abs() < 1e-12);
    // The combined rear frame is the parallel-axis sum.
    let (b, c) = (BicycleGeometry::builtin("rigid").unwrap().benchmark, s.combined);
    assert!((c.mB - b.mB - s.rider.mB).abs() < 1e-12);
    assert!((c.xB - (b.mB * b.xB + s.rider.mB * s.rider.xB) / c.mB).abs() < 1e-15);
}

#[test]
fn the_grips_are_where_the_hub_distances_meet() {
    let rigid = BicycleGeometry::builtin("rigid").unwrap();
    let (m, b) = (rigid.seat.unwrap(), rigid.benchmark);
    let c = Contacts::of(&rigid).unwrap();
    let rear = Vector3::new(0.0, 0.0, -b.rR);
    let front = Vector3::new(b.w, 0.0, -b.rF);
    for grip in [c.left_grip, c.right_grip] {
        assert!(
            ((grip - rear).norm() - m.LhbR).abs() < 1e-14 && ((grip - front).norm() - m.LhbF).abs() < 1e-14
        );
        assert!((grip.y.abs() - m.whb / 2.0).abs() < 1e-15 && grip.z < -b.rR);
    }
}

#[test]
fn bad_geometry_is_one_sentence() {
    let text = include_str!("../../../tests/data/bicycles/rigid.toml");
    let from_toml = BicycleGeometry::from_toml(text, "mine.toml").unwrap();
    let rigid = BicycleGeometry::builtin("rigid").unwrap();
    assert_eq!(from_toml.seat, rigid.seat);
    let err = |t: &str| BicycleGeometry::from_toml(t, "mine.toml").unwrap_err().to_string();
    assert_eq!(
        err(&text.replace("lsp = 0.2032\n", "")),
        "mine.toml line 8: it gives the seating measurement `lst` but not `lsp`: a rider is seated by all \
         of lst, lsp, lamst, hbb, lcs, whb, LhbR and LhbF"
    );
    assert_eq!(
        err(&text.replace("lsp = 0.2032", "lsp = \"long\"")),
        "mine.toml line 9: `lsp = long` is not a number"
    );
    assert_eq!(
        err(&text.replace("lsp = 0.2032", "lsp = 0.2\nlsq = 1")),
        "mine.toml line 10: unknown parameter `lsq` (did you mean `lsp`?)"
    );
    assert_eq!(
        BicycleGeometry::builtin("bmx").unwrap_err().to_string(),
        "there is no built-in bicycle or bicycle file `bmx` (the built-in bicycles are: balanceassistv1, \
         browser, browserins, crescendo, fisher, gyro, pista, rigid, rigidcl, silver, stratos, yellow, yellowrev)"
    );
    assert!(err("[measured").starts_with("mine.toml: not valid TOML ("), "{}", err("[measured"));
    // The benchmark table is checked in its own terms, as a benchmark file is.
    assert_eq!(
        err(&text.replace("w = 1.06378677685", "w = 0.0")),
        "mine.toml: `[benchmark] w = 0` is not physical: the wheelbase must be positive"
    );
}

#[test]
fn a_bicycle_too_big_for_the_rider_is_one_sentence() {
    let mut far = BicycleGeometry::builtin("rigid").unwrap();
    let geometry = far.seat.as_mut().unwrap();
    geometry.LhbF += 0.5;
    geometry.LhbR += 0.5;
    let err = seat(&Rider::builtin("child").unwrap(), &far).unwrap_err();
    assert!(matches!(err, RiderError::Unreachable { .. }));
    let text = err.to_string();
    assert!(
        text.starts_with("rider `child` cannot reach the bottom bracket of bicycle `rigid`: it is "),
        "{text}"
    );
    let mut no_grips = BicycleGeometry::builtin("rigid").unwrap();
    no_grips.seat.as_mut().unwrap().LhbF = 0.2;
    assert!(seat(&Rider::builtin("jason").unwrap(), &no_grips)
        .unwrap_err()
        .to_string()
        .contains("do not meet"));
}

#[test]
fn riders_from_files_are_the_builtins() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/riders");
    let jason =
        Rider::from_files(dir.join("JasonYeadonMeas.txt"), dir.join("JasonRigidYeadonCFG.txt")).unwrap();
    assert_eq!(jason.name, "JasonYeadonMeas");
    let builtin = Rider::builtin("jason").unwrap();
    assert_eq!((&jason.configuration, jason.measurements.total_mass), (&builtin.configuration, Some(83.5)));
    assert_eq!(
        jason.measurements.iter().collect::<Vec<_>>(),
        builtin.measurements.iter().collect::<Vec<_>>()
    );
    let err = Rider::from_files(dir.join("NoSuch.txt"), dir.join("JasonRigidYeadonCFG.txt"))
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("cannot read ") && err.contains("NoSuch.txt"), "{err}");
}

#[test]
fn a_tilted_rider_gets_each_side_solved() {
    let mut jason = Rider::builtin("jason").unwrap();
    jason.configuration.set("tilt", 0.05).unwrap();
    let s = seat(&jason, &BicycleGeometry::builtin("rigid").unwrap()).unwrap();
    check_contacts(&s);
    assert!(s.rider.yB.abs() > 1e-4);
}
