//! Nonlinear simulation from the upright motion (`bicycle::simulate`).

use approx::assert_relative_eq;
use bicycle::simulate::{simulate, SimulationConfig};
use bicycle::System;

fn kick(speed: f64, t_end: f64) -> SimulationConfig {
    SimulationConfig { speed, t_end, outputs: 201, initial: vec![("u4".into(), 0.5)], ..Default::default() }
}

#[test]
fn inside_the_stable_speed_range_a_roll_kick_dies_away() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let sim = simulate(&system, &kick(5.0, 8.0)).unwrap();
    assert_eq!(sim.fell, None);
    assert_eq!(sim.t.len(), 201);
    let roll: Vec<f64> = sim.q.iter().map(|q| q[3].abs()).collect();
    let peak = roll.iter().cloned().fold(0.0, f64::max);
    let late = roll[180..].iter().cloned().fold(0.0, f64::max);
    assert!(peak > 0.02 && late < peak / 10.0, "roll peak {peak}, late {late}");
    let e0 = sim.energy[0];
    for (e, r) in sim.energy.iter().zip(&sim.residual) {
        assert_relative_eq!(*e, e0, max_relative = 1e-9);
        assert!(*r < 1e-10, "constraint residual {r}");
    }
    assert_eq!(sim.lateral, ["q4", "q7"]);
}

#[test]
fn below_the_weave_speed_the_bicycle_falls_over() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let sim = simulate(&system, &kick(2.0, 10.0)).unwrap();
    let fell = sim.fell.expect("the bicycle falls");
    assert!((0.5..5.0).contains(&fell), "fell at {fell} s");
    assert!(*sim.t.last().unwrap() <= fell, "no output after the fall");
}

#[test]
fn bad_simulation_input_is_an_error() {
    let system = System::new("whipple", "benchmark", &[]).unwrap();
    let zero = SimulationConfig { t_end: 0.0, ..kick(5.0, 1.0) };
    assert!(simulate(&system, &zero).unwrap_err().to_string().contains("duration"));
    let unknown = SimulationConfig { initial: vec![("u12".into(), 1.0)], ..kick(5.0, 1.0) };
    assert!(simulate(&system, &unknown).unwrap_err().to_string().contains("u12"));
}
