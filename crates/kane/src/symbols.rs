//! Symbol queries: names, kinds, time derivatives, and the free symbols of an expression.

use crate::arena::{self, Arena, Expr, Node, Symbol, SymbolKind};
use crate::lower::children;

impl Symbol {
    /// The symbol's name (`q4`, `rr`, `q4'`).
    pub fn name(self) -> String {
        arena::with(|a| a.symbols[self.0 as usize].name.clone())
    }

    /// The expression that is this symbol.
    pub fn expr(self) -> Expr {
        arena::with(|a| a.symbols[self.0 as usize].expr)
    }

    /// Constant or dynamic, with derivative order.
    pub fn kind(self) -> SymbolKind {
        arena::with(|a| a.symbols[self.0 as usize].kind.clone())
    }

    /// True for functions of time.
    pub fn is_dynamic(self) -> bool {
        matches!(self.kind(), SymbolKind::Dynamic { .. })
    }
}

impl Expr {
    /// The symbols this expression depends on, sorted by creation order.
    pub fn free_symbols(self) -> Vec<Symbol> {
        arena::with_mut(|a| free_symbols_in(a, self).to_vec())
    }

    /// True when the expression depends on the symbol `s` (a bare symbol expression).
    pub fn depends_on(self, s: Expr) -> bool {
        let s = s.as_symbol().expect("depends_on takes a symbol");
        arena::with_mut(|a| free_symbols_in(a, self).binary_search(&s).is_ok())
    }
}

/// The name of a bare symbol expression (panics otherwise): handy for metadata.
pub fn name_of(e: Expr) -> String {
    e.as_symbol().expect("expected a symbol").name()
}

/// Memoised free symbols of `e`: computed once per node, children first.
pub(crate) fn free_symbols_in(a: &mut Arena, e: Expr) -> Box<[Symbol]> {
    if let Some(f) = a.free_memo.get(&e) {
        return f.clone();
    }
    // Iterative post-order so deep graphs cannot overflow the stack.
    let mut stack = vec![(e, false)];
    let mut kids = Vec::new();
    while let Some((n, expanded)) = stack.pop() {
        if a.free_memo.contains_key(&n) {
            continue;
        }
        kids.clear();
        children(a.node(n), &mut kids);
        if !expanded {
            stack.push((n, true));
            for &k in &kids {
                if !a.free_memo.contains_key(&k) {
                    stack.push((k, false));
                }
            }
            continue;
        }
        let mut set: Vec<Symbol> = match a.node(n) {
            Node::Sym(s) => vec![*s],
            _ => Vec::new(),
        };
        for k in &kids {
            set.extend(a.free_memo[k].iter().copied());
        }
        set.sort();
        set.dedup();
        a.free_memo.insert(n, set.into_boxed_slice());
    }
    a.free_memo[&e].clone()
}
