//! Derivatives with respect to the parameters (issue 26): the reduced `A` and `B` differentiated
//! through the generated code over dual numbers equal central differences of the model's own
//! linearisation, for every catalogue model.

use bicycle::linear::linearize_reduced;
use bicycle::params::BUILTIN_NAMES;
use bicycle::sensitivity::linear_derivatives;
use bicycle::System;
use kane_runtime::DMatrix;

/// A shipped set for `model`: a built-in one, or a built-in bicycle with a built-in rider.
fn system_for(model: &str) -> System {
    let candidates = BUILTIN_NAMES.iter().copied().chain([
        "rigid+jason",
        "browser-jason-lean+gyrobike-flywheel",
        "benchmark+gyrobike-flywheel",
        "lateral-1m+gyrobike-flywheel",
        "rigid+jason+gyrobike-flywheel",
        "delorenzo",
        "lateral-1m+delorenzo",
        "benchmark+schwalbe-400kpa",
        "browser-jason-lean+schwalbe-400kpa",
        "delorenzo+schwalbe-400kpa",
        "rigid+jason+schwalbe-400kpa",
        "kickplate-balanceassistv1-gabriele+kickplate-linear",
    ]);
    let mut found = candidates.filter_map(|set| System::new(model, set, &[]).ok());
    found.next().unwrap_or_else(|| panic!("no shipped set fits {model}"))
}

fn largest(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[test]
fn parameter_derivatives_equal_central_differences_for_every_model() {
    for name in models::CATALOGUE {
        let system = system_for(name);
        let info = system.info();
        let v = 4.5;
        let d = linear_derivatives(&system, v).unwrap_or_else(|e| panic!("{name}: {e}"));
        let lin = linearize_reduced(&system, v).expect("linear");
        assert!(largest(&(&d.a - &lin.a)) <= 1e-12 * largest(&lin.a), "{name}: A differs");
        let mut worst = (0.0f64, "");
        for k in (0..info.np()).filter(|k| !d.fixed.contains(k)) {
            let x = system.p()[k];
            // Richardson's extrapolation of central differences at h and h/2 (truncation h^4), so
            // h can be large against the noise of a linearisation through solved configurations
            // (the arms' Newton solve, about 1e-12): a plain difference at 1e-5 of the arms' inertia
            // ih33 left 2.6e-6 of noise, at 1e-4 of their length d11 1.7e-6 of truncation.
            let h = 1e-3 * x.abs().max(1e-2);
            let at = |y: f64| {
                let s = system
                    .with_parameters(&[(info.parameters[k].name.to_string(), y)])
                    .expect("a nearby set");
                let lin = linearize_reduced(&s, v).expect("linear");
                (lin.a, lin.b)
            };
            let central = |h: f64| {
                let ((a1, b1), (a0, b0)) = (at(x + h), at(x - h));
                ((a1 - a0) / (2.0 * h), (b1 - b0) / (2.0 * h))
            };
            let ((a_h, b_h), (a_half, b_half)) = (central(h), central(h / 2.0));
            let richardson = |fine: DMatrix<f64>, coarse: DMatrix<f64>| (fine * 4.0 - coarse) / 3.0;
            let (da, db) = (richardson(a_half, a_h), richardson(b_half, b_h));
            for (exact, difference, whole) in [(&d.da_dp[k], da, &lin.a), (&d.db_dp[k], db, &lin.b)] {
                // Relative to the derivative's own size, or to the matrix's over the parameter
                // where the derivative is (nearly) zero.
                let scale =
                    largest(&difference).max(largest(exact)).max(1e-6 * largest(whole) / x.abs().max(1e-2));
                let error = largest(&(exact - &difference)) / scale;
                if error > worst.0 {
                    worst = (error, info.parameters[k].name);
                }
            }
        }
        assert!(worst.0 <= 1e-6, "{name}: d/d{} differs from central differences by {:e}", worst.1, worst.0);
        println!("{name}: worst relative difference {:.1e} (d/d{})", worst.0, worst.1);
    }
}

/// Along the speed, `dA/dv` against a central difference.
#[test]
fn speed_derivatives_equal_central_differences_for_every_model() {
    for name in models::CATALOGUE {
        let system = system_for(name);
        let (v, h) = (4.5, 1e-4);
        let d = linear_derivatives(&system, v).expect("derivatives");
        let at = |v| linearize_reduced(&system, v).expect("linear").a;
        let difference = (at(v + h) - at(v - h)) / (2.0 * h);
        let error = largest(&(&d.da_dv - &difference)) / largest(&difference);
        assert!(error <= 1e-6, "{name}: dA/dv differs by {error:e}");
    }
}
