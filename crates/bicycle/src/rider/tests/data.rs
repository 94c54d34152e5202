//! Where the built-in bicycle numbers come from, re-derived: Rigidcl's rear frame from its pendulum
//! measurements by BicycleParameters' method (checked first on Rigid, whose published benchmark file
//! it must reproduce), and the GyroBike's benchmark parameters from the shipped Moore-form set.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector};

use crate::params::{benchmark_to_moore, builtin, Benchmark, ParameterSet, BENCHMARK_NAMES};
use crate::rider::{BicycleGeometry, Rider, BUILTIN_BICYCLES, BUILTIN_RIDERS};

/// The rear-frame pendulum measurements of a `<Bike>Measured.txt` (BicycleParameters `RawData`).
struct FramePendulum {
    mass: f64,
    /// Orientation angles of the frame on the pendulum \[deg\] and the pendulum axis' distance from
    /// the rear wheel centre \[m\], one per hanging.
    alpha: &'static [f64],
    a: &'static [f64],
    /// Compound pendulum period (frame swinging about the rear axle) \[s\].
    compound: f64,
    /// Torsional pendulum periods, one per hanging \[s\].
    torsional: &'static [f64],
}

/// The calibration rod of the torsional pendulum (the same rod for Rigid and Rigidcl).
const ROD_MASS: f64 = 4.65;
const ROD_LENGTH: f64 = 0.8355;
const ROD_PERIOD: f64 = 0.95691904392;
fn rod_diameter() -> f64 {
    (0.03009 + 0.03010 + 0.03012) / 3.0
}

/// moorepants/BicycleParameters@e061bc9:data/bicycles/Rigid/RawData/RigidMeasured.txt.
const RIGID: FramePendulum = FramePendulum {
    mass: 22.90,
    alpha: &[233.0, 180.2, 55.7, 342.5, 51.8],
    a: &[-0.5215, -0.295, 0.51825, 0.1395, 0.51625],
    compound: 1.88230886153,
    torsional: &[3.42292311327, 2.70613266739, 3.07592110787, 2.46588489403, 3.08044654264],
};

/// moorepants/BicycleParameters@e061bc9:data/bicycles/Rigidcl/RawData/RigidclMeasured.txt.
const RIGIDCL: FramePendulum = FramePendulum {
    mass: 22.9971332,
    alpha: &[228.2, 176.0, 54.4, 344.1],
    a: &[-0.50725, -0.2445, 0.5105, 0.1490],
    compound: 1.86669679749,
    torsional: &[3.02521246125, 2.5589495205, 3.03204989469, 2.4171363178],
};

/// xB, zB, IBxx, IByy, IBzz, IBxz of a rear frame, as BicycleParameters `calculate_benchmark_from_measured`
/// computes them (com.part_com_lines, com.center_of_mass, compound and torsional pendulum inertias,
/// inertia.inertia_components), given the bicycle's `lam`, `rR` and `g`.
fn rear_frame_from_pendulum(p: &FramePendulum, lam: f64, rr: f64, g: f64) -> [f64; 6] {
    // Each hanging puts the mass centre on the line z = m x + b (benchmark frame).
    let beta: Vec<f64> = p.alpha.iter().map(|alpha| lam - alpha * PI / 180.0).collect();
    let lines: Vec<(f64, f64)> = beta.iter().zip(p.a).map(|(b, a)| (-b.tan(), -a / b.cos() - rr)).collect();
    // The mean of the intersections of every ordered pair of distinct lines.
    let (mut x, mut z, mut n) = (0.0, 0.0, 0.0);
    for (i, &(mi, bi)) in lines.iter().enumerate() {
        for (j, &(mj, bj)) in lines.iter().enumerate() {
            if i != j {
                let xi = (bj - bi) / (mi - mj);
                x += xi;
                z += mi * xi + bi;
                n += 1.0;
            }
        }
    }
    let (xb, zb) = (x / n, z / n);
    let l = (xb * xb + (zb + rr).powi(2)).sqrt();
    let iyy = (p.compound / (2.0 * PI)).powi(2) * p.mass * g * l - p.mass * l * l;
    let r = rod_diameter() / 2.0;
    let rod = ROD_MASS / 12.0 * (3.0 * r * r + ROD_LENGTH * ROD_LENGTH);
    let stiffness = 4.0 * rod * PI * PI / (ROD_PERIOD * ROD_PERIOD);
    let moments: Vec<f64> = p.torsional.iter().map(|t| stiffness * t * t / (4.0 * PI * PI)).collect();
    // Least squares: J_i = cos^2 b Ixx - 2 sin b cos b Ixz + sin^2 b Izz.
    let rows: Vec<f64> =
        beta.iter().flat_map(|b| [b.cos().powi(2), -2.0 * b.sin() * b.cos(), b.sin().powi(2)]).collect();
    let a = DMatrix::from_row_slice(beta.len(), 3, &rows);
    let solution = (a.transpose() * &a).lu().solve(&(a.transpose() * DVector::from_vec(moments))).unwrap();
    [xb, zb, solution[0], iyy, solution[2], solution[1]]
}

/// `got` against `expected`, component by component, within `rel` relative error.
fn check(names: &[&str], got: &[f64], expected: &[f64], rel: f64) {
    for ((name, g), e) in names.iter().zip(got).zip(expected) {
        assert!((g - e).abs() <= rel * e.abs(), "{name}: got {g:?}, expected {e:?}");
    }
}

const REAR: [&str; 6] = ["xB", "zB", "IBxx", "IByy", "IBzz", "IBxz"];

fn rear(b: &Benchmark) -> [f64; 6] {
    [b.xB, b.zB, b.IBxx, b.IByy, b.IBzz, b.IBxz]
}

#[test]
fn the_pendulum_method_reproduces_rigids_published_rear_frame() {
    let rigid = BicycleGeometry::builtin("rigid").unwrap().benchmark;
    let derived = rear_frame_from_pendulum(&RIGID, rigid.lam, rigid.rR, rigid.g);
    check(&REAR, &derived, &rear(&rigid), 1e-10);
}

#[test]
fn rigidcl_is_rigid_with_its_own_rear_frame_from_the_same_method() {
    let (rigid, rigidcl) =
        (BicycleGeometry::builtin("rigid").unwrap(), BicycleGeometry::builtin("rigidcl").unwrap());
    let derived =
        rear_frame_from_pendulum(&RIGIDCL, rigid.benchmark.lam, rigid.benchmark.rR, rigid.benchmark.g);
    check(&REAR, &rear(&rigidcl.benchmark), &derived, 1e-14);
    assert_eq!(rigidcl.benchmark.mB, RIGIDCL.mass);
    let same = Benchmark {
        mB: rigid.benchmark.mB,
        xB: rigid.benchmark.xB,
        zB: rigid.benchmark.zB,
        ..rigidcl.benchmark
    };
    let same = Benchmark {
        IBxx: rigid.benchmark.IBxx,
        IByy: rigid.benchmark.IByy,
        IBzz: rigid.benchmark.IBzz,
        ..same
    };
    let same =
        Benchmark { IBxz: rigid.benchmark.IBxz, xcl: rigid.benchmark.xcl, zcl: rigid.benchmark.zcl, ..same };
    assert_eq!(same, rigid.benchmark);
    assert_eq!(rigidcl.measured, crate::rider::SeatGeometry { lsp: 0.1524, ..rigid.measured });
}

/// The benchmark parameters whose Moore form is `set` (the inverse of `benchmark_to_moore`); the
/// steer axis tilt is the set's nominal pitch, `sin(lam) = (rf - rr + d2 cos(lam)) / (d1 + d3)`.
fn moore_to_benchmark(set: &ParameterSet) -> Benchmark {
    let p = |n: &str| set.get(n).unwrap();
    let (rf, rr, d1, d2, d3) = (p("rf"), p("rr"), p("d1"), p("d2"), p("d3"));
    let mut lam: f64 = 0.3;
    for _ in 0..50 {
        let f = lam.sin() - (rf - rr + d2 * lam.cos()) / (d1 + d3);
        let df = lam.cos() + d2 * lam.sin() / (d1 + d3);
        lam -= f / df;
    }
    let (s, c) = lam.sin_cos();
    let trail = rf * s / c - d3 / c;
    let w = d1 / c - trail + rr * s / c;
    let (l1, l2, l3, l4) = (p("l1"), p("l2"), p("l3"), p("l4"));
    let xb = c * l1 + s * l2;
    let zb = -s * l1 + c * l2 - rr;
    let xh = w + l3 * c + l4 * s;
    let zh = (l4 - (xh - w) * s) / c - rf;
    let unrotate = |xx: f64, yy: f64, zz: f64, zx: f64| {
        let r = crate::rider::y_rot(lam);
        let i = nalgebra::Matrix3::new(xx, 0.0, zx, 0.0, yy, 0.0, zx, 0.0, zz);
        let b = r.transpose() * i * r;
        [b[(0, 0)], b[(1, 1)], b[(2, 2)], b[(2, 0)]]
    };
    let [ibxx, ibyy, ibzz, ibxz] = unrotate(p("ic11"), p("ic22"), p("ic33"), p("ic31"));
    let [ihxx, ihyy, ihzz, ihxz] = unrotate(p("ie11"), p("ie22"), p("ie33"), p("ie31"));
    Benchmark::from_values([
        w,
        trail,
        lam,
        p("g"),
        rr,
        p("md"),
        p("id11"),
        p("id22"),
        xb,
        zb,
        p("mc"),
        ibxx,
        ibyy,
        ibzz,
        ibxz,
        xh,
        zh,
        p("me"),
        ihxx,
        ihyy,
        ihzz,
        ihxz,
        rf,
        p("mf"),
        p("if11"),
        p("if22"),
    ])
}

#[test]
fn gyro_is_the_gyrobike_moore_set_converted_back() {
    let gyro = BicycleGeometry::builtin("gyro").unwrap().benchmark;
    let moore = builtin("gyrobike").unwrap();
    // The file has the 12 significant digits BicycleParameters writes.
    check(&BENCHMARK_NAMES, &gyro.values(), &moore_to_benchmark(&moore).values(), 1e-11);
    // And forward again: the Whipple part of the shipped set, digit for digit (to round-off).
    let back = benchmark_to_moore(&gyro);
    for (name, value) in back.iter() {
        let want = moore.get(name).unwrap();
        assert!((value - want).abs() <= 1e-11 * want.abs().max(1e-3), "{name}: {value:?} vs {want:?}");
    }
    let json_lam = 0.29319977594700003;
    assert!((gyro.lam - json_lam).abs() < 1e-12);
}

#[test]
fn every_builtin_loads_and_names_its_sources() {
    for name in BUILTIN_BICYCLES {
        let b = BicycleGeometry::builtin(name).unwrap();
        assert_eq!(b.name, name);
        for n in crate::rider::MEASURED_NAMES.iter().chain(&BENCHMARK_NAMES) {
            let source = b.source_of(n).unwrap_or_else(|| panic!("{name}: {n} has no source"));
            assert!(source.contains('@') || source.starts_with("derived"), "{name}: {n}: {source}");
        }
    }
    for name in BUILTIN_RIDERS {
        assert_eq!(Rider::builtin(name).unwrap().name, name);
    }
    assert_eq!(
        Rider::builtin("luke").unwrap_err().to_string(),
        "there is no built-in rider or measurement file `luke` (the built-in riders are: jason, charlie, child)"
    );
}
