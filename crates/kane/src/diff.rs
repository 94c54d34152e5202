//! Partial and time derivatives, memoised per (node, variable) in the arena.
//!
//! The time derivative maps a dynamic symbol `q` to `q'` (created on demand) and constants to zero;
//! everything else follows the chain rule through the same code as partial differentiation.

use crate::arena::{self, Arena, DiffVar, Expr, Func, Node, SymbolKind};
use crate::expr::{add_many, call_in, mul_many, pow_num};
use crate::num::Num;
use crate::symbols::free_symbols_in;
use std::ops::{Add, Mul};

impl Expr {
    /// Partial derivative with respect to the symbol `wrt`. Panics if `wrt` is not a bare symbol.
    pub fn diff(self, wrt: Expr) -> Expr {
        let s = wrt.as_symbol().unwrap_or_else(|| panic!("can only differentiate with respect to a symbol"));
        arena::with_mut(|a| derivative(a, self, DiffVar::Sym(s)))
    }

    /// Total time derivative: dynamic symbols `q` become `q'`, constants are constant.
    pub fn dt(self) -> Expr {
        arena::with_mut(|a| derivative(a, self, DiffVar::Time))
    }
}

fn independent_of(a: &mut Arena, e: Expr, var: DiffVar) -> bool {
    let free = free_symbols_in(a, e);
    match var {
        DiffVar::Sym(s) => free.binary_search(&s).is_err(),
        DiffVar::Time => free.iter().all(|s| matches!(a.symbols[s.0 as usize].kind, SymbolKind::Constant)),
    }
}

pub(crate) fn derivative(a: &mut Arena, e: Expr, var: DiffVar) -> Expr {
    if let Some(&d) = a.diff_memo.get(&(e, var)) {
        return d;
    }
    let d = if independent_of(a, e, var) { a.intern(Node::Num(Num::ZERO)) } else { compute(a, e, var) };
    a.diff_memo.insert((e, var), d);
    d
}

fn compute(a: &mut Arena, e: Expr, var: DiffVar) -> Expr {
    let zero = || Num::ZERO;
    match a.node(e).clone() {
        Node::Num(_) => a.intern(Node::Num(zero())),
        Node::Sym(s) => match var {
            DiffVar::Sym(v) => a.intern(Node::Num(if s == v { Num::ONE } else { zero() })),
            DiffVar::Time => match a.derivative_symbol(s) {
                Some(d) => a.symbols[d.0 as usize].expr,
                None => a.intern(Node::Num(zero())),
            },
        },
        Node::Add(_, terms) => {
            let parts: Vec<(Num, Expr)> = terms.iter().map(|&(c, t)| (c, derivative(a, t, var))).collect();
            add_many(a, parts)
        }
        Node::Mul(c, factors) => {
            let mut parts: Vec<(Num, Expr)> = Vec::with_capacity(factors.len());
            for (i, &(b, x)) in factors.iter().enumerate() {
                let db = derivative(a, b, var);
                if a.node(db) == &Node::Num(Num::ZERO) {
                    continue;
                }
                let mut fs: Vec<(Expr, Num)> = Vec::with_capacity(factors.len() + 1);
                for (j, &f) in factors.iter().enumerate() {
                    if j == i {
                        fs.push((b, x.add(Num::MINUS_ONE)));
                    } else {
                        fs.push(f);
                    }
                }
                fs.push((db, Num::ONE));
                let term = mul_many(a, c.mul(x), fs);
                parts.push((Num::ONE, term));
            }
            add_many(a, parts)
        }
        Node::Pow(b, x) => {
            // d(b^x) = b^x * (x' ln b + x b'/b)
            let db = derivative(a, b, var);
            let dx = derivative(a, x, var);
            let ln_b = call_in(a, Func::Ln, b);
            let t1 = mul_many(a, Num::ONE, [(dx, Num::ONE), (ln_b, Num::ONE)]);
            let t2 = mul_many(a, Num::ONE, [(x, Num::ONE), (db, Num::ONE), (b, Num::MINUS_ONE)]);
            let inner = add_many(a, [(Num::ONE, t1), (Num::ONE, t2)]);
            mul_many(a, Num::ONE, [(e, Num::ONE), (inner, Num::ONE)])
        }
        Node::Call(f, x) => {
            let dx = derivative(a, x, var);
            let outer = match f {
                Func::Sin => call_in(a, Func::Cos, x),
                Func::Cos => {
                    let s = call_in(a, Func::Sin, x);
                    mul_many(a, Num::MINUS_ONE, [(s, Num::ONE)])
                }
                Func::Tan => {
                    let c = call_in(a, Func::Cos, x);
                    pow_num(a, c, Num::int(-2))
                }
                Func::Exp => e,
                Func::Ln => pow_num(a, x, Num::MINUS_ONE),
                Func::Asin | Func::Acos => {
                    let x2 = pow_num(a, x, Num::int(2));
                    let one = a.intern(Node::Num(Num::ONE));
                    let r = add_many(a, [(Num::ONE, one), (Num::MINUS_ONE, x2)]);
                    let inv = pow_num(a, r, Num::rational(-1, 2).unwrap());
                    if f == Func::Asin {
                        inv
                    } else {
                        mul_many(a, Num::MINUS_ONE, [(inv, Num::ONE)])
                    }
                }
                Func::Atan => {
                    let x2 = pow_num(a, x, Num::int(2));
                    let one = a.intern(Node::Num(Num::ONE));
                    let r = add_many(a, [(Num::ONE, one), (Num::ONE, x2)]);
                    pow_num(a, r, Num::MINUS_ONE)
                }
            };
            mul_many(a, Num::ONE, [(outer, Num::ONE), (dx, Num::ONE)])
        }
        Node::Atan2(y, x) => {
            // d atan2(y, x) = (x y' - y x') / (x^2 + y^2)
            let dy = derivative(a, y, var);
            let dx = derivative(a, x, var);
            let t1 = mul_many(a, Num::ONE, [(x, Num::ONE), (dy, Num::ONE)]);
            let t2 = mul_many(a, Num::ONE, [(y, Num::ONE), (dx, Num::ONE)]);
            let numer = add_many(a, [(Num::ONE, t1), (Num::MINUS_ONE, t2)]);
            let x2 = pow_num(a, x, Num::int(2));
            let y2 = pow_num(a, y, Num::int(2));
            let den = add_many(a, [(Num::ONE, x2), (Num::ONE, y2)]);
            mul_many(a, Num::ONE, [(numer, Num::ONE), (den, Num::MINUS_ONE)])
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::Expr;

    fn check(e: Expr, expected: &str) {
        assert_eq!(e.to_string(), expected);
    }

    #[test]
    fn elementary_rules() {
        let x = Expr::dynamic("x");
        let y = Expr::constant("y");
        check((x * x).diff(x), "2*x");
        check(x.sin().diff(x), "cos(x)");
        check(x.cos().diff(x), "-sin(x)");
        check((y * x.sin()).diff(y), "sin(x)");
        check(x.sqrt().diff(x), "1/2/x^(1/2)");
        check(y.atan2(x).diff(y), "x/(x^2 + y^2)");
        check(x.ln().diff(x), "1/x");
        check(x.exp().diff(x), "exp(x)");
        check(x.tan().diff(x), "1/cos(x)^2");
    }

    #[test]
    fn time_derivatives_introduce_dotted_symbols() {
        let q = Expr::dynamic("q");
        let c = Expr::constant("c");
        check((c * q.sin()).dt(), "c*q'*cos(q)");
        check(q.dt().dt(), "q''");
        check(c.dt(), "0");
    }

    #[test]
    fn derivative_of_independent_expression_is_zero() {
        let x = Expr::dynamic("x");
        let y = Expr::dynamic("y");
        check((y.sin() * y).diff(x), "0");
    }
}
