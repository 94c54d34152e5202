use super::*;

/// `(kPa, alpha [deg, ours], gamma [deg], fz [N], offsets, fy [N], mz [N m])`: the Magic Formula
/// evaluated by an independent Python transcription of mechmotum/Magic-Formula-89's
/// `Modello_Pac89_Fy.m` and `Modello_Pac89_Mz.m` at the fits' `-alpha` (written this session, not
/// this module's code).
const ORACLE: [(u32, f64, f64, f64, bool, f64, f64); 12] = [
    (300, -2.0, 0.0, 500.0, true, 202.79953164519458, -3.5963892277966334),
    (300, 1.5, 3.0, 350.0, false, -119.74221807519592, 2.100662872921331),
    (300, -0.7, -4.0, 800.0, true, 34.56842519474554, -2.903273446177186),
    (300, -5.0, 2.0, 600.0, false, 420.7983397272802, -3.2483127371044893),
    (400, -2.0, 0.0, 500.0, true, 215.53377493879734, -3.0232964885392146),
    (400, 1.5, 3.0, 350.0, false, -112.68406155507347, 1.7434892132267183),
    (400, -0.7, -4.0, 800.0, true, 83.75134703677611, -1.4659352358024986),
    (400, -5.0, 2.0, 600.0, false, 436.9150156108035, -2.2088114506249688),
    (500, -2.0, 0.0, 500.0, true, 212.19397454252535, -2.7820861322565773),
    (500, 1.5, 3.0, 350.0, false, -110.68196569902392, 1.606634807443208),
    (500, -0.7, -4.0, 800.0, true, 103.21328512849543, -2.6979346516284077),
    (500, -5.0, 2.0, 600.0, false, 404.74015885142893, -1.082134033608736),
];

fn magic(tyre: &Tyre) -> &MagicFormula89 {
    match &tyre.law {
        TyreLaw::MagicFormula89(mf) => mf,
        TyreLaw::Linear(_) => panic!("{} is linear", tyre.name),
    }
}

#[test]
fn the_magic_formula_is_the_fits_formula() {
    for (kpa, alpha, gamma, fz, offsets, fy, mz) in ORACLE {
        let tyre = Tyre::builtin(&format!("schwalbe-{kpa}kpa")).unwrap();
        let mf = MagicFormula89 { offsets, ..magic(&tyre).clone() };
        let f = mf.forces(alpha.to_radians(), gamma.to_radians(), fz);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
        assert!(close(f.fy, fy) && close(f.mz, mz), "{kpa} kPa at {alpha} deg, {gamma} deg, {fz} N: {f:?}");
    }
}

/// Every built-in tyre behaves as a tyre: the slip force opposes the sliding, camber thrust points
/// towards the lean, the moment aligns the wheel with its velocity; the fits' twisting moment from
/// camber is small and of either sign (it changes with pressure), so only its size is bounded.
#[test]
fn every_built_in_tyre_pushes_the_right_way() {
    for name in BUILTIN_TYRES.into_iter().filter(|n| *n != "kickplate-as-published") {
        let tyre = Tyre::builtin(name).unwrap();
        for fz in [300.0, 500.0, 700.0] {
            let l = tyre.law.linearised(fz);
            println!("{name} at {fz} N: {l:?}");
            assert!(l.cornering > 5.0 && l.cornering < 20.0, "{name} at {fz} N: {l:?}");
            assert!(l.camber > 0.3 && l.camber < 1.5, "{name} at {fz} N: {l:?}");
            let trail = l.aligning / l.cornering;
            assert!(trail > 0.005 && trail < 0.04, "{name} at {fz} N: pneumatic trail {trail} m");
            assert!(l.camber_moment.abs() < 0.1 * l.aligning, "{name} at {fz} N: {l:?}");
            let f = tyre.law.forces(0.01, 0.0, fz);
            assert!(f.fy < 0.0 && f.mz > 0.0, "{name}: {f:?}");
            assert!(tyre.law.forces(0.0, 0.05, fz).fy > 0.0, "{name}: camber thrust towards the lean");
        }
        assert!(tyre.relaxation_length > 0.0 && tyre.source.contains("kickplate-model"), "{name}");
    }
}

/// The kick-plate model's tyre as it applies it is the physical one with the camber terms turned
/// round: its camber thrust points away from the lean.
#[test]
fn the_kick_plate_tyre_as_published_pushes_away_from_the_lean() {
    let [physical, published] =
        ["kickplate-linear", "kickplate-as-published"].map(|n| Tyre::builtin(n).unwrap());
    for (alpha, gamma) in [(0.01, 0.0), (0.0, 0.05), (0.02, -0.03)] {
        let (p, q) = (physical.law.forces(alpha, gamma, 500.0), published.law.forces(alpha, gamma, 500.0));
        let (p_slip, q_slip) =
            (physical.law.forces(alpha, 0.0, 500.0), published.law.forces(alpha, 0.0, 500.0));
        assert_eq!(p_slip, q_slip);
        assert!(
            (p.fy - p_slip.fy + (q.fy - q_slip.fy)).abs() < 1e-12
                && (p.mz - p_slip.mz + (q.mz - q_slip.mz)).abs() < 1e-12
        );
    }
    assert!(published.law.forces(0.0, 0.05, 500.0).fy < 0.0);
}

/// The slopes are the formula's: against central differences of the forces. In camber the
/// formula is not smooth at zero (its `|gamma|` factors make terms in `gamma |gamma|`, whose slope
/// there is zero but which leave a central difference an error of the order of its step), so the
/// camber step is smaller and the tolerance wider.
#[test]
fn the_slopes_are_exact_derivatives() {
    for kpa in [300, 400, 500] {
        let mf = magic(&Tyre::builtin(&format!("schwalbe-{kpa}kpa")).unwrap()).clone();
        for fz in [250.0, 500.0, 900.0] {
            let l = mf.linearised(fz);
            let d = |h: f64, f: &dyn Fn(f64) -> TyreForces| {
                let (a, b) = (f(h), f(-h));
                ((a.fy - b.fy) / (2.0 * h) / fz, (a.mz - b.mz) / (2.0 * h) / fz)
            };
            let (fy_a, mz_a) = d(1e-6, &|x| mf.forces(x, 0.0, fz));
            let (fy_g, mz_g) = d(1e-9, &|x| mf.forces(0.0, x, fz));
            for (exact, numeric, tolerance, what) in [
                (-l.cornering, fy_a, 1e-8, "cornering"),
                (l.aligning, mz_a, 1e-8, "aligning"),
                (l.camber, fy_g, 1e-6, "camber"),
                (l.camber_moment, mz_g, 1e-6, "camber moment"),
            ] {
                let off = (exact - numeric).abs() / exact.abs().max(1e-3);
                assert!(off <= tolerance, "{kpa} kPa {fz} N {what}: {exact} {numeric}");
            }
        }
    }
}

/// Without the fits' shifts a tyre is odd in slip and camber together, so straight running is an
/// equilibrium; with them it is not (the rig's force at zero slip, reproduced on request).
#[test]
fn without_offsets_straight_running_is_an_equilibrium() {
    let mf = magic(&Tyre::builtin("schwalbe-500kpa").unwrap()).clone();
    assert!(!mf.offsets);
    assert_eq!(mf.forces(0.0, 0.0, 500.0), TyreForces { fy: 0.0, mz: 0.0 });
    for (alpha, gamma) in [(0.02, 0.0), (0.0, 0.1), (-0.03, 0.07)] {
        let (a, b) = (mf.forces(alpha, gamma, 600.0), mf.forces(-alpha, -gamma, 600.0));
        assert!((a.fy + b.fy).abs() < 1e-12 && (a.mz + b.mz).abs() < 1e-12, "{a:?} {b:?}");
    }
    let fitted = MagicFormula89 { offsets: true, ..mf };
    assert!(fitted.forces(0.0, 0.0, 500.0).fy > 20.0, "the 500 kPa fit's 22 N at zero slip");
    assert_eq!(mf.forces(0.01, 0.0, 0.0), TyreForces { fy: 0.0, mz: 0.0 }, "no load, no force");
}

#[test]
fn a_linear_tyre_is_linear() {
    let tyre = Tyre::builtin("kickplate-linear").unwrap();
    let f = tyre.law.forces(0.01, 0.02, 400.0);
    assert!((f.fy - 400.0 * (-11.46 * 0.01 + 0.573 * 0.02)).abs() < 1e-12);
    assert!((f.mz - 400.0 * (0.33 * 0.01 + 0.005 * 0.02)).abs() < 1e-12);
    assert_eq!(tyre.law.linearised(123.0), tyre.law.linearised(700.0));
}

#[test]
fn bad_tyre_files_are_refused_in_one_sentence() {
    let refused = |text: &str| Tyre::from_toml(text, "my.toml").unwrap_err();
    let head = "name = \"t\"\nsource = \"s\"\nrelaxation_length = 0.2\n";
    let linear = "[linear]\ncornering = 11\ncamber = 0.5\naligning = 0.3\ncamber_moment = 0\n";
    assert!(Tyre::from_toml(&format!("{head}{linear}"), "my.toml").is_ok());
    let e = refused(&format!("{head}{linear}[magic_formula_89]\nfy = []\nmz = []\n"));
    assert!(e.starts_with("my.toml: "), "{e}");
    let e = refused(head);
    assert_eq!(e, "my.toml: a tyre has one law: a [linear] or a [magic_formula_89] table");
    let e = refused(&format!("{}{linear}", head.replace("0.2", "-1")));
    assert!(e.contains("`relaxation_length = -1`"), "{e}");
    let e = refused(&format!("{head}{linear}stiffness = 3\n"));
    assert!(e.contains("stiffness"), "{e}");
    let e = Tyre::builtin("michelin").unwrap_err();
    assert!(e.contains("`michelin` is not a built-in tyre"), "{e}");
}
