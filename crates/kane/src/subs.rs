//! Substitution: replace symbols (or any subexpressions) and rebuild canonically.

use crate::arena::{self, Arena, Expr, Node};
use crate::expr::{add_many, atan2_in, call_in, mul_many};
use std::collections::HashMap;

impl Expr {
    /// Replace every occurrence of each `from` by its `to` and re-canonicalise.
    pub fn subs(self, pairs: &[(Expr, Expr)]) -> Expr {
        let mut s = Substitution::new(pairs);
        s.apply(self)
    }
}

/// A reusable substitution: its memo is shared by every expression it is applied to, so applying it to
/// many expressions of one graph costs one pass over their union.
pub struct Substitution {
    memo: HashMap<Expr, Expr>,
}

impl Substitution {
    /// A substitution of each `from` by its `to`.
    pub fn new(pairs: &[(Expr, Expr)]) -> Substitution {
        Substitution { memo: pairs.iter().copied().collect() }
    }

    /// Apply to one expression.
    pub fn apply(&mut self, e: Expr) -> Expr {
        arena::with_mut(|a| subs_in(a, e, &mut self.memo))
    }
}

pub(crate) fn subs_in(a: &mut Arena, e: Expr, memo: &mut HashMap<Expr, Expr>) -> Expr {
    if let Some(&r) = memo.get(&e) {
        return r;
    }
    let r = match a.node(e).clone() {
        Node::Num(_) | Node::Sym(_) => e,
        Node::Add(c, terms) => {
            let mut parts = Vec::with_capacity(terms.len() + 1);
            let k = a.intern(Node::Num(c));
            parts.push((crate::num::Num::ONE, k));
            for &(ci, t) in terms.iter() {
                parts.push((ci, subs_in(a, t, memo)));
            }
            add_many(a, parts)
        }
        Node::Mul(c, factors) => {
            let fs: Vec<_> = factors.iter().map(|&(b, x)| (subs_in(a, b, memo), x)).collect();
            mul_many(a, c, fs)
        }
        Node::Pow(b, x) => {
            let (b, x) = (subs_in(a, b, memo), subs_in(a, x, memo));
            match a.node(x).clone() {
                Node::Num(n) => crate::expr::pow_num(a, b, n),
                _ => a.intern(Node::Pow(b, x)),
            }
        }
        Node::Call(f, x) => {
            let x = subs_in(a, x, memo);
            call_in(a, f, x)
        }
        Node::Atan2(y, x) => {
            let (y, x) = (subs_in(a, y, memo), subs_in(a, x, memo));
            atan2_in(a, y, x)
        }
    };
    memo.insert(e, r);
    r
}
