//! The built-in bicycles and riders: where their numbers come from, and the two facts about them
//! that other sources state: Rigidcl is the Rigid with its own rear frame (its file says so), and
//! the Gyro's benchmark parameters are the GyroBike repository's Moore-form set converted back.

use crate::params::{benchmark_to_moore, builtin, moore_to_benchmark, Benchmark};
use crate::rider::{BicycleGeometry, Rider, BUILTIN_BICYCLES, BUILTIN_RIDERS};

/// Each `(name, got)` against `(name, expected)` within `rel` relative error (absolute below 1).
fn check(names: &[&str], got: &[f64], expected: &[f64], rel: f64) {
    for ((name, g), e) in names.iter().zip(got).zip(expected) {
        let error = (g - e).abs() / e.abs().max(1.0);
        assert!(error <= rel, "{name}: got {g:.12}, expected {e:.12}, error {error:.2e} > {rel:.0e}");
    }
}

#[test]
fn rigidcl_is_rigid_with_its_own_rear_frame() {
    let (rigid, rigidcl) =
        (BicycleGeometry::builtin("rigid").unwrap(), BicycleGeometry::builtin("rigidcl").unwrap());
    let (a, b) = (&rigid.benchmark, &rigidcl.benchmark);
    let same = Benchmark {
        mB: a.mB,
        xB: a.xB,
        zB: a.zB,
        IBxx: a.IBxx,
        IByy: a.IByy,
        IBzz: a.IBzz,
        IBxz: a.IBxz,
        xcl: a.xcl,
        zcl: a.zcl,
        ..*b
    };
    assert_eq!(&same, a);
    assert_ne!(b.xB, a.xB);
    let (ra, rb) = (rigid.seat.unwrap(), rigidcl.seat.unwrap());
    assert_eq!(rb, crate::rider::SeatGeometry { lsp: 0.1524, ..ra });
}

#[test]
fn gyro_is_the_gyrobike_moore_set_converted_back() {
    // moorepants/gyrobike@c2e56a9:src/matlab/gyrobike_constants_without_rider.txt, which
    // BicycleParameters computed from GyroMeasured.txt and wrote with 12 significant digits.
    let gyro = BicycleGeometry::builtin("gyro").unwrap().benchmark;
    let moore = builtin("gyrobike").unwrap();
    let names = crate::params::BENCHMARK_NAMES;
    check(&names, &gyro.values(), &moore_to_benchmark(&moore).unwrap().values(), 1e-11);
    // The set's values came from benchmark values rounded to 12 digits: 1e-11 relative, of the
    // tensor's largest moment for a product of inertia (ie31 is a difference of rotated moments
    // 50 times its size), and of a millimetre for the fork's offset d3 (zero on the Gyro).
    for (name, value) in benchmark_to_moore(&gyro).iter() {
        let want = moore.get(name).unwrap();
        let scale = match name {
            "ic31" => moore.get("ic11").unwrap(),
            "ie31" => moore.get("ie11").unwrap(),
            _ => want.abs().max(1e-3),
        };
        assert!((value - want).abs() <= 1e-11 * scale, "{name}: {value:?} vs {want:?}");
    }
}

#[test]
fn every_builtin_loads_and_names_its_sources() {
    for name in BUILTIN_BICYCLES {
        let b = BicycleGeometry::builtin(name).unwrap();
        assert_eq!(b.name, name);
        for table in ["measured", "benchmark"] {
            let source = b.source_of(table).unwrap_or_else(|| panic!("{name}: {table} has no source"));
            assert!(source.contains("BicycleParameters@e061bc9c8277"), "{name}: {table}: {source}");
        }
        assert_eq!(b.measured.is_some(), name != "silver", "{name}");
        assert_eq!(b.seat.is_some(), !["fisher", "pista"].contains(&name), "{name}");
    }
    for name in BUILTIN_RIDERS {
        assert_eq!(Rider::builtin(name).unwrap().name, name);
    }
    assert_eq!(
        Rider::builtin("lucas").unwrap_err().to_string(),
        "there is no built-in rider or measurement file `lucas` (the built-in riders are: aurelia, charlie, \
         child, chris, jason, luke, mont)"
    );
}
