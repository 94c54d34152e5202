//! The de Lorenzo flexible rider (Moore 2012, "David de Lorenzo extension") with the 2007 numbers
//! (`delorenzo`): its limits and the chapter's findings that these numbers reproduce; and the
//! chapter's findings for the rider with its realistic joints, which come from the 2007 model's
//! kinematics (`delorenzo-2007`, `bfr01 = 1`).

use bicycle::modes::{critical_speeds, eigenvalues_at, linspace, speed_sweep, Sweep, Vectors};
use bicycle::System;
use kane_runtime::Complex;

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

fn largest_real_part(system: &System, v: f64) -> f64 {
    eigenvalues_at(system, v).unwrap().iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max)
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
    assert!((weave - rigid.weave.unwrap()).abs() < 0.01 && (capsize - rigid.capsize.unwrap()).abs() < 0.01);
    assert!(largest_real_part(&stiff, 0.5 * (weave + capsize)) < 0.0);
}

#[test]
fn with_the_realistic_joints_there_is_no_stable_speed() {
    // "... no stable speed range is present": with the exact kinematics too, though not through
    // the weave but through the rider toppling off its foot pivot (the next test); the chapter's
    // account of it comes from the 2007 kinematics (tests below).
    let realistic = rider((1.0, 1.0));
    for v in linspace(0.0, 10.0, 41) {
        assert!(largest_real_part(&realistic, v) > 0.0, "stable at {v} m/s");
    }
}

#[test]
fn the_rider_is_statically_unstable_on_these_numbers() {
    // Why the 2007 numbers give a real unstable root at every speed, which the chapter does not
    // describe: about the foot pivot the seat spring's restoring stiffness k9 d5^2 is 519.4 N m/rad,
    // less than the toppling stiffness of the rider's weight, g (mh l6 + mj (d5 + l8)) = 552.3 N m/rad
    // (heights above the pivot, so with the signs of d3 pointing down).
    let s = rider((1.0, 1.0));
    let p = |n: &str| s.parameter(n).unwrap();
    let restoring = p("k9") * p("d5") * p("d5");
    let toppling = -p("g") * (p("mh") * p("l6") + p("mj") * (p("d5") + p("l8")));
    assert!(
        (restoring - 519.3804).abs() < 1e-3 && (toppling - 552.303).abs() < 1e-3,
        "{restoring} {toppling}"
    );
    // The unstable real root is the rider falling off the seat spring: it stays above 1.5 1/s at
    // every speed, where the bicycle's own capsize root would be slow or stable.
    let rates: Vec<f64> = [2.0, 5.0, 8.0]
        .iter()
        .map(|&v| {
            eigenvalues_at(&s, v)
                .unwrap()
                .iter()
                .filter(|z| z.im == 0.0)
                .map(|z| z.re)
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .collect();
    assert!(rates.iter().all(|&r| r > 1.5), "{rates:?}");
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
        // The bicycle owns at most four real roots (castor, capsize and, below the weave's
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
    assert!((weave.re + 0.76).abs() < 0.03 && (weave.im - 4.33).abs() < 0.15, "{weave}");
    let (sweep, m) = weave_2007(&rider_2007(&[]));
    let flexible = sweep.eigenvalues[50][m];
    let flexible = if flexible.im < 0.0 { flexible.conj() } else { flexible };
    assert!((flexible.re - 1.11).abs() < 0.2 && (flexible.im - 3.43).abs() < 0.1, "{flexible}");
}

#[test]
fn the_chapters_findings_come_from_the_2007_kinematics() {
    // The same numbers with the exact kinematics: the rider falls off its foot pivot (a real root
    // above 1.5 1/s at every speed, see the_rider_is_statically_unstable_on_these_numbers); with
    // BFR_01.AL's no real root is above 0.5 1/s from 2 m/s on (capsize reaches 0.19 at 10 m/s).
    let largest_real_root = |s: &System, v: f64| {
        eigenvalues_at(s, v)
            .unwrap()
            .iter()
            .filter(|z| z.im == 0.0)
            .map(|z| z.re)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let (exact, slipped) = (rider_2007(&[("bfr01", 0.0)]), rider_2007(&[]));
    for v in [2.0, 4.0, 6.0, 8.0, 10.0] {
        assert!(largest_real_root(&exact, v) > 1.5, "exact kinematics at {v} m/s");
        assert!(largest_real_root(&slipped, v) < 0.5, "2007 kinematics at {v} m/s");
    }
}
