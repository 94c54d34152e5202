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

impl Interpreter {
    /// Evaluate every output together with a first-order bound on its rounding error: the returned
    /// magnitude `m` is such that evaluating the same graph in any order, with every operation
    /// rounded to relative precision `eps`, errs by about `eps * m` times the operation depth at most
    /// (sums count the magnitudes of their terms, not their value; products, powers and functions
    /// scale their arguments' magnitudes by their derivatives). Tests compare generated code, which
    /// evaluates the graph in another order, against the interpreter within this bound.
    pub fn eval_with_magnitudes(&self, value: impl Fn(Symbol) -> f64) -> (Vec<f64>, Vec<f64>) {
        let mut v = vec![0.0; self.nodes.len()];
        let mut m = vec![0.0; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            let get = |e: &Expr| (v[self.slot[e]], m[self.slot[e]]);
            let (value, magnitude) = match n {
                Node::Num(c) => (c.to_f64(), c.to_f64().abs()),
                Node::Sym(s) => (value(*s), value(*s).abs()),
                Node::Add(c, ts) => ts.iter().fold((c.to_f64(), c.to_f64().abs()), |(acc, mag), (k, t)| {
                    let (x, mx) = get(t);
                    (acc + k.to_f64() * x, mag + k.to_f64().abs() * mx)
                }),
                Node::Mul(c, fs) => {
                    let mut prod = c.to_f64();
                    let mut relative = 0.0;
                    for (b, x) in fs.iter() {
                        let ((vb, mb), x) = (get(b), x.to_f64());
                        prod *= pow(vb, x);
                        relative += x.abs() * mb / vb.abs();
                    }
                    (prod, prod.abs() * (1.0 + relative))
                }
                Node::Pow(b, x) => {
                    let ((vb, mb), (vx, mx)) = (get(b), get(x));
                    let y = vb.powf(vx);
                    (y, y.abs() * (1.0 + vx.abs() * mb / vb.abs() + vb.abs().ln().abs() * mx))
                }
                Node::Call(f, x) => {
                    let (vx, mx) = get(x);
                    let y = f.apply(vx);
                    (y, y.abs() + derivative(*f, vx).abs() * mx)
                }
                Node::Atan2(y, x) => {
                    let ((vy, my), (vx, mx)) = (get(y), get(x));
                    let r = vy.atan2(vx);
                    (r, r.abs() + (vx.abs() * my + vy.abs() * mx) / (vx * vx + vy * vy))
                }
            };
            v[i] = value;
            m[i] = magnitude;
        }
        (self.outputs.iter().map(|&i| v[i]).collect(), self.outputs.iter().map(|&i| m[i]).collect())
    }
}

/// `f'(x)`.
fn derivative(f: crate::arena::Func, x: f64) -> f64 {
    use crate::arena::Func;
    match f {
        Func::Sin => x.cos(),
        Func::Cos => -x.sin(),
        Func::Tan => 1.0 / (x.cos() * x.cos()),
        Func::Exp => x.exp(),
        Func::Ln => 1.0 / x,
        Func::Asin => 1.0 / (1.0 - x * x).sqrt(),
        Func::Acos => -1.0 / (1.0 - x * x).sqrt(),
        Func::Atan => 1.0 / (1.0 + x * x),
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
