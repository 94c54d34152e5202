use approx::assert_relative_eq;
use kane_runtime::{Complex, DMatrix, DVector};

use super::design::{design, Options};
use super::loops::second_order;
use super::plant::Responses;
use super::*;
use crate::system::System;

fn benchmark() -> System {
    System::new("whipple", "benchmark", &[]).unwrap()
}

fn designed(system: &System, v: f64, options: &Options) -> Design {
    design(system, v, options).unwrap().unwrap_or_else(|f| panic!("no controller at {v} m/s: {f}"))
}

/// `c (jw I - A)^-1 b` by a dense complex solve.
fn transfer(a: &DMatrix<f64>, b: &DVector<f64>, c: &DVector<f64>, w: f64) -> Complex<f64> {
    let n = a.nrows();
    let m = DMatrix::from_fn(n, n, |i, j| Complex::new(-a[(i, j)], if i == j { w } else { 0.0 }));
    let x = m.lu().solve(&b.map(|x| Complex::new(x, 0.0))).unwrap();
    (0..n).map(|i| x[i] * c[i]).sum()
}

#[test]
fn the_loop_algebra_is_the_state_space_closed_loop() {
    // Closing the loops one by one on the plant's frequency responses gives the transfer functions
    // of the interconnection in state space, for every loop and both inputs.
    let system = benchmark();
    for input in [Input::Steer, Input::Roll] {
        let d = designed(&system, 5.0, &Options { input, ..Options::default() });
        let mut responses = Responses::new(&d.plant);
        for &lp in input.loops() {
            let (a, b) = d.operator.state_space(&d.plant, lp);
            let n = d.plant.len();
            let mut c = DVector::zeros(n + 2);
            c.rows_mut(0, n).copy_from(&d.plant.signals.row(lp.index()).transpose());
            for w in [0.05, 0.7, 3.0, 13.0, 60.0] {
                let expected = transfer(&a, &b, &c, w);
                let got = d.operator.closed_loop(responses.at(w), w, lp);
                assert_relative_eq!(
                    got.re,
                    expected.re,
                    epsilon = 1e-10 * expected.norm(),
                    max_relative = 1e-9
                );
                assert_relative_eq!(
                    got.im,
                    expected.im,
                    epsilon = 1e-10 * expected.norm(),
                    max_relative = 1e-9
                );
            }
        }
    }
}

#[test]
fn the_plant_responses_are_its_transfer_functions() {
    let plant = Plant::new(&benchmark(), 4.8, Input::Steer).unwrap();
    let mut responses = Responses::new(&plant);
    for w in [0.01, 1.0, 4.2, 30.0] {
        let p = responses.at(w);
        for lp in Loop::ALL {
            let expected = transfer(&plant.a, &plant.b, &plant.signals.row(lp.index()).transpose(), w);
            assert_relative_eq!(
                p[lp.index()].re,
                expected.re,
                epsilon = 1e-12 * expected.norm(),
                max_relative = 1e-9
            );
            assert_relative_eq!(
                p[lp.index()].im,
                expected.im,
                epsilon = 1e-12 * expected.norm(),
                max_relative = 1e-9
            );
        }
    }
}

#[test]
fn the_benchmark_at_4_8_m_s_has_the_published_gains() {
    // HumanControl's BenchmarkSteerGains.txt at 4.8 m/s (the issue quotes it): kDelta 44.6406,
    // kPhiDot -0.0529, kPhi 13.2253, kPsi 0.1720, kY 0.1001.
    let d = designed(&benchmark(), 4.8, &Options::default());
    for (got, published) in d.operator.gains.iter().zip([44.6406, -0.0529, 13.2253, 0.1720, 0.1001]) {
        assert_relative_eq!(*got, published, max_relative = 1e-3);
    }
    // The outer loops cross over where the rule put them.
    let crossovers: Vec<f64> = d.loops[2..].iter().map(|l| l.crossover.unwrap()).collect();
    for (got, wanted) in crossovers.iter().zip(Input::Steer.crossovers()) {
        assert_relative_eq!(*got, wanted, max_relative = 1e-9);
    }
    assert!(d.eigenvalues.iter().all(|l| l.re < 0.0));
}

#[test]
fn the_pole_placement_rule_finds_humancontrols_known_solution() {
    // HumanControl's `compute_inner_gains` starts its solve from "the known solution for the
    // Benchmark bike at 5 m/s": kDelta 46.5520391, kPhiDot -0.0521602768, with the resonant pairs'
    // natural frequencies 13.9479436 and 14.1766516 rad/s.
    let options = Options { rule: Rule::PolePlacement, ..Options::default() };
    let d = designed(&benchmark(), 5.0, &options);
    assert_relative_eq!(d.operator.gains[0], 46.5520391, max_relative = 1e-7);
    assert_relative_eq!(d.operator.gains[1], -0.0521602768, max_relative = 1e-7);
    for (lp, w) in [(Loop::Delta, 13.9479436), (Loop::PhiDot, 14.1766516)] {
        let (a, _) = d.operator.state_space(&d.plant, lp);
        let values = kane_runtime::eigenvalues(&a).unwrap();
        let pole = values
            .iter()
            .copied()
            .filter(|l| l.im > 0.0)
            .min_by(|x, y| (x.norm() - w).abs().total_cmp(&(y.norm() - w).abs()))
            .unwrap();
        assert_relative_eq!(pole.norm(), w, max_relative = 1e-7);
        assert_relative_eq!(-pole.re / pole.norm(), rules::POLE_DAMPING[lp.index()], max_relative = 1e-9);
    }
}

#[test]
fn where_the_rules_fail_there_are_no_numbers_but_the_reason() {
    // At 2 m/s the benchmark's roll-rate loop never reaches a 10 dB peak of a stable resonance.
    let f = design(&benchmark(), 2.0, &Options::default()).unwrap().unwrap_err();
    assert_eq!(
        f.to_string(),
        "no kPhiDot gain of magnitude 1e-4 to 1e5 gives the roll rate loop's closed loop a 10 dB resonant peak"
    );
}

#[test]
fn a_roll_torque_rider_leaves_the_steer_loop_open_and_takes_the_metric_at_2_rad_s() {
    let d = designed(&benchmark(), 6.0, &Options { input: Input::Roll, ..Options::default() });
    assert_eq!(d.loops.iter().map(|l| l.lp).collect::<Vec<_>>(), Loop::ALL[1..]);
    assert_eq!(d.operator.gains[0], 1.0);
    let mut responses = Responses::new(&d.plant);
    let l = d.hqm.operator.open_loop(responses.at(2.0), 2.0, Loop::Phi);
    assert_relative_eq!(l.norm(), 1.0, max_relative = 1e-12);
    // The metric's operator differs from the rider's only in kPhi.
    let mut op = d.hqm.operator;
    op.gains[2] = d.operator.gains[2];
    assert_eq!(op, d.operator);
}

#[test]
fn the_metric_is_the_filtered_roll_rate_loop_signal() {
    // Steer input: -(phiDot + delta / kPhiDot) / kPhi of the roll loop closed, through the filter.
    let d = designed(&benchmark(), 5.0, &Options::default());
    let mut responses = Responses::new(&d.plant);
    let w = 7.0;
    let p = responses.at(w);
    let h = d.operator.responses(p, w, Loop::Phi, true);
    let [_, kpd, kp, _, _] = d.operator.gains;
    let filter = second_order(Complex::new(0.0, w), loops::HQM_FILTER);
    let expected = -(h[1] + h[0] / kpd) / kp * filter;
    assert_relative_eq!((d.hqm.at(p, w) - expected).norm(), 0.0, epsilon = 1e-14);
    assert!(d.hqm_peak.0 >= d.hqm.at(responses.at(d.hqm_peak.1 * 1.01), d.hqm_peak.1 * 1.01).norm());
    assert!(d.hqm_peak.0 >= d.hqm.at(responses.at(d.hqm_peak.1 * 0.99), d.hqm_peak.1 * 0.99).norm());
}

#[test]
fn the_peak_and_valley_are_found_as_humancontrol_finds_them() {
    // A second-order resonance over a flat floor: the valley is where the curvature turns up.
    let freqs = rules::peak_grid();
    let resonance = |w: f64| second_order(Complex::new(0.0, w), (10.0, 0.1)).norm();
    let mag: Vec<f64> = freqs.iter().map(|&w| resonance(w)).collect();
    let ratio = rules::peak_to_valley(&mag, &freqs, Loop::Delta).unwrap();
    let top = (0..mag.len()).fold(0, |m, i| if mag[i] > mag[m] { i } else { m });
    assert!(ratio > 4.0 && ratio <= mag[top] / mag[0] * 1.0001, "{ratio}");
    // A peak at the grid's first frequency has no valley.
    let falling: Vec<f64> = freqs.iter().map(|w| 1.0 / (1.0 + w)).collect();
    assert_eq!(rules::peak_to_valley(&falling, &freqs, Loop::PhiDot), None);
    // No upward curvature crossing below the peak: the roll-rate loop takes the magnitude at 3 rad/s.
    let rising: Vec<f64> = freqs.iter().map(|w| w * w).collect();
    let at_3 = freqs
        .iter()
        .map(|w| (w - 3.0).abs())
        .enumerate()
        .fold((0, f64::MAX), |m, (i, d)| if d < m.1 { (i, d) } else { m })
        .0;
    assert_relative_eq!(
        rules::peak_to_valley(&rising, &freqs, Loop::PhiDot).unwrap(),
        rising[999] / rising[at_3]
    );
}

#[test]
fn the_lane_change_is_tracked_exactly_between_samples() {
    // The exact first-order hold against an adaptive integration of the same closed loop, and the
    // single lane change settles in the new lane.
    let d = designed(&benchmark(), 5.0, &Options::default());
    let run = lane_change(&d, Lane::Single);
    assert_relative_eq!(*run.front.last().unwrap(), 2.0, epsilon = 1e-3);
    assert_relative_eq!(*run.rear.last().unwrap(), 2.0, epsilon = 1e-3);
    assert!(run
        .road
        .iter()
        .zip(&run.distance)
        .all(|(&y, &x)| y == lane_change::path(Lane::Single, x - 5.0 * 2.75)));

    let n = d.plant.len();
    let (a, b) = d.operator.state_space(&d.plant, Loop::Y);
    let (w, _) = loops::PATH_FILTER;
    // Path filter states after the loop's: the command is w^2 f1.
    let rhs = |t: f64, x: &[f64], dx: &mut [f64]| {
        let raw = {
            let s = t * 5.0;
            let k = (s / 0.5).floor();
            let (x0, x1) = (k * 0.5, (k + 1.0) * 0.5);
            let (y0, y1) = (lane_change::path(Lane::Single, x0), lane_change::path(Lane::Single, x1));
            y0 + (y1 - y0) * (s - x0) / (x1 - x0)
        };
        let command = w * w * x[n + 2];
        for i in 0..n + 2 {
            dx[i] = (0..n + 2).map(|j| a[(i, j)] * x[j]).sum::<f64>() + b[i] * command;
        }
        dx[n + 2] = x[n + 3];
        dx[n + 3] = -w * w * x[n + 2] - 2.0 * w * x[n + 3] + raw;
        Ok(())
    };
    let times: Vec<f64> = run.time[..=120].to_vec();
    let options = kane_runtime::OdeOptions { rtol: 1e-11, atol: 1e-13, max_step: 0.1, ..Default::default() };
    let solution = kane_runtime::integrate(rhs, &vec![0.0; n + 4], &times, &options, None).unwrap();
    for (k, x) in solution.x.iter().enumerate() {
        let front: f64 = (0..n).map(|j| d.plant.signals[(Loop::Y.index(), j)] * x[j]).sum();
        assert_relative_eq!(front, run.front[k], epsilon = 1e-8);
    }
}
