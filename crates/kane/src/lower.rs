//! Lowering of one canonical node to elementary operations.
//!
//! A [`Term`] is what a node computes from its children in terms of the operations emitted code executes
//! (`+ - * /`, negation, `powi`, `sqrt`, `powf`, function calls). Printing, operation counting and the
//! Rust emitter all go through [`lower`], so the operation count is exactly what the generated code does.

use crate::arena::{self, Arena, Expr, Func, Node, Symbol};
use crate::num::Num;
use std::collections::HashSet;

/// Elementary operations computing one node from references to its children.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// Another node of the graph.
    Ref(Expr),
    /// A numeric literal (never negative: signs are explicit operations).
    Lit(Num),
    /// A symbol.
    Sym(Symbol),
    /// Unary minus.
    Neg(Box<Term>),
    /// Sum.
    Add(Box<Term>, Box<Term>),
    /// Difference.
    Sub(Box<Term>, Box<Term>),
    /// Product.
    Mul(Box<Term>, Box<Term>),
    /// Quotient.
    Div(Box<Term>, Box<Term>),
    /// Integer power.
    Powi(Box<Term>, i32),
    /// Square root.
    Sqrt(Box<Term>),
    /// Square root of a node, computed once wherever it is used (`x^(n/2)` shares one `sqrt(x)`).
    Root(Expr),
    /// `1 / x` of a node, computed once wherever it is used (code only: see [`lower_for_code`]).
    Inv(Expr),
    /// `1 / sqrt(x)` of a node, computed once from its shared square root (code only).
    InvRoot(Expr),
    /// A partial product shared by several products, computed once (code only: see
    /// [`crate::products`]).
    Partial(usize),
    /// Real power.
    Powf(Box<Term>, Box<Term>),
    /// Elementary function.
    Call(Func, Box<Term>),
    /// `atan2(y, x)`.
    Atan2(Box<Term>, Box<Term>),
}

impl Term {
    /// Number of operations this term executes (references, literals and symbols are free).
    pub fn ops(&self) -> usize {
        let mut n = 0;
        self.visit(&mut |t| {
            if !matches!(
                t,
                Term::Ref(_)
                    | Term::Lit(_)
                    | Term::Sym(_)
                    | Term::Root(_)
                    | Term::Inv(_)
                    | Term::InvRoot(_)
                    | Term::Partial(_)
            ) {
                n += 1;
            }
        });
        n
    }

    /// Visit this term and every subterm.
    fn visit(&self, f: &mut impl FnMut(&Term)) {
        f(self);
        match self {
            Term::Ref(_)
            | Term::Root(_)
            | Term::Inv(_)
            | Term::InvRoot(_)
            | Term::Partial(_)
            | Term::Lit(_)
            | Term::Sym(_) => {}
            Term::Neg(a) | Term::Powi(a, _) | Term::Sqrt(a) | Term::Call(_, a) => a.visit(f),
            Term::Add(a, b)
            | Term::Sub(a, b)
            | Term::Mul(a, b)
            | Term::Div(a, b)
            | Term::Powf(a, b)
            | Term::Atan2(a, b) => {
                a.visit(f);
                b.visit(f);
            }
        }
    }

    /// The nodes whose shared square roots this term uses (a shared `1/sqrt(x)` uses `sqrt(x)`).
    pub fn roots(&self, out: &mut Vec<Expr>) {
        self.visit(&mut |t| {
            if let Term::Root(e) | Term::InvRoot(e) = t {
                out.push(*e)
            }
        });
    }

    /// The nodes whose shared reciprocals (`inverse_roots`: of their square roots) this term uses.
    pub fn inverses(&self, inverses: &mut Vec<Expr>, inverse_roots: &mut Vec<Expr>) {
        self.visit(&mut |t| match t {
            Term::Inv(e) => inverses.push(*e),
            Term::InvRoot(e) => inverse_roots.push(*e),
            _ => {}
        });
    }

    /// The nodes this term refers to (including the bases of shared roots and reciprocals).
    pub fn refs(&self, out: &mut Vec<Expr>) {
        self.visit(&mut |t| {
            if let Term::Ref(e) | Term::Root(e) | Term::Inv(e) | Term::InvRoot(e) = t {
                out.push(*e)
            }
        });
    }
}

fn bx(t: Term) -> Box<Term> {
    Box::new(t)
}

/// `|c| * t`, omitting the literal when it is one.
fn scaled(c: Num, t: Term) -> Term {
    let c = c.abs();
    if c.is_one() {
        t
    } else {
        Term::Mul(bx(Term::Lit(c)), bx(t))
    }
}

/// `b ^ |x|` for one factor of a product.
fn power(a: &Arena, b: Expr, x: Num) -> Term {
    let x = x.abs();
    let base = Term::Ref(b);
    if x.is_one() {
        return base;
    }
    if let Some(n) = x.as_int().and_then(|n| i32::try_from(n).ok()) {
        return Term::Powi(bx(base), n);
    }
    if let Num::Rat(n, 2) = x {
        let root = if matches!(a.node(b), Node::Num(_)) { Term::Sqrt(bx(base)) } else { Term::Root(b) };
        return match i32::try_from(n) {
            Ok(1) => root,
            Ok(n) => Term::Powi(bx(root), n),
            Err(_) => Term::Powf(bx(Term::Ref(b)), bx(Term::Lit(x))),
        };
    }
    Term::Powf(bx(base), bx(Term::Lit(x)))
}

fn product(items: Vec<Term>) -> Option<Term> {
    items.into_iter().reduce(|acc, t| Term::Mul(bx(acc), bx(t)))
}

/// `c + sum(k t)` (or its negation) as additions and subtractions, starting from a positive term.
pub(crate) fn sum_term(c: Num, terms: &[(Num, Expr)], negate: bool) -> Term {
    let negative = |k: Num| k.is_negative() != negate;
    let mut items: Vec<(bool, Term)> = Vec::with_capacity(terms.len() + 1);
    if !c.is_zero() {
        items.push((negative(c), Term::Lit(c.abs())));
    }
    items.extend(terms.iter().map(|&(k, t)| (negative(k), scaled(k, Term::Ref(t)))));
    let first = items.iter().position(|(neg, _)| !neg).unwrap_or(0);
    let (neg0, t0) = items.remove(first);
    let mut acc = if neg0 { Term::Neg(bx(t0)) } else { t0 };
    for (neg, t) in items {
        acc = if neg { Term::Sub(bx(acc), bx(t)) } else { Term::Add(bx(acc), bx(t)) };
    }
    acc
}

/// Lower one node; children appear as [`Term::Ref`].
pub fn lower(e: Expr) -> Term {
    arena::with(|a| lower_in(a, e))
}

pub(crate) fn lower_in(a: &Arena, e: Expr) -> Term {
    match a.node(e) {
        Node::Num(n) => {
            if n.is_negative() {
                Term::Neg(bx(Term::Lit(n.abs())))
            } else {
                Term::Lit(*n)
            }
        }
        Node::Sym(s) => Term::Sym(*s),
        Node::Add(c, terms) => sum_term(*c, terms, false),
        Node::Mul(c, factors) => {
            let num = factors.iter().filter(|f| !f.1.is_negative()).map(|&(b, x)| power(a, b, x)).collect();
            product_term(a, *c, num, factors)
        }
        Node::Pow(b, x) => Term::Powf(bx(Term::Ref(*b)), bx(Term::Ref(*x))),
        Node::Call(f, x) => Term::Call(*f, bx(Term::Ref(*x))),
        Node::Atan2(y, x) => Term::Atan2(bx(Term::Ref(*y)), bx(Term::Ref(*x))),
    }
}

/// `c * num / den` with `den` the negative powers of `factors`, the sign as an explicit negation.
fn product_term(a: &Arena, c: Num, num: Vec<Term>, factors: &[(Expr, Num)]) -> Term {
    let mut items = Vec::with_capacity(num.len() + 1);
    if !c.abs().is_one() {
        items.push(Term::Lit(c.abs()));
    }
    items.extend(num);
    let den: Vec<Term> = factors.iter().filter(|f| f.1.is_negative()).map(|&(b, x)| power(a, b, x)).collect();
    let mut t = product(items).unwrap_or(Term::Lit(Num::ONE));
    if let Some(d) = product(den) {
        t = Term::Div(bx(t), bx(d));
    }
    if c.is_negative() {
        t = Term::Neg(bx(t));
    }
    t
}

/// How one function's nodes are lowered for code: the divisors with a shared reciprocal and the
/// shared partial products.
pub(crate) struct Lowering {
    pub(crate) divisors: HashSet<Divisor>,
    pub(crate) products: crate::products::ProductPlan,
}

impl Lowering {
    /// The plan for `nodes` (every node a function evaluates).
    pub(crate) fn of(a: &Arena, nodes: &[Expr]) -> Lowering {
        Lowering { divisors: shared_divisors(a, nodes), products: crate::products::plan(a, nodes) }
    }

    /// The term of shared partial product `k`.
    pub(crate) fn partial(&self, a: &Arena, k: usize) -> Term {
        let (f, g) = self.products.partials[k];
        Term::Mul(bx(factor_term(a, f)), bx(factor_term(a, g)))
    }
}

fn factor_term(a: &Arena, f: crate::products::Factor) -> Term {
    match f {
        crate::products::Factor::Power(b, twice) => {
            power(a, b, Num::rational(twice as i64, 2).expect("a nonzero denominator"))
        }
        crate::products::Factor::Partial(k) => Term::Partial(k),
    }
}

/// The divisors (a node, or its square root) that more than one division among `nodes` uses: those
/// generated code divides by through a shared reciprocal (see [`lower_for_code`]).
pub(crate) fn shared_divisors(a: &Arena, nodes: &[Expr]) -> HashSet<Divisor> {
    let mut count: std::collections::HashMap<Divisor, usize> = std::collections::HashMap::new();
    for &e in nodes {
        if let Term::Div(_, den) = strip_neg(lower_in(a, e)) {
            let mut found = Vec::new();
            divisors(&den, &mut found);
            for d in found {
                *count.entry(d).or_insert(0) += 1;
            }
        }
    }
    count.into_iter().filter(|&(_, n)| n > 1).map(|(d, _)| d).collect()
}

/// A divisor: a node (`false`) or its square root (`true`).
pub(crate) type Divisor = (Expr, bool);

fn strip_neg(t: Term) -> Term {
    match t {
        Term::Neg(x) => *x,
        other => other,
    }
}

fn divisors(d: &Term, out: &mut Vec<Divisor>) {
    match d {
        Term::Ref(e) => out.push((*e, false)),
        Term::Root(e) => out.push((*e, true)),
        Term::Powi(x, _) => divisors(x, out),
        Term::Mul(x, y) => {
            divisors(x, out);
            divisors(y, out);
        }
        _ => {}
    }
}

/// [`lower_in`] as generated code computes it: a division whose every divisor (a node, its square
/// root, or their integer powers) is `shared` is a multiplication by the shared reciprocals
/// (`1 / x`, `1 / sqrt(x)`, computed once per function), since many products divide by the same
/// contact-geometry root.
pub(crate) fn lower_for_code(a: &Arena, e: Expr, plan: &Lowering) -> Term {
    let t = match (plan.products.factors.get(&e), a.node(e)) {
        (Some(fs), Node::Mul(c, factors)) => {
            product_term(a, *c, fs.iter().map(|&f| factor_term(a, f)).collect(), factors)
        }
        _ => lower_in(a, e),
    };
    match t {
        Term::Neg(x) => Term::Neg(bx(invert_division(a, *x, &plan.divisors))),
        t => invert_division(a, t, &plan.divisors),
    }
}

fn invert_division(a: &Arena, t: Term, shared: &HashSet<Divisor>) -> Term {
    let Term::Div(num, den) = t else { return t };
    match reciprocal(a, &den, shared) {
        Some(inv) if *num == Term::Lit(Num::ONE) => inv,
        Some(inv) => Term::Mul(num, bx(inv)),
        None => Term::Div(num, den),
    }
}

/// `1 / d` as shared reciprocals, if every divisor of `d` is shared (and not a number).
fn reciprocal(a: &Arena, d: &Term, shared: &HashSet<Divisor>) -> Option<Term> {
    let ok = |e: &Expr, root: bool| !matches!(a.node(*e), Node::Num(_)) && shared.contains(&(*e, root));
    Some(match d {
        Term::Ref(e) if ok(e, false) => Term::Inv(*e),
        Term::Root(e) if ok(e, true) => Term::InvRoot(*e),
        Term::Powi(x, n) => Term::Powi(bx(reciprocal(a, x, shared)?), *n),
        Term::Mul(x, y) => Term::Mul(bx(reciprocal(a, x, shared)?), bx(reciprocal(a, y, shared)?)),
        _ => return None,
    })
}

/// All nodes reachable from `roots`, in increasing id order (a topological order).
pub fn reachable(roots: &[Expr]) -> Vec<Expr> {
    arena::with(|a| reachable_in(a, roots))
}

pub(crate) fn reachable_in(a: &Arena, roots: &[Expr]) -> Vec<Expr> {
    let mut seen: HashSet<Expr> = HashSet::new();
    let mut stack: Vec<Expr> = roots.to_vec();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        children(a.node(e), &mut stack);
    }
    let mut out: Vec<Expr> = seen.into_iter().collect();
    out.sort();
    out
}

pub(crate) fn children(n: &Node, out: &mut Vec<Expr>) {
    match n {
        Node::Num(_) | Node::Sym(_) => {}
        Node::Add(_, ts) => out.extend(ts.iter().map(|t| t.1)),
        Node::Mul(_, fs) => out.extend(fs.iter().map(|f| f.0)),
        Node::Pow(b, x) | Node::Atan2(b, x) => out.extend([*b, *x]),
        Node::Call(_, x) => out.push(*x),
    }
}

/// The number of operations needed to evaluate all of `roots`, each shared node counted once.
pub fn count_ops(roots: &[Expr]) -> usize {
    arena::with(|a| {
        let (mut shared_roots, mut inverses, mut inverse_roots) = (Vec::new(), Vec::new(), Vec::new());
        let mut ops = 0;
        let nodes = reachable_in(a, roots);
        let plan = Lowering::of(a, &nodes);
        let partials = (0..plan.products.partials.len()).map(|k| plan.partial(a, k));
        for t in nodes.iter().map(|&e| lower_for_code(a, e, &plan)).chain(partials) {
            ops += t.ops();
            t.roots(&mut shared_roots);
            t.inverses(&mut inverses, &mut inverse_roots);
        }
        let unique = |v: &mut Vec<Expr>| {
            v.sort();
            v.dedup();
            v.len()
        };
        ops + unique(&mut shared_roots) + unique(&mut inverses) + unique(&mut inverse_roots)
    })
}
