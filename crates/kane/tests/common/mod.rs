//! Numeric helpers for the mechanics tests: a deterministic PRNG, evaluation of expressions at a state,
//! a tiny dense linear solver and matrix rows for `approx`. Nothing here knows any mechanics.
#![allow(dead_code)]

use kane::{EquationSet, Expr, Interpreter, Symbol};
use std::collections::HashMap;

/// xorshift64: deterministic, seedable, good enough to pick test states.
pub struct Rng(u64);

impl Rng {
    /// A generator; the same seed always gives the same sequence.
    pub fn new(seed: u64) -> Rng {
        Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }
}

/// Evaluate `outputs` with symbol values given as `(symbol, value)` pairs.
pub fn eval(outputs: &[Expr], values: &[(Expr, f64)]) -> Vec<f64> {
    let map: HashMap<Symbol, f64> =
        values.iter().map(|&(e, x)| (e.as_symbol().expect("values are keyed by symbols"), x)).collect();
    Interpreter::new(outputs)
        .eval(|s| *map.get(&s).unwrap_or_else(|| panic!("no value given for symbol `{}`", s.name())))
}

/// Evaluate a matrix of expressions.
pub fn eval_matrix(m: &[Vec<Expr>], values: &[(Expr, f64)]) -> Vec<Vec<f64>> {
    let cols = m.first().map_or(0, |r| r.len());
    let flat: Vec<Expr> = m.iter().flatten().copied().collect();
    let v = eval(&flat, values);
    v.chunks(cols.max(1)).map(|c| c.to_vec()).take(m.len()).collect()
}

/// The equation set evaluated at one state.
#[derive(Debug)]
pub struct Numeric {
    pub mass_matrix: Vec<Vec<f64>>,
    pub forcing: Vec<f64>,
    pub constraint_matrix: Vec<Vec<f64>>,
    pub constraint_bias: Vec<f64>,
    pub holonomic: Vec<f64>,
    pub kinematics: Vec<f64>,
}

impl Numeric {
    pub fn new(eqs: &EquationSet, values: &[(Expr, f64)]) -> Numeric {
        Numeric {
            mass_matrix: eval_matrix(&eqs.mass_matrix, values),
            forcing: eval(&eqs.forcing, values),
            constraint_matrix: eval_matrix(&eqs.constraint_matrix, values),
            constraint_bias: eval(&eqs.constraint_bias, values),
            holonomic: eval(&eqs.holonomic, values),
            kinematics: eval(&eqs.kinematics, values),
        }
    }

    /// `B u`.
    pub fn constraint_residual(&self, u: &[f64]) -> Vec<f64> {
        self.constraint_matrix.iter().map(|row| row.iter().zip(u).map(|(b, u)| b * u).sum()).collect()
    }

    /// Accelerations and multipliers of the constrained system: the saddle-point system
    /// `[[M, -B^T], [B, 0]] [a; lam] = [F; -b]`.
    pub fn reduce(&self) -> (Vec<f64>, Vec<f64>) {
        let n = self.forcing.len();
        let nc = self.constraint_bias.len();
        let mut a = vec![vec![0.0; n + nc]; n + nc];
        let mut rhs = vec![0.0; n + nc];
        for r in 0..n {
            a[r][..n].copy_from_slice(&self.mass_matrix[r]);
            for j in 0..nc {
                a[r][n + j] = -self.constraint_matrix[j][r];
            }
            rhs[r] = self.forcing[r];
        }
        for j in 0..nc {
            a[n + j][..n].copy_from_slice(&self.constraint_matrix[j]);
            rhs[n + j] = -self.constraint_bias[j];
        }
        let x = solve(a, rhs);
        (x[..n].to_vec(), x[n..].to_vec())
    }
}

/// Solve `a x = b` by Gaussian elimination with partial pivoting (panics on a singular matrix).
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs())).unwrap();
        assert!(a[p][k].abs() > 1e-12, "singular matrix in the test solver");
        a.swap(k, p);
        b.swap(k, p);
        let pivot = a[k].clone();
        for i in k + 1..n {
            let f = a[i][k] / pivot[k];
            for (x, p) in a[i][k..].iter_mut().zip(&pivot[k..]) {
                *x -= f * p;
            }
            b[i] -= f * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x
}

/// A matrix's rows as slices, which `approx` compares element by element (and by shape).
pub fn rows(m: &[Vec<f64>]) -> Vec<&[f64]> {
    m.iter().map(Vec::as_slice).collect()
}
