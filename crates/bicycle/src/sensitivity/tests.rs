//! The derivatives against central differences of the model's own linearisation.

use super::*;
use crate::linear::linearize_reduced;
use crate::modes::critical_speeds;

/// `(f(x + h) - f(x - h)) / 2h` of the reduced `A` along parameter `k`, with `h` relative.
fn central_difference(system: &System, v: f64, k: usize) -> DMatrix<f64> {
    let name = system.info().parameters[k].name.to_string();
    let x = system.p()[k];
    let h = 1e-6 * x.abs().max(1e-3);
    let at = |y: f64| {
        linearize_reduced(&system.with_parameters(&[(name.clone(), y)]).expect("a nearby set"), v)
            .expect("linear")
            .a
    };
    (at(x + h) - at(x - h)) / (2.0 * h)
}

#[test]
fn whipple_derivatives_equal_central_differences() {
    let system = System::new("whipple", "benchmark", &[]).expect("the benchmark bicycle");
    let d = linear_derivatives(&system, 4.0).expect("derivatives");
    assert_eq!(d.a, linearize_reduced(&system, 4.0).expect("linear").a);
    for k in 0..system.info().np() {
        let difference = central_difference(&system, 4.0, k);
        let scale = difference.abs().max().max(d.da_dp[k].abs().max()).max(1e-3);
        let error = (&d.da_dp[k] - &difference).abs().max();
        assert!(error <= 1e-6 * scale, "{}: {error:e} of {scale:e}", system.info().parameters[k].name);
    }
}

#[test]
fn critical_speed_derivatives_equal_central_differences() {
    let system = System::new("whipple", "benchmark", &[]).expect("the benchmark bicycle");
    let speeds = critical_speeds(&system, 10.0).expect("critical speeds");
    let d = critical_speed_derivatives(&system, &speeds).expect("derivatives");
    for k in 0..system.info().np() {
        let name = system.info().parameters[k].name.to_string();
        let x = system.p()[k];
        let h = 1e-5 * x.abs().max(1e-3);
        let at = |y: f64| {
            critical_speeds(&system.with_parameters(&[(name.clone(), y)]).expect("a set"), 10.0)
                .expect("speeds")
        };
        let (up, down) = (at(x + h), at(x - h));
        for (label, got, hi, lo) in [
            ("weave", &d.weave, up.weave, down.weave),
            ("capsize", &d.capsize, up.capsize, down.capsize),
            ("bifurcation", &d.bifurcation, up.bifurcation, down.bifurcation),
        ] {
            let difference = (hi.unwrap() - lo.unwrap()) / (2.0 * h);
            let got = got.as_ref().unwrap()[k];
            assert!(
                (got - difference).abs() <= 1e-5 * difference.abs().max(1e-2),
                "{label} {name}: {got} vs {difference}"
            );
        }
    }
}
