//! Canonical constructors of expressions.
//!
//! Every expression is built through these functions, which keep the graph canonical: sums and products
//! are flattened and their operands sorted by id, exact rational constants are folded, like terms are
//! collected (`x - x = 0`, `2x + 3x = 5x`, `x*x = x^2`), numeric coefficients are distributed over sums,
//! and the sign rules `sin(-x) = -sin(x)`, `cos(-x) = cos(x)` are applied. Two expressions that are
//! equal up to these rules have the same id.

use crate::arena::{self, Arena, Expr, Func, Node, Symbol, SymbolKind};
use crate::num::Num;
use std::ops::{Add, Mul};

impl Expr {
    /// A numeric constant.
    pub fn num(n: Num) -> Expr {
        arena::with_mut(|a| a.intern(Node::Num(n)))
    }

    /// The integer `n`.
    pub fn int(n: i64) -> Expr {
        Expr::num(Num::int(n))
    }

    /// The exact rational `n/d`. Panics when `d == 0`.
    pub fn rational(n: i64, d: i64) -> Expr {
        Expr::num(Num::rational(n, d).expect("rational constant with zero denominator"))
    }

    /// A float constant. Panics on NaN or infinity, which have no place in a model.
    pub fn float(x: f64) -> Expr {
        Expr::num(Num::float(x).unwrap_or_else(|| panic!("non-finite constant {x} in an expression")))
    }

    /// Zero.
    pub fn zero() -> Expr {
        Expr::int(0)
    }

    /// One.
    pub fn one() -> Expr {
        Expr::int(1)
    }

    /// The constant symbol (parameter) called `name`; the same name always gives the same symbol.
    pub fn constant(name: &str) -> Expr {
        arena::with_mut(|a| {
            let s = a.symbol(name, SymbolKind::Constant);
            a.symbols[s.0 as usize].expr
        })
    }

    /// The function of time called `name` (a coordinate, a speed, a specified input).
    pub fn dynamic(name: &str) -> Expr {
        arena::with_mut(|a| {
            let s = a.symbol(name, SymbolKind::Dynamic { base: Symbol(u32::MAX), order: 0 });
            if let SymbolKind::Dynamic { base, .. } = &mut a.symbols[s.0 as usize].kind {
                if base.0 == u32::MAX {
                    *base = s;
                }
            }
            a.symbols[s.0 as usize].expr
        })
    }

    /// The stored node (a clone).
    pub fn node(self) -> Node {
        arena::with(|a| a.node(self).clone())
    }

    /// The constant value, if this is a number.
    pub fn as_num(self) -> Option<Num> {
        match self.node() {
            Node::Num(n) => Some(n),
            _ => None,
        }
    }

    /// The symbol, if this is a bare symbol.
    pub fn as_symbol(self) -> Option<Symbol> {
        match self.node() {
            Node::Sym(s) => Some(s),
            _ => None,
        }
    }

    /// True for the constant zero.
    pub fn is_zero(self) -> bool {
        self.as_num().is_some_and(Num::is_zero)
    }

    /// The sum of any number of expressions (one canonicalisation for all of them).
    pub fn sum(terms: impl IntoIterator<Item = Expr>) -> Expr {
        // Collect first: the iterator may build expressions itself, which needs the arena.
        let terms: Vec<(Num, Expr)> = terms.into_iter().map(|t| (Num::ONE, t)).collect();
        arena::with_mut(|a| add_many(a, terms))
    }

    /// The product of any number of expressions.
    pub fn product(factors: impl IntoIterator<Item = Expr>) -> Expr {
        let factors: Vec<(Expr, Num)> = factors.into_iter().map(|f| (f, Num::ONE)).collect();
        arena::with_mut(|a| mul_many(a, Num::ONE, factors))
    }

    /// `self ^ exponent` for any exponent.
    pub fn pow(self, exponent: Expr) -> Expr {
        arena::with_mut(|a| match a.node(exponent).clone() {
            Node::Num(n) => pow_num(a, self, n),
            _ => a.intern(Node::Pow(self, exponent)),
        })
    }

    /// `self ^ n` for an integer `n`.
    pub fn powi(self, n: i64) -> Expr {
        arena::with_mut(|a| pow_num(a, self, Num::int(n)))
    }

    /// `self ^ (n/d)`.
    pub fn powr(self, n: i64, d: i64) -> Expr {
        let e = Num::rational(n, d).expect("rational exponent with zero denominator");
        arena::with_mut(|a| pow_num(a, self, e))
    }

    /// Square root, `self ^ (1/2)`.
    pub fn sqrt(self) -> Expr {
        self.powr(1, 2)
    }

    /// Reciprocal, `self ^ -1`. Panics for the constant zero.
    pub fn recip(self) -> Expr {
        self.powi(-1)
    }

    /// Sine.
    pub fn sin(self) -> Expr {
        call(Func::Sin, self)
    }

    /// Cosine.
    pub fn cos(self) -> Expr {
        call(Func::Cos, self)
    }

    /// Tangent.
    pub fn tan(self) -> Expr {
        call(Func::Tan, self)
    }

    /// Exponential.
    pub fn exp(self) -> Expr {
        call(Func::Exp, self)
    }

    /// Natural logarithm.
    pub fn ln(self) -> Expr {
        call(Func::Ln, self)
    }

    /// Arc sine.
    pub fn asin(self) -> Expr {
        call(Func::Asin, self)
    }

    /// Arc cosine.
    pub fn acos(self) -> Expr {
        call(Func::Acos, self)
    }

    /// Arc tangent.
    pub fn atan(self) -> Expr {
        call(Func::Atan, self)
    }

    /// Two-argument arc tangent of `self / x`, the angle of the point `(x, self)`.
    pub fn atan2(self, x: Expr) -> Expr {
        arena::with_mut(|a| atan2_in(a, self, x))
    }
}

/// Rebuild `node` canonically with each child replaced by `map(child)` (substitution, rewriting).
pub(crate) fn rebuild(a: &mut Arena, node: Node, map: &mut dyn FnMut(&mut Arena, Expr) -> Expr) -> Expr {
    match node {
        Node::Num(_) | Node::Sym(_) => a.intern(node),
        Node::Add(c, terms) => {
            let mut parts = Vec::with_capacity(terms.len() + 1);
            parts.push((Num::ONE, a.intern(Node::Num(c))));
            for &(k, t) in terms.iter() {
                parts.push((k, map(a, t)));
            }
            add_many(a, parts)
        }
        Node::Mul(c, factors) => {
            let fs: Vec<_> = factors.iter().map(|&(b, x)| (map(a, b), x)).collect();
            mul_many(a, c, fs)
        }
        Node::Pow(b, x) => {
            let (b, x) = (map(a, b), map(a, x));
            match a.node(x).clone() {
                Node::Num(n) => pow_num(a, b, n),
                _ => a.intern(Node::Pow(b, x)),
            }
        }
        Node::Call(f, x) => {
            let x = map(a, x);
            call_in(a, f, x)
        }
        Node::Atan2(y, x) => {
            let (y, x) = (map(a, y), map(a, x));
            atan2_in(a, y, x)
        }
    }
}

/// Canonical `atan2(y, x)`.
pub(crate) fn atan2_in(a: &mut Arena, y: Expr, x: Expr) -> Expr {
    match (a.node(y).clone(), a.node(x).clone()) {
        (Node::Num(yv), Node::Num(xv)) if !yv.is_exact() || !xv.is_exact() => {
            float_const(a, yv.to_f64().atan2(xv.to_f64()))
        }
        (Node::Num(yv), Node::Num(xv)) if yv.is_zero() && !xv.is_negative() && !xv.is_zero() => {
            a.intern(Node::Num(Num::ZERO))
        }
        _ => a.intern(Node::Atan2(y, x)),
    }
}

fn float_const(a: &mut Arena, x: f64) -> Expr {
    match Num::float(x) {
        Some(n) => a.intern(Node::Num(n)),
        None => panic!("constant folding produced a non-finite value"),
    }
}

/// `e` is in negative form when its leading coefficient is negative; exactly one of `e` and `-e` is.
pub(crate) fn is_negative_form(a: &Arena, e: Expr) -> bool {
    match a.node(e) {
        Node::Num(n) => n.is_negative(),
        Node::Mul(c, _) => c.is_negative(),
        Node::Add(c, terms) => match terms.first() {
            Some((k, _)) => k.is_negative(),
            None => c.is_negative(),
        },
        _ => false,
    }
}

pub(crate) fn neg(a: &mut Arena, e: Expr) -> Expr {
    mul_many(a, Num::MINUS_ONE, [(e, Num::ONE)])
}

fn call(f: Func, x: Expr) -> Expr {
    arena::with_mut(|a| call_in(a, f, x))
}

/// Canonical `f(x)`.
pub(crate) fn call_in(a: &mut Arena, f: Func, x: Expr) -> Expr {
    {
        if let Node::Num(n) = a.node(x).clone() {
            if n.is_zero() {
                let v = match f {
                    Func::Sin | Func::Tan | Func::Asin | Func::Atan => Some(Num::ZERO),
                    Func::Cos | Func::Exp => Some(Num::ONE),
                    Func::Ln | Func::Acos => None,
                };
                if let Some(v) = v {
                    return a.intern(Node::Num(v));
                }
            }
            if f == Func::Ln && n.is_one() {
                return a.intern(Node::Num(Num::ZERO));
            }
            if !n.is_exact() {
                let v = f.apply(n.to_f64());
                if v.is_finite() {
                    return float_const(a, v);
                }
            }
        }
        let odd = matches!(f, Func::Sin | Func::Tan | Func::Asin | Func::Atan);
        let even = f == Func::Cos;
        if (odd || even) && is_negative_form(a, x) {
            let minus_x = neg(a, x);
            let inner = a.intern(Node::Call(f, minus_x));
            return if odd { neg(a, inner) } else { inner };
        }
        a.intern(Node::Call(f, x))
    }
}

/// Canonical sum of `coefficient * expression` pairs.
pub(crate) fn add_many(a: &mut Arena, items: impl IntoIterator<Item = (Num, Expr)>) -> Expr {
    let mut constant = Num::ZERO;
    let mut terms: Vec<(Expr, Num)> = Vec::new();
    for (c, e) in items {
        match a.node(e) {
            Node::Num(n) => constant = constant.add(c.mul(*n)),
            Node::Add(k, ts) => {
                constant = constant.add(c.mul(*k));
                terms.extend(ts.iter().map(|&(ci, ti)| (ti, c.mul(ci))));
            }
            Node::Mul(k, fs) if !k.is_one() => {
                let (k, fs) = (*k, fs.clone());
                let monomial = monomial(a, fs);
                // A negated sum (`-(x + y)`, see below) flattens into this one.
                if let Node::Add(k2, ts) = a.node(monomial) {
                    let c = c.mul(k);
                    constant = constant.add(c.mul(*k2));
                    terms.extend(ts.iter().map(|&(ci, ti)| (ti, c.mul(ci))));
                } else {
                    terms.push((monomial, c.mul(k)));
                }
            }
            _ => terms.push((e, c)),
        }
    }
    if constant.is_zero() {
        // A float zero constant adds nothing: store it as exact zero, as a lone term would.
        constant = Num::ZERO;
    }
    terms.sort_by_key(|t| t.0);
    let mut merged: Vec<(Num, Expr)> = Vec::with_capacity(terms.len());
    for (t, c) in terms {
        match merged.last_mut() {
            Some(last) if last.1 == t => last.0 = last.0.add(c),
            _ => merged.push((c, t)),
        }
    }
    merged.retain(|(c, _)| !c.is_zero());
    while let Some((i, j, rest)) = pythagorean_pair(a, &merged) {
        // c R sin(x)^2 + c R cos(x)^2 = c R
        let c = merged[i].0;
        merged.remove(j.max(i));
        merged.remove(j.min(i));
        match a.node(rest) {
            Node::Num(n) => constant = constant + c * *n,
            _ => {
                let at = merged.partition_point(|t| t.1 < rest);
                match merged.get_mut(at) {
                    Some(t) if t.1 == rest => t.0 = t.0 + c,
                    _ => merged.insert(at, (c, rest)),
                }
            }
        }
        merged.retain(|(c, _)| !c.is_zero());
    }
    match merged.len() {
        0 => a.intern(Node::Num(constant)),
        1 if constant.is_zero() => {
            let (c, t) = merged[0];
            scale(a, c, t)
        }
        // A sum is stored with its leading term positive: `y - x` is `-(x - y)`, so a sum and its
        // negation share one node and products of either share their factors.
        _ if merged[0].0.is_negative() => {
            let positive: Box<[(Num, Expr)]> = merged.iter().map(|&(c, t)| (-c, t)).collect();
            let sum = a.intern(Node::Add(-constant, positive));
            a.intern(Node::Mul(Num::MINUS_ONE, Box::new([(sum, Num::ONE)])))
        }
        _ => a.intern(Node::Add(constant, merged.into_boxed_slice())),
    }
}

/// Find terms `c R sin(x)^2` and `c R cos(x)^2` (same `c`, `R`); returns their indices and `R`.
fn pythagorean_pair(a: &mut Arena, terms: &[(Num, Expr)]) -> Option<(usize, usize, Expr)> {
    for (i, &(c, t)) in terms.iter().enumerate() {
        let factors: Vec<(Expr, Num)> = match a.node(t) {
            Node::Mul(_, fs) => fs.to_vec(),
            _ => continue,
        };
        for (k, &(b, x)) in factors.iter().enumerate() {
            let Node::Call(Func::Sin, arg) = *a.node(b) else { continue };
            if x.as_int().is_none_or(|n| n < 2) {
                continue;
            }
            let cos = a.intern(Node::Call(Func::Cos, arg));
            let mut rest: Vec<(Expr, Num)> = factors.clone();
            rest[k].1 = x + Num::int(-2);
            let rest_expr = mul_many(a, Num::ONE, rest.clone());
            rest.push((cos, Num::int(2)));
            let partner = mul_many(a, Num::ONE, rest);
            if let Ok(j) = terms.binary_search_by_key(&partner, |t| t.1) {
                if terms[j].0 == c {
                    return Some((i, j, rest_expr));
                }
            }
        }
    }
    None
}

/// The product of factors with coefficient one (a single `x^1` is just `x`).
fn monomial(a: &mut Arena, fs: Box<[(Expr, Num)]>) -> Expr {
    if fs.len() == 1 && fs[0].1.is_one() {
        fs[0].0
    } else {
        a.intern(Node::Mul(Num::ONE, fs))
    }
}

/// `c * t` for a term `t` that is not a number, sum or scaled product.
fn scale(a: &mut Arena, c: Num, t: Expr) -> Expr {
    if c.is_one() {
        return t;
    }
    let fs: Box<[(Expr, Num)]> = match a.node(t) {
        Node::Mul(k, fs) => {
            debug_assert!(k.is_one());
            fs.clone()
        }
        _ => Box::new([(t, Num::ONE)]),
    };
    a.intern(Node::Mul(c, fs))
}

/// Canonical product `coefficient * product(base ^ exponent)`.
pub(crate) fn mul_many(
    a: &mut Arena,
    coefficient: Num,
    items: impl IntoIterator<Item = (Expr, Num)>,
) -> Expr {
    let mut coef = coefficient;
    let mut factors: Vec<(Expr, Num)> = Vec::new();
    let mut work: Vec<(Expr, Num)> = items.into_iter().collect();
    loop {
        for (e, x) in work.drain(..) {
            push_factor(a, &mut coef, &mut factors, e, x);
        }
        factors.sort_by_key(|f| f.0);
        let mut merged: Vec<(Expr, Num)> = Vec::with_capacity(factors.len());
        for (b, x) in factors.drain(..) {
            match merged.last_mut() {
                Some(last) if last.0 == b => last.1 = last.1.add(x),
                _ => merged.push((b, x)),
            }
        }
        merged.retain(|(_, x)| !x.is_zero());
        // Merging exponents can make a kept numeric or product base integral again: expand it.
        let (again, keep): (Vec<_>, Vec<_>) = merged
            .into_iter()
            .partition(|&(b, x)| x.as_int().is_some() && matches!(a.node(b), Node::Num(_) | Node::Mul(..)));
        factors = keep;
        if again.is_empty() {
            break;
        }
        work = again;
    }
    if coef.is_zero() {
        return a.intern(Node::Num(Num::ZERO));
    }
    if factors.is_empty() {
        return a.intern(Node::Num(coef));
    }
    if factors.len() == 1 && factors[0].1.is_one() {
        let b = factors[0].0;
        if coef.is_one() {
            return b;
        }
        if matches!(a.node(b), Node::Add(..)) {
            return add_many(a, [(coef, b)]);
        }
    }
    a.intern(Node::Mul(coef, factors.into_boxed_slice()))
}

fn push_factor(a: &mut Arena, coef: &mut Num, factors: &mut Vec<(Expr, Num)>, e: Expr, x: Num) {
    match a.node(e) {
        Node::Num(n) => match x.as_int() {
            Some(k) => {
                let p = n.powi(k).unwrap_or_else(|| panic!("division by zero in a symbolic expression"));
                *coef = coef.mul(p);
            }
            None if n.is_one() => {}
            None if !n.is_exact() && !n.is_negative() => {
                *coef = coef.mul(Num::float(n.to_f64().powf(x.to_f64())).expect("finite power"));
            }
            None => factors.push((e, x)),
        },
        Node::Mul(k, fs) if x.as_int().is_some() => {
            let (k, fs) = (*k, fs.clone());
            let p = k.powi(x.as_int().unwrap()).expect("nonzero coefficient");
            *coef = coef.mul(p);
            factors.extend(fs.iter().map(|&(b, y)| (b, y.mul(x))));
        }
        // (b^p)^x = b^(p x) is safe for |p| <= 1 (no sign information is lost). Applied here rather
        // than in `pow_num` so that substitution, which rebuilds products directly, agrees.
        Node::Mul(k, fs) if k.is_one() && fs.len() == 1 && fs[0].1.to_f64().abs() <= 1.0 => {
            let (b, p) = fs[0];
            factors.push((b, p.mul(x)));
        }
        _ => factors.push((e, x)),
    }
}

/// `base ^ n` for a numeric exponent.
pub(crate) fn pow_num(a: &mut Arena, base: Expr, n: Num) -> Expr {
    if n.is_zero() {
        return a.intern(Node::Num(Num::ONE));
    }
    if n.is_one() {
        return base;
    }
    if n.as_int().is_none() {
        if let Node::Num(b) = a.node(base) {
            if b.is_zero() && !n.is_negative() {
                return base;
            }
        }
    }
    mul_many(a, Num::ONE, [(base, n)])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x() -> Expr {
        Expr::dynamic("x")
    }
    fn y() -> Expr {
        Expr::dynamic("y")
    }

    fn check(e: Expr, expected: &str) {
        assert_eq!(e.to_string(), expected);
    }

    #[test]
    fn like_terms_cancel_and_collect() {
        check(x() - x(), "0");
        check(2 * x() + 3 * x(), "5*x");
        check(x() + y() - (x() + y()), "0");
        check(x() + 1 + y() + 2, "3 + x + y");
    }

    #[test]
    fn products_collect_powers() {
        check(x() * x(), "x^2");
        check(x() * x() / x(), "x");
        check(x() / x(), "1");
        check((x() * y()).powi(2) / y(), "x^2*y");
        check(x().sqrt() * x().sqrt(), "x");
        check(x().powi(2).sqrt(), "(x^2)^(1/2)");
        check(x().sqrt().sqrt(), "x^(1/4)");
    }

    #[test]
    fn rational_constants_fold_exactly() {
        check(Expr::rational(1, 3) + Expr::rational(1, 6), "1/2");
        check(Expr::int(2).sqrt() * Expr::int(2).sqrt(), "2");
        check(Expr::int(4) * Expr::rational(1, 8) * x(), "1/2*x");
    }

    #[test]
    fn coefficients_distribute_over_sums() {
        check(2 * (x() + y()), "2*x + 2*y");
        check(-(x() - 1), "1 - x");
    }

    #[test]
    fn products_are_ordered_so_construction_order_does_not_matter() {
        assert_eq!(x() * y(), y() * x());
        assert_eq!(x() + y(), y() + x());
        assert_eq!(Expr::sum([x(), y(), x()]), 2 * x() + y());
    }

    #[test]
    fn sums_and_products_of_lazily_built_terms() {
        // The iterators build expressions themselves, so the arena must not be borrowed while they run
        // (as in a dot product `Expr::sum((0..3).map(|i| a[i] * b[i]))`).
        check(Expr::sum((1..=3).map(|i| Expr::int(i) * x())), "6*x");
        assert_eq!(Expr::product((1..=2).map(|i| x() + Expr::int(i))), (x() + 1) * (x() + 2));
    }

    #[test]
    fn trigonometric_sign_rules() {
        check((-x()).sin(), "-sin(x)");
        check((-x()).cos(), "cos(x)");
        check((y() - x()).sin() + (x() - y()).sin(), "0");
        check((y() - x()).cos() - (x() - y()).cos(), "0");
        check(Expr::zero().sin(), "0");
        check(Expr::zero().cos(), "1");
        check((-x()).tan(), "-tan(x)");
    }

    #[test]
    fn float_constants_fold() {
        check(Expr::float(0.5) + Expr::float(0.25), "0.75");
        check(Expr::float(0.0).exp(), "1");
    }

    #[test]
    fn symbols_are_interned_by_name() {
        assert_eq!(Expr::constant("rr"), Expr::constant("rr"));
        assert_ne!(Expr::constant("rr"), Expr::constant("rf"));
    }
}
