//! Property tests of the expression engine against a naive evaluator.
//!
//! Random expression trees are built twice: as canonical `kane` graphs through the public API, and as
//! plain trees evaluated directly with `f64` or with forward-mode dual numbers. The canonical graph
//! must compute the same values, its derivatives must match the duals, substitution must commute with
//! evaluation, and construction must be deterministic across fresh arenas.
//!
//! Every tree stays away from division by zero, logarithms and roots of non-positive numbers, poles of
//! `tan` and the branch cut of `atan2`, so that the naive value is well conditioned and any
//! disagreement is the engine's fault.

use approx::abs_diff_eq;
use kane::{count_ops, with_new_arena, Expr, Interpreter, Node, Num};
use proptest::prelude::*;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// Number of symbols in a tree: `q0`, `q1`, `q2` are dynamic, `c` is a constant parameter.
const NSYM: usize = 4;
const NAMES: [&str; NSYM] = ["q0", "q1", "q2", "c"];

/// A random expression. `P(a)` below stands for the positive form `1 + a*a`.
#[derive(Clone, Debug)]
enum Tree {
    Int(i64),
    Rat(i64, i64),
    Float(f64),
    Sym(usize),
    Neg(Box<Tree>),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    /// `(a + b) - a`: like terms must cancel exactly.
    Cancel(Box<Tree>, Box<Tree>),
    /// `a / (2 + b*b)`.
    Div(Box<Tree>, Box<Tree>),
    /// `a^n` for `0 <= n <= 4`.
    Powi(Box<Tree>, i64),
    /// `P(a)^-n` for `1 <= n <= 3`.
    RecipPow(Box<Tree>, i64),
    /// `sqrt(P(a))`.
    Sqrt(Box<Tree>),
    /// `ln(P(a))`.
    Ln(Box<Tree>),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
    /// `tan(a)`, valid only away from the poles.
    Tan(Box<Tree>),
    Exp(Box<Tree>),
    /// `atan2(a, b)`, valid only away from the origin and the branch cut.
    Atan2(Box<Tree>, Box<Tree>),
}

fn leaf(floats: bool) -> BoxedStrategy<Tree> {
    let exact = prop_oneof![
        3 => (0..NSYM).prop_map(Tree::Sym),
        1 => (-3i64..=3).prop_map(Tree::Int),
        1 => (-5i64..=5, 1i64..=4).prop_map(|(n, d)| Tree::Rat(n, d)),
    ];
    if floats {
        let float = prop_oneof![Just(0.0), Just(0.5), Just(-1.25), -2.0..2.0f64].prop_map(Tree::Float);
        prop_oneof![4 => exact, 1 => float].boxed()
    } else {
        exact.boxed()
    }
}

/// Trees of depth at most 4; `floats` allows float constants (exact trees fold deterministically).
fn tree(floats: bool) -> BoxedStrategy<Tree> {
    leaf(floats)
        .prop_recursive(4, 24, 2, |inner| {
            let b = || inner.clone().prop_map(Box::new);
            prop_oneof![
                b().prop_map(Tree::Neg),
                (b(), b()).prop_map(|(x, y)| Tree::Add(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Sub(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Mul(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Cancel(x, y)),
                (b(), b()).prop_map(|(x, y)| Tree::Div(x, y)),
                (b(), 0i64..=4).prop_map(|(x, n)| Tree::Powi(x, n)),
                (b(), 1i64..=3).prop_map(|(x, n)| Tree::RecipPow(x, n)),
                b().prop_map(Tree::Sqrt),
                b().prop_map(Tree::Ln),
                b().prop_map(Tree::Sin),
                b().prop_map(Tree::Cos),
                b().prop_map(Tree::Tan),
                b().prop_map(Tree::Exp),
                (b(), b()).prop_map(|(x, y)| Tree::Atan2(x, y)),
            ]
        })
        .boxed()
}

fn values() -> impl Strategy<Value = [f64; NSYM]> {
    [-1.5..1.5f64, -1.5..1.5f64, -1.5..1.5f64, -1.5..1.5f64]
}

/// The symbols of a tree, created in a fixed order (so fresh arenas give the same ids).
fn symbols() -> [Expr; NSYM] {
    [Expr::dynamic(NAMES[0]), Expr::dynamic(NAMES[1]), Expr::dynamic(NAMES[2]), Expr::constant(NAMES[3])]
}

/// Build the canonical graph of a tree through the public API.
fn build(t: &Tree, s: &[Expr]) -> Expr {
    let p = |a: &Tree| 1 + build(a, s) * build(a, s);
    match t {
        Tree::Int(n) => Expr::int(*n),
        Tree::Rat(n, d) => Expr::rational(*n, *d),
        Tree::Float(x) => Expr::float(*x),
        Tree::Sym(i) => s[*i],
        Tree::Neg(a) => -build(a, s),
        Tree::Add(a, b) => build(a, s) + build(b, s),
        Tree::Sub(a, b) => build(a, s) - build(b, s),
        Tree::Mul(a, b) => build(a, s) * build(b, s),
        Tree::Cancel(a, b) => (build(a, s) + build(b, s)) - build(a, s),
        Tree::Div(a, b) => build(a, s) / (2 + build(b, s) * build(b, s)),
        Tree::Powi(a, n) => build(a, s).powi(*n),
        Tree::RecipPow(a, n) => p(a).powi(-n),
        Tree::Sqrt(a) => p(a).sqrt(),
        Tree::Ln(a) => p(a).ln(),
        Tree::Sin(a) => build(a, s).sin(),
        Tree::Cos(a) => build(a, s).cos(),
        Tree::Tan(a) => build(a, s).tan(),
        Tree::Exp(a) => build(a, s).exp(),
        Tree::Atan2(a, b) => build(a, s).atan2(build(b, s)),
    }
}

/// True when some constant of the graph is a float (exact trees can overflow `i64` into floats,
/// and float folding depends on the order of operations).
fn has_float(roots: &[Expr]) -> bool {
    let float = |n: &Num| !n.is_exact();
    kane::reachable(roots).into_iter().any(|e| match e.node() {
        Node::Num(n) => float(&n),
        Node::Add(c, ts) => float(&c) || ts.iter().any(|t| float(&t.0)),
        Node::Mul(c, fs) => float(&c) || fs.iter().any(|f| float(&f.1)),
        _ => false,
    })
}

/// The tree with symbol `k` replaced by the tree `r`.
fn replace(t: &Tree, k: usize, r: &Tree) -> Tree {
    let f = |a: &Tree| Box::new(replace(a, k, r));
    match t {
        Tree::Sym(i) if *i == k => r.clone(),
        Tree::Int(_) | Tree::Rat(..) | Tree::Float(_) | Tree::Sym(_) => t.clone(),
        Tree::Neg(a) => Tree::Neg(f(a)),
        Tree::Add(a, b) => Tree::Add(f(a), f(b)),
        Tree::Sub(a, b) => Tree::Sub(f(a), f(b)),
        Tree::Mul(a, b) => Tree::Mul(f(a), f(b)),
        Tree::Cancel(a, b) => Tree::Cancel(f(a), f(b)),
        Tree::Div(a, b) => Tree::Div(f(a), f(b)),
        Tree::Powi(a, n) => Tree::Powi(f(a), *n),
        Tree::RecipPow(a, n) => Tree::RecipPow(f(a), *n),
        Tree::Sqrt(a) => Tree::Sqrt(f(a)),
        Tree::Ln(a) => Tree::Ln(f(a)),
        Tree::Sin(a) => Tree::Sin(f(a)),
        Tree::Cos(a) => Tree::Cos(f(a)),
        Tree::Tan(a) => Tree::Tan(f(a)),
        Tree::Exp(a) => Tree::Exp(f(a)),
        Tree::Atan2(a, b) => Tree::Atan2(f(a), f(b)),
    }
}

/// The scalars the naive evaluator runs on: `f64` and dual numbers.
trait Scalar:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> + Neg<Output = Self>
{
    fn cst(x: f64) -> Self;
    fn value(self) -> f64;
    /// The largest absolute component (value or derivative), for the error scale.
    fn magnitude(self) -> f64;
    fn powi(self, n: i32) -> Self;
    fn sqrt(self) -> Self;
    fn ln(self) -> Self;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn tan(self) -> Self;
    fn exp(self) -> Self;
    fn atan2(self, x: Self) -> Self;
}

impl Scalar for f64 {
    fn cst(x: f64) -> f64 {
        x
    }
    fn value(self) -> f64 {
        self
    }
    fn magnitude(self) -> f64 {
        self.abs()
    }
    fn powi(self, n: i32) -> f64 {
        f64::powi(self, n)
    }
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    fn ln(self) -> f64 {
        f64::ln(self)
    }
    fn sin(self) -> f64 {
        f64::sin(self)
    }
    fn cos(self) -> f64 {
        f64::cos(self)
    }
    fn tan(self) -> f64 {
        f64::tan(self)
    }
    fn exp(self) -> f64 {
        f64::exp(self)
    }
    fn atan2(self, x: f64) -> f64 {
        f64::atan2(self, x)
    }
}

/// Forward-mode dual number `v + d ε` with `ε² = 0`.
#[derive(Clone, Copy, Debug)]
struct Dual {
    v: f64,
    d: f64,
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, o: Dual) -> Dual {
        Dual { v: self.v + o.v, d: self.d + o.d }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, o: Dual) -> Dual {
        Dual { v: self.v - o.v, d: self.d - o.d }
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, o: Dual) -> Dual {
        Dual { v: self.v * o.v, d: self.d * o.v + self.v * o.d }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, o: Dual) -> Dual {
        Dual { v: self.v / o.v, d: (self.d * o.v - self.v * o.d) / (o.v * o.v) }
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual { v: -self.v, d: -self.d }
    }
}

impl Dual {
    /// Apply a function with value `f` and derivative `df` at `self.v` (chain rule).
    fn chain(self, f: f64, df: f64) -> Dual {
        Dual { v: f, d: df * self.d }
    }
}

impl Scalar for Dual {
    fn cst(x: f64) -> Dual {
        Dual { v: x, d: 0.0 }
    }
    fn value(self) -> f64 {
        self.v
    }
    fn magnitude(self) -> f64 {
        self.v.abs().max(self.d.abs())
    }
    fn powi(self, n: i32) -> Dual {
        if n == 0 {
            return Dual::cst(1.0);
        }
        self.chain(self.v.powi(n), f64::from(n) * self.v.powi(n - 1))
    }
    fn sqrt(self) -> Dual {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    fn ln(self) -> Dual {
        self.chain(self.v.ln(), 1.0 / self.v)
    }
    fn sin(self) -> Dual {
        self.chain(self.v.sin(), self.v.cos())
    }
    fn cos(self) -> Dual {
        self.chain(self.v.cos(), -self.v.sin())
    }
    fn tan(self) -> Dual {
        let t = self.v.tan();
        self.chain(t, 1.0 + t * t)
    }
    fn exp(self) -> Dual {
        let e = self.v.exp();
        self.chain(e, e)
    }
    fn atan2(self, x: Dual) -> Dual {
        let r2 = x.v * x.v + self.v * self.v;
        Dual { v: self.v.atan2(x.v), d: (x.v * self.d - self.v * x.d) / r2 }
    }
}

/// What the naive evaluation saw: the largest magnitude of any intermediate, and whether every
/// operation stayed in its well-conditioned domain.
struct Stats {
    scale: f64,
    valid: bool,
}

/// Intermediates beyond this magnitude make the comparison meaningless: such cases are discarded.
const MAX_MAGNITUDE: f64 = 1e6;

fn naive<S: Scalar>(t: &Tree, env: &[S; NSYM], st: &mut Stats) -> S {
    let mut go = |a: &Tree| naive(a, env, st);
    let r = match t {
        Tree::Int(n) => S::cst(*n as f64),
        Tree::Rat(n, d) => S::cst(*n as f64 / *d as f64),
        Tree::Float(x) => S::cst(*x),
        Tree::Sym(i) => env[*i],
        Tree::Neg(a) => -go(a),
        Tree::Add(a, b) => go(a) + go(b),
        Tree::Sub(a, b) => go(a) - go(b),
        Tree::Mul(a, b) => go(a) * go(b),
        Tree::Cancel(a, b) => {
            let a = go(a);
            (a + go(b)) - a
        }
        Tree::Div(a, b) => {
            let (a, b) = (go(a), go(b));
            a / (S::cst(2.0) + b * b)
        }
        Tree::Powi(a, n) => go(a).powi(*n as i32),
        Tree::RecipPow(a, n) => {
            let a = go(a);
            (S::cst(1.0) + a * a).powi(-*n as i32)
        }
        Tree::Sqrt(a) => {
            let a = go(a);
            (S::cst(1.0) + a * a).sqrt()
        }
        Tree::Ln(a) => {
            let a = go(a);
            (S::cst(1.0) + a * a).ln()
        }
        Tree::Sin(a) => go(a).sin(),
        Tree::Cos(a) => go(a).cos(),
        Tree::Tan(a) => {
            let a = go(a);
            if a.value().cos().abs() < 0.2 {
                st.valid = false;
            }
            a.tan()
        }
        Tree::Exp(a) => go(a).exp(),
        Tree::Atan2(a, b) => {
            let (y, x) = (go(a), go(b));
            let (yv, xv) = (y.value(), x.value());
            if yv.hypot(xv) < 0.1 || (xv < 0.0 && yv.abs() < 0.1) {
                st.valid = false;
            }
            y.atan2(x)
        }
    };
    let m = r.magnitude();
    if !m.is_finite() || m > MAX_MAGNITUDE {
        st.valid = false;
    }
    st.scale = st.scale.max(m);
    r
}

/// Naive evaluation and its error scale; the case is rejected when the tree left the
/// well-conditioned domain.
fn naive_checked<S: Scalar>(t: &Tree, env: &[S; NSYM]) -> Result<(S, f64), TestCaseError> {
    let mut st = Stats { scale: 0.0, valid: true };
    let r = naive(t, env, &mut st);
    if st.valid {
        Ok((r, st.scale))
    } else {
        Err(TestCaseError::reject("ill-conditioned"))
    }
}

/// `a` and `b` agree to 1e-10 relative to the magnitude of the computation (absolute near zero).
fn close(a: f64, b: f64, scale: f64) -> bool {
    abs_diff_eq!(a, b, epsilon = 1e-10 * (1.0 + scale.max(a.abs()).max(b.abs())))
}

fn seeds(vals: &[f64; NSYM], slopes: &[f64; NSYM]) -> [Dual; NSYM] {
    std::array::from_fn(|i| Dual { v: vals[i], d: slopes[i] })
}

/// 256 cases by default (`PROPTEST_CASES` overrides it for a longer hunt).
fn config() -> ProptestConfig {
    ProptestConfig { max_global_rejects: 4096, ..ProptestConfig::default() }
}

proptest! {
    #![proptest_config(config())]

    /// The canonical graph evaluates to what the tree computes.
    #[test]
    fn canonical_graph_evaluates_like_the_tree(t in tree(true), vals in values()) {
        let (expected, scale) = naive_checked(&t, &vals)?;
        with_new_arena(|| {
            let s = symbols();
            let e = build(&t, &s);
            let pairs: Vec<(Expr, f64)> = s.iter().copied().zip(vals).collect();
            let got = e.eval(&pairs);
            prop_assert!(close(got, expected, scale), "{e} = {got}, tree gives {expected}");
            Ok(())
        })?;
    }

    /// Substituting an expression for a symbol, then evaluating, is evaluating with its value.
    #[test]
    fn substitution_commutes_with_evaluation(
        t in tree(true),
        r in tree(true),
        k in 0..NSYM,
        vals in values(),
    ) {
        let (rv, _) = naive_checked(&r, &vals)?;
        let mut inner = vals;
        inner[k] = rv;
        let (expected, scale) = naive_checked(&replace(&t, k, &r), &vals)?;
        let direct = naive_checked(&t, &inner).ok();
        with_new_arena(|| {
            let s = symbols();
            let e = build(&t, &s).subs(&[(s[k], build(&r, &s))]);
            let pairs: Vec<(Expr, f64)> = s.iter().copied().zip(vals).collect();
            let got = e.eval(&pairs);
            prop_assert!(close(got, expected, scale), "{e} = {got}, tree gives {expected}");
            if let Some((direct, direct_scale)) = direct {
                prop_assert!(
                    close(got, direct, scale.max(direct_scale)),
                    "{e} = {got}, tree at the value gives {direct}"
                );
            }
            Ok(())
        })?;
    }

    /// Renaming a symbol gives the graph built directly from the renamed tree. (Substituting constants
    /// can differ structurally: a numeric coefficient is distributed over a sum only when the sum is
    /// the whole product, so `(2 + 2*x)^2` and `4*(1 + x)^2` are distinct graphs.)
    #[test]
    fn renaming_is_canonical(t in tree(false), j in 0..NSYM, k in 0..NSYM) {
        let r = Tree::Sym(j);
        with_new_arena(|| {
            let s = symbols();
            let e = build(&t, &s);
            prop_assume!(!has_float(&[e]), "overflow into floats");
            let substituted = e.subs(&[(s[k], build(&r, &s))]);
            let direct = build(&replace(&t, k, &r), &s);
            prop_assert_eq!(substituted, direct, "{} versus {}", substituted, direct);
            Ok(())
        })?;
    }

    /// Partial derivatives agree with forward-mode duals seeded on one symbol at a time, and the
    /// interpreter evaluates all of them in one pass.
    #[test]
    fn partial_derivatives_match_dual_numbers(t in tree(true), vals in values()) {
        let mut expected = Vec::new();
        for k in 0..NSYM {
            let slopes: [f64; NSYM] = std::array::from_fn(|i| if i == k { 1.0 } else { 0.0 });
            let (d, scale) = naive_checked(&t, &seeds(&vals, &slopes))?;
            expected.push((d.d, scale));
        }
        with_new_arena(|| {
            let s = symbols();
            let e = build(&t, &s);
            let derivatives: Vec<Expr> = s.iter().map(|&x| e.diff(x)).collect();
            let plan = Interpreter::new(&derivatives);
            let got = plan.eval(|sym| vals[s.iter().position(|x| x.as_symbol() == Some(sym)).unwrap()]);
            for k in 0..NSYM {
                let (want, scale) = expected[k];
                prop_assert!(
                    close(got[k], want, scale),
                    "d({e})/d{} = {} = {}, duals give {want}", NAMES[k], derivatives[k], got[k]
                );
            }
            Ok(())
        })?;
    }

    /// The time derivative agrees with duals seeded with the rates `q'` (zero for the constant).
    #[test]
    fn time_derivatives_match_dual_numbers(t in tree(true), vals in values(), rates in values()) {
        let mut slopes = rates;
        slopes[NSYM - 1] = 0.0;
        let (d, scale) = naive_checked(&t, &seeds(&vals, &slopes))?;
        with_new_arena(|| {
            let s = symbols();
            let e = build(&t, &s);
            let de = e.dt();
            let mut pairs: Vec<(Expr, f64)> = s.iter().copied().zip(vals).collect();
            pairs.extend((0..NSYM - 1).map(|i| (s[i].dt(), rates[i])));
            let got = de.eval(&pairs);
            prop_assert!(close(got, d.d, scale), "d({e})/dt = {de} = {got}, duals give {}", d.d);
            Ok(())
        })?;
    }

    /// The same construction in two fresh arenas prints the same and costs the same.
    #[test]
    fn construction_is_deterministic(t in tree(true)) {
        let run = || {
            with_new_arena(|| {
                let s = symbols();
                let e = build(&t, &s);
                let derivatives: Vec<Expr> = s.iter().map(|&x| e.diff(x)).chain([e.dt()]).collect();
                let printed = (e.to_string(), derivatives[0].to_string());
                (printed, count_ops(&[e]), count_ops(&derivatives), kane::arena_len())
            })
        };
        prop_assert_eq!(run(), run());
    }

    /// Sums and products do not depend on the order of their operands; sums not on grouping either.
    #[test]
    fn operand_order_does_not_matter(
        a in tree(true),
        b in tree(true),
        c in tree(false),
        d in tree(false),
        f in tree(false),
    ) {
        with_new_arena(|| {
            let s = symbols();
            let (a, b) = (build(&a, &s), build(&b, &s));
            prop_assert_eq!(a + b, b + a);
            prop_assert_eq!(a * b, b * a);
            let (c, d, f) = (build(&c, &s), build(&d, &s), build(&f, &s));
            prop_assume!(!has_float(&[c, d, f]), "overflow into floats");
            let (x, y) = ((c + d) + f, c + (d + f));
            prop_assert_eq!(x, y, "{} {:?} versus {} {:?}", x, x.node(), y, y.node());
            let (x, y) = (Expr::sum([c, d, f]), f + d + c);
            prop_assert_eq!(x, y, "{} {:?} versus {} {:?}", x, x.node(), y, y.node());
            Ok(())
        })?;
    }
}
