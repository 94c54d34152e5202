//! Substitution: replace symbols (or any subexpressions) and rebuild canonically.

use crate::arena::{self, Arena, Expr};
use crate::expr::rebuild;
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

    /// Also replace `from` by `to` from now on; `from` must not have been met yet (a symbol bound
    /// before any expression holding it is substituted).
    pub fn insert(&mut self, from: Expr, to: Expr) {
        let earlier = self.memo.insert(from, to);
        debug_assert!(earlier.is_none_or(|e| e == to), "a substitution changed after use");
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
    let node = a.node(e).clone();
    let r = rebuild(a, node, &mut |a, child| subs_in(a, child, memo));
    memo.insert(e, r);
    r
}
