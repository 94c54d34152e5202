//! Reference frames, DCMs, angular velocities and point kinematics, checked numerically at random
//! angles against rotation matrices and derivatives written by hand in plain `f64`.

use crate::common;

use approx::{assert_relative_eq, relative_eq};
use common::{eval, Rng};
use kane::{Expr, Mat3, Point, ReferenceFrame, UnrelatedFrames, Vector};
use std::f64::consts::PI;

type M3 = [[f64; 3]; 3];

/// DCM (`new_i . old_j`) of a frame rotated by `angle` about the old frame's axis `axis` (1, 2, 3).
fn simple(axis: usize, angle: f64) -> M3 {
    let (s, c) = angle.sin_cos();
    match axis {
        1 => [[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]],
        2 => [[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]],
        3 => [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]],
        _ => unreachable!(),
    }
}

fn mul(a: &M3, b: &M3) -> M3 {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

fn transpose(a: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| a[j][i]))
}

fn axes(sequence: &str) -> [usize; 3] {
    let d: Vec<usize> = sequence.chars().map(|c| c.to_digit(10).unwrap() as usize).collect();
    [d[0], d[1], d[2]]
}

/// Body-fixed sequence: the child's DCM is the product of the three simple ones, last rotation first.
fn body_fixed(sequence: &str, angles: [f64; 3]) -> M3 {
    let a = axes(sequence);
    mul(&simple(a[2], angles[2]), &mul(&simple(a[1], angles[1]), &simple(a[0], angles[0])))
}

/// Rotation by `angle` about the unit `axis` (parent components), built as `Q R3(angle) Q^T` with `Q`
/// an orthonormal basis whose third column is the axis: rotate into a frame whose third axis is `axis`,
/// turn about it, and carry the result back.
fn about_axis(axis: [f64; 3], angle: f64) -> M3 {
    let k = axis;
    let a = if k[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let ak = a[0] * k[0] + a[1] * k[1] + a[2] * k[2];
    let p1 = [a[0] - ak * k[0], a[1] - ak * k[1], a[2] - ak * k[2]];
    let norm = (p1[0] * p1[0] + p1[1] * p1[1] + p1[2] * p1[2]).sqrt();
    let p1 = p1.map(|x| x / norm);
    let p2 = [k[1] * p1[2] - k[2] * p1[1], k[2] * p1[0] - k[0] * p1[2], k[0] * p1[1] - k[1] * p1[0]];
    let q = [0, 1, 2].map(|i| [p1[i], p2[i], k[i]]);
    mul(&q, &mul(&simple(3, angle), &transpose(&q)))
}

/// Angular velocity (child components) of a frame whose DCM is `dcm(t)`, from `d/dt C = -[w]x C`
/// by central differences.
fn angular_velocity(dcm: impl Fn(f64) -> M3) -> [f64; 3] {
    let h = 1e-5;
    let (plus, minus, c) = (dcm(h), dcm(-h), dcm(0.0));
    let rate = [0, 1, 2].map(|i| [0, 1, 2].map(|j| (plus[i][j] - minus[i][j]) / (2.0 * h)));
    let skew = mul(&rate, &transpose(&c)).map(|row| row.map(|x| -x));
    [skew[2][1], skew[0][2], skew[1][0]]
}

fn eval_m3(m: &Mat3, values: &[(Expr, f64)]) -> M3 {
    let v = eval(&m.iter().flatten().copied().collect::<Vec<_>>(), values);
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| v[3 * i + j]))
}

fn eval_v3(v: &[Expr; 3], values: &[(Expr, f64)]) -> [f64; 3] {
    let v = eval(v, values);
    [v[0], v[1], v[2]]
}

/// `got` is `want` to `tol`, absolute near zero and relative beyond one, entry by entry.
fn assert_m3(what: &str, got: &M3, want: &M3, tol: f64) {
    let (g, w) = (got.as_flattened(), want.as_flattened());
    assert!(relative_eq!(g, w, epsilon = tol, max_relative = tol), "{what}: {got:?} vs {want:?}");
}

/// [`assert_m3`] for vectors.
fn assert_v3(what: &str, got: &[f64; 3], want: &[f64; 3], tol: f64) {
    assert!(
        relative_eq!(got[..], want[..], epsilon = tol, max_relative = tol),
        "{what}: {got:?} vs {want:?}"
    );
}

const IDENTITY: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn q(i: usize) -> Expr {
    Expr::dynamic(&format!("q{i}"))
}

/// Values for `q1..qn`, their first and second derivatives.
fn random_angles(rng: &mut Rng, n: usize) -> (Vec<f64>, Vec<(Expr, f64)>) {
    let mut angles = Vec::new();
    let mut values = Vec::new();
    for i in 1..=n {
        let (a, rate, acc) = (rng.uniform(-PI, PI), rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        angles.push(a);
        values.extend([(q(i), a), (q(i).dt(), rate), (q(i).dt().dt(), acc)]);
    }
    (angles, values)
}

fn rate(values: &[(Expr, f64)], i: usize) -> f64 {
    values.iter().find(|v| v.0 == q(i).dt()).unwrap().1
}

// ---------------------------------------------------------------------------------------------------
// Body-fixed sequences against chains of simple rotations and hand-multiplied matrices.

fn check_body_fixed(sequence: &str, seed: u64) {
    kane::with_new_arena(|| {
        let a = axes(sequence);
        let n = ReferenceFrame::new("N");
        let b = ReferenceFrame::new("B").orient_body_fixed(n, [q(1), q(2), q(3)], sequence);
        let a1 = ReferenceFrame::new("A1").orient_axis(n, &n.unit(a[0] - 1), q(1));
        let a2 = ReferenceFrame::new("A2").orient_axis(a1, &a1.unit(a[1] - 1), q(2));
        let a3 = ReferenceFrame::new("A3").orient_axis(a2, &a2.unit(a[2] - 1), q(3));
        let dcm_body_fixed = b.dcm(n).unwrap();
        let dcm_chain = a3.dcm(n).unwrap();
        let dcm_between = b.dcm(a3).unwrap();
        let w_body_fixed = b.ang_vel_in(n).unwrap().to_matrix(b).unwrap();
        let w_chain = a3.ang_vel_in(n).unwrap().to_matrix(b).unwrap();
        let alpha_body_fixed = b.ang_acc_in(n).unwrap().to_matrix(b).unwrap();
        let alpha_chain = a3.ang_acc_in(n).unwrap().to_matrix(b).unwrap();
        let mut rng = Rng::new(seed);
        for _ in 0..5 {
            let (angles, values) = random_angles(&mut rng, 3);
            let angles = [angles[0], angles[1], angles[2]];
            let what = |x: &str| format!("{sequence} {x}");
            let own = body_fixed(sequence, angles);
            assert_m3(&what("body-fixed DCM"), &eval_m3(&dcm_body_fixed, &values), &own, 1e-13);
            assert_m3(&what("chain DCM"), &eval_m3(&dcm_chain, &values), &own, 1e-13);
            assert_m3(&what("body-fixed vs chain"), &eval_m3(&dcm_between, &values), &IDENTITY, 1e-13);
            let w = eval_v3(&w_body_fixed, &values);
            assert_v3(&what("angular velocity vs chain"), &w, &eval_v3(&w_chain, &values), 1e-12);
            let rates = [1, 2, 3].map(|i| rate(&values, i));
            let w_own =
                angular_velocity(|t| body_fixed(sequence, [0, 1, 2].map(|i| angles[i] + t * rates[i])));
            assert_v3(&what("angular velocity vs d/dt DCM"), &w, &w_own, 1e-8);
            let alpha = eval_v3(&alpha_body_fixed, &values);
            assert_v3(&what("angular acceleration vs chain"), &alpha, &eval_v3(&alpha_chain, &values), 1e-12);
        }
    })
}

#[test]
fn body_fixed_123() {
    check_body_fixed("123", 101);
}
#[test]
fn body_fixed_231() {
    check_body_fixed("231", 102);
}
#[test]
fn body_fixed_312() {
    check_body_fixed("312", 103);
}
#[test]
fn body_fixed_132() {
    check_body_fixed("132", 104);
}
#[test]
fn body_fixed_213() {
    check_body_fixed("213", 105);
}
#[test]
fn body_fixed_321() {
    check_body_fixed("321", 106);
}
#[test]
fn body_fixed_121() {
    check_body_fixed("121", 107);
}
#[test]
fn body_fixed_131() {
    check_body_fixed("131", 108);
}
#[test]
fn body_fixed_212() {
    check_body_fixed("212", 109);
}
#[test]
fn body_fixed_232() {
    check_body_fixed("232", 110);
}
#[test]
fn body_fixed_313() {
    check_body_fixed("313", 111);
}
#[test]
fn body_fixed_323() {
    check_body_fixed("323", 112);
}

#[test]
fn body_fixed_sequence_by_axis_letters() {
    // x, y, z name the same axes as 1, 2, 3.
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let b = ReferenceFrame::new("B").orient_body_fixed(n, [q(1), q(2), q(3)], "zyx");
        let values = [(q(1), 0.3), (q(2), -0.8), (q(3), 2.1)];
        assert_m3(
            "zyx DCM",
            &eval_m3(&b.dcm(n).unwrap(), &values),
            &body_fixed("321", [0.3, -0.8, 2.1]),
            1e-13,
        );
    })
}

// ---------------------------------------------------------------------------------------------------
// DCM properties on a tree of frames: N -> A (313) -> B (about an oblique axis) -> D (simple 2), and
// N -> C (231).

struct Tree {
    frames: [ReferenceFrame; 5],
}

const NAMES: [&str; 5] = ["N", "A", "B", "C", "D"];

fn build_tree() -> Tree {
    let n = ReferenceFrame::new("N");
    let a = ReferenceFrame::new("A").orient_body_fixed(n, [q(1), q(2), q(3)], "313");
    let k = ["k1", "k2", "k3"].map(Expr::constant);
    let b = ReferenceFrame::new("B").orient_axis(a, &Vector::from_components(a, k), q(4));
    let c = ReferenceFrame::new("C").orient_body_fixed(n, [q(5), q(6), q(7)], "231");
    let d = ReferenceFrame::new("D").orient_axis(b, &b.y(), q(8));
    Tree { frames: [n, a, b, c, d] }
}

/// The hand-multiplied DCM of each frame of the tree relative to N.
fn tree_dcms(angles: &[f64], axis: [f64; 3]) -> [M3; 5] {
    let a = body_fixed("313", [angles[0], angles[1], angles[2]]);
    let b = mul(&about_axis(axis, angles[3]), &a);
    let c = body_fixed("231", [angles[4], angles[5], angles[6]]);
    let d = mul(&simple(2, angles[7]), &b);
    [IDENTITY, a, b, c, d]
}

fn random_axis(rng: &mut Rng) -> [f64; 3] {
    let v = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
    let norm = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    v.map(|x| x / norm)
}

fn with_axis(mut values: Vec<(Expr, f64)>, axis: [f64; 3]) -> Vec<(Expr, f64)> {
    values.extend(["k1", "k2", "k3"].iter().zip(axis).map(|(n, x)| (Expr::constant(n), x)));
    values
}

/// Every pair's DCM, asked for in the order `(i, j)` row by row or reversed, in a fresh arena (so the
/// memo of one order cannot answer the other).
fn pair_dcms(reverse: bool, angles: &[f64], axis: [f64; 3]) -> Vec<Vec<M3>> {
    kane::with_new_arena(|| {
        let tree = build_tree();
        let values = with_axis(angles.iter().enumerate().map(|(i, &x)| (q(i + 1), x)).collect(), axis);
        let mut out = vec![vec![IDENTITY; 5]; 5];
        let mut pairs: Vec<(usize, usize)> = (0..5).flat_map(|i| (0..5).map(move |j| (i, j))).collect();
        if reverse {
            pairs.reverse();
        }
        for (i, j) in pairs {
            out[i][j] = eval_m3(&tree.frames[i].dcm(tree.frames[j]).unwrap(), &values);
        }
        out
    })
}

#[test]
fn dcms_of_a_tree_are_orthonormal_transposes_and_hand_products() {
    let mut rng = Rng::new(200);
    for _ in 0..4 {
        let angles: Vec<f64> = (0..8).map(|_| rng.uniform(-PI, PI)).collect();
        let axis = random_axis(&mut rng);
        let forward = pair_dcms(false, &angles, axis);
        let backward = pair_dcms(true, &angles, axis);
        let own = tree_dcms(&angles, axis);
        for i in 0..5 {
            for j in 0..5 {
                let what = format!("dcm({}, {})", NAMES[i], NAMES[j]);
                let m = forward[i][j];
                assert_m3(&format!("{what} M M^T"), &mul(&m, &transpose(&m)), &IDENTITY, 1e-13);
                assert_m3(&format!("{what} = dcm(.., ..)^T"), &m, &transpose(&backward[j][i]), 1e-13);
                assert_m3(&format!("{what} = hand product"), &m, &mul(&own[i], &transpose(&own[j])), 1e-13);
            }
        }
    }
}

/// A rotation about a unit axis leaves the axis alone, has trace `1 + 2 cos(angle)` and skew part
/// `C - C^T = -2 sin(angle) [k]x` (the DCM is the transpose of the active rotation).
fn check_axis_rotation(axis: [f64; 3], angle: f64) {
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let k = ["k1", "k2", "k3"].map(Expr::constant);
        let b = ReferenceFrame::new("B").orient_axis(n, &Vector::from_components(n, k), q(1));
        let values = with_axis(vec![(q(1), angle), (q(1).dt(), 0.7)], axis);
        let c = eval_m3(&b.dcm(n).unwrap(), &values);
        let ck: Vec<f64> = (0..3).map(|i| (0..3).map(|j| c[i][j] * axis[j]).sum()).collect();
        assert_v3("axis is invariant", &[ck[0], ck[1], ck[2]], &axis, 1e-13);
        assert_relative_eq!(
            c[0][0] + c[1][1] + c[2][2],
            1.0 + 2.0 * angle.cos(),
            epsilon = 1e-13,
            max_relative = 1e-13
        );
        let s = -2.0 * angle.sin();
        assert_relative_eq!(c[2][1] - c[1][2], s * axis[0], epsilon = 1e-13, max_relative = 1e-13);
        assert_relative_eq!(c[0][2] - c[2][0], s * axis[1], epsilon = 1e-13, max_relative = 1e-13);
        assert_relative_eq!(c[1][0] - c[0][1], s * axis[2], epsilon = 1e-13, max_relative = 1e-13);
        assert_m3("Q R3 Q^T", &c, &about_axis(axis, angle), 1e-13);
        let w = eval_v3(&b.ang_vel_in(n).unwrap().to_matrix(n).unwrap(), &values);
        assert_v3("angular velocity", &w, &axis.map(|x| 0.7 * x), 1e-13);
    })
}

#[test]
fn axis_rotation_about_a_basis_vector() {
    check_axis_rotation([0.0, 0.0, 1.0], 0.4);
    check_axis_rotation([1.0, 0.0, 0.0], -2.0);
}

#[test]
fn axis_rotation_about_the_diagonal_permutes_the_axes() {
    let k = 1.0 / 3f64.sqrt();
    check_axis_rotation([k, k, k], 2.0 * PI / 3.0);
}

#[test]
fn axis_rotation_about_random_axes() {
    let mut rng = Rng::new(201);
    for _ in 0..5 {
        let axis = random_axis(&mut rng);
        check_axis_rotation(axis, rng.uniform(-PI, PI));
    }
}

#[test]
fn angular_velocity_across_branches_of_the_tree() {
    // w of D in C: D hangs off N through A and B, C through its own branch.
    let mut rng = Rng::new(202);
    for _ in 0..4 {
        let angles: Vec<f64> = (0..8).map(|_| rng.uniform(-PI, PI)).collect();
        let rates: Vec<f64> = (0..8).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let axis = random_axis(&mut rng);
        let w = kane::with_new_arena(|| {
            let tree = build_tree();
            let [_, _, _, c, d] = tree.frames;
            let mut values: Vec<(Expr, f64)> = (0..8).map(|i| (q(i + 1), angles[i])).collect();
            values.extend((0..8).map(|i| (q(i + 1).dt(), rates[i])));
            eval_v3(&d.ang_vel_in(c).unwrap().to_matrix(d).unwrap(), &with_axis(values, axis))
        });
        let w_own = angular_velocity(|t| {
            let at: Vec<f64> = (0..8).map(|i| angles[i] + t * rates[i]).collect();
            let own = tree_dcms(&at, axis);
            mul(&own[4], &transpose(&own[3]))
        });
        assert_v3("w of D in C", &w, &w_own, 1e-8);
    }
}

// ---------------------------------------------------------------------------------------------------
// Unrelated frames are an error, not a panic.

#[test]
fn unrelated_frames_are_an_error() {
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q(1));
        let m = ReferenceFrame::new("M");
        let e = ReferenceFrame::new("E").orient_axis(m, &m.x(), q(2));
        let want = |x: &str, y: &str| Err(UnrelatedFrames(x.into(), y.into()));
        assert_eq!(a.dcm(e).map(|_| ()), want("A", "E"));
        assert_eq!(e.dcm(n).map(|_| ()), want("E", "N"));
        assert_eq!(e.ang_vel_in(a).map(|_| ()), want("E", "A"));
        assert_eq!(a.x().dot(&e.x()).map(|_| ()), want("A", "E"));
        assert_eq!(a.x().cross(&m.y()).map(|_| ()), want("A", "M"));
        assert_eq!(e.z().express(n).map(|_| ()), want("N", "E"));
        assert_eq!(
            UnrelatedFrames("A".into(), "E".into()).to_string(),
            "frames `A` and `E` are not related by any chain of orientations"
        );
        // Relating the two trees afterwards makes the same questions answerable.
        m.orient_axis(n, &n.y(), q(3));
        let values = [(q(1), 0.3), (q(2), -1.1), (q(3), 0.6)];
        let own = mul(&mul(&simple(1, -1.1), &simple(2, 0.6)), &transpose(&simple(3, 0.3)));
        assert_m3("dcm(E, A) once related", &eval_m3(&e.dcm(a).unwrap(), &values), &own, 1e-13);
    })
}

// ---------------------------------------------------------------------------------------------------
// Points: velocities and accelerations by differentiation and by the two-point theorem.

#[test]
fn point_on_a_turning_arm() {
    // P at distance r along A.x, A turning about N.z by q1:
    // v = r q1' (-sin, cos, 0), a = r q1'' (-sin, cos, 0) - r q1'^2 (cos, sin, 0).
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let a = ReferenceFrame::new("A").orient_axis(n, &n.z(), q(1));
        let r = Expr::constant("r");
        let o = Point::new("O");
        o.set_vel(n, Vector::zero());
        let p = o.locate_new("P", a.x() * r);
        let v = p.vel(n).unwrap().to_matrix(n).unwrap();
        let acc = p.acc(n).unwrap().to_matrix(n).unwrap();
        let mut rng = Rng::new(300);
        for _ in 0..5 {
            let (x, w, dw, rr) = (rng.uniform(-PI, PI), rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), 0.8);
            let values = [(q(1), x), (q(1).dt(), w), (q(1).dt().dt(), dw), (r, rr)];
            let (s, c) = x.sin_cos();
            assert_v3("v", &eval_v3(&v, &values), &[-rr * w * s, rr * w * c, 0.0], 1e-13);
            let want = [-rr * dw * s - rr * w * w * c, rr * dw * c - rr * w * w * s, 0.0];
            assert_v3("a", &eval_v3(&acc, &values), &want, 1e-13);
        }
    })
}

#[test]
fn point_on_a_tumbling_body() {
    // P fixed in B (body-fixed 213) at `offset`; its velocity by differentiation, by the two-point
    // theorem, and by central differences of the hand-multiplied position C(t)^T offset agree.
    kane::with_new_arena(|| {
        let n = ReferenceFrame::new("N");
        let b = ReferenceFrame::new("B").orient_body_fixed(n, [q(1), q(2), q(3)], "213");
        let offset = [0.3, -0.5, 0.9];
        let o = Point::new("O");
        o.set_vel(n, Vector::zero());
        let p = o.locate_new("P", Vector::from_components(b, offset.map(Expr::float)));
        let v_diff = p.vel(n).unwrap().to_matrix(n).unwrap();
        let p2 = o.locate_new("P2", Vector::from_components(b, offset.map(Expr::float)));
        let v_two_point = p2.v2pt_theory(o, n, b).unwrap().to_matrix(n).unwrap();
        let mut rng = Rng::new(301);
        for _ in 0..5 {
            let (angles, values) = random_angles(&mut rng, 3);
            let rates = [1, 2, 3].map(|i| rate(&values, i));
            let position = |t: f64| {
                let c = body_fixed("213", [0, 1, 2].map(|i| angles[i] + t * rates[i]));
                [0, 1, 2].map(|j| (0..3).map(|i| c[i][j] * offset[i]).sum::<f64>())
            };
            let h = 1e-5;
            let want = [0, 1, 2].map(|j| (position(h)[j] - position(-h)[j]) / (2.0 * h));
            assert_v3("v by differentiation", &eval_v3(&v_diff, &values), &want, 1e-8);
            assert_v3("v by two-point theorem", &eval_v3(&v_two_point, &values), &want, 1e-8);
        }
    })
}
