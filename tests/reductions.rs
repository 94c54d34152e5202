//! Reductions of the chapter's extensions to the Whipple bicycle: each extension, with what it adds
//! switched off, placed where it is a known input, or made rigid, is the Whipple model (with the
//! addition's mass lumped into the part that carries it).

use approx::abs_diff_eq;
use bicycle::linear::linearize_reduced;
use bicycle::System;
use kane_runtime::DMatrix;

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// The lateral-force point 1 m straight above the rear contact in the nominal configuration, in
/// Moore's form (the benchmark -> Moore formulas with xcl = 0, zcl = -1).
fn one_metre_above_rear_contact() -> Vec<(String, f64)> {
    let (rr, lam) = (0.3, std::f64::consts::PI / 10.0);
    vec![("d4".into(), (1.0 - rr) * lam.sin()), ("d5".into(), -(1.0 - rr) * lam.cos())]
}

#[test]
fn lateral_force_model_without_the_force_is_the_whipple_model() {
    let whipple = System::new("whipple", "benchmark", &[]).unwrap();
    let lateral = System::new("lateral", "benchmark", &one_metre_above_rear_contact()).unwrap();
    for v in [0.5, 3.0, 6.0] {
        let (w, l) = (linearize_reduced(&whipple, v).unwrap(), linearize_reduced(&lateral, v).unwrap());
        assert_eq!(l.states, w.states);
        // The same states, so the same shape (approx compares matrices entry by entry only).
        assert!(abs_diff_eq!(l.a, w.a, epsilon = 1e-12 * max_abs(&w.a)), "A differs at {v} m/s");
    }
}

#[test]
fn lateral_force_one_metre_above_the_rear_contact_is_a_roll_torque() {
    let lateral = System::new("lateral", "benchmark", &one_metre_above_rear_contact()).unwrap();
    for v in [0.5, 3.0, 6.0] {
        let l = linearize_reduced(&lateral, v).unwrap();
        assert_eq!(l.inputs, ["T4", "T7", "Fcl"]);
        let (t4, fcl) = (l.b.column(0), l.b.column(2));
        assert!(
            abs_diff_eq!(fcl, t4, epsilon = 1e-12 * t4.abs().max()),
            "at {v} m/s the Fcl column {fcl} differs from T4's {t4}"
        );
    }
}

#[test]
fn lateral_force_at_the_seat_also_steers() {
    // Rider Jason's lateral-force point (Moore 2012): below 1 m and ahead of the rear contact, so a
    // unit force is less than a unit roll torque and its steer effect differs from the roll torque's.
    let lateral = System::new("lateral", "rigid-jason", &[]).unwrap();
    let l = linearize_reduced(&lateral, 7.0).unwrap();
    let (u4, u7) =
        (l.states.iter().position(|s| s == "u4").unwrap(), l.states.iter().position(|s| s == "u7").unwrap());
    let (t4, fcl) = (l.b.column(0), l.b.column(2));
    assert!(fcl[u4].abs() < t4[u4].abs(), "a force below 1 m rolls less than a unit roll torque");
    let ratio = |c: &nalgebra::DVectorView<f64>| c[u7] / c[u4];
    assert!(
        (ratio(&fcl.as_view()) - ratio(&t4.as_view())).abs() > 1e-3,
        "the steer share differs from a roll torque's"
    );
}

#[test]
fn flywheel_turning_with_the_front_wheel_is_extra_front_wheel_inertia() {
    // With the flywheel not spinning relative to the front wheel (u9 = 0), the GyroBike's lateral
    // dynamics are the Whipple model's with the flywheel's mass and inertia added to the front wheel.
    let (mg, ig11, ig22) = (1.3, 0.05, 0.09);
    let set = |pairs: &[(&str, f64)]| pairs.iter().map(|&(n, x)| (n.to_string(), x)).collect::<Vec<_>>();
    let gyro = System::new("gyro", "benchmark", &set(&[("mg", mg), ("ig11", ig11), ("ig22", ig22)])).unwrap();
    let heavier = set(&[("mf", 3.0 + mg), ("if11", 0.1405 + ig11), ("if22", 0.28 + ig22)]);
    let whipple = System::new("whipple", "benchmark", &heavier).unwrap();
    for v in [0.5, 3.0, 6.0] {
        let (g, w) = (linearize_reduced(&gyro, v).unwrap(), linearize_reduced(&whipple, v).unwrap());
        assert_eq!(g.states, w.states, "the flywheel angle and rate decouple");
        assert!(abs_diff_eq!(g.a, w.a, epsilon = 1e-12 * max_abs(&w.a)), "A differs at {v} m/s");
        let b = g.b.columns(0, 2).into_owned();
        assert_eq!(b.shape(), w.b.shape());
        assert!(abs_diff_eq!(b, w.b, epsilon = 1e-12 * max_abs(&w.b)), "B differs at {v} m/s");
    }
}

/// The rear frame and a rider's upper body welded together at zero lean, as one Whipple rear frame:
/// combined mass, mass centre and central inertia (parallel-axis theorem) in the rear frame C.
fn weld_upper_body(lean: &System) -> Vec<(String, f64)> {
    let p = |n: &str| lean.parameter(n).unwrap();
    let (lam, d4, l5, l6, mc, mg) = (p("lam"), p("d4"), p("l5"), p("l6"), p("mc"), p("mg"));
    // Upper body mass centre in C (G is C turned back by lam, so g1, g3 are b1, b3 at zero lean).
    let (s, c) = (lam.sin(), lam.cos());
    let r_c = [p("l1"), 0.0, p("l2")];
    let r_g = [l5 * c - (d4 + l6) * s, 0.0, l5 * s + (d4 + l6) * c];
    let m = mc + mg;
    let r = [0, 1, 2].map(|i| (mc * r_c[i] + mg * r_g[i]) / m);
    let i_c = [[p("ic11"), 0.0, p("ic31")], [0.0, p("ic22"), 0.0], [p("ic31"), 0.0, p("ic33")]];
    let i_g_in_g = [[p("ig11"), 0.0, p("ig31")], [0.0, p("ig22"), 0.0], [p("ig31"), 0.0, p("ig33")]];
    let rot = [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]]; // [v]_C = rot [v]_G
    let mut total = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let i_g: f64 = (0..3)
                .flat_map(|k| (0..3).map(move |l| (k, l)))
                .map(|(k, l)| rot[i][k] * i_g_in_g[k][l] * rot[j][l])
                .sum();
            let shift = |mass: f64, at: [f64; 3]| {
                let d = [0, 1, 2].map(|k| at[k] - r[k]);
                let d2: f64 = d.iter().map(|x| x * x).sum();
                mass * (if i == j { d2 } else { 0.0 } - d[i] * d[j])
            };
            total[i][j] = i_c[i][j] + i_g + shift(mc, r_c) + shift(mg, r_g);
        }
    }
    let whipple_names = [
        "rf", "rr", "d1", "d2", "d3", "l3", "l4", "md", "me", "mf", "id11", "id22", "ie11", "ie22", "ie33",
        "ie31", "if11", "if22", "g",
    ];
    let mut set: Vec<(String, f64)> = whipple_names.iter().map(|n| (n.to_string(), p(n))).collect();
    set.extend(
        [
            ("l1", r[0]),
            ("l2", r[2]),
            ("mc", m),
            ("ic11", total[0][0]),
            ("ic22", total[1][1]),
            ("ic33", total[2][2]),
            ("ic31", total[2][0]),
        ]
        .map(|(n, x)| (n.to_string(), x)),
    );
    set
}

/// Eigenvalues sorted for comparison, with the `n` smallest in magnitude kept.
fn slowest(mut e: Vec<kane_runtime::Complex<f64>>, n: usize) -> Vec<kane_runtime::Complex<f64>> {
    e.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    e.truncate(n);
    e.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    e
}

#[test]
fn a_stiff_lean_joint_reproduces_the_whipple_model_with_the_rider_welded_on() {
    use bicycle::modes::eigenvalues_at;
    let error = |k9: f64, v: f64| -> f64 {
        let lean = System::new("lean", "browser-jason-lean", &[("k9".to_string(), k9)]).unwrap();
        let whipple = System::new("whipple", "benchmark", &weld_upper_body(&lean)).unwrap();
        let (l, w) = (eigenvalues_at(&lean, v).unwrap(), eigenvalues_at(&whipple, v).unwrap());
        let l = slowest(l, 4);
        l.iter().zip(&w).map(|(a, b)| (a - b).norm() / b.norm().max(1.0)).fold(0.0, f64::max)
    };
    for v in [1.0, 4.0, 7.0] {
        // The lean mode's frequency grows as sqrt(k9), and the other modes converge to the welded
        // bicycle's like 1/k9: measured 2.5e-6 (1 m/s) to 2.4e-5 (7 m/s) at 1e6 N m/rad, and ten
        // times less at ten times the stiffness.
        let (coarse, fine) = (error(1e6, v), error(1e7, v));
        assert!(
            fine < 5e-6,
            "at {v} m/s the stiff rider's eigenvalues are {fine:e} from the welded bicycle's"
        );
        assert!(fine < coarse / 9.0, "at {v} m/s the error falls from {coarse:e} only to {fine:e}");
    }
}
