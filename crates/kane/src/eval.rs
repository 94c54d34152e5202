//! Numeric evaluation of expressions: a forward interpreter over the graph.
//!
//! This is the oracle for generated code: the same graph, evaluated node by node in id order.

use crate::arena::{self, Expr, Node, Symbol};
use crate::lower::reachable_in;
use std::collections::HashMap;

/// A compiled evaluation plan for a set of output expressions.
pub struct Interpreter {
    nodes: Vec<Node>,
    slot: HashMap<Expr, usize>,
    outputs: Vec<usize>,
    symbols: Vec<Symbol>,
}

impl Interpreter {
    /// Plan the evaluation of `outputs`.
    pub fn new(outputs: &[Expr]) -> Interpreter {
        arena::with(|a| {
            let order = reachable_in(a, outputs);
            let slot: HashMap<Expr, usize> = order.iter().enumerate().map(|(i, &e)| (e, i)).collect();
            let nodes: Vec<Node> = order.iter().map(|&e| a.node(e).clone()).collect();
            let mut symbols: Vec<Symbol> =
                nodes.iter().filter_map(|n| if let Node::Sym(s) = n { Some(*s) } else { None }).collect();
            symbols.sort();
            Interpreter { outputs: outputs.iter().map(|e| slot[e]).collect(), nodes, slot, symbols }
        })
    }

    /// The symbols the outputs depend on.
    pub fn symbols(&self) -> &[Symbol] {
        &self.symbols
    }

    /// Evaluate every output, reading symbol values from `value`.
    pub fn eval(&self, value: impl Fn(Symbol) -> f64) -> Vec<f64> {
        let mut v = vec![0.0; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            let get = |e: &Expr| v[self.slot[e]];
            v[i] = match n {
                Node::Num(c) => c.to_f64(),
                Node::Sym(s) => value(*s),
                Node::Add(c, ts) => ts.iter().fold(c.to_f64(), |acc, (k, t)| acc + k.to_f64() * get(t)),
                Node::Mul(c, fs) => fs.iter().fold(c.to_f64(), |acc, (b, x)| acc * pow(get(b), x.to_f64())),
                Node::Pow(b, x) => get(b).powf(get(x)),
                Node::Call(f, x) => f.apply(get(x)),
                Node::Atan2(y, x) => get(y).atan2(get(x)),
            };
        }
        self.outputs.iter().map(|&i| v[i]).collect()
    }
}

fn pow(b: f64, x: f64) -> f64 {
    if x == x.trunc() && x.abs() < 64.0 {
        b.powi(x as i32)
    } else if x == 0.5 {
        b.sqrt()
    } else {
        b.powf(x)
    }
}

impl Expr {
    /// Evaluate with the given symbol values; panics if a symbol has no value.
    pub fn eval(self, values: &[(Expr, f64)]) -> f64 {
        let map: HashMap<Symbol, f64> =
            values.iter().map(|&(e, x)| (e.as_symbol().expect("values are keyed by symbols"), x)).collect();
        Interpreter::new(&[self])
            .eval(|s| *map.get(&s).unwrap_or_else(|| panic!("no value given for symbol `{}`", s.name())))[0]
    }
}
