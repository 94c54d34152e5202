//! The Rust emitter: an [`EquationSet`] becomes a self-contained Rust module implementing
//! `kane_runtime::Model`.
//!
//! Common subexpressions are the graph itself: within one generated function every node used more
//! than once becomes a `let`, numbered in graph order; single-use nodes are inlined. Code is built as
//! tokens with `quote!`, parsed by `syn` and formatted by `prettyplease`, so the output is always valid,
//! deterministic Rust.

use crate::arena::{self, Expr, Node};
use crate::description::{ModelDescription, Output as NamedOutput, Roles, Variable};
use crate::elimination::Elimination;
use crate::heading::ZeroHeading;
use crate::kanes_method::{EquationSet, ExprMatrix};
use crate::lower::{children, lower_for_code, reachable_in, Lowering, Term};
use crate::subs::Substitution;
use crate::upright::UprightLinear;
use crate::Symbol;
use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};
use std::cell::RefCell;
use std::collections::HashMap;

/// One input array of a generated function.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Arg {
    Q,
    U,
    A,
    Lam,
    R,
    P,
}

impl Arg {
    fn ident(self) -> Ident {
        format_ident!(
            "{}",
            match self {
                Arg::Q => "q",
                Arg::U => "u",
                Arg::A => "a",
                Arg::Lam => "lam",
                Arg::R => "r",
                Arg::P => "p",
            }
        )
    }
}

/// One output array: its name and contents (row-major).
struct Output {
    name: &'static str,
    values: Vec<Expr>,
}

/// A generated function.
struct Function {
    name: &'static str,
    doc: String,
    args: Vec<Arg>,
    outputs: Vec<Output>,
    /// A method of `kane_runtime::Model` (the elimination is not: `fixed_accelerations` calls it).
    in_trait: bool,
    /// Intermediate values bound to symbols, in order, before the outputs (the elimination's steps);
    /// such a function is emitted as written, without Horner factoring.
    lets: Vec<(Expr, Expr)>,
    /// The safety test of a fixed elimination, which the function returns.
    guard: Option<Guard>,
}

/// Whether the pivots of an elimination fixed at generation are safe (see `kane_runtime::fixed`).
struct Guard {
    /// Each constraint pivot with the structurally nonzero entries of the row of `B` it was taken
    /// from (the pivot itself left out).
    constraint: Vec<(Expr, Vec<Expr>)>,
    /// Each `D` of the reduced mass matrix's `L D L^T` with that matrix's diagonal entry.
    mass: Vec<(Expr, Expr)>,
    /// Values that must be negligible against the others, if any.
    negligible: Option<(Vec<Expr>, Vec<Expr>)>,
}

impl Guard {
    /// The guard of `pivots` (as [`Elimination::pivots`]) with `b`, `B` row-major, for their scale.
    fn new(pivots: &[Expr], rows: &[usize], b: &[Expr]) -> Guard {
        let nc = rows.len();
        let nu = b.len() / nc.max(1);
        let ni = (pivots.len() - nc) / 2;
        let constraint = rows
            .iter()
            .zip(pivots)
            .map(|(&row, &pivot)| {
                let entries = &b[row * nu..(row + 1) * nu];
                (pivot, entries.iter().copied().filter(|&e| !e.is_zero() && e != pivot).collect())
            })
            .collect();
        let mass = (0..ni).map(|k| (pivots[nc + k], pivots[nc + ni + k])).collect();
        Guard { constraint, mass, negligible: None }
    }

    fn exprs(&self) -> impl Iterator<Item = Expr> + '_ {
        let constraint =
            self.constraint.iter().flat_map(|(p, row)| std::iter::once(*p).chain(row.iter().copied()));
        let negligible = self.negligible.iter().flat_map(|(small, scale)| small.iter().chain(scale).copied());
        constraint.chain(self.mass.iter().flat_map(|&(d, m)| [d, m])).chain(negligible)
    }
}

fn flatten(m: &ExprMatrix) -> Vec<Expr> {
    m.iter().flatten().copied().collect()
}

/// Float literal through one helper, so every number is printed the same way.
fn float_lit(x: f64) -> TokenStream {
    let text = format!("{x:?}");
    let lit = syn::LitFloat::new(&text, Span::call_site());
    quote!(#lit)
}

/// Where each symbol comes from: argument array and index.
struct SymbolTable {
    slots: HashMap<Symbol, (Arg, usize)>,
    names: HashMap<Symbol, Ident>,
    /// Every name given so far (and the reserved ones).
    taken: Vec<String>,
}

/// Names of the generated functions' arguments and outputs, which symbol locals must not shadow.
const RESERVED: [&str; 31] = [
    "q", "u", "a", "lam", "r", "p", "qdot", "dq", "du", "dr", "m", "f", "b", "bias", "fh", "jac", "out",
    "k_q", "k_u", "r_q", "r_u", "r_r", "g_q", "c_q", "c_u", "acc", "pivots", "a_r", "b_r", "self", "_",
];

/// `x12`, `r3`, `i0`, `ir1` and `pr4` are the emitter's temporaries, shared roots, reciprocals and
/// partial products.
fn is_temporary(name: &str) -> bool {
    ["x", "r", "i", "ir", "pr"].iter().any(|prefix| {
        name.strip_prefix(prefix)
            .is_some_and(|digits| !digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit()))
    })
}

fn sanitize(name: &str) -> String {
    let mut s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) {
        s.insert(0, '_');
    }
    s.to_lowercase()
}

impl SymbolTable {
    fn new(eqs: &EquationSet, elimination: Option<&Elimination>) -> SymbolTable {
        let taken = RESERVED.iter().map(|s| s.to_string()).collect();
        let mut table = SymbolTable { slots: HashMap::new(), names: HashMap::new(), taken };
        table.add(&eqs.coordinates, Some(Arg::Q), "");
        table.add(&eqs.speeds, Some(Arg::U), "");
        table.add(&eqs.accelerations(), Some(Arg::A), "d");
        table.add(&eqs.multipliers(), Some(Arg::Lam), "");
        table.add(&eqs.inputs, Some(Arg::R), "");
        table.add(&eqs.parameters, Some(Arg::P), "");
        if let Some(e) = elimination {
            // `state_accelerations` binds these to their values: names, no argument slot.
            let steps: Vec<Expr> = e.lets.iter().map(|l| l.0).collect();
            table.add(&[&e.m[..], &e.f, &e.b, &e.bias, &steps].concat(), None, "");
        }
        table
    }

    /// Names for the symbols of `list`, the `i`-th the `i`-th entry of `arg` (`None` names a symbol
    /// bound inside a function: the elimination's numbers and steps).
    fn add(&mut self, list: &[Expr], arg: Option<Arg>, suffix: &str) {
        for (i, e) in list.iter().enumerate() {
            // The elimination's arrays hold zeros where the matrices are structurally zero, and
            // one symbol for both halves of the symmetric mass matrix.
            let Some(s) = e.as_symbol() else { continue };
            if self.names.contains_key(&s) {
                continue;
            }
            if let Some(arg) = arg {
                self.slots.insert(s, (arg, i));
            }
            let base = format!("{}{}", sanitize(&s.name().replace('\'', "")), suffix);
            // Never shadow an argument, an output or a temporary (`x3`, `r0`), nor another symbol.
            let mut name = base.clone();
            while self.taken.contains(&name) || is_temporary(&name) {
                name.push('_');
            }
            self.taken.push(name.clone());
            self.names.insert(s, format_ident!("{}", name));
        }
    }
}

/// Emit the body of one function: loads of the symbols it uses, `let`s for shared nodes, outputs.
fn emit_function(f: &Function, table: &SymbolTable) -> (TokenStream, usize) {
    let values: Vec<Expr> = f.outputs.iter().flat_map(|o| o.values.iter().copied()).collect();
    let mut roots: Vec<Expr> = if f.lets.is_empty() { crate::optimize::factor_sums(&values) } else { values };
    let mut next = roots.iter().copied();
    let outputs: Vec<Vec<Expr>> =
        f.outputs.iter().map(|o| next.by_ref().take(o.values.len()).collect()).collect();
    // A let's value is computed where its symbol is first needed (its nodes come before the symbol).
    let lets: HashMap<Symbol, Expr> =
        f.lets.iter().map(|&(s, v)| (s.as_symbol().expect("lets bind symbols"), v)).collect();
    roots.extend(f.lets.iter().map(|l| l.1));
    roots.extend(f.guard.iter().flat_map(Guard::exprs));
    arena::with(|a| {
        let order = reachable_in(a, &roots);
        let mut uses: HashMap<Expr, usize> = HashMap::new();
        let mut kids = Vec::new();
        for &e in &order {
            kids.clear();
            children(a.node(e), &mut kids);
            for &k in &kids {
                *uses.entry(k).or_insert(0) += 1;
            }
        }
        for &r in &roots {
            *uses.entry(r).or_insert(0) += 1;
        }
        // Bases of shared square roots and reciprocals are bound so their root and reciprocal can
        // follow them.
        let (mut root_bases, mut inv_bases, mut inv_root_bases) = (Vec::new(), Vec::new(), Vec::new());
        let plan = Lowering::of(a, &order);
        let partials = (0..plan.products.partials.len()).map(|k| plan.partial(a, k));
        for t in order.iter().map(|&e| lower_for_code(a, e, &plan)).chain(partials) {
            t.roots(&mut root_bases);
            t.inverses(&mut inv_bases, &mut inv_root_bases);
        }
        for v in [&mut root_bases, &mut inv_bases, &mut inv_root_bases] {
            v.sort();
            v.dedup();
        }
        for &b in root_bases.iter().chain(&inv_bases) {
            *uses.entry(b).or_insert(0) += 2;
        }
        let mut shared = Shared {
            plan,
            roots: HashMap::new(),
            inverses: HashMap::new(),
            inverse_roots: HashMap::new(),
            partials: RefCell::new(HashMap::new()),
            pending: RefCell::new(TokenStream::new()),
        };
        let bind_root =
            |e: Expr, code: &TokenStream, body: &mut TokenStream, ops: &mut usize, shared: &mut Shared| {
                if root_bases.binary_search(&e).is_ok() {
                    let name = format_ident!("r{}", shared.roots.len());
                    body.extend(quote!(let #name = #code.sqrt();));
                    shared.roots.insert(e, quote!(#name));
                    *ops += 1;
                    if inv_root_bases.binary_search(&e).is_ok() {
                        let inv = format_ident!("ir{}", shared.inverse_roots.len());
                        body.extend(quote!(let #inv = 1.0 / #name;));
                        shared.inverse_roots.insert(e, quote!(#inv));
                        *ops += 1;
                    }
                }
                if inv_bases.binary_search(&e).is_ok() {
                    let inv = format_ident!("i{}", shared.inverses.len());
                    body.extend(quote!(let #inv = 1.0 / #code;));
                    shared.inverses.insert(e, quote!(#inv));
                    *ops += 1;
                }
            };
        let mut ops = 0usize;
        let mut bound: HashMap<Expr, TokenStream> = HashMap::new();
        let mut body = TokenStream::new();
        // Symbol loads, in symbol order.
        let mut syms: Vec<Symbol> = order
            .iter()
            .filter_map(|&e| if let Node::Sym(s) = a.node(e) { Some(*s) } else { None })
            .filter(|s| !lets.contains_key(s))
            .collect();
        syms.sort();
        for s in syms {
            let (arg, i) = *table.slots.get(&s).unwrap_or_else(|| {
                panic!("symbol `{}` is not an argument of `{}`", a.symbols[s.0 as usize].name, f.name)
            });
            let name = &table.names[&s];
            let arr = arg.ident();
            body.extend(quote!(let #name = #arr[#i];));
            let e = a.symbols[s.0 as usize].expr;
            bound.insert(e, quote!(#name));
            bind_root(e, &quote!(#name), &mut body, &mut ops, &mut shared);
        }
        let mut temp = 0usize;
        for &e in &order {
            if let Node::Sym(s) = a.node(e) {
                if let Some(&value) = lets.get(s) {
                    let code = expr_tokens(a, value, &bound, &shared, &mut ops, 0);
                    let name = &table.names[s];
                    body.extend(shared.pending.take());
                    body.extend(quote!(let #name = #code;));
                    bound.insert(e, quote!(#name));
                    bind_root(e, &quote!(#name), &mut body, &mut ops, &mut shared);
                }
                continue;
            }
            if matches!(a.node(e), Node::Num(_)) {
                continue;
            }
            if uses.get(&e).copied().unwrap_or(0) > 1 {
                let term = lower_for_code(a, e, &shared.plan);
                ops += term.ops();
                let code = term_tokens(a, &term, &bound, &shared, &mut ops, 0);
                let name = format_ident!("x{}", temp);
                temp += 1;
                body.extend(shared.pending.take());
                body.extend(quote!(let #name = #code;));
                bound.insert(e, quote!(#name));
                bind_root(e, &quote!(#name), &mut body, &mut ops, &mut shared);
            }
        }
        for (out, values) in f.outputs.iter().zip(&outputs) {
            let arr = format_ident!("{}", out.name);
            for (i, &e) in values.iter().enumerate() {
                let code = expr_tokens(a, e, &bound, &shared, &mut ops, 0);
                body.extend(shared.pending.take());
                body.extend(quote!(#arr[#i] = #code;));
            }
        }
        if let Some(g) = &f.guard {
            let mut code = |e: Expr| {
                let t = expr_tokens(a, e, &bound, &shared, &mut ops, 0);
                body.extend(shared.pending.take());
                t
            };
            let mut checks = Vec::new();
            for (pivot, row) in &g.constraint {
                let pivot = code(*pivot);
                let row: Vec<TokenStream> = row.iter().map(|&e| code(e)).collect();
                checks.push(quote!(kane_runtime::fixed::constraint_pivot_is_safe(#pivot, [#(#row),*])));
            }
            let (d, diagonal): (Vec<TokenStream>, Vec<TokenStream>) =
                g.mass.iter().map(|&(d, m)| (code(d), code(m))).unzip();
            checks.push(quote!(kane_runtime::fixed::mass_pivots_are_safe([#(#d),*], [#(#diagonal),*])));
            if let Some((small, scale)) = &g.negligible {
                let small: Vec<TokenStream> = small.iter().map(|&e| code(e)).collect();
                let scale: Vec<TokenStream> = scale.iter().map(|&e| code(e)).collect();
                checks.push(quote!(kane_runtime::fixed::negligible([#(#small),*], [#(#scale),*])));
            }
            body.extend(quote!(kane_runtime::fixed::all([#(#checks),*])));
        }
        (body, ops)
    })
}

const SUM: u8 = 1;
const PRODUCT: u8 = 2;
const UNARY: u8 = 3;
const POSTFIX: u8 = 4;

/// The function's lowering plan and the names bound to its shared square roots, reciprocals (by base
/// node) and partial products (bound where first used: `pending` holds their `let`s until the
/// statement that uses them is written).
struct Shared {
    plan: Lowering,
    roots: HashMap<Expr, TokenStream>,
    inverses: HashMap<Expr, TokenStream>,
    inverse_roots: HashMap<Expr, TokenStream>,
    partials: RefCell<HashMap<usize, TokenStream>>,
    pending: RefCell<TokenStream>,
}

/// Tokens for a node reference: its binding if it has one, else its inlined lowering.
fn expr_tokens(
    a: &arena::Arena,
    e: Expr,
    bound: &HashMap<Expr, TokenStream>,
    shared: &Shared,
    ops: &mut usize,
    parent: u8,
) -> TokenStream {
    if let Some(t) = bound.get(&e) {
        return t.clone();
    }
    let term = lower_for_code(a, e, &shared.plan);
    *ops += term.ops();
    term_tokens(a, &term, bound, shared, ops, parent)
}

fn paren(t: TokenStream, prec: u8, parent: u8) -> TokenStream {
    if prec < parent {
        quote!((#t))
    } else {
        t
    }
}

fn term_tokens(
    a: &arena::Arena,
    t: &Term,
    bound: &HashMap<Expr, TokenStream>,
    shared: &Shared,
    ops: &mut usize,
    parent: u8,
) -> TokenStream {
    let sub = |x: &Term, p: u8, ops: &mut usize| term_tokens(a, x, bound, shared, ops, p);
    let bound_after_base = "shared roots and reciprocals are bound after their base";
    match t {
        Term::Ref(e) => expr_tokens(a, *e, bound, shared, ops, parent),
        Term::Root(e) => shared.roots.get(e).cloned().expect(bound_after_base),
        Term::Inv(e) => shared.inverses.get(e).cloned().expect(bound_after_base),
        Term::InvRoot(e) => shared.inverse_roots.get(e).cloned().expect(bound_after_base),
        Term::Partial(k) => {
            if let Some(name) = shared.partials.borrow().get(k) {
                return name.clone();
            }
            let term = shared.plan.partial(a, *k);
            *ops += term.ops();
            let code = term_tokens(a, &term, bound, shared, ops, 0);
            let name = format_ident!("pr{}", k);
            shared.pending.borrow_mut().extend(quote!(let #name = #code;));
            shared.partials.borrow_mut().insert(*k, quote!(#name));
            quote!(#name)
        }
        Term::Lit(n) => {
            let lit = float_lit(n.to_f64());
            if parent >= POSTFIX {
                quote!((#lit as f64))
            } else {
                lit
            }
        }
        Term::Sym(s) => {
            let e = a.symbols[s.0 as usize].expr;
            bound.get(&e).cloned().unwrap_or_else(|| panic!("unbound symbol"))
        }
        Term::Neg(x) => paren(
            {
                let x = sub(x, UNARY, ops);
                quote!(-#x)
            },
            UNARY,
            parent,
        ),
        Term::Add(x, y) => paren(
            {
                let (x, y) = (sub(x, SUM, ops), sub(y, SUM + 1, ops));
                quote!(#x + #y)
            },
            SUM,
            parent,
        ),
        Term::Sub(x, y) => paren(
            {
                let (x, y) = (sub(x, SUM, ops), sub(y, SUM + 1, ops));
                quote!(#x - #y)
            },
            SUM,
            parent,
        ),
        Term::Mul(x, y) => paren(
            {
                let (x, y) = (sub(x, PRODUCT, ops), sub(y, PRODUCT + 1, ops));
                quote!(#x * #y)
            },
            PRODUCT,
            parent,
        ),
        Term::Div(x, y) => paren(
            {
                let (x, y) = (sub(x, PRODUCT, ops), sub(y, PRODUCT + 1, ops));
                quote!(#x / #y)
            },
            PRODUCT,
            parent,
        ),
        Term::Powi(x, n) => {
            let x = sub(x, POSTFIX, ops);
            quote!(#x.powi(#n))
        }
        Term::Sqrt(x) => {
            let x = sub(x, POSTFIX, ops);
            quote!(#x.sqrt())
        }
        Term::Powf(x, y) => {
            let (x, y) = (sub(x, POSTFIX, ops), sub(y, 0, ops));
            quote!(#x.powf(#y))
        }
        Term::Call(func, x) => {
            let x = sub(x, POSTFIX, ops);
            let m = format_ident!("{}", func.name());
            quote!(#x.#m())
        }
        Term::Atan2(y, x) => {
            let (y, x) = (sub(y, POSTFIX, ops), sub(x, 0, ops));
            quote!(#y.atan2(#x))
        }
    }
}

fn functions(
    eqs: &EquationSet,
    roles: &Roles,
    outputs: &[NamedOutput],
    elimination: Option<&Elimination>,
    factored_state_terms: &[Expr],
    heading: Option<&ZeroHeading>,
) -> Vec<Function> {
    use Arg::*;
    let (kq, ku) = eqs.kinematics_jacobian();
    let (rq, ru, rr) = eqs.dynamics_jacobian();
    let (cq, cu) = eqs.acceleration_constraint_jacobian();
    let f = |name, doc: &str, args: Vec<Arg>, outputs: Vec<Output>| Function {
        name,
        doc: doc.to_string(),
        args,
        outputs,
        in_trait: true,
        lets: Vec::new(),
        guard: None,
    };
    let o = |name, values| Output { name, values };
    let mut functions = vec![
        f(
            "kinematics",
            "Kinematic differential equations `q' = k(q, u)`.",
            vec![Q, U, P],
            vec![o("qdot", eqs.kinematics.clone())],
        ),
        f(
            "kinematics_jacobian",
            "`dk/dq` and `dk/du` of the kinematic differential equations.",
            vec![Q, U, P],
            vec![o("dq", flatten(&kq)), o("du", flatten(&ku))],
        ),
        f(
            "mass_matrix",
            "Mass matrix `M(q)` over all speeds, row-major.",
            vec![Q, P],
            vec![o("m", flatten(&eqs.mass_matrix))],
        ),
        f(
            "forcing",
            "Forcing `F(q, u, r)` with `M u' = F`.",
            vec![Q, U, R, P],
            vec![o("f", eqs.forcing.clone())],
        ),
        f(
            "constraint_matrix",
            "Velocity constraint matrix `B(q)` with `B u = 0`, row-major.",
            vec![Q, P],
            vec![o("b", flatten(&eqs.constraint_matrix))],
        ),
        f(
            "constraint_bias",
            "Acceleration constraint bias `b(q, u)` with `B u' + b = 0`.",
            vec![Q, U, P],
            vec![o("bias", eqs.constraint_bias.clone())],
        ),
        f(
            "state_terms",
            "Everything one state derivative needs, sharing subexpressions: `M`, `F`, `B` and `b`.",
            vec![Q, U, R, P],
            vec![
                o("m", flatten(&eqs.mass_matrix)),
                o("f", eqs.forcing.clone()),
                o("b", flatten(&eqs.constraint_matrix)),
                o("bias", eqs.constraint_bias.clone()),
            ],
        ),
        f(
            "outputs",
            "The named outputs of `INFO.outputs` at a state.",
            vec![Q, U, P],
            vec![o("out", outputs.iter().map(|o| o.expr).collect())],
        ),
        f(
            "holonomic",
            "Holonomic constraint residuals `f_h(q)`.",
            vec![Q, P],
            vec![o("fh", eqs.holonomic.clone())],
        ),
        f(
            "holonomic_jacobian",
            "`df_h/dq`, row-major.",
            vec![Q, P],
            vec![o("jac", flatten(&eqs.holonomic_jacobian()))],
        ),
        f(
            "dynamics_jacobian",
            "Jacobians of `R = M(q) a - F(q, u, r) - B(q)^T lam` with respect to `q`, `u` and `r`.",
            vec![Q, U, A, Lam, R, P],
            vec![o("dq", flatten(&rq)), o("du", flatten(&ru)), o("dr", flatten(&rr))],
        ),
        f(
            "velocity_constraint_jacobian",
            "`d(B u)/dq`, row-major.",
            vec![Q, U, P],
            vec![o("dq", flatten(&eqs.velocity_constraint_jacobian()))],
        ),
        f(
            "acceleration_constraint_jacobian",
            "`d/dq` and `d/du` of `B(q) a + b(q, u)`.",
            vec![Q, U, A, P],
            vec![o("dq", flatten(&cq)), o("du", flatten(&cu))],
        ),
    ];
    // The same Jacobians at the upright motion, sharing their subexpressions.
    let mut at = Substitution::new(&crate::upright::upright_zeros(eqs, roles));
    let mut up = |values: Vec<Expr>| values.into_iter().map(|e| at.apply(e)).collect::<Vec<Expr>>();
    functions.push(Function {
        name: "upright_jacobians",
        doc: "The Jacobians a linearisation reads besides `holonomic_jacobian` (`kinematics_jacobian`, \
              `dynamics_jacobian`, `velocity_constraint_jacobian`, `acceleration_constraint_jacobian`) at \
              an upright motion: every independent coordinate zero, and every independent speed but the \
              forward speed and the nominal rates zero (see `ModelInfo::roles`). Elsewhere its values are \
              not the Jacobians."
            .to_string(),
        args: vec![Q, U, A, Lam, R, P],
        outputs: vec![
            o("k_q", up(flatten(&kq))),
            o("k_u", up(flatten(&ku))),
            o("r_q", up(flatten(&rq))),
            o("r_u", up(flatten(&ru))),
            o("r_r", up(flatten(&rr))),
            o("g_q", up(flatten(&eqs.velocity_constraint_jacobian()))),
            o("c_q", up(flatten(&cq))),
            o("c_u", up(flatten(&cu))),
        ],
        in_trait: false,
        lets: Vec::new(),
        guard: None,
    });
    if !eqs.holonomic.is_empty() {
        functions.push(Function {
            name: "upright_holonomic",
            doc: "`holonomic` and `holonomic_jacobian` in one call where every independent coordinate \
                  is zero (an upright configuration, solved by Newton's method on the dependent ones); \
                  elsewhere its values are not theirs."
                .to_string(),
            args: vec![Q, P],
            outputs: vec![
                o("fh", up(eqs.holonomic.clone())),
                o("jac", up(flatten(&eqs.holonomic_jacobian()))),
            ],
            in_trait: false,
            lets: Vec::new(),
            guard: None,
        });
    }
    if let Some(e) = elimination {
        // The elimination's symbols for the numbers of M, F, B and b bound to their (factored)
        // expressions: one function from the state to the accelerations, so those numbers stay in
        // registers and the two halves interleave. With the heading symmetry the values are at zero
        // heading over the turned ground-plane speeds, which are bound first.
        let symbols = [&e.m[..], &e.f, &e.b, &e.bias].concat();
        let mut lets: Vec<(Expr, Expr)> = heading.map_or(Vec::new(), |h| h.lets.clone());
        for (&symbol, &value) in symbols.iter().zip(factored_state_terms) {
            if symbol.as_symbol().is_some() && !lets.iter().any(|l| l.0 == symbol) {
                lets.push((symbol, value));
            }
        }
        lets.extend(e.lets.iter().copied());
        functions.push(Function {
            name: "state_accelerations",
            doc: "The constrained accelerations at a state by the elimination fixed at generation, and \
                  whether its pivots are safe (those of `B_d` against their rows of `B`, then the `D` \
                  of the reduced mass matrix against its diagonal): the accelerations are valid only \
                  when it returns `true`."
                .to_string()
                + if heading.is_some() {
                    " Evaluated at zero heading, the ground-plane accelerations turned back (see \
                     `kane::heading`)."
                } else {
                    ""
                },
            args: vec![Q, U, R, P],
            outputs: vec![o("acc", heading.map_or(e.acc.clone(), |h| h.turn_back(&e.acc)))],
            in_trait: false,
            lets,
            guard: Some(Guard::new(&e.pivots, &e.pivot_rows, &e.b)),
        });
    }
    functions
}

/// The generated reduced linear model at the upright motion (see [`crate::upright`]).
fn upright_function(l: &UprightLinear) -> Function {
    let o = |name, values: &Vec<Expr>| Output { name, values: values.clone() };
    Function {
        name: "upright_linear",
        doc: "The reduced linear model at an upright motion with zero inputs: `A` over the reduced \
              coordinates and their speeds and `B` against the reduced inputs (see `ModelInfo::roles`), \
              the derivative of the state derivative taken at generation, and whether the elimination's \
              pivots are safe there (as `state_accelerations`). `q` holds the solved dependent \
              coordinates, `u` the forward speed and nominal rates; the dependent speeds are computed."
            .to_string(),
        args: vec![Arg::Q, Arg::U, Arg::P],
        outputs: vec![o("a_r", &l.a), o("b_r", &l.b)],
        in_trait: false,
        lets: l.lets.clone(),
        guard: Some({
            let mut guard = Guard::new(&l.pivots, &l.pivot_rows, &l.constraint_matrix);
            guard.constraint.extend(l.holonomic_pivots.iter().cloned());
            if !l.coupling.is_empty() {
                guard.negligible = Some((l.coupling.clone(), l.a.clone()));
            }
            guard
        }),
    }
}

/// `eqs` with `M`, `F`, `B` and `b` replaced by `terms` (as [`state_term_values`] orders them).
fn with_state_terms(eqs: &EquationSet, terms: &[Expr]) -> EquationSet {
    let (nu, nc) = (eqs.speeds.len(), eqs.constraint_matrix.len());
    let (m, rest) = terms.split_at(nu * nu);
    let (f, rest) = rest.split_at(nu);
    let (b, bias) = rest.split_at(nc * nu);
    let rows = |flat: &[Expr]| flat.chunks(nu).map(<[Expr]>::to_vec).collect();
    EquationSet {
        mass_matrix: rows(m),
        forcing: f.to_vec(),
        constraint_matrix: rows(b),
        constraint_bias: bias.to_vec(),
        ..eqs.clone()
    }
}

/// `M`, `F`, `B` and `b` (row-major, in that order), as one state derivative needs them.
fn state_term_values(eqs: &EquationSet) -> Vec<Expr> {
    let mut values = flatten(&eqs.mass_matrix);
    values.extend(&eqs.forcing);
    values.extend(flatten(&eqs.constraint_matrix));
    values.extend(&eqs.constraint_bias);
    values
}

/// The size constant of an argument array.
fn arg_size(arg: Arg) -> TokenStream {
    match arg {
        Arg::Q => quote!(NQ),
        Arg::U | Arg::A => quote!(NU),
        Arg::Lam => quote!(NC),
        Arg::R => quote!(NR),
        Arg::P => quote!(NP),
    }
}

fn var_tokens(name: &str, doc: &str, unit: &str, component: &str, local: &str) -> TokenStream {
    quote!(Var { name: #name, doc: #doc, unit: #unit, component: #component, local: #local })
}

fn var_list(eqs_vars: &[Expr], docs: &HashMap<String, Variable>) -> TokenStream {
    let items = eqs_vars.iter().map(|e| {
        let name = crate::symbols::name_of(*e);
        match docs.get(&name) {
            Some(v) => var_tokens(&name, &v.doc, &v.unit, &v.component, &v.local),
            None => var_tokens(&name, "", "", "", &name),
        }
    });
    quote!(&[#(#items),*])
}

/// The Rust module name of a catalogue model: `gyro+lean` is `gyro_lean`.
pub fn module_name(model: &str) -> String {
    model.replace(['+', '-'], "_")
}

/// `ModelInfo::roles` as tokens: indices into the model's variable lists.
fn roles_tokens(model: &ModelDescription) -> TokenStream {
    let eqs = &model.equations;
    let index = |list: &[Expr], e: Expr| list.iter().position(|&x| x == e).expect("roles are validated");
    let coordinates = model.roles.coordinates.iter().map(|(role, q)| {
        let i = index(&eqs.coordinates, *q);
        quote!((#role, #i))
    });
    let forward = match model.roles.forward_speed {
        Some((u, p, c)) => {
            let (u, p, c) = (index(&eqs.speeds, u), index(&eqs.parameters, p), float_lit(c));
            quote!(Some(ForwardSpeed { speed: #u, parameter: #p, coefficient: #c }))
        }
        None => quote!(None),
    };
    let rates = model.roles.nominal_rates.iter().map(|&u| index(&eqs.speeds, u));
    let reduced_q = model.roles.reduced_coordinates.iter().map(|&q| index(&eqs.coordinates, q));
    let reduced_r = model.roles.reduced_inputs.iter().map(|&r| index(&eqs.inputs, r));
    let guesses = model.roles.guesses.iter().map(|&(q, x)| {
        let (i, x) = (index(&eqs.coordinates, q), float_lit(x));
        quote!((#i, #x))
    });
    quote!(Roles {
        coordinates: &[#(#coordinates),*],
        forward_speed: #forward,
        nominal_rates: &[#(#rates),*],
        reduced_coordinates: &[#(#reduced_q),*],
        reduced_inputs: &[#(#reduced_r),*],
        guesses: &[#(#guesses),*],
    })
}

/// Generate the Rust module for a model: deterministic text, formatted by `prettyplease`.
pub fn emit_model(model: &ModelDescription) -> String {
    let eqs = &model.equations;
    let docs: HashMap<String, Variable> =
        model.variables.iter().map(|v| (v.name.clone(), v.clone())).collect();
    // The accelerations at zero heading where the model has that symmetry (see `crate::heading`).
    let terms = state_term_values(eqs);
    let heading = crate::heading::zero_heading(eqs, &model.roles, &terms);
    // Factored before the elimination makes its symbols, so a function binding those symbols to
    // these values meets the values' nodes first (increasing id order is the emission order).
    let (factored_state_terms, elimination) = match &heading {
        Some(h) => {
            let factored = crate::optimize::factor_sums(&h.turned_terms);
            // The elimination reads the terms' sparsity and `B` (which has no speeds) only.
            (factored, crate::elimination::eliminate(&with_state_terms(eqs, &h.turned_terms)))
        }
        None => (crate::optimize::factor_sums(&terms), crate::elimination::eliminate(eqs)),
    };
    // The upright model is at zero heading, where the turned speeds are the speeds.
    let upright_terms = match &heading {
        Some(h) => h.unturned(&factored_state_terms),
        None => factored_state_terms.clone(),
    };
    let mut table = SymbolTable::new(eqs, elimination.as_ref());
    if let Some(h) = &heading {
        table.add(&h.lets.iter().map(|l| l.0).collect::<Vec<_>>(), None, "");
    }
    let (nq, nu, nr, np, nc, nh) = (
        eqs.coordinates.len(),
        eqs.speeds.len(),
        eqs.inputs.len(),
        eqs.parameters.len(),
        eqs.constraint_matrix.len(),
        eqs.holonomic.len(),
    );
    let mut items = TokenStream::new();
    let mut counts = Vec::new();
    let mut trait_methods = TokenStream::new();
    let mut emit = |f: &Function, table: &SymbolTable| {
        let (body, ops) = emit_function(f, table);
        counts.push((f.name, ops));
        let name = format_ident!("{}", f.name);
        let doc = format!(" {} {} operations.", f.doc, ops);
        let mut params = Vec::new();
        let mut call_args = Vec::new();
        let mut trait_params = Vec::new();
        let ret = if f.guard.is_some() { quote!(-> bool) } else { TokenStream::new() };
        for &arg in &f.args {
            let id = arg.ident();
            let size = arg_size(arg);
            params.push(quote!(#id: &[f64; #size]));
            trait_params.push(quote!(#id: &[f64]));
            call_args.push(
                quote!(#id.try_into().expect(concat!("`", stringify!(#id), "` has the model's length"))),
            );
        }
        for out in &f.outputs {
            let id = format_ident!("{}", out.name);
            let size = out.values.len();
            params.push(quote!(#id: &mut [f64; #size]));
            trait_params.push(quote!(#id: &mut [f64]));
            call_args.push(
                quote!(#id.try_into().expect(concat!("`", stringify!(#id), "` has the model's length"))),
            );
        }
        items.extend(quote! {
            #[doc = #doc]
            #[inline(never)]
            pub fn #name(#(#params),*) #ret { #body }
        });
        if f.in_trait {
            trait_methods.extend(quote! {
                fn #name(&self, #(#trait_params),*) { #name(#(#call_args),*) }
            });
        }
    };
    for f in functions(
        eqs,
        &model.roles,
        &model.outputs,
        elimination.as_ref(),
        &factored_state_terms,
        heading.as_ref(),
    ) {
        emit(&f, &table);
    }
    // Derived after the other functions are emitted, so their nodes (and so their text) do not move.
    let upright = elimination
        .as_ref()
        .and_then(|e| crate::upright::upright_linear(eqs, &model.roles, e, &upright_terms));
    if let Some(l) = &upright {
        table.add(&l.lets.iter().map(|l| l.0).collect::<Vec<_>>(), None, "");
        emit(&upright_function(l), &table);
    }
    let fixed = match &elimination {
        Some(_) => quote! {
            fn fixed_accelerations(
                &self,
                q: &[f64],
                u: &[f64],
                r: &[f64],
                p: &[f64],
                acc: &mut [f64],
            ) -> Option<bool> {
                Some(state_accelerations(q.try_into().ok()?, u.try_into().ok()?, r.try_into().ok()?, p.try_into().ok()?, acc.try_into().ok()?))
            }
        },
        None => TokenStream::new(),
    };
    let linear = match &upright {
        Some(l) => {
            let (na, nb) = (l.a.len(), l.b.len());
            quote! {
                fn upright_linear(&self, q: &[f64], u: &[f64], p: &[f64], a: &mut [f64], b: &mut [f64]) -> Option<bool> {
                    let (a_r, b_r): (&mut [f64; #na], &mut [f64; #nb]) = (a.try_into().ok()?, b.try_into().ok()?);
                    Some(upright_linear(q.try_into().ok()?, u.try_into().ok()?, p.try_into().ok()?, a_r, b_r))
                }
            }
        }
        None => TokenStream::new(),
    };
    let holonomic = if eqs.holonomic.is_empty() {
        TokenStream::new()
    } else {
        quote! {
            fn upright_holonomic(&self, q: &[f64], p: &[f64], fh: &mut [f64], jac: &mut [f64]) -> bool {
                let (Ok(q), Ok(p), Ok(fh), Ok(jac)) = (q.try_into(), p.try_into(), fh.try_into(), jac.try_into()) else {
                    return false;
                };
                upright_holonomic(q, p, fh, jac);
                true
            }
        }
    };
    let upright = quote! {
        fn upright_jacobians(
            &self,
            q: &[f64],
            u: &[f64],
            a: &[f64],
            lam: &[f64],
            r: &[f64],
            p: &[f64],
            out: kane_runtime::Jacobians<'_>,
        ) -> bool {
            let (Ok(k_q), Ok(k_u), Ok(r_q), Ok(r_u), Ok(r_r), Ok(g_q), Ok(c_q), Ok(c_u)) = (
                out.kq.try_into(), out.ku.try_into(), out.rq.try_into(), out.ru.try_into(),
                out.rr.try_into(), out.gq.try_into(), out.cq.try_into(), out.cu.try_into(),
            ) else {
                return false;
            };
            let (Ok(q), Ok(u), Ok(a), Ok(lam), Ok(r), Ok(p)) =
                (q.try_into(), u.try_into(), a.try_into(), lam.try_into(), r.try_into(), p.try_into())
            else {
                return false;
            };
            upright_jacobians(q, u, a, lam, r, p, k_q, k_u, r_q, r_u, r_r, g_q, c_q, c_u);
            true
        }
    };
    let count_items = counts.iter().map(|(n, c)| quote!((#n, #c)));
    let name = &model.name;
    let doc = &model.doc;
    let index_list = |idx: &[usize]| quote!(&[#(#idx),*]);
    let dep_q = index_list(&eqs.dependent_coordinates);
    let dep_u = index_list(&eqs.dependent_speeds);
    let output_vars = model.outputs.iter().map(|o| var_tokens(&o.name, &o.doc, &o.unit, "", &o.name));
    let components = &model.components;
    let roles = roles_tokens(model);
    let no = model.outputs.len();
    let (coords, speeds, inputs, params) = (
        var_list(&eqs.coordinates, &docs),
        var_list(&eqs.speeds, &docs),
        var_list(&eqs.inputs, &docs),
        var_list(&eqs.parameters, &docs),
    );
    let parameters = parameters_struct(eqs, &docs, &table);
    let struct_name = format_ident!("{}", camel(&module_name(&model.name)));
    let struct_doc = format!(" The `{}` model: {}", model.name, model.doc);
    let file = quote! {
        use kane_runtime::{ForwardSpeed, Model, ModelInfo, Roles, Var};

        /// Number of coordinates.
        pub const NQ: usize = #nq;
        /// Number of speeds.
        pub const NU: usize = #nu;
        /// Number of inputs.
        pub const NR: usize = #nr;
        /// Number of parameters.
        pub const NP: usize = #np;
        /// Number of velocity constraints.
        pub const NC: usize = #nc;

        /// Number of holonomic constraints.
        pub const NH: usize = #nh;
        /// Number of named outputs.
        pub const NO: usize = #no;

        /// Names, documentation and sizes of the model.
        pub static INFO: ModelInfo = ModelInfo {
            name: #name,
            doc: #doc,
            coordinates: #coords,
            speeds: #speeds,
            inputs: #inputs,
            parameters: #params,
            dependent_coordinates: #dep_q,
            dependent_speeds: #dep_u,
            outputs: &[#(#output_vars),*],
            operation_counts: &[#(#count_items),*],
            components: &[#(#components),*],
            roles: #roles,
        };

        #parameters

        #items

        #[doc = #struct_doc]
        #[derive(Clone, Copy, Debug, Default)]
        pub struct #struct_name;

        impl Model for #struct_name {
            fn info(&self) -> &'static ModelInfo { &INFO }
            #trait_methods
            #fixed
            #upright
            #holonomic
            #linear
        }
    };
    let parsed: syn::File = syn::parse2(file).expect("the emitter produces valid Rust");
    let header = format!(
        "// Generated by `cargo xtask generate` from `{}`: do not edit.\n//! {}\n#![allow(unused_variables, clippy::all)]\n\n",
        model.source, model.doc
    );
    header + &prettyplease::unparse(&parsed)
}

/// `Parameters`: the parameter vector as a struct with named, documented fields.
fn parameters_struct(
    eqs: &EquationSet,
    docs: &HashMap<String, Variable>,
    table: &SymbolTable,
) -> TokenStream {
    let fields: Vec<Ident> = eqs
        .parameters
        .iter()
        .map(|e| table.names[&e.as_symbol().expect("parameters are symbols")].clone())
        .collect();
    let names: Vec<String> = eqs.parameters.iter().map(|e| crate::symbols::name_of(*e)).collect();
    // Units in brackets (`[m]`) would read as intra-doc links: they are escaped.
    let field_docs: Vec<String> = names
        .iter()
        .map(|n| match docs.get(n) {
            Some(v) if v.unit.is_empty() => format!(" `{n}`: {}", v.doc),
            Some(v) => format!(" `{n}`: {} \\[{}\\]", v.doc, v.unit),
            None => format!(" `{n}`"),
        })
        .collect();
    let index: Vec<usize> = (0..fields.len()).collect();
    quote! {
        /// The model's parameters by name; `to_array` gives the vector every function takes.
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct Parameters {
            #( #[doc = #field_docs] pub #fields: f64, )*
        }

        impl Parameters {
            /// The parameter vector, in `INFO.parameters` order.
            pub fn to_array(&self) -> [f64; NP] { [#(self.#fields),*] }
            /// From a parameter vector in `INFO.parameters` order.
            pub fn from_array(p: &[f64; NP]) -> Parameters { Parameters { #(#fields: p[#index]),* } }
            /// A parameter by name.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name { #(#names => Some(self.#fields),)* _ => None }
            }
            /// Set a parameter by name; `false` if the model has no such parameter.
            pub fn set(&mut self, name: &str, value: f64) -> bool {
                match name { #(#names => self.#fields = value,)* _ => return false }
                true
            }
        }
    }
}

/// `generated/src/lib.rs`: a module per catalogue model and `CATALOGUE`, the list of them, so that
/// adding a model to `models::CATALOGUE` and running `cargo xtask generate` is all it takes. Each
/// item is `#[rustfmt::skip]`: `cargo fmt` leaves the emitted text as it is.
pub fn emit_catalogue(names: &[&str]) -> String {
    let modules = names.iter().map(|n| {
        let ident = format_ident!("{}", module_name(n));
        quote!(#[rustfmt::skip] pub mod #ident;)
    });
    let models = names.iter().map(|n| {
        let module = module_name(n);
        let (ident, model) = (format_ident!("{}", module), format_ident!("{}", camel(&module)));
        quote!(&#ident::#model)
    });
    let file = quote! {
        #(#modules)*

        /// Every generated model, in catalogue order.
        #[rustfmt::skip]
        pub static CATALOGUE: &[&dyn kane_runtime::Model] = &[#(#models),*];
    };
    let parsed: syn::File = syn::parse2(file).expect("the emitter produces valid Rust");
    "// Generated by `cargo xtask generate` from `models/src/lib.rs`: do not edit.\n//! The catalogue's models, each a module implementing `kane_runtime::Model`, and `CATALOGUE`.\n\n".to_string()
        + &prettyplease::unparse(&parsed)
}

fn camel(name: &str) -> String {
    name.split('_')
        .map(|w| {
            let mut c = w.chars();
            match c.next() {
                Some(f) => f.to_ascii_uppercase().to_string() + c.as_str(),
                None => String::new(),
            }
        })
        .collect()
}
