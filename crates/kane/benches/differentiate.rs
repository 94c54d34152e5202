//! How long the engine takes to build a large product and take all its partial derivatives.
//!
//! The expression is a product of 200 distinct factors `sin(q_i + q_j)` over 20 dynamic symbols
//! (factor `k` pairs `i = k mod 20` with `j = (i + k div 20) mod 20`), the shape of the trigonometric
//! products a multibody model is made of. Each iteration runs in a fresh arena, so neither hash-consing
//! nor the derivative memo carries over from one iteration to the next.
//!
//! Run with `cargo bench -p kane --bench differentiate`.

use kane::{with_new_arena, Expr};

const SYMBOLS: usize = 20;
const FACTORS: usize = 200;

fn coordinates() -> Vec<Expr> {
    (0..SYMBOLS).map(|i| Expr::dynamic(&format!("q{i}"))).collect()
}

fn product(q: &[Expr]) -> Expr {
    Expr::product((0..FACTORS).map(|k| {
        let i = k % SYMBOLS;
        let j = (i + k / SYMBOLS) % SYMBOLS;
        (q[i] + q[j]).sin()
    }))
}

/// Baseline: build the product only. Returns the number of nodes created.
#[divan::bench]
fn build() -> usize {
    with_new_arena(|| {
        let q = coordinates();
        divan::black_box(product(&q));
        kane::arena_len()
    })
}

/// Build the product and differentiate it with respect to each of the 20 symbols.
#[divan::bench]
fn build_and_differentiate() -> usize {
    with_new_arena(|| {
        let q = coordinates();
        let p = product(&q);
        let gradient: Vec<Expr> = q.iter().map(|&x| p.diff(x)).collect();
        divan::black_box(gradient);
        kane::arena_len()
    })
}

fn main() {
    divan::main();
}
