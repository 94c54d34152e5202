//! The canonical form of expressions, one simplification rule at a time.
//!
//! Every test builds a small expression in a fresh arena, where the symbols `x`, `y`, `z` (dynamic)
//! and `a`, `b` (constant parameters) are created first, in that order, so ids and therefore the
//! printed order of operands are the same on every run.

use kane::{count_ops, name_of, with_new_arena, Expr, Num, Substitution};

fn x() -> Expr {
    Expr::dynamic("x")
}
fn y() -> Expr {
    Expr::dynamic("y")
}
fn z() -> Expr {
    Expr::dynamic("z")
}
fn a() -> Expr {
    Expr::constant("a")
}
fn b() -> Expr {
    Expr::constant("b")
}

/// Run `f` in a fresh arena whose first nodes are the symbols `x, y, z, a, b`.
fn fresh<R>(f: impl FnOnce() -> R) -> R {
    with_new_arena(|| {
        let _ = (x(), y(), z(), a(), b());
        f()
    })
}

/// The expression built by `build` prints as `expected`.
fn check(build: impl FnOnce() -> Expr, expected: &str) {
    let got = fresh(|| build().to_string());
    assert_eq!(got, expected);
}

/// The two expressions built by `build` are the same node.
fn check_same(build: impl FnOnce() -> (Expr, Expr)) {
    fresh(|| {
        let (l, r) = build();
        assert_eq!(l, r, "{l} and {r} are different nodes");
    });
}

/// Evaluating the expressions built by `build` needs `expected` operations.
fn check_ops(build: impl FnOnce() -> Vec<Expr>, expected: usize) {
    let got = fresh(|| count_ops(&build()));
    assert_eq!(got, expected);
}

/// The free symbols of the expression built by `build` are named `expected`, in creation order.
fn check_free(build: impl FnOnce() -> Expr, expected: &[&str]) {
    let got: Vec<String> = fresh(|| build().free_symbols().iter().map(|s| s.name()).collect());
    assert_eq!(got, expected);
}

// Flattening.

#[test]
fn nested_sums_flatten() {
    check(|| (x() + y()) + z(), "x + y + z");
    check(|| x() + (y() + z()), "x + y + z");
    check(|| (x() + 1) + (y() + 2), "3 + x + y");
}

#[test]
fn nested_products_flatten() {
    check(|| (x() * y()) * z(), "x*y*z");
    check(|| x() * (y() * z()), "x*y*z");
    check(|| (2 * x()) * (3 * y()), "6*x*y");
}

#[test]
fn sum_and_product_of_many() {
    check(|| Expr::sum([x(), y(), z(), x()]), "2*x + y + z");
    check(|| Expr::product([x(), y(), x()]), "x^2*y");
    check(|| Expr::sum([]), "0");
    check(|| Expr::product([]), "1");
    check(|| [x(), y()].into_iter().sum(), "x + y");
}

#[test]
fn sums_and_products_of_lazy_iterators() {
    // The items are built while the iterator is consumed: this used to panic ("already borrowed").
    check(|| Expr::sum((1..=3).map(|k| k * x())), "6*x");
    check(|| (1..=3).map(|k| x().powi(k)).sum(), "x + x^2 + x^3");
    check(|| Expr::product((1..=3).map(|k| x().powi(k))), "x^6");
    check(|| Expr::product([x(), y()].map(|e| (e + 1).sin())), "sin(1 + x)*sin(1 + y)");
}

#[test]
fn flattened_groupings_are_the_same_node() {
    check_same(|| ((x() + y()) + z(), x() + (y() + z())));
    check_same(|| ((x() * y()) * z(), x() * (y() * z())));
}

// Ordering independence.

#[test]
fn operands_sort_by_creation_order() {
    check(|| z() + y() + x(), "x + y + z");
    check(|| z() * x() * y(), "x*y*z");
    check(|| b() * a() + y(), "y + a*b");
}

#[test]
fn construction_order_does_not_matter() {
    check_same(|| (x() + y(), y() + x()));
    check_same(|| (x() * y(), y() * x()));
    check_same(|| (x().sin() * a() + y(), y() + a() * x().sin()));
}

// Rational folding.

#[test]
fn rationals_fold_exactly() {
    check(|| Expr::rational(1, 3) + Expr::rational(1, 6), "1/2");
    check(|| Expr::rational(2, 4), "1/2");
    check(|| Expr::rational(3, -6), "-1/2");
    check(|| 2 * Expr::rational(1, 2), "1");
    check(|| Expr::int(4) * Expr::rational(1, 8) * x(), "1/2*x");
    check(|| Expr::int(2) / Expr::int(6), "1/3");
}

#[test]
fn integer_powers_of_rationals_fold() {
    check(|| Expr::int(2).powi(-2), "1/4");
    check(|| Expr::rational(2, 3).powi(3), "8/27");
    check(|| Expr::rational(-1, 2).powi(-3), "-8");
    check(|| Expr::int(7).powi(0), "1");
}

#[test]
fn division_by_a_number_is_a_rational_coefficient() {
    check(|| x() / 2, "1/2*x");
    check(|| x() / 2 + x() / 3, "5/6*x");
    check(|| 3 * x() / 3, "x");
}

#[test]
fn rational_overflow_becomes_a_float() {
    check(|| Expr::int(i64::MAX) * 2, "1.8446744073709552e19");
}

// Like terms.

#[test]
fn like_terms_collect() {
    check(|| x() - x(), "0");
    check(|| x() + x(), "2*x");
    check(|| 2 * x() + 3 * x(), "5*x");
    check(|| x() - 2 * x(), "-x");
    check(|| x().sin() + 2 * x().sin(), "3*sin(x)");
}

#[test]
fn like_products_collect_whatever_their_factor_order() {
    check(|| x() * y() + y() * x(), "2*x*y");
    check(|| x() * y() - y() * x(), "0");
    check(|| 3 * x() * y() - y() * x() * 3, "0");
    check(|| x() + y() - (x() + y()), "0");
}

// Powers in products.

#[test]
fn repeated_factors_become_powers() {
    check(|| x() * x(), "x^2");
    check(|| x() * x() * x(), "x^3");
    check(|| x().powi(2) * x().powi(-1), "x");
    check(|| x().sin() * x().sin(), "sin(x)^2");
}

#[test]
fn quotients_of_equal_factors_cancel() {
    check(|| x() / x(), "1");
    check(|| x() * x().recip(), "1");
    check(|| (x() * y()) / (y() * x()), "1");
    check(|| x() / (x() * y()), "1/y");
    check(|| x() * x() / x(), "x");
}

#[test]
fn negative_powers_print_as_quotients() {
    check(|| x().recip(), "1/x");
    check(|| x().powi(-2), "1/x^2");
    check(|| y() / (x() * z()), "y/(x*z)");
    check(|| -2 * x() / y(), "-2*x/y");
}

#[test]
fn integer_powers_of_products_distribute() {
    check(|| (x() * y()).powi(2), "x^2*y^2");
    check(|| (2 * x()).powi(3), "8*x^3");
    check(|| (x() * y()).powi(-1), "1/(x*y)");
    check(|| (x() * y()).powi(2) / y(), "x^2*y");
    check(|| x().powi(2).powi(3), "x^6");
    check(|| (-x()).powi(2), "x^2");
}

#[test]
fn square_root_of_a_square_is_kept() {
    // sqrt(x^2) = |x|, not x: the rule (x^p)^n = x^(p n) is only applied for |p| <= 1.
    check(|| x().powi(2).sqrt(), "(x^2)^(1/2)");
    check(|| x().powi(2).sqrt().powi(2), "x^2");
    check(|| x().powi(2).sqrt().sqrt(), "(x^2)^(1/4)");
}

#[test]
fn square_of_a_square_root_is_the_base() {
    check(|| x().sqrt().powi(2), "x");
    check(|| x().sqrt() * x().sqrt(), "x");
    check(|| x().sqrt().powi(3), "(x^(1/2))^3");
    check(|| Expr::int(2).sqrt() * Expr::int(2).sqrt(), "2");
}

#[test]
fn fractional_powers_of_fractional_powers_multiply() {
    check(|| x().sqrt().sqrt(), "x^(1/4)");
    check(|| x().recip().sqrt(), "1/x^(1/2)");
    check(|| x().powr(1, 3), "x^(1/3)");
    check(|| x().powr(-1, 3), "1/x^(1/3)");
    check(|| x().powr(1, 3) * x().powr(2, 3), "x");
}

#[test]
fn roots_of_numbers() {
    check(|| Expr::int(4).sqrt(), "4^(1/2)");
    check(|| Expr::int(1).sqrt(), "1");
    check(|| Expr::zero().sqrt(), "0");
    check(|| Expr::float(4.0).sqrt(), "2.0");
    check(|| (2 * x()).sqrt(), "(2*x)^(1/2)");
}

#[test]
fn symbolic_exponents() {
    check(|| x().pow(y()), "x^(y)");
    check(|| x().pow(Expr::int(2)), "x^2");
    check(|| x().pow(Expr::zero()), "1");
}

// Numeric coefficients and sums.

#[test]
fn numeric_coefficients_distribute_over_sums() {
    check(|| 2 * (x() + y()), "2*x + 2*y");
    check(|| -(x() - 1), "1 - x");
    check(|| (x() + 1) / 2, "1/2 + 1/2*x");
    check(|| 2 * (x() + y()) - 2 * x(), "2*y");
}

#[test]
fn numeric_coefficients_distribute_only_over_a_lone_sum() {
    // Inside a longer product the sum is kept as a factor, so these two equal values are two
    // different nodes: the grouping of the construction decides which.
    check(|| 2 * (x() + y()) * z(), "z*(2*x + 2*y)");
    check(|| 2 * ((x() + y()) * z()), "2*z*(x + y)");
    check(|| (2 * (x() + 1)).powi(2), "(2 + 2*x)^2");
    check(|| 4 * (x() + 1).powi(2), "4*(1 + x)^2");
}

#[test]
fn negated_sums_and_products() {
    // The printer brackets whatever a unary minus applies to unless it binds tighter than a product.
    check(|| -(x() + y()), "-x - y");
    check(|| -(x() * y()), "-x*y");
    check(|| -(-x()), "x");
    // A sum is stored with its leading term positive, so the minus sign of `-1 - y` joins the product.
    check(|| x() * (-1 - y()), "-x*(1 + y)");
    check_same(|| (-(x() + y()), -1 * (x() + y())));
    check_same(|| (y() - x(), -(x() - y())));
    check(|| y() - x(), "y - x");
}

// Elementary functions.

#[test]
fn odd_functions_take_the_sign_out() {
    check(|| (-x()).sin(), "-sin(x)");
    check(|| (-x()).tan(), "-tan(x)");
    check(|| (-x()).asin(), "-asin(x)");
    check(|| (-x()).atan(), "-atan(x)");
    check(|| (-2 * x()).sin(), "-sin(2*x)");
    check(|| Expr::rational(-1, 2).sin(), "-sin(1/2)");
}

#[test]
fn cosine_is_even() {
    check(|| (-x()).cos(), "cos(x)");
    check(|| (y() - x()).cos(), "cos(x - y)");
    check(|| (y() - x()).cos() - (x() - y()).cos(), "0");
}

#[test]
fn the_sign_of_a_difference_is_decided_by_its_first_term() {
    check(|| (y() - x()).sin(), "-sin(x - y)");
    check(|| (y() - x()).sin() + (x() - y()).sin(), "0");
    check(|| (-x()).sin().powi(2), "sin(x)^2");
}

#[test]
fn functions_without_a_symmetry_keep_the_sign() {
    check(|| (-x()).exp(), "exp(-x)");
    check(|| (-x()).acos(), "acos(-x)");
}

#[test]
fn functions_at_zero_and_one() {
    check(|| Expr::zero().sin(), "0");
    check(|| Expr::zero().cos(), "1");
    check(|| Expr::zero().tan(), "0");
    check(|| Expr::zero().exp(), "1");
    check(|| Expr::one().ln(), "0");
    check(|| Expr::zero().asin(), "0");
    check(|| Expr::zero().atan(), "0");
    check(|| (x() - x()).sin(), "0");
    check(|| Expr::zero().acos(), "acos(0)");
}

#[test]
fn functions_of_exact_numbers_stay_symbolic() {
    check(|| Expr::int(1).sin(), "sin(1)");
    check(|| Expr::int(2).ln(), "ln(2)");
}

#[test]
fn two_argument_arc_tangent() {
    check(|| y().atan2(x()), "atan2(y, x)");
    check(|| Expr::zero().atan2(Expr::int(2)), "0");
    check(|| Expr::zero().atan2(Expr::int(-2)), "atan2(0, -2)");
    check(|| Expr::float(0.0).atan2(Expr::float(-1.0)), &format!("{:?}", std::f64::consts::PI));
}

// Floats.

#[test]
fn floats_fold() {
    check(|| Expr::float(0.5) + Expr::float(0.25), "0.75");
    check(|| Expr::float(0.5) + Expr::rational(1, 4), "0.75");
    check(|| Expr::float(2.0) * x(), "2.0*x");
    check(|| Expr::float(1.5) * Expr::float(2.0) * x(), "3.0*x");
    check(|| Expr::float(0.5).sin(), &format!("{:?}", 0.5f64.sin()));
    check(|| Expr::float(2.0).ln(), &format!("{:?}", 2f64.ln()));
}

#[test]
fn float_zero_is_zero() {
    check(|| Expr::float(0.0) + x(), "x");
    check(|| x() * 0.0, "0");
    check(|| Expr::float(0.0).exp(), "1");
    check(|| Expr::float(-0.0), "0.0");
    // A float zero constant must not leave a trace in a sum of several terms either.
    check_same(|| (Expr::float(0.0) + x() + y(), x() + y()));
    check_same(|| (Expr::sum([x(), Expr::float(0.0), y()]), x() + y()));
}

#[test]
fn non_finite_float_results_are_not_folded() {
    check(|| Expr::float(1000.0).exp(), "exp(1000.0)");
    check(|| Expr::float(-1.0).ln(), "ln(-1.0)");
}

#[test]
fn non_finite_floats_are_rejected() {
    assert_eq!(Num::float(f64::NAN), None);
    assert_eq!(Num::float(f64::INFINITY), None);
    assert_eq!(Num::float(f64::NEG_INFINITY), None);
    assert_eq!(Num::float(1.5), Some(Num::Float(1.5)));
    assert_eq!(Num::float(-0.0), Some(Num::Float(0.0)));
    assert!(std::panic::catch_unwind(|| Expr::float(f64::NAN)).is_err());
    assert!(std::panic::catch_unwind(|| Expr::float(f64::INFINITY)).is_err());
}

// Operation counts.

#[test]
fn operation_counts_of_leaves() {
    check_ops(|| vec![x()], 0);
    check_ops(|| vec![Expr::int(3)], 0);
    check_ops(|| vec![Expr::int(-3)], 1);
}

#[test]
fn operation_counts_of_arithmetic() {
    check_ops(|| vec![x() + y()], 1);
    check_ops(|| vec![x() - y()], 1);
    check_ops(|| vec![-x()], 1);
    check_ops(|| vec![-x() - y()], 2);
    check_ops(|| vec![x() - 3], 1);
    check_ops(|| vec![2 * x()], 1);
    check_ops(|| vec![2 * x() * y()], 2);
    check_ops(|| vec![x() * y() + z()], 2);
    check_ops(|| vec![x() / y()], 1);
}

#[test]
fn operation_counts_of_powers_and_functions() {
    check_ops(|| vec![x().powi(2)], 1);
    check_ops(|| vec![x().sqrt()], 1);
    check_ops(|| vec![x().powr(3, 2)], 2);
    check_ops(|| vec![x().powr(1, 3)], 1);
    check_ops(|| vec![x().sin()], 1);
    check_ops(|| vec![x().sin() * x().cos()], 3);
    check_ops(|| vec![y().atan2(x())], 1);
}

#[test]
fn shared_nodes_are_counted_once() {
    // sin(x) once, its square once, the sum once.
    check_ops(
        || {
            let s = x().sin();
            vec![s * s + s]
        },
        3,
    );
    // x + y once, its square once, and the outer sum flattens x + y into x + y + (x + y)^2.
    check_ops(
        || {
            let s = x() + y();
            vec![s.powi(2) + s]
        },
        4,
    );
    check_ops(
        || {
            let s = (x() + y()).sin();
            vec![s, 2 * s, s.powi(2), s]
        },
        4,
    );
}

// Free symbols.

#[test]
fn free_symbols_in_creation_order() {
    check_free(|| a() * x() + y().sin(), &["x", "y", "a"]);
    check_free(|| x() - x() + a(), &["a"]);
    check_free(|| Expr::int(3), &[]);
    check_free(|| x().dt(), &["x'"]);
    check_free(|| (a() * x().sin()).dt(), &["x", "a", "x'"]);
}

#[test]
fn dependence_on_a_symbol() {
    fresh(|| {
        let e = a() * x().sin();
        assert!(e.depends_on(x()));
        assert!(e.depends_on(a()));
        assert!(!e.depends_on(y()));
        assert!(!(e - e).depends_on(x()));
        assert_eq!(name_of(x().dt()), "x'");
    });
}

// Derivatives.

#[test]
fn partial_derivatives() {
    check(|| (x() * y()).diff(x()), "y");
    check(|| (a() * x().powi(3)).diff(x()), "3*x^2*a");
    check(|| x().atan().diff(x()), "1/(1 + x^2)");
    check(|| x().asin().diff(x()), "1/(1 - x^2)^(1/2)");
    check(|| x().acos().diff(x()), "-1/(1 - x^2)^(1/2)");
    check(|| x().pow(y()).diff(y()), "x^(y)*ln(x)");
    check(|| x().pow(y()).diff(x()), "y*x^(y)/x");
    check(|| (x().sin() * y()).diff(z()), "0");
}

#[test]
fn time_derivatives() {
    check(|| x().sin().dt(), "x'*cos(x)");
    check(|| (a() * x()).dt(), "a*x'");
    check(|| (x() * y()).dt(), "y*x' + x*y'");
    check(|| x().dt().dt(), "x''");
    check(|| a().dt(), "0");
}

// Substitution.

#[test]
fn substitution_recanonicalises() {
    check(|| (x() + y()).subs(&[(x(), y())]), "2*y");
    check(|| (x() * y()).subs(&[(y(), x().recip())]), "1");
    check(|| x().sin().subs(&[(x(), -y())]), "-sin(y)");
    check(|| x().cos().subs(&[(x(), Expr::zero())]), "1");
    check(|| (x().powi(2) + a()).subs(&[(x(), a().sqrt())]), "2*a");
    check(|| x().pow(y()).subs(&[(y(), Expr::int(2))]), "x^2");
    check(|| y().atan2(x()).subs(&[(y(), Expr::zero())]), "atan2(0, x)");
    check(|| y().atan2(x()).subs(&[(y(), Expr::zero()), (x(), Expr::one())]), "0");
}

#[test]
fn substitution_is_simultaneous() {
    check(|| (x() + 2 * y()).subs(&[(x(), y()), (y(), x())]), "2*x + y");
}

#[test]
fn substitution_of_a_subexpression() {
    check(|| (x().sin() + 1).powi(2).subs(&[(x().sin(), y())]), "(1 + y)^2");
}

#[test]
fn substitution_agrees_with_direct_construction() {
    // Found by the property tests: a fractional power of a substituted fractional power was left
    // nested, `(y^(1/2))^(1/2)`, while building it directly gives `y^(1/4)`.
    check(|| x().sqrt().subs(&[(x(), y().sqrt())]), "y^(1/4)");
    check_same(|| (x().sqrt().subs(&[(x(), y().sqrt())]), y().sqrt().sqrt()));
    check(|| (z() * x().sqrt()).subs(&[(x(), y().recip())]), "z/y^(1/2)");
}

#[test]
fn a_reusable_substitution() {
    fresh(|| {
        let mut s = Substitution::new(&[(x(), 2 * y())]);
        assert_eq!(s.apply(x() + 1).to_string(), "1 + 2*y");
        assert_eq!(s.apply(x().powi(2)).to_string(), "4*y^2");
        assert_eq!(s.apply(z()).to_string(), "z");
    });
}

#[test]
fn operation_counts_share_partial_products() {
    // a*b*c and a*b*d multiply a*b once: 3 operations, not 4.
    check_ops(|| vec![x() * y() * z(), x() * y() * Expr::constant("w")], 3);
}
