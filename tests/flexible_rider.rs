//! The de Lorenzo flexible rider (Moore 2012, "David de Lorenzo extension") with the 2007 numbers
//! (`delorenzo`): its limits and the chapter's findings that these numbers reproduce; and the
//! chapter's findings for the rider with its realistic joints, which come from the 2007 model's
//! kinematics (`delorenzo-2007`, `bfr01 = 1`).

use approx::{abs_diff_eq, assert_abs_diff_eq};
use bicycle::linear::linearize_reduced;
use bicycle::modes::{critical_speeds, eigenvalues_at, linspace, speed_sweep, Sweep, Vectors};
use bicycle::System;
use kane_runtime::{eigensystem, Complex, DMatrix, Phase, SecondOrderSystem};

fn set(pairs: &[(&str, f64)]) -> Vec<(String, f64)> {
    pairs.iter().map(|&(n, x)| (n.to_string(), x)).collect()
}

/// The rider's two bodies welded to the rear frame at zero rider angles, as one Whipple rear frame:
/// combined mass, mass centre and central inertia (parallel-axis theorem) in the rear frame C.
fn welded(rider: &System) -> Vec<(String, f64)> {
    let p = |n: &str| rider.parameter(n).unwrap();
    let (s, c) = (p("lam").sin(), p("lam").cos());
    // The rider frames are C turned back by lam: [v]_C = rot [v]_D.
    let rot = [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]];
    let in_c = |v: [f64; 3]| [0, 1, 2].map(|i| (0..3).map(|k| rot[i][k] * v[k]).sum::<f64>());
    let inertia = |xx: f64, yy: f64, zz: f64, zx: f64| [[xx, 0.0, zx], [0.0, yy, 0.0], [zx, 0.0, zz]];
    let rotate = |m: [[f64; 3]; 3]| {
        let mut out = [[0.0; 3]; 3];
        for (i, row) in out.iter_mut().enumerate() {
            for (j, x) in row.iter_mut().enumerate() {
                *x = (0..3)
                    .flat_map(|k| (0..3).map(move |l| (k, l)))
                    .map(|(k, l)| rot[i][k] * m[k][l] * rot[j][l])
                    .sum();
            }
        }
        out
    };
    let (d4, d5) = (p("d4"), p("d5"));
    let bodies = [
        (p("mc"), [p("l1"), 0.0, p("l2")], inertia(p("ic11"), p("ic22"), p("ic33"), p("ic31"))),
        (
            p("mh"),
            in_c([p("l5"), 0.0, d4 + p("l6")]),
            rotate(inertia(p("ih11"), p("ih22"), p("ih33"), p("ih31"))),
        ),
        (
            p("mj"),
            in_c([p("l7"), 0.0, d4 + d5 + p("l8")]),
            rotate(inertia(p("ij11"), p("ij22"), p("ij33"), p("ij31"))),
        ),
    ];
    let m: f64 = bodies.iter().map(|b| b.0).sum();
    let r = [0, 1, 2].map(|i| bodies.iter().map(|b| b.0 * b.1[i]).sum::<f64>() / m);
    let mut total = [[0.0; 3]; 3];
    for (mass, at, own) in &bodies {
        let d = [0, 1, 2].map(|k| at[k] - r[k]);
        let d2: f64 = d.iter().map(|x| x * x).sum();
        for i in 0..3 {
            for j in 0..3 {
                total[i][j] += own[i][j] + mass * (if i == j { d2 } else { 0.0 } - d[i] * d[j]);
            }
        }
    }
    let kept = [
        "rf", "rr", "d1", "d2", "d3", "l3", "l4", "md", "me", "mf", "id11", "id22", "ie11", "ie22", "ie33",
        "ie31", "if11", "if22", "g",
    ];
    let mut out: Vec<(String, f64)> = kept.iter().map(|n| (n.to_string(), p(n))).collect();
    let lumped = [
        ("l1", r[0]),
        ("l2", r[2]),
        ("mc", m),
        ("ic11", total[0][0]),
        ("ic22", total[1][1]),
        ("ic33", total[2][2]),
        ("ic31", total[2][0]),
    ];
    out.extend(lumped.map(|(n, x)| (n.to_string(), x)));
    out
}

/// The `n` eigenvalues smallest in magnitude, sorted.
fn slowest(mut e: Vec<Complex<f64>>, n: usize) -> Vec<Complex<f64>> {
    e.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    e.truncate(n);
    e.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    e
}

fn rider(factors: (f64, f64)) -> System {
    let factors = set(&[("stiffness_factor", factors.0), ("damping_factor", factors.1)]);
    System::new("flexible_rider", "delorenzo", &factors).unwrap()
}

/// The `delorenzo` rider with these parameters changed.
fn rider_with(overrides: &[(&str, f64)]) -> System {
    System::new("flexible_rider", "delorenzo", &set(overrides)).unwrap()
}

fn largest_real_part(system: &System, v: f64) -> f64 {
    eigenvalues_at(system, v).unwrap().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

/// The largest real eigenvalue at `v`.
fn largest_real_root(system: &System, v: f64) -> f64 {
    let values = eigenvalues_at(system, v).unwrap();
    values.iter().filter(|z| z.im == 0.0).map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn locked_joints_give_the_whipple_model_of_the_same_bicycle() {
    let flexible = rider((1.0, 1.0));
    let whipple = System::new("whipple", "benchmark", &welded(&flexible)).unwrap();
    let error = |stiff: f64, v: f64| -> f64 {
        let locked = rider((stiff, 30.0));
        let (l, w) = (eigenvalues_at(&locked, v).unwrap(), eigenvalues_at(&whipple, v).unwrap());
        let l = slowest(l, 4);
        l.iter().zip(&w).map(|(a, b)| (a - b).norm() / b.norm().max(1.0)).fold(0.0, f64::max)
    };
    for v in [1.0, 5.0, 9.0] {
        // The rider's joints converge like 1/stiffness down to round-off, which is about 1e-7 from a
        // factor of 1e7 up (1 m/s: 5.3e-6 at 1e5, 5.4e-7 at 1e6, 1.3e-7 at 1e7).
        let (coarse, fine) = (error(1e6, v), error(1e7, v));
        assert!(
            fine < 1e-6,
            "at {v} m/s the locked rider's eigenvalues are {fine:e} from the welded bicycle's"
        );
        assert!(fine < coarse / 3.0, "at {v} m/s the error falls from {coarse:e} only to {fine:e}");
    }
}

#[test]
fn stiffer_and_more_damped_joints_approach_the_rigid_rider_and_a_stable_speed_range_returns() {
    // "As the stiffness and damping coefficients ... are increased (by factors of about 10^3 and 30
    // respectively), the eigenvalues begin to match those of the Whipple model, and a stable speed
    // range reappears" (Figure 4.21).
    let stiff = rider((1e3, 30.0));
    let whipple = System::new("whipple", "benchmark", &welded(&stiff)).unwrap();
    for v in [2.0, 5.0, 8.0] {
        let (s, w) = (slowest(eigenvalues_at(&stiff, v).unwrap(), 4), eigenvalues_at(&whipple, v).unwrap());
        for (a, b) in s.iter().zip(&w) {
            assert!(
                (a - b).norm() < 0.02 * b.norm().max(1.0),
                "at {v} m/s: stiff rider {a}, rigid rider {b}"
            );
        }
    }
    let (c, rigid) = (critical_speeds(&stiff, 10.0).unwrap(), critical_speeds(&whipple, 10.0).unwrap());
    let (weave, capsize) = (c.weave.expect("a weave speed"), c.capsize.expect("a capsize speed"));
    assert!(weave < capsize, "stable between {weave} and {capsize} m/s");
    assert_abs_diff_eq!(weave, rigid.weave.unwrap(), epsilon = 0.01);
    assert_abs_diff_eq!(capsize, rigid.capsize.unwrap(), epsilon = 0.01);
    assert!(largest_real_part(&stiff, 0.5 * (weave + capsize)) < 0.0);
}

#[test]
fn with_the_realistic_joints_there_is_no_stable_speed() {
    // "... no stable speed range is present": with the exact kinematics too, though not through
    // the weave but through the upper body toppling in lean and twist (the next tests); the
    // chapter's account of it comes from the 2007 kinematics (tests below).
    let realistic = rider((1.0, 1.0));
    for v in linspace(0.0, 10.0, 41) {
        assert!(largest_real_part(&realistic, v) > 0.0, "stable at {v} m/s");
    }
}

/// The rider's coordinates in the reduced linear model, in its order: frame roll, steer, lower body
/// lean, upper body lean, upper body twist.
const COORDINATES: [&str; 5] = ["q4", "q7", "q9", "q10", "q11"];
const ROLL: usize = 0;
const LOWER: usize = 2;
const LEAN: usize = 3;
const TWIST: usize = 4;

/// The reduced linear model at `v` as `M q'' + C q' + K q = T` over [`COORDINATES`], each row the
/// equation its own torque (`T4`, `T7`, `T9`, `T10`, `T11`) enters alone.
fn second_order(system: &System, v: f64) -> SecondOrderSystem {
    let lin = linearize_reduced(system, v).unwrap();
    let states: Vec<&str> = lin.states.iter().map(String::as_str).collect();
    let own: Vec<&str> = lin.inputs[..COORDINATES.len()].iter().map(String::as_str).collect();
    let second = lin.select(&states, &own).unwrap().canonical_second_order().unwrap();
    assert_eq!(second.coordinates, COORDINATES);
    second
}

/// The largest real root of `M q'' + C q' + K q = 0` (`K` given, `M` and `C` those of `second`)
/// over the coordinates `keep`, the others held at zero by their torques, with its eigenvector's
/// shares over `keep` (each component's magnitude over their sum); `None` if no root is real.
fn real_root(second: &SecondOrderSystem, k: &DMatrix<f64>, keep: &[usize]) -> Option<(f64, Vec<f64>)> {
    let n = keep.len();
    let pick = |x: &DMatrix<f64>| x.select_rows(keep).select_columns(keep);
    let inverse = pick(&second.m).try_inverse().unwrap();
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    a.view_mut((0, n), (n, n)).fill_with_identity();
    a.view_mut((n, 0), (n, n)).copy_from(&(-&inverse * pick(k)));
    a.view_mut((n, n), (n, n)).copy_from(&(-&inverse * pick(&second.c)));
    let e = eigensystem(&a, Phase::Largest).unwrap();
    let (i, root) =
        e.values.iter().enumerate().filter(|(_, z)| z.im == 0.0).max_by(|a, b| a.1.re.total_cmp(&b.1.re))?;
    let total: f64 = (0..n).map(|j| e.vectors[i][j].norm()).sum();
    Some((root.re, (0..n).map(|j| e.vectors[i][j].norm() / total).collect()))
}

/// [`real_root`] of the whole reduced model at `v`.
fn free_root(system: &System, v: f64) -> (f64, Vec<f64>) {
    let second = second_order(system, v);
    real_root(&second, &second.k, &[0, 1, 2, 3, 4]).expect("a real root")
}

/// [`real_root`] of the rider on a frame held upright and straight (roll and steer held at zero by
/// their torques): the frame then moves straight at constant speed, so this is the same at any.
fn held_root(system: &System) -> Option<(f64, Vec<f64>)> {
    let second = second_order(system, 0.0);
    real_root(&second, &second.k, &[LOWER, LEAN, TWIST])
}

#[test]
fn the_exact_riders_real_root_is_its_upper_body_toppling_in_lean_and_twist() {
    // The unstable real root of the delorenzo numbers (every speed; the chapter does not describe
    // it) is the upper body falling over on the hip, lean and twist together. Its mass centre is
    // l7 = 0.51 m ahead of its twist axis, so a twist moves it sideways (a lean torque) and a lean
    // of the upper body over the ground (q4 + q9 + q10) tilts that axis (a twist torque): gravity
    // couples them by -mj g l7 = -200.1 N m/rad, where the twist spring is k11 = 20.5 and the lean's
    // net stiffness k10 + mj g l8 = 10.1. Not the seat spring being too soft for the rider's weight
    // about the foot pivot (k9 d5^2 = 519.4 < 552.3 N m/rad, as this test once said): the root is
    // as fast with a rigid seat, and goes without the coupling (l7 = 0) with the seat as it is.
    let s = rider((1.0, 1.0));
    let p = |n: &str| s.parameter(n).unwrap();
    let k = second_order(&s, 0.0).k;
    let coupling = -p("mj") * p("g") * p("l7");
    assert!(abs_diff_eq!(coupling, -200.124, epsilon = 1e-9), "{coupling}");
    for j in [ROLL, LOWER, LEAN] {
        assert!(
            abs_diff_eq!(k[(TWIST, j)], coupling, epsilon = 1e-9)
                && abs_diff_eq!(k[(j, TWIST)], coupling, epsilon = 1e-9),
            "{k}"
        );
    }
    let lean = p("k10") + p("mj") * p("g") * p("l8");
    let lower = p("k9") * p("d5") * p("d5") + p("g") * (p("mh") * p("l6") + p("mj") * (p("d5") + p("l8")));
    assert!(
        abs_diff_eq!(k[(TWIST, TWIST)], p("k11"), epsilon = 1e-9)
            && abs_diff_eq!(k[(LEAN, LEAN)], lean, epsilon = 1e-9),
        "{k}"
    );
    assert!(
        abs_diff_eq!(lean, 10.08, epsilon = 1e-9)
            && abs_diff_eq!(k[(LOWER, LOWER)], lower, epsilon = 1e-9)
            && abs_diff_eq!(lower, -32.9226, epsilon = 1e-4)
    );

    // The root at 2, 5 and 8 m/s, and its eigenvector: upper body lean and twist (with frame roll),
    // hardly the lower body.
    let measured = [
        (2.0, 2.3328, 0.548, 0.017, 2.3459),
        (5.0, 2.4438, 0.677, 0.027, 2.4543),
        (8.0, 2.5527, 0.760, 0.034, 2.5527),
    ];
    let rigid_seat = rider_with(&[("k9", 1e5)]);
    let no_coupling = rider_with(&[("l7", 0.0)]);
    for (v, rate, upper, lower, rigid) in measured {
        let (root, share) = free_root(&s, v);
        assert!(abs_diff_eq!(root, rate, epsilon = 5e-4), "{root} at {v} m/s");
        assert!(abs_diff_eq!(root, largest_real_root(&s, v), epsilon = 1e-8), "{root} at {v} m/s");
        assert!(
            abs_diff_eq!(share[LEAN] + share[TWIST], upper, epsilon = 5e-3)
                && abs_diff_eq!(share[LOWER], lower, epsilon = 3e-3),
            "{share:?}"
        );
        // A seat 100 times stiffer (k9 d5^2 = 59,290 N m/rad) leaves it, a little faster.
        let (stiff, share) = free_root(&rigid_seat, v);
        assert!(
            abs_diff_eq!(stiff, rigid, epsilon = 5e-4) && share[LOWER] < 1e-3,
            "{stiff} at {v} m/s: {share:?}"
        );
        // Without the coupling no real root is unstable but the bicycle's capsize at 8 m/s (0.2994,
        // roll 0.78 of the eigenvector; 2 m/s: -0.513, 5 m/s: -9.110).
        let (free, share) = free_root(&no_coupling, v);
        if v < 8.0 {
            assert!(free < 0.0, "l7 = 0: {free} at {v} m/s");
        } else {
            assert!(
                abs_diff_eq!(free, 0.2994, epsilon = 5e-4) && share[ROLL] > 0.75,
                "l7 = 0: {free} at {v} m/s {share:?}"
            );
        }
    }
    // A twist spring as stiff as the coupling is not enough (k11 = 200: 1.2877 at 5 m/s); the root
    // crosses zero at k11 = 1336.5 N m/rad at 5 m/s (1127.7 at 2 m/s).
    let twist = |k11: f64| free_root(&rider_with(&[("k11", k11)]), 5.0).0;
    assert!(
        abs_diff_eq!(twist(200.0), 1.2877, epsilon = 5e-4)
            && abs_diff_eq!(twist(1000.0), 0.1549, epsilon = 5e-4)
    );
    assert!(twist(1300.0) > 0.0 && twist(1375.0) < 0.0, "{} {}", twist(1300.0), twist(1375.0));
}

#[test]
fn on_a_held_frame_the_upper_body_topples_on_a_rigid_seat_unless_k11_beats_its_static_bound() {
    // The rider alone, on a frame held upright and straight: 2.7355 1/s at any speed, 0.43 upper
    // lean and 0.53 twist; with a rigid seat (k9 = 1e7 N/m) 2.7157.
    let s = rider((1.0, 1.0));
    let (root, share) = held_root(&s).unwrap();
    assert!(
        abs_diff_eq!(root, 2.7355, epsilon = 5e-4)
            && abs_diff_eq!(share[1], 0.429, epsilon = 5e-3)
            && abs_diff_eq!(share[2], 0.526, epsilon = 5e-3)
    );
    let at_8 = second_order(&s, 8.0);
    assert_abs_diff_eq!(real_root(&at_8, &at_8.k, &[LOWER, LEAN, TWIST]).unwrap().0, root, epsilon = 1e-9);
    let rigid = |k11: f64| held_root(&rider_with(&[("k9", 1e7), ("k11", k11)])).unwrap().0;
    assert_abs_diff_eq!(rigid(20.5), 2.7157, epsilon = 5e-4);
    // With the lower body held the upper body stands if its lean-twist stiffness is positive
    // definite, k11 (k10 + mj g l8) > (mj g l7)^2: k11 > 3973.2 N m/rad. The model agrees (the
    // root is +0.004 at 2% below, -0.004 at 2% above; with k9 = 1e5, 3973.2 becomes 4085.4).
    let p = |n: &str| s.parameter(n).unwrap();
    let (mg, lean) = (p("mj") * p("g"), p("k10") + p("mj") * p("g") * p("l8"));
    let bound = (mg * p("l7")).powi(2) / lean;
    assert!(abs_diff_eq!(bound, 3973.2, epsilon = 0.05), "{bound}");
    assert!(
        rigid(0.98 * bound) > 0.0 && rigid(1.02 * bound) < 0.0,
        "{} {}",
        rigid(0.98 * bound),
        rigid(1.02 * bound)
    );
    // The seat deficit is a second instability of the held rider, not the moving one's (l7 = 0 has
    // no unstable real root but capsize on the moving bicycle): without the coupling the lower body
    // and the upper body's lean fall together about the foot pivot, 1.2816 1/s. Its bound is not
    // k9 d5^2 > 552.3 N m/rad (k9 > 931.5 N/m) but the positive definite lean block,
    // K99 (k10 + mj g l8) > (mj g l8)^2: k9 > 3250.3 N/m.
    let uncoupled = |k9: f64| held_root(&rider_with(&[("l7", 0.0), ("k9", k9)])).unwrap().0;
    assert_abs_diff_eq!(uncoupled(p("k9")), 1.2816, epsilon = 5e-4);
    let toppling = -p("g") * (p("mh") * p("l6") + p("mj") * (p("d5") + p("l8")));
    let seat = ((mg * p("l8")).powi(2) / lean + toppling) / (p("d5") * p("d5"));
    assert!(abs_diff_eq!(seat, 3250.3, epsilon = 0.05), "{seat}");
    assert!(uncoupled(1000.0) > 1.0 && uncoupled(0.95 * seat) > 0.0 && uncoupled(1.05 * seat) < 0.0);
}

/// The 2007 computation: BFR_01.AL's velocity of the upper body's mass centre and the dampers of
/// testconstants.m (see the `delorenzo-2007` set).
fn rider_2007(overrides: &[(&str, f64)]) -> System {
    System::new("flexible_rider", "delorenzo-2007", &set(overrides)).unwrap()
}

/// The share of roll and steer in mode `m`'s eigenvector at `step`, over the coordinates.
fn roll_steer_share(sweep: &Sweep, step: usize, m: usize) -> f64 {
    let v = &sweep.eigenvectors[step][m];
    let coordinates =
        ["q4", "q7", "q9", "q10", "q11"].map(|c| sweep.states.iter().position(|s| s == c).unwrap());
    let total: f64 = coordinates.iter().map(|&i| v[i].norm()).sum();
    (v[coordinates[0]].norm() + v[coordinates[1]].norm()) / total
}

/// A 0 to 10 m/s sweep with eigenvectors, and the tracked mode the chapter calls the weave: the
/// oscillatory one most in roll and steer at 1 m/s ("at low speeds the weave mode is dominated by
/// frame roll and steer").
fn weave_2007(system: &System) -> (Sweep, usize) {
    let sweep = speed_sweep(system, &linspace(0.0, 10.0, 101), Vectors::Phase(None)).unwrap();
    let at_1 = 10;
    let oscillatory = (0..sweep.eigenvalues[at_1].len()).filter(|&m| sweep.eigenvalues[at_1][m].im > 0.0);
    let weave = oscillatory
        .max_by(|&a, &b| roll_steer_share(&sweep, at_1, a).total_cmp(&roll_steer_share(&sweep, at_1, b)))
        .unwrap();
    (sweep, weave)
}

#[test]
fn with_the_2007_model_the_weave_is_unstable_at_every_speed_and_the_rider_modes_oscillate() {
    // "The weave mode has become unstable for all velocities and no stable speed range is present.
    // Additionally, the rider modes are all complex at all speeds ... another unstable oscillatory
    // eigenvalue pair is present at velocities below about 4 m/s."
    let system = rider_2007(&[]);
    let (sweep, weave) = weave_2007(&system);
    for (step, values) in sweep.eigenvalues.iter().enumerate() {
        let v = sweep.values[step];
        assert!(values[weave].re > 0.0, "the weave is stable at {v} m/s: {}", values[weave]);
        // The bicycle owns at most four real roots (caster, capsize and, below the weave's
        // onset, its two real roots); the rider's six eigenvalues are complex.
        let real = values.iter().filter(|z| z.im == 0.0).count();
        assert!(real <= 4, "{real} real eigenvalues at {v} m/s: {values:?}");
        // The other unstable oscillation: present from 1 to 4 m/s, gone from 5 m/s on.
        let other = values.iter().any(|z| {
            z.im != 0.0
                && z.re > 0.0
                && (z - values[weave]).norm() > 1e-9
                && (z - values[weave].conj()).norm() > 1e-9
        });
        if (1.0..=4.0).contains(&v) {
            assert!(other, "no second unstable oscillation at {v} m/s: {values:?}");
        } else if v >= 5.0 {
            assert!(!other, "a second unstable oscillation at {v} m/s: {values:?}");
        }
    }
    // "at low speeds the weave mode is dominated by frame roll and steer, while at high speeds the
    // weave is dominated by upper body lean and twist": measured 0.82 at 1 m/s, 0.29 at 8 m/s.
    assert!(roll_steer_share(&sweep, 10, weave) > 0.75);
    assert!(roll_steer_share(&sweep, 80, weave) < 0.35);
}

#[test]
fn the_weave_at_5_m_s_beside_the_chapters() {
    // The chapter reads about -0.76 +- 4.33j for the Whipple model's weave and 1.11 +- 3.43j for
    // the flexible rider's. The benchmark bicycle's is -0.7753 +- 4.4649j (3% above the chapter's
    // frequency); the 2007 flexible rider's 1.2673 +- 3.3917j (real part 0.16 above, frequency 1%
    // below). Not from BFR_01.AL's pitch constraint linearised in the pitch: the pitch is even in
    // roll and steer, so its second derivatives at the upright configuration, all the linear model
    // sees, are the same either way. The 2007 files disagree among themselves by as much:
    // testconstants.m's upper body of 38 kg gives 1.233 +- 3.433j.
    let whipple = eigenvalues_at(&System::new("whipple", "benchmark", &[]).unwrap(), 5.0).unwrap();
    let weave = whipple.iter().find(|z| z.im > 0.0).unwrap();
    assert!(
        abs_diff_eq!(weave.re, -0.76, epsilon = 0.03) && abs_diff_eq!(weave.im, 4.33, epsilon = 0.15),
        "{weave}"
    );
    let (sweep, m) = weave_2007(&rider_2007(&[]));
    let flexible = sweep.eigenvalues[50][m];
    let flexible = if flexible.im < 0.0 { flexible.conj() } else { flexible };
    assert!(
        abs_diff_eq!(flexible.re, 1.11, epsilon = 0.2) && abs_diff_eq!(flexible.im, 3.43, epsilon = 0.1),
        "{flexible}"
    );
}

#[test]
fn the_chapters_findings_come_from_the_2007_kinematics() {
    // The same numbers with the exact kinematics: the upper body topples in lean and twist (a real
    // root above 1.5 1/s at every speed, see
    // the_exact_riders_real_root_is_its_upper_body_toppling_in_lean_and_twist and
    // the_2007_slip_takes_the_gravity_coupling_out_of_the_twist_equation); with BFR_01.AL's no real
    // root is above 0.5 1/s from 2 m/s on (capsize reaches 0.19 at 10 m/s).
    let (exact, slipped) = (rider_2007(&[("bfr01", 0.0)]), rider_2007(&[]));
    for v in [2.0, 4.0, 6.0, 8.0, 10.0] {
        assert!(largest_real_root(&exact, v) > 1.5, "exact kinematics at {v} m/s");
        assert!(largest_real_root(&slipped, v) < 0.5, "2007 kinematics at {v} m/s");
    }
}

#[test]
fn the_2007_slip_takes_the_gravity_coupling_out_of_the_twist_equation() {
    // BFR_01.AL's upper body mass centre moves with the lean frame I, which does not twist: the
    // twist's partial velocity of it is zero, so gravity gives the twist equation no lean terms
    // (its row of K), while the lean equations keep the twist's (its column). K is triangular in
    // the twist, which is then its own spring (k11 = 20.5, inertia ij33 = 1.1103 for the exact
    // ij33 + mj l7^2 = 11.5143), and the real root is gone. The lean also swings about the lower
    // body's mass centre: its gravity term in q9 is mj g (l8 + d5 - l6) = -243.3, not mj g l8.
    let (exact, slipped) = (rider_2007(&[("bfr01", 0.0)]), rider_2007(&[]));
    let p = |n: &str| exact.parameter(n).unwrap();
    let coupling = -p("mj") * p("g") * p("l7");
    let (e, s) = (second_order(&exact, 0.0), second_order(&slipped, 0.0));
    for j in [ROLL, LOWER, LEAN] {
        assert!(
            s.k[(TWIST, j)].abs() < 1e-9 && abs_diff_eq!(s.k[(j, TWIST)], coupling, epsilon = 1e-9),
            "{}",
            s.k
        );
        assert!(abs_diff_eq!(e.k[(TWIST, j)], coupling, epsilon = 1e-9), "{}", e.k);
    }
    let swung = p("mj") * p("g") * (p("l8") + p("d5") - p("l6"));
    assert!(
        abs_diff_eq!(s.k[(LEAN, LOWER)], swung, epsilon = 1e-9)
            && abs_diff_eq!(swung, -243.2880, epsilon = 1e-4),
        "{}",
        s.k
    );
    assert!(abs_diff_eq!(e.k[(LEAN, LOWER)], p("mj") * p("g") * p("l8"), epsilon = 1e-9), "{}", e.k);
    let twist_inertia = p("ij33") + p("mj") * p("l7") * p("l7");
    assert!(
        abs_diff_eq!(s.m[(TWIST, TWIST)], p("ij33"), epsilon = 1e-9)
            && abs_diff_eq!(e.m[(TWIST, TWIST)], twist_inertia, epsilon = 1e-9)
    );
    // That row alone switches the root (same dampers, c10 = c11 = 0): the exact model without it
    // has no unstable real root, the 2007 one with it a faster one than the exact.
    let measured =
        [(2.0, 4.9071, -3.6097, 7.0064), (5.0, 4.8406, -3.9493, 6.8823), (8.0, 4.7713, -3.1043, 6.8371)];
    for (v, exact_rate, without, with) in measured {
        let (e, s) = (second_order(&exact, v), second_order(&slipped, v));
        let toggled = |second: &SecondOrderSystem, by: f64| {
            let mut k = second.k.clone();
            for j in [ROLL, LOWER, LEAN] {
                k[(TWIST, j)] += by;
            }
            real_root(second, &k, &[0, 1, 2, 3, 4]).unwrap().0
        };
        let (root, share) = real_root(&e, &e.k, &[0, 1, 2, 3, 4]).unwrap();
        assert!(
            abs_diff_eq!(root, exact_rate, epsilon = 5e-4) && share[LEAN] + share[TWIST] > 0.7,
            "{root} {share:?}"
        );
        assert!(
            abs_diff_eq!(toggled(&e, -coupling), without, epsilon = 5e-4),
            "exact without the row at {v} m/s"
        );
        assert!(abs_diff_eq!(toggled(&s, coupling), with, epsilon = 5e-4), "2007 with the row at {v} m/s");
    }
}
