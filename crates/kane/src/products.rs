//! Common factors of products, for code generation.
//!
//! A canonical product is flat (`a*b*c` is one node), so `a*b*c` and `a*b*d` share no node although
//! both multiply `a*b`. This pass finds such shared partial products across a function's nodes:
//! greedily, the pair of factors that the most products contain becomes one partial product, computed
//! once (Paar's algorithm), until no pair is shared. Values are unchanged; only the multiplications
//! are fewer.

use crate::arena::{Arena, Expr, Node};
use crate::num::Num;
use std::cmp::Reverse;
use std::collections::{BTreeSet, BinaryHeap, HashMap};

/// A factor of a product's numerator: a node to a positive power (twice the exponent, so square
/// roots are integers), or a shared partial product.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub(crate) enum Factor {
    /// `base ^ (twice / 2)`.
    Power(Expr, i32),
    /// The partial product of that index.
    Partial(usize),
}

type Pair = (Factor, Factor);

/// Which products use which shared partial products.
#[derive(Default)]
pub(crate) struct ProductPlan {
    /// The numerator factors of each product node that shares any, in order.
    pub(crate) factors: HashMap<Expr, Vec<Factor>>,
    /// The shared partial products, each the product of two factors, in creation order (a partial
    /// product's factors are nodes or earlier partials).
    pub(crate) partials: Vec<Pair>,
}

/// The numerator factors of a product node that the pass can share: positive integer or
/// half-integer powers of non-numeric bases. `None` if the node is not such a product.
fn numerator(a: &Arena, e: Expr) -> Option<Vec<Factor>> {
    let Node::Mul(_, fs) = a.node(e) else { return None };
    let mut out = Vec::new();
    for &(b, x) in fs.iter() {
        if x.is_negative() || matches!(a.node(b), Node::Num(_)) {
            continue;
        }
        let twice = match x {
            Num::Rat(n, 1) => n.checked_mul(2),
            Num::Rat(n, 2) => Some(n),
            _ => None,
        };
        // Powers the pass cannot key (real exponents) keep the product out of it.
        match twice.and_then(|t| i32::try_from(t).ok()) {
            Some(t) => out.push(Factor::Power(b, t)),
            None => return None,
        }
    }
    Some(out)
}

fn ordered(f: Factor, g: Factor) -> Pair {
    if f <= g {
        (f, g)
    } else {
        (g, f)
    }
}

/// The shared partial products of the products among `nodes`.
pub(crate) fn plan(a: &Arena, nodes: &[Expr]) -> ProductPlan {
    let products: Vec<(Expr, Vec<Factor>)> =
        nodes.iter().filter_map(|&e| numerator(a, e).map(|f| (e, f))).filter(|(_, f)| f.len() >= 2).collect();
    let mut lists: Vec<Vec<Factor>> = products.iter().map(|p| p.1.clone()).collect();
    let mut holders: HashMap<Pair, BTreeSet<usize>> = HashMap::new();
    for (n, fs) in lists.iter().enumerate() {
        for i in 0..fs.len() {
            for j in i + 1..fs.len() {
                holders.entry(ordered(fs[i], fs[j])).or_default().insert(n);
            }
        }
    }
    let mut heap: BinaryHeap<(usize, Reverse<Pair>)> =
        holders.iter().filter(|(_, s)| s.len() >= 2).map(|(&p, s)| (s.len(), Reverse(p))).collect();
    let mut partials: Vec<Pair> = Vec::new();
    while let Some((count, Reverse(pair))) = heap.pop() {
        let current = holders.get(&pair).map_or(0, BTreeSet::len);
        if current != count || count < 2 {
            if current >= 2 && current != count {
                heap.push((current, Reverse(pair)));
            }
            continue;
        }
        let k = Factor::Partial(partials.len());
        partials.push(pair);
        let users = holders.remove(&pair).unwrap_or_default();
        for n in users {
            let fs = &mut lists[n];
            for &g in fs.iter() {
                for f in [pair.0, pair.1] {
                    if g != pair.0 && g != pair.1 {
                        if let Some(s) = holders.get_mut(&ordered(f, g)) {
                            s.remove(&n);
                        }
                    }
                }
            }
            fs.retain(|&g| g != pair.0 && g != pair.1);
            for &g in fs.iter() {
                let s = holders.entry(ordered(k, g)).or_default();
                s.insert(n);
                if s.len() >= 2 {
                    heap.push((s.len(), Reverse(ordered(k, g))));
                }
            }
            fs.push(k);
        }
    }
    let factors = products
        .iter()
        .zip(lists)
        .filter(|(_, fs)| fs.iter().any(|f| matches!(f, Factor::Partial(_))))
        .map(|((e, _), fs)| (*e, fs))
        .collect();
    ProductPlan { factors, partials }
}
