//! The arms data: segments that add back up to the whole rider, left-right symmetry, Moore's
//! parameters for Jason on Rigid, and the right arm's angles against the chapter's guesses.

use nalgebra::{DMatrix, DVector, Vector3};
use yeadon::MassProperties;

use crate::params::benchmark_to_moore;
use crate::rider::{rear_frame, seat, seat_with, BicycleGeometry, HandPoint, Rider, Seated, Seating};

/// Jason on the Rigid as BicycleParameters' shipped RigidBenchmark.txt gives it (12 significant
/// digits; the built-in Rigid is computed from the raw measurements, within 4e-12 of it), the input
/// the expected values below were computed from.
fn jason_on_rigid(seating: &Seating) -> (Seated, BicycleGeometry) {
    let text = include_str!("../../tests/data/bicycles/rigid.toml");
    let rigid = BicycleGeometry::from_toml(text, "rigid.toml").unwrap();
    (seat_with(&Rider::builtin("jason").unwrap(), &rigid, seating).unwrap(), rigid)
}

/// The arms model's parameter `name`: an arm parameter, or one of the armless bicycle's.
fn parameter(s: &Seated, rigid: &BicycleGeometry) -> impl Fn(&str) -> f64 {
    let pairs = super::arms_parameters(&s.arms, &rigid.benchmark);
    let armless = benchmark_to_moore(&s.arms.armless);
    move |n: &str| pairs.iter().find(|(k, _, _)| *k == n).map(|t| t.1).or_else(|| armless.get(n)).unwrap()
}

fn check_same(a: &MassProperties, b: &MassProperties) {
    assert!((a.mass - b.mass).abs() < 1e-12 * b.mass);
    assert!((a.center - b.center).norm() < 1e-12);
    assert!((a.inertia - b.inertia).abs().max() < 1e-12, "{} vs {}", a.inertia, b.inertia);
}

#[test]
fn adding_the_arms_back_to_the_armless_bicycle_gives_the_seated_combination() {
    for (rider, bicycle) in [("jason", "rigid"), ("child", "gyro")] {
        let b = BicycleGeometry::builtin(bicycle).unwrap();
        let s = seat(&Rider::builtin(rider).unwrap(), &b).unwrap();
        let arms: Vec<MassProperties> = s.arms.segments().iter().map(|a| a.benchmark).collect();
        let mut parts = vec![rear_frame(&s.arms.armless)];
        parts.extend(arms.iter().copied());
        check_same(&MassProperties::combine(&parts), &rear_frame(&s.combined));
        // And the armless rider plus the arms is the rider.
        let mut rider_parts = vec![s.arms.armless_rider];
        rider_parts.extend(arms);
        check_same(&MassProperties::combine(&rider_parts), &s.rider.mass_properties());
    }
}

#[test]
fn shoulders_elbows_and_hands_are_left_right_symmetric() {
    let (s, _) = jason_on_rigid(&Seating::default());
    let a = &s.arms;
    for [right, left] in [a.shoulders, a.elbows, a.hands] {
        assert!((right.x - left.x).abs() < 1e-14 && (right.z - left.z).abs() < 1e-14);
        assert!((right.y + left.y).abs() < 1e-14 && right.y > 0.0);
    }
    assert_eq!(a.right_upper.mass, a.left_upper.mass);
    assert_eq!(a.right_lower.inertia_yeadon, a.left_lower.inertia_yeadon);
}

#[test]
fn moore_arm_parameters_of_jason_on_rigid() {
    let (s, rigid) = jason_on_rigid(&Seating::default());
    let got = super::arms_parameters(&s.arms, &rigid.benchmark);
    let expected = [
        ("d6", 0.6764899817306202),
        ("d7", 0.1715),
        ("d8", -0.9862874435964792),
        ("d9", -0.08482205591703736),
        ("d10", 0.275520037609401),
        ("d11", -0.8447932379705538),
        ("d12", 0.2995),
        ("d13", 0.345),
        ("l5", 0.13981981178365765),
        ("l6", 0.16446842464029443),
        ("mg", 2.391529082570302),
        ("mh", 1.869245635129745),
        ("mi", 2.391529082570302),
        ("mj", 1.869245635129745),
        ("ig11", 0.0195464008031367),
        ("ig33", 0.002765406086786094),
        ("ih11", 0.026039428974652203),
        ("ih33", 0.0013835623841390945),
        ("ii11", 0.0195464008031367),
        ("ii33", 0.002765406086786094),
        ("ij11", 0.026039428974652203),
        ("ij33", 0.0013835623841390945),
    ];
    assert_eq!(got.len(), expected.len());
    for ((name, value, doc), (n, e)) in got.iter().zip(expected) {
        assert_eq!(*name, n);
        assert!(!doc.is_empty());
        assert!((value - e).abs() < 1e-12, "{name}: {value:?} vs {e:?}");
    }
    // d7 is half of Ls4w; d12 and d13 are Jason's averaged La2L and La4L - La2L + La6L.
    assert!((s.arms.right_upper.length - 0.5 * (0.296 + 0.303)).abs() < 1e-15);
    let knuckle_to_thumb = s.arms_with(HandPoint::ThumbBase, &rigid).right_lower.length;
    assert!(
        (s.arms.right_lower.length - knuckle_to_thumb - 0.5 * (0.076 + 0.085 - 0.048 - 0.05)).abs() < 1e-15
    );
}

#[test]
fn the_arm_segments_are_nearly_symmetric_about_their_axes() {
    let (s, _) = jason_on_rigid(&Seating::default());
    // The upper arm is lofted from circles: exactly axisymmetric. The lower arm's hand is stadia.
    assert_eq!(s.arms.right_upper.asymmetry, 0.0);
    let lower = &s.arms.right_lower;
    assert!((lower.asymmetry - 8.04e-3).abs() < 1e-5, "{}", lower.asymmetry);
    let i = lower.inertia_yeadon;
    assert_eq!(lower.symmetric, (0.5 * (i[(0, 0)] + i[(1, 1)]), i[(2, 2)]));
}

#[test]
fn todays_pose_satisfies_moores_arm_constraints() {
    // Both the seating and the arms model keep the elbow hinge horizontal, so the Yeadon pose is a
    // solution of the model's constraints, and Newton from the chapter's guesses finds it.
    let (s, rigid) = jason_on_rigid(&Seating::default());
    let p = parameter(&s, &rigid);
    let implied = s.arms.right_arm_angles(rigid.benchmark.lam);
    let r = right_arm_residual(&implied, rigid.benchmark.lam, &p);
    assert!(r.iter().all(|x| x.abs() < 1e-14), "{r:?}");
    let solved = solve_right_arm([-0.0257, -0.2245, 0.2572, 1.288], rigid.benchmark.lam, &p).unwrap();
    let expected = [-0.05441996740527855, -0.11585397664831158, 0.252319093446438, 1.1400933672201619];
    for ((a, b), e) in solved.iter().zip(implied).zip(expected) {
        assert!((a - b).abs() < 1e-10 && (b - e).abs() < 1e-12, "{solved:?} {implied:?}");
    }
}

#[test]
fn the_chapters_guesses_are_jasons_arms_seated_by_the_2011_rules() {
    // arms_linear.m starts fsolve from q9..q12 = -0.0257, -0.2245, 0.2572, 1.288. With the geometry
    // of Jason seated by the 2011 rules (knuckles on the grips), Newton on the model's constraints
    // from there converges to those same four numbers to their last digit: they are that solution.
    let (s, rigid) = jason_on_rigid(&Seating::bicycleparameters_2011());
    let p = parameter(&s, &rigid);
    let guesses = [-0.0257, -0.2245, 0.2572, 1.288];
    let solved = solve_right_arm(guesses, rigid.benchmark.lam, &p).unwrap();
    for (a, g) in solved.iter().zip(guesses) {
        assert!((a - g).abs() < 5e-5, "{solved:?}");
    }
    // The Yeadon pose of the 2011 rules has no shoulder rotation, so its elbow hinge is not
    // horizontal and it is not the model's pose; the elbow angle is the same (it only depends on
    // the shoulder-to-grip distance).
    let implied = s.arms.right_arm_angles(rigid.benchmark.lam);
    assert!((implied[3] - solved[3]).abs() < 1e-12);
    assert!(right_arm_residual(&implied, rigid.benchmark.lam, &p)[3].abs() > 0.1);
}

// The right arm's constraints written out independently of the generated model (from Arms.al), the
// oracle the seated pose is checked against.

/// The residual of the arms model's right-arm holonomic constraints (hand on the grip, three
/// components in C, and g2 horizontal) at zero roll and steer and pitch `q5`, for the parameters
/// `p` (by name). Written from the model's kinematics in Arms.al.
fn right_arm_residual(q: &[f64; 4], q5: f64, p: &dyn Fn(&str) -> f64) -> [f64; 4] {
    let [q9, q10, q11, q12] = *q;
    let g = yeadon::euler_123(q9, q10, q11);
    let h = g * yeadon::inertia::rot_y(q12);
    let shoulder = Vector3::new(p("d6"), p("d7"), p("d8"));
    let grip = Vector3::new(p("d1") + p("d3") + p("d9"), p("d10"), p("d2") + p("d11"));
    let hand = shoulder + g.column(2) * p("d12") + h.column(2) * p("d13");
    let b3 = Vector3::new(-q5.sin(), 0.0, q5.cos());
    let miss = hand - grip;
    [miss.x, miss.y, miss.z, g.column(1).dot(&b3)]
}

/// Solves [`right_arm_residual`] by Newton's method from `guess` (as arms_linear.m does with fsolve);
/// `None` if it does not converge.
fn solve_right_arm(guess: [f64; 4], q5: f64, p: &dyn Fn(&str) -> f64) -> Option<[f64; 4]> {
    let mut q = guess;
    for _ in 0..50 {
        let r = right_arm_residual(&q, q5, p);
        let rv = DVector::from_column_slice(&r);
        if rv.norm() < 1e-13 {
            return Some(q);
        }
        let mut jac = DMatrix::zeros(4, 4);
        for k in 0..4 {
            let mut qh = q;
            qh[k] += 1e-7;
            let rh = right_arm_residual(&qh, q5, p);
            for row in 0..4 {
                jac[(row, k)] = (rh[row] - r[row]) / 1e-7;
            }
        }
        let step = jac.lu().solve(&(-rv))?;
        for k in 0..4 {
            q[k] += step[k];
        }
    }
    (DVector::from_column_slice(&right_arm_residual(&q, q5, p)).norm() < 1e-10).then_some(q)
}
