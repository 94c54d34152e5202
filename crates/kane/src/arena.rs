//! The hash-consed expression arena and its symbol table.
//!
//! Every distinct node is stored once; an [`Expr`] is its index. A node's children are always created
//! before it, so they have smaller ids: evaluating all nodes in id order is a valid topological order.
//! Each thread owns one arena; [`with_new_arena`] runs code against a fresh one (used for
//! deterministic code generation: the same construction always produces the same ids).

use crate::num::Num;
use std::cell::RefCell;
use std::collections::HashMap;

/// A node of the expression graph: a small `Copy` id into the current thread's arena.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Expr(pub(crate) u32);

/// A symbol: a parameter (constant) or a function of time.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Symbol(pub(crate) u32);

/// Elementary functions of one argument.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub enum Func {
    /// Sine.
    Sin,
    /// Cosine.
    Cos,
    /// Tangent.
    Tan,
    /// Exponential.
    Exp,
    /// Natural logarithm.
    Ln,
    /// Arc sine.
    Asin,
    /// Arc cosine.
    Acos,
    /// Arc tangent.
    Atan,
}

impl Func {
    /// The function's name as printed and emitted (`f64` method name).
    pub fn name(self) -> &'static str {
        match self {
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Exp => "exp",
            Func::Ln => "ln",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
        }
    }

    /// Evaluate on a float.
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Func::Sin => x.sin(),
            Func::Cos => x.cos(),
            Func::Tan => x.tan(),
            Func::Exp => x.exp(),
            Func::Ln => x.ln(),
            Func::Asin => x.asin(),
            Func::Acos => x.acos(),
            Func::Atan => x.atan(),
        }
    }
}

/// The stored form of a node. The canonical constructors (`Expr::sum`, operators, ...) keep every node
/// canonical.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A numeric constant.
    Num(Num),
    /// A symbol.
    Sym(Symbol),
    /// `constant + sum(coefficient * term)`: at least one term; terms sorted by id, distinct, never
    /// numbers, sums, or products with a coefficient other than one; coefficients nonzero, the first
    /// positive (a sum led by a negative term is stored as `-1 * ` its negation); and not a bare
    /// single term with coefficient one and zero constant.
    Add(Num, Box<[(Num, Expr)]>),
    /// `coefficient * product(base ^ exponent)`: at least one factor; bases sorted by id, distinct,
    /// never products (unless raised to a non-integer power) or rational numbers (unless raised to a
    /// non-integer power); exponents nonzero; not a bare single base with exponent one and coefficient one;
    /// a lone sum with exponent one only with coefficient `-1` (a negated sum, see `Add`).
    Mul(Num, Box<[(Expr, Num)]>),
    /// `base ^ exponent` with a non-numeric exponent.
    Pow(Expr, Expr),
    /// An elementary function of one argument.
    Call(Func, Expr),
    /// Two-argument arc tangent `atan2(y, x)`.
    Atan2(Expr, Expr),
}

/// What a symbol stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    /// A constant parameter.
    Constant,
    /// A function of time; `base` is the undifferentiated symbol and `order` the derivative order.
    Dynamic {
        /// The undifferentiated symbol.
        base: Symbol,
        /// How many times it has been differentiated with respect to time.
        order: u32,
    },
}

#[derive(Clone, Debug)]
pub(crate) struct SymbolData {
    pub name: String,
    pub kind: SymbolKind,
    pub expr: Expr,
    /// The first time derivative, created on demand.
    pub derivative: Option<Symbol>,
}

/// Which derivative a memoised result belongs to.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub(crate) enum DiffVar {
    Sym(Symbol),
    Time,
}

/// One thread's expression graph and symbol table.
#[derive(Default)]
pub struct Arena {
    pub(crate) nodes: Vec<Node>,
    pub(crate) index: HashMap<Node, Expr>,
    pub(crate) symbols: Vec<SymbolData>,
    pub(crate) symbol_index: HashMap<String, Symbol>,
    pub(crate) diff_memo: HashMap<(Expr, DiffVar), Expr>,
    /// Free symbols of each node, sorted (memo for derivatives).
    pub(crate) free_memo: HashMap<Expr, Box<[Symbol]>>,
    /// Reference frames and their orientations.
    pub(crate) frames: crate::frame::Frames,
    /// Points and their positions.
    pub(crate) points: Vec<crate::point::PointData>,
}

thread_local! {
    static ARENA: RefCell<Arena> = RefCell::new(Arena::default());
}

/// Run `f` with shared access to the current arena.
pub(crate) fn with<R>(f: impl FnOnce(&Arena) -> R) -> R {
    ARENA.with(|a| f(&a.borrow()))
}

/// Run `f` with exclusive access to the current arena.
pub(crate) fn with_mut<R>(f: impl FnOnce(&mut Arena) -> R) -> R {
    ARENA.with(|a| f(&mut a.borrow_mut()))
}

/// Run `f` against a fresh, empty arena, restoring the previous one afterwards.
///
/// Expressions created inside must not be used outside: their ids mean nothing in the outer arena.
pub fn with_new_arena<R>(f: impl FnOnce() -> R) -> R {
    let saved = ARENA.with(|a| std::mem::take(&mut *a.borrow_mut()));
    struct Restore(Option<Arena>);
    impl Drop for Restore {
        fn drop(&mut self) {
            if let Some(saved) = self.0.take() {
                ARENA.with(|a| *a.borrow_mut() = saved);
            }
        }
    }
    let _restore = Restore(Some(saved));
    f()
}

/// Number of nodes in the current arena (for diagnostics and benchmarks).
pub fn arena_len() -> usize {
    with(|a| a.nodes.len())
}

impl Arena {
    /// Intern a node, returning the id of the existing copy if there is one.
    pub(crate) fn intern(&mut self, node: Node) -> Expr {
        if let Some(&e) = self.index.get(&node) {
            return e;
        }
        let id = Expr(u32::try_from(self.nodes.len()).expect("expression arena overflow"));
        self.nodes.push(node.clone());
        self.index.insert(node, id);
        id
    }

    pub(crate) fn node(&self, e: Expr) -> &Node {
        &self.nodes[e.0 as usize]
    }

    pub(crate) fn symbol(&mut self, name: &str, kind: SymbolKind) -> Symbol {
        if let Some(&s) = self.symbol_index.get(name) {
            assert!(
                std::mem::discriminant(&self.symbols[s.0 as usize].kind) == std::mem::discriminant(&kind),
                "symbol `{name}` was already created with a different kind"
            );
            return s;
        }
        let s = Symbol(self.symbols.len() as u32);
        let expr = self.intern(Node::Sym(s));
        self.symbols.push(SymbolData { name: name.to_string(), kind, expr, derivative: None });
        self.symbol_index.insert(name.to_string(), s);
        s
    }

    /// The time derivative of a dynamic symbol (created on first use), or `None` for a constant.
    pub(crate) fn derivative_symbol(&mut self, s: Symbol) -> Option<Symbol> {
        let data = &self.symbols[s.0 as usize];
        if let Some(d) = data.derivative {
            return Some(d);
        }
        let SymbolKind::Dynamic { base, order } = data.kind else {
            return None;
        };
        let name = format!("{}'", data.name);
        let d = self.symbol(&name, SymbolKind::Dynamic { base, order: order + 1 });
        self.symbols[s.0 as usize].derivative = Some(d);
        Some(d)
    }
}
