//! Operation-count optimisation before emission: greedy multivariate Horner factoring of sums.
//!
//! A sum whose terms share a factor `f` is rewritten `f * (sum of the rest) + (others)`, choosing at
//! each step the factor that occurs in the most terms (ties by smallest id, so output is
//! deterministic). Values are unchanged; only the shape, and so the operation count, is.

use crate::arena::{self, Arena, Expr, Node};
use crate::expr::{add_many, mul_many, rebuild};
use crate::num::Num;
use std::collections::HashMap;

/// Factor every sum reachable from `roots`; returns the rewritten roots (same values).
pub fn factor_sums(roots: &[Expr]) -> Vec<Expr> {
    let mut memo = HashMap::new();
    arena::with_mut(|a| roots.iter().map(|&r| rewrite(a, r, &mut memo)).collect())
}

/// A term of a sum: coefficient and factors.
type Monomial = (Num, Vec<(Expr, Num)>);

fn factors_of(a: &Arena, t: Expr) -> Vec<(Expr, Num)> {
    match a.node(t) {
        Node::Mul(_, fs) => fs.to_vec(),
        _ => vec![(t, Num::ONE)],
    }
}

fn rewrite(a: &mut Arena, e: Expr, memo: &mut HashMap<Expr, Expr>) -> Expr {
    if let Some(&r) = memo.get(&e) {
        return r;
    }
    let r = match a.node(e).clone() {
        Node::Add(c, terms) => {
            let mut monomials: Vec<Monomial> = Vec::with_capacity(terms.len());
            for &(k, t) in terms.iter() {
                let fs: Vec<(Expr, Num)> =
                    factors_of(a, t).into_iter().map(|(b, x)| (rewrite(a, b, memo), x)).collect();
                monomials.push((k, fs));
            }
            let sum = horner(a, monomials);
            let k = a.intern(Node::Num(c));
            add_many(a, [(Num::ONE, k), (Num::ONE, sum)])
        }
        node => rebuild(a, node, &mut |a, child| rewrite(a, child, memo)),
    };
    memo.insert(e, r);
    r
}

/// Build `sum(c_i * prod(f_ij))` with common factors pulled out greedily.
fn horner(a: &mut Arena, terms: Vec<Monomial>) -> Expr {
    // The base that appears (with a positive exponent) in the most terms.
    let mut counts: HashMap<Expr, usize> = HashMap::new();
    for (_, fs) in &terms {
        for &(b, x) in fs {
            if !x.is_negative() && x.as_int().is_some() && !matches!(a.node(b), Node::Add(..)) {
                *counts.entry(b).or_insert(0) += 1;
            }
        }
    }
    let best = counts
        .iter()
        .filter(|(_, &n)| n >= 2)
        .max_by_key(|(&b, &n)| (n, std::cmp::Reverse(b)))
        .map(|(&b, _)| b);
    let Some(f) = best else {
        let parts: Vec<(Num, Expr)> =
            terms.into_iter().map(|(c, fs)| (c, mul_many(a, Num::ONE, fs))).collect();
        return add_many(a, parts);
    };
    let (mut with, mut without): (Vec<Monomial>, Vec<Monomial>) = (Vec::new(), Vec::new());
    for (c, mut fs) in terms {
        match fs.iter().position(|&(b, x)| b == f && !x.is_negative() && x.as_int().is_some()) {
            Some(i) => {
                fs[i].1 = fs[i].1 + Num::MINUS_ONE;
                if fs[i].1.is_zero() {
                    fs.remove(i);
                }
                with.push((c, fs));
            }
            None => without.push((c, fs)),
        }
    }
    let inner = horner(a, with);
    let factored = mul_many(a, Num::ONE, [(f, Num::ONE), (inner, Num::ONE)]);
    if without.is_empty() {
        return factored;
    }
    let rest = horner(a, without);
    add_many(a, [(Num::ONE, factored), (Num::ONE, rest)])
}
