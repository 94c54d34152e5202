//! Readable printing of expressions (shared nodes are printed inline, so use it on small ones).

use crate::arena::{self, Arena, Expr, Node};
use crate::lower::{lower_in, sum_term, Term};
use std::fmt;

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const UNARY: u8 = 3;
const POWER: u8 = 4;

fn write_term(a: &Arena, t: &Term, parent: u8, right: bool, out: &mut String) {
    let (prec, text) = match t {
        Term::Ref(e) => {
            let inner = lower_in(a, *e);
            return write_term(a, &inner, parent, right, out);
        }
        Term::Lit(n) => (if n.as_int().is_some() { POWER + 1 } else { PRODUCT }, n.to_string()),
        Term::Sym(s) => (POWER + 1, a.symbols[s.0 as usize].name.clone()),
        // A negated sum reads as the sum with its signs flipped: `1 - x`, not `-(x - 1)`.
        Term::Neg(x) if matches!(**x, Term::Ref(e) if matches!(a.node(e), Node::Add(..))) => {
            let Term::Ref(e) = **x else { unreachable!("matched above") };
            let Node::Add(c, terms) = a.node(e) else { unreachable!("matched above") };
            return write_term(a, &sum_term(*c, terms, true), parent, right, out);
        }
        // -(a*b) = (-a)*b, so a product needs no brackets after a minus sign.
        Term::Neg(x) => (UNARY, format!("-{}", sub(a, x, PRODUCT, false))),
        Term::Add(x, y) => (SUM, format!("{} + {}", sub(a, x, SUM, false), sub(a, y, SUM, false))),
        Term::Sub(x, y) => (SUM, format!("{} - {}", sub(a, x, SUM, false), sub(a, y, SUM, true))),
        Term::Mul(x, y) => (PRODUCT, format!("{}*{}", sub(a, x, PRODUCT, false), sub(a, y, PRODUCT, false))),
        Term::Div(x, y) => (PRODUCT, format!("{}/{}", sub(a, x, PRODUCT, false), sub(a, y, PRODUCT, true))),
        Term::Powi(x, n) => (POWER, format!("{}^{}", sub(a, x, POWER, false), int_exponent(*n))),
        Term::Sqrt(x) => (POWER, format!("{}^(1/2)", sub(a, x, POWER, false))),
        Term::Root(e) => (POWER, format!("{}^(1/2)", sub(a, &Term::Ref(*e), POWER, false))),
        Term::Inv(e) => (POWER, format!("{}^(-1)", sub(a, &Term::Ref(*e), POWER, false))),
        Term::InvRoot(e) => (POWER, format!("{}^(-1/2)", sub(a, &Term::Ref(*e), POWER, false))),
        Term::Partial(k) => (POWER + 1, format!("partial{k}")),
        Term::Powf(x, y) => (POWER, format!("{}^({})", sub(a, x, POWER, false), sub(a, y, 0, false))),
        Term::Call(f, x) => (POWER + 1, format!("{}({})", f.name(), sub(a, x, 0, false))),
        Term::Atan2(y, x) => (POWER + 1, format!("atan2({}, {})", sub(a, y, 0, false), sub(a, x, 0, false))),
    };
    // Right operands of - and / need brackets at equal precedence; powers are right-associative.
    let needs =
        prec < parent || (right && prec == parent && parent != POWER) || (parent == POWER && prec == POWER);
    if needs {
        out.push('(');
        out.push_str(&text);
        out.push(')');
    } else {
        out.push_str(&text);
    }
}

fn int_exponent(n: i32) -> String {
    if n < 0 {
        format!("({n})")
    } else {
        n.to_string()
    }
}

fn sub(a: &Arena, t: &Term, parent: u8, right: bool) -> String {
    let mut s = String::new();
    write_term(a, t, parent, right, &mut s);
    s
}

impl fmt::Display for Expr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = arena::with(|a| sub(a, &Term::Ref(*self), 0, false));
        f.write_str(&s)
    }
}
