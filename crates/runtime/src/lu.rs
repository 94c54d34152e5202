//! Small dense LU factorisation with partial pivoting, in place and allocation-free.
//!
//! The hot path factors the same few small matrices (`J_d`, `B_d`, the saddle-point matrix) at every
//! state derivative. nalgebra's `LU` takes ownership of its matrix and allocates its permutation on each
//! call, and calls a matrix singular only when a pivot is exactly zero; this one keeps its buffers
//! between calls and judges each pivot against a per-row reference magnitude (`scale`), so a block of a
//! larger matrix (the dependent columns of `B`) can be judged against the whole row.

use nalgebra::DMatrix;

/// Pivots below this many `n * epsilon` (after row scaling) count as zero.
pub(crate) const PIVOT_TOLERANCE: f64 = 100.0 * f64::EPSILON;

/// A reusable `n x n` LU factorisation, row-major.
#[derive(Clone, Debug)]
pub(crate) struct Lu {
    n: usize,
    /// The matrix to factor (row-major), overwritten by its factors.
    pub(crate) a: Vec<f64>,
    /// Reference magnitude of each row; rows are divided by it before factoring.
    pub(crate) scale: Vec<f64>,
    perm: Vec<usize>,
    /// `1 / scale` and the reciprocal pivots, from [`Lu::factor`]: the solves multiply, as a
    /// division takes several multiplications' time on the small solves' critical paths.
    inverse_scale: Vec<f64>,
    inverse_pivot: Vec<f64>,
}

impl Lu {
    /// Buffers for an `n x n` matrix.
    pub(crate) fn new(n: usize) -> Self {
        Lu {
            n,
            a: vec![0.0; n * n],
            scale: vec![1.0; n],
            perm: vec![0; n],
            inverse_scale: vec![1.0; n],
            inverse_pivot: vec![1.0; n],
        }
    }

    /// Uses each row's own largest magnitude as its reference.
    pub(crate) fn scale_by_rows(&mut self) {
        let n = self.n;
        for (i, s) in self.scale.iter_mut().enumerate() {
            *s = self.a[i * n..(i + 1) * n].iter().fold(0.0, |m, v| f64::max(m, v.abs()));
        }
    }

    /// Factors `a` in place; `Err(k)` if pivot `k` is negligible (the matrix is singular).
    pub(crate) fn factor(&mut self) -> Result<(), usize> {
        let n = self.n;
        let tol = PIVOT_TOLERANCE * n as f64;
        for i in 0..n {
            let s = self.scale[i];
            if !(s > 0.0 && s.is_finite()) {
                return Err(i);
            }
            let inverse = 1.0 / s;
            self.inverse_scale[i] = inverse;
            for v in &mut self.a[i * n..(i + 1) * n] {
                *v *= inverse;
            }
        }
        let a = &mut self.a;
        for k in 0..n {
            let mut p = k;
            let mut best = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if best.is_nan() || best <= tol {
                return Err(k);
            }
            self.perm[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
            }
            let inverse = 1.0 / a[k * n + k];
            self.inverse_pivot[k] = inverse;
            for i in k + 1..n {
                let l = a[i * n + k] * inverse;
                a[i * n + k] = l;
                if l != 0.0 {
                    for j in k + 1..n {
                        a[i * n + j] -= l * a[k * n + j];
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves `A x = b` in place with the factors from [`Lu::factor`].
    pub(crate) fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for (bi, s) in b.iter_mut().zip(&self.inverse_scale) {
            *bi *= s;
        }
        for k in 0..n {
            b.swap(k, self.perm[k]);
        }
        for i in 1..n {
            let mut s = b[i];
            for j in 0..i {
                s -= a[i * n + j] * b[j];
            }
            b[i] = s;
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s -= a[i * n + j] * b[j];
            }
            b[i] = s * self.inverse_pivot[i];
        }
    }

    /// Solves `A X = B` in place for the `n x m` row-major `b`: each column as [`Lu::solve`] solves
    /// it (the same operations in the same order), the rows updated whole.
    pub(crate) fn solve_rows(&self, b: &mut [f64], m: usize) {
        let n = self.n;
        let a = &self.a;
        for (row, s) in b.chunks_mut(m.max(1)).zip(&self.inverse_scale) {
            for v in row {
                *v *= s;
            }
        }
        for k in 0..n {
            let p = self.perm[k];
            if p != k {
                let (top, bottom) = b.split_at_mut(p * m);
                top[k * m..(k + 1) * m].swap_with_slice(&mut bottom[..m]);
            }
        }
        for i in 1..n {
            let (done, rest) = b.split_at_mut(i * m);
            let row = &mut rest[..m];
            for j in 0..i {
                let l = a[i * n + j];
                for (x, y) in row.iter_mut().zip(&done[j * m..(j + 1) * m]) {
                    *x -= l * y;
                }
            }
        }
        for i in (0..n).rev() {
            let (head, tail) = b.split_at_mut((i + 1) * m);
            let row = &mut head[i * m..];
            for j in i + 1..n {
                let u = a[i * n + j];
                for (x, y) in row.iter_mut().zip(&tail[(j - i - 1) * m..(j - i) * m]) {
                    *x -= u * y;
                }
            }
            let inverse = self.inverse_pivot[i];
            for x in row {
                *x *= inverse;
            }
        }
    }

    /// Solves `A^T x = b` in place with the factors from [`Lu::factor`]: with the rows scaled by `S`,
    /// `P S^-1 A = L U`, so `A^T = U^T L^T P S` and `x = S^-1 P^T (L^T)^-1 (U^T)^-1 b`.
    pub(crate) fn solve_transposed(&self, b: &mut [f64]) {
        let n = self.n;
        let a = &self.a;
        for i in 0..n {
            let mut s = b[i];
            for j in 0..i {
                s -= a[j * n + i] * b[j];
            }
            b[i] = s * self.inverse_pivot[i];
        }
        for i in (0..n).rev() {
            let mut s = b[i];
            for j in i + 1..n {
                s -= a[j * n + i] * b[j];
            }
            b[i] = s;
        }
        for k in (0..n).rev() {
            b.swap(k, self.perm[k]);
        }
        for (bi, s) in b.iter_mut().zip(&self.inverse_scale) {
            *bi *= s;
        }
    }

    /// Solves `A X = B` in place, column by column.
    pub(crate) fn solve_columns(&self, rhs: &mut DMatrix<f64>) {
        for mut col in rhs.column_iter_mut() {
            self.solve(col.as_mut_slice());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(a: &[f64], b: &[f64], expected: Result<&[f64], usize>) {
        let n = b.len();
        let mut lu = Lu::new(n);
        lu.a.copy_from_slice(a);
        lu.scale_by_rows();
        match (lu.factor(), expected) {
            (Ok(()), Ok(x)) => {
                let mut y = b.to_vec();
                lu.solve(&mut y);
                for (yi, xi) in y.iter().zip(x) {
                    assert!((yi - xi).abs() <= 1e-14 * (1.0 + xi.abs()), "{y:?} != {x:?}");
                }
            }
            (Err(k), Err(e)) => assert_eq!(k, e),
            (got, want) => panic!("factor gave {got:?}, expected {want:?}"),
        }
    }

    #[test]
    fn solves_with_pivoting() {
        check(&[0.0, 1.0, 1.0, 0.0], &[2.0, 3.0], Ok(&[3.0, 2.0]));
        check(
            &[4.0, -2.0, 1.0, -2.0, 4.0, -2.0, 1.0, -2.0, 4.0],
            &[11.0, -16.0, 17.0],
            Ok(&[1.0, -2.0, 3.0]),
        );
        check(&[1e-20, 1.0, 1.0, 1.0], &[1.0, 2.0], Ok(&[1.0 / (1.0 - 1e-20), 1.0 - 1e-20 / (1.0 - 1e-20)]));
    }

    #[test]
    fn solves_the_transposed_system_with_the_same_factors() {
        let a = [0.0, 2.0, 1.0, 3.0, -1.0, 4.0, 1.0, 5.0, -2.0];
        let mut lu = Lu::new(3);
        lu.a.copy_from_slice(&a);
        lu.scale.copy_from_slice(&[2.0, 4.0, 5.0]);
        lu.factor().unwrap();
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3).map(|i| (0..3).map(|j| a[j * 3 + i] * x[j]).sum()).collect();
        lu.solve_transposed(&mut b);
        for (bi, xi) in b.iter().zip(x) {
            assert!((bi - xi).abs() < 1e-14, "{b:?} != {x:?}");
        }
    }

    #[test]
    fn solving_rows_is_solving_each_column() {
        let a = [0.0, 2.0, 1.0, 3.0, -1.0, 4.0, 1.0, 5.0, -2.0];
        let mut lu = Lu::new(3);
        lu.a.copy_from_slice(&a);
        lu.scale_by_rows();
        lu.factor().unwrap();
        let b: Vec<f64> = (0..6).map(|k| (k as f64 * 0.7).sin()).collect();
        let mut rows = b.clone();
        lu.solve_rows(&mut rows, 2);
        for col in 0..2 {
            let mut x = vec![b[col], b[2 + col], b[4 + col]];
            lu.solve(&mut x);
            assert_eq!(x, [rows[col], rows[2 + col], rows[4 + col]]);
        }
    }

    #[test]
    fn reports_singular_pivot() {
        check(&[1.0, 2.0, 2.0, 4.0], &[1.0, 1.0], Err(1));
        check(&[0.0, 0.0, 0.0, 1.0], &[1.0, 1.0], Err(0));
        check(&[f64::NAN, 0.0, 0.0, 1.0], &[1.0, 1.0], Err(0));
    }

    #[test]
    fn external_scale_judges_a_block_against_its_row() {
        let mut lu = Lu::new(1);
        lu.a[0] = 1e-15;
        lu.scale[0] = 1.0;
        assert_eq!(lu.factor(), Err(0));
        lu.a[0] = 1e-15;
        lu.scale[0] = 1e-15;
        assert_eq!(lu.factor(), Ok(()));
    }
}
