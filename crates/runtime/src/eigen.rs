//! Eigenvalues and eigenvectors of a real state matrix (following modes across a sweep is
//! `tracking`'s job).
//!
//! Eigenvalues come from Francis' double-shift QR iteration on the balanced matrix's Hessenberg
//! form (`hqr`; nalgebra's real Schur decomposition where it does not converge) and are sorted by real part, then
//! imaginary part, so the same matrix always gives the same order. Each eigenvector comes from inverse
//! iteration on the complex matrix `A - lambda I` (its smallest right singular vector where that fails),
//! unit-normalised with its phase fixed so a reference component is real and positive (so eigenvectors
//! of a sweep can be compared and plotted).

use nalgebra::{Complex, Const, DMatrix, DVector, Dim, Dyn};

use crate::hqr::{hessenberg, hessenberg_eigenvalues, quartic_shifts, MAX_N, QUARTIC};
use crate::RuntimeError;

/// Iteration budget per matrix dimension for the Schur and SVD iterations.
const ITERATIONS_PER_DIM: usize = 1000;

/// Which component of an eigenvector is made real and positive.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Phase {
    /// The component of largest magnitude (the first of them on a tie).
    #[default]
    Largest,
    /// The component with this index (left as is if it is zero).
    Component(usize),
}

/// Eigenvalues and their eigenvectors (`vectors[i]` belongs to `values[i]`).
#[derive(Clone, Debug, PartialEq)]
pub struct Eigensystem {
    /// Eigenvalues, sorted by real part then imaginary part.
    pub values: Vec<Complex<f64>>,
    /// Unit eigenvectors, phase fixed by [`Phase`].
    pub vectors: Vec<DVector<Complex<f64>>>,
}

/// Eigenvalues of a real square matrix, sorted by real part then imaginary part.
pub fn eigenvalues(a: &DMatrix<f64>) -> Result<Vec<Complex<f64>>, RuntimeError> {
    let mut values = Vec::new();
    EigenvalueSolver::new().eigenvalues(a, &mut values)?;
    Ok(values)
}

/// Eigenvalues of a sequence of nearby matrices (the steps of a sweep), each solve warm-started
/// from the previous one: its balancing is the first scaling and its eigenvalues the first shifts
/// of the QR iteration, so fewer iterations are needed (a 4 x 4 takes its characteristic
/// polynomial's roots as first shifts instead, nearer still). Each result is the matrix's eigenvalues as
/// [`eigenvalues`] gives them, to rounding, sorted alike.
#[derive(Clone, Debug, Default)]
pub struct EigenvalueSolver {
    /// The previous matrix's balancing scale (powers of two).
    scale: Vec<f64>,
    h: Vec<f64>,
    /// The previous matrix's eigenvalues (empty before the first solve and after a failure).
    previous: Vec<Complex<f64>>,
    /// The eigenvalues before those (empty if none).
    before: Vec<Complex<f64>>,
    /// The shifts to start from: the previous eigenvalues, extrapolated linearly where two
    /// previous matrices' are known (for a 4 x 4, the roots of its characteristic polynomial).
    hints: Vec<Complex<f64>>,
}

impl EigenvalueSolver {
    /// A solver with nothing to start from yet.
    pub fn new() -> EigenvalueSolver {
        EigenvalueSolver::default()
    }

    /// Forget the previous matrices: the next solve starts cold, as a new solver's does.
    pub fn reset(&mut self) {
        self.previous.clear();
        self.before.clear();
    }

    /// The eigenvalues of `a`, sorted as by [`eigenvalues`], into `out`.
    pub fn eigenvalues(&mut self, a: &DMatrix<f64>, out: &mut Vec<Complex<f64>>) -> Result<(), RuntimeError> {
        check_square(a)?;
        let n = a.nrows();
        if !(self.scale.len() == n && self.previous.len() == n) {
            self.scale.clear();
            self.scale.resize(n, 1.0);
            self.previous.clear();
            self.before.clear();
        }
        out.clear();
        out.resize(n, Complex::new(0.0, 0.0));
        // The eigenvalues of A^T are A's: the column-major entries are taken as a row-major matrix.
        self.h.clear();
        self.h.extend_from_slice(a.as_slice());
        // The bicycles' sizes (4 x 4, a leaning rider's 6 x 6, the flexible rider's 10 x 10) get their
        // own copies of the kernels, compiled for that size (loops unrolled, no index checks).
        let fast = match n {
            4 => self.small_eigenvalues(Const::<4>, a.as_slice(), out),
            6 => self.small_eigenvalues(Const::<6>, a.as_slice(), out),
            10 => self.small_eigenvalues(Const::<10>, a.as_slice(), out),
            _ => self.small_eigenvalues(Dyn(n), a.as_slice(), out),
        };
        std::mem::swap(&mut self.before, &mut self.previous);
        self.previous.clear();
        if !fast {
            let mut balanced = a.clone();
            balance(balanced.as_mut_slice(), Dyn(n), &mut vec![1.0; n]);
            let schur = nalgebra::Schur::try_new(balanced, f64::EPSILON, ITERATIONS_PER_DIM * n)
                .ok_or(RuntimeError::EigenNotConverged(n))?;
            out.clear();
            out.extend(schur.complex_eigenvalues().iter().copied());
        }
        out.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        self.previous.extend_from_slice(out);
        Ok(())
    }

    /// Balancing (from the previous scale, afresh if that overflows), Hessenberg reduction and QR of
    /// the row-major `h` (a copy of `a`, `n x n` for `n = dim.value()`) into `out`; `false` where the
    /// caller's general Schur must decide (too large, or no convergence). A `Const` dimension compiles
    /// it for that size; inlined so the slices' lengths are known to the kernels too.
    #[inline(always)]
    fn small_eigenvalues<D: Dim>(&mut self, dim: D, a: &[f64], out: &mut [Complex<f64>]) -> bool {
        let n = dim.value();
        let (h, a, out, scale) = (&mut self.h[..n * n], &a[..n * n], &mut out[..n], &mut self.scale[..n]);
        if !balance(h, dim, scale) {
            // The previous scaling overflows on this matrix: balance it afresh.
            h.copy_from_slice(a);
            scale.fill(1.0);
            balance(h, dim, scale);
        }
        n <= MAX_N && {
            hessenberg(h, dim);
            first_shifts(h, dim, &self.previous, &self.before, &mut self.hints);
            hessenberg_eigenvalues(h, dim, out, &self.hints)
        }
    }
}

/// The first shifts of the QR iteration on the upper Hessenberg `h`, into `hints`: the previous
/// eigenvalues, extrapolated linearly where the two before are known; for a 4 x 4, the roots of its
/// characteristic polynomial.
#[inline(always)]
fn first_shifts<D: Dim>(
    h: &[f64],
    dim: D,
    previous: &[Complex<f64>],
    before: &[Complex<f64>],
    hints: &mut Vec<Complex<f64>>,
) {
    hints.clear();
    if dim.value() == QUARTIC {
        // A bicycle's 4 x 4: its characteristic polynomial's roots are near-exact first shifts,
        // better than a sweep's extrapolated eigenvalues (a cold solve takes 3 QR iterations instead
        // of 6; the Whipple 1,000-speed sweep 1,642 instead of 3,007).
        quartic_shifts(h, hints);
    } else if before.len() == dim.value() {
        hints.extend(previous.iter().zip(before).map(|(p, b)| p * 2.0 - b));
    } else {
        hints.extend_from_slice(previous);
    }
}

/// Eigenvalues (sorted as by [`eigenvalues`]) and unit eigenvectors with the phase fixed by `phase`.
pub fn eigensystem(a: &DMatrix<f64>, phase: Phase) -> Result<Eigensystem, RuntimeError> {
    let values = eigenvalues(a)?;
    let vectors = eigenvectors(a, &values, phase)?;
    Ok(Eigensystem { values, vectors })
}

/// Unit eigenvectors of `a` for its eigenvalues `values` (as [`eigenvalues`] or an
/// [`EigenvalueSolver`] gave them, in their order), the phase fixed by `phase`.
pub fn eigenvectors(
    a: &DMatrix<f64>,
    values: &[Complex<f64>],
    phase: Phase,
) -> Result<Vec<DVector<Complex<f64>>>, RuntimeError> {
    check_square(a)?;
    let n = a.nrows();
    if let Phase::Component(k) = phase {
        if k >= n {
            return Err(RuntimeError::InvalidArgument(format!(
                "phase reference component {k} is out of range for a {n}x{n} matrix"
            )));
        }
    }
    let ac = a.map(|v| Complex::new(v, 0.0));
    let mut vectors: Vec<DVector<Complex<f64>>> = Vec::with_capacity(n);
    for (i, &lambda) in values.iter().enumerate() {
        // A real matrix's eigenvector for the conjugate of an eigenvalue is the conjugate vector:
        // one solve serves both of a complex pair.
        let pair = (lambda.im != 0.0).then(|| values[..i].iter().position(|z| *z == lambda.conj())).flatten();
        if let Some(j) = pair {
            let mut v = vectors[j].map(|z| z.conj());
            normalise(&mut v, phase);
            vectors.push(v);
            continue;
        }
        let mut v = null_vector(&ac, lambda)?;
        normalise(&mut v, phase);
        vectors.push(v);
    }
    Ok(vectors)
}

/// A vector `v` with `(a - lambda I) v = 0` for an eigenvalue `lambda` of `a`, by inverse iteration:
/// two solves with `a - (lambda + d) I`, `d` a rounding-sized shift so the factorisation never meets
/// an exact zero pivot; each solve multiplies the error by `d / gap` to the nearest other eigenvalue.
/// Falls back to the SVD's smallest right singular vector if the solve fails.
fn null_vector(
    a: &DMatrix<Complex<f64>>,
    lambda: Complex<f64>,
) -> Result<DVector<Complex<f64>>, RuntimeError> {
    let n = a.nrows();
    let scale = a.iter().fold(lambda.norm(), |m, z| m.max(z.norm())).max(f64::MIN_POSITIVE);
    let shift = lambda + Complex::new(1e-14 * scale, 0.0);
    let lu = (a - DMatrix::from_diagonal_element(n, n, shift)).lu();
    // A start with every component nonzero and no symmetry a bicycle's vectors share.
    let mut v = DVector::from_fn(n, |i, _| Complex::new(1.0 + 0.1 * i as f64, 0.0));
    for _ in 0..2 {
        let solved = lu.solve(&v).filter(|x| x.iter().all(|z| z.re.is_finite() && z.im.is_finite()));
        let Some(x) = solved else { return smallest_singular_vector(a, lambda) };
        let norm = x.norm();
        if !(norm > 0.0 && norm.is_finite()) {
            return smallest_singular_vector(a, lambda);
        }
        v = x / Complex::new(norm, 0.0);
    }
    Ok(v)
}

/// The right singular vector of `a - lambda I` for its smallest singular value.
fn smallest_singular_vector(
    a: &DMatrix<Complex<f64>>,
    lambda: Complex<f64>,
) -> Result<DVector<Complex<f64>>, RuntimeError> {
    let n = a.nrows();
    let shifted = a - DMatrix::from_diagonal_element(n, n, lambda);
    let svd = nalgebra::SVD::try_new_unordered(shifted, false, true, f64::EPSILON, ITERATIONS_PER_DIM * n)
        .ok_or(RuntimeError::EigenNotConverged(n))?;
    let smallest = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|x, y| x.1.total_cmp(y.1))
        .map(|(i, _)| i)
        .expect("a non-empty matrix has singular values");
    let v_t = svd.v_t.as_ref().expect("right singular vectors were requested");
    Ok(v_t.row(smallest).transpose().map(|z| z.conj()))
}

/// Scales `v` to unit length and rotates it so the reference component is real and positive.
fn normalise(v: &mut DVector<Complex<f64>>, phase: Phase) {
    let norm = v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
    let k = match phase {
        Phase::Component(k) => k,
        Phase::Largest => {
            let mut best = 0;
            for (i, z) in v.iter().enumerate() {
                if z.norm() > v[best].norm() {
                    best = i;
                }
            }
            best
        }
    };
    let reference = v[k];
    let rotation =
        if reference.norm() > 0.0 { reference.conj() / reference.norm() } else { Complex::new(1.0, 0.0) };
    for z in v.iter_mut() {
        *z = *z * rotation / norm;
    }
    // The reference component is now real by construction; remove its round-off imaginary part.
    v[k].im = 0.0;
}

/// `D^-1 A D` for the diagonal `D` of powers of two that makes each row and column of comparable
/// size (Parlett and Reinsch's balancing, as LAPACK's `gebal` does before its QR iteration). The
/// eigenvalues are the same (powers of two scale exactly); their rounding error, about
/// `eps ||A||`, shrinks for badly scaled matrices: a rider's very stiff spring (`k9 = 1e12`) puts
/// `k/m ~ 5e11` beside entries of order one, and unbalanced the real part of its mode (0.1479 at
/// 1 m/s) had only four correct digits.
///
/// `b` is `n x n` (`n = dim.value()`), balanced in place; either storage order (balancing the transpose is balancing).
/// `scale` holds `D`'s diagonal: it starts as a previous matrix's (all ones for none), applied first
/// so a nearby matrix needs about one pass; `false` if applying it overflowed (`b` is then spoilt).
#[inline(always)]
fn balance<D: Dim>(b: &mut [f64], dim: D, scale: &mut [f64]) -> bool {
    let n = dim.value();
    if scale.iter().any(|&d| d != 1.0) {
        for i in 0..n {
            let inverse = 1.0 / scale[i];
            for k in 0..n {
                b[i * n + k] *= inverse * scale[k];
            }
        }
        if b.iter().any(|x| !x.is_finite()) {
            return false;
        }
    }
    let mut converged = false;
    while !converged {
        converged = true;
        for i in 0..n {
            let column: f64 = (0..n).filter(|&k| k != i).map(|k| b[k * n + i].abs()).sum();
            let row: f64 = (0..n).filter(|&k| k != i).map(|k| b[i * n + k].abs()).sum();
            if column == 0.0 || row == 0.0 {
                continue;
            }
            let (mut c, mut r, mut f) = (column, row, 1.0);
            let sum = c + r;
            // Powers of two, multiplied (exact, and a multiplication is quicker than a division).
            while c < r * 0.5 {
                c *= 2.0;
                r *= 0.5;
                f *= 2.0;
            }
            while c >= r * 2.0 {
                c *= 0.5;
                r *= 2.0;
                f *= 0.5;
            }
            // Scale only when it reduces the row plus column norm by a clear margin.
            if c + r < 0.95 * sum {
                converged = false;
                scale[i] *= f;
                let g = 1.0 / f;
                for k in 0..n {
                    b[i * n + k] *= g;
                    b[k * n + i] *= f;
                }
            }
        }
    }
    true
}

/// Fails unless `a` is square and finite.
fn check_square(a: &DMatrix<f64>) -> Result<(), RuntimeError> {
    if !a.is_square() {
        return Err(RuntimeError::InvalidArgument(format!(
            "eigenvalues need a square matrix, not {}x{}",
            a.nrows(),
            a.ncols()
        )));
    }
    // One pass without a branch per entry.
    if !a.as_slice().iter().fold(true, |ok, v| ok & v.is_finite()) {
        return Err(RuntimeError::InvalidArgument("the matrix has a non-finite entry".to_string()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    fn check_values(rows: usize, a: &[f64], expected: &[Complex<f64>]) {
        let values = eigenvalues(&DMatrix::from_row_slice(rows, rows, a)).unwrap();
        assert_eq!(values.len(), expected.len());
        for (v, e) in values.iter().zip(expected) {
            assert!((v - e).norm() < 1e-12, "{values:?} != {expected:?}");
        }
    }

    #[test]
    fn eigenvalues_are_sorted_by_real_then_imaginary_part() {
        check_values(2, &[0.0, 1.0, -4.0, 0.0], &[c(0.0, -2.0), c(0.0, 2.0)]);
        check_values(
            3,
            &[3.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 2.0],
            &[c(-1.0, 0.0), c(2.0, 0.0), c(3.0, 0.0)],
        );
        // Rotation-scaling block [[1, -2], [2, 1]] (1 +/- 2i) plus a real eigenvalue -3.
        check_values(
            3,
            &[1.0, -2.0, 0.0, 2.0, 1.0, 0.0, 0.5, 0.0, -3.0],
            &[c(-3.0, 0.0), c(1.0, -2.0), c(1.0, 2.0)],
        );
        check_values(0, &[], &[]);
    }

    #[test]
    fn eigenvectors_are_unit_with_fixed_phase() {
        // Companion of x'' = -4 x: eigenvalues +/- 2i, eigenvectors (1, +/- 2i)/sqrt(5).
        let a = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]);
        let e = eigensystem(&a, Phase::Largest).unwrap();
        let s = 5f64.sqrt();
        // v = (1, lambda)/sqrt(5) rotated so v[1] = |lambda|/sqrt(5) is real: v[0] = -i sign(Im lambda)/sqrt(5).
        for (lambda, v) in e.values.iter().zip(&e.vectors) {
            let residual = a.map(|x| c(x, 0.0)) * v - v * *lambda;
            assert!(residual.norm() < 1e-12);
            assert!((v.norm() - 1.0).abs() < 1e-14);
            assert_eq!(v[1].im, 0.0);
            assert!(v[1].re > 0.0);
            assert!((v[1].re - 2.0 / s).abs() < 1e-14);
            assert!((v[0] - c(0.0, -1.0 / s) * (lambda.im / 2.0)).norm() < 1e-14, "{v}");
        }
        let e = eigensystem(&a, Phase::Component(0)).unwrap();
        for (lambda, v) in e.values.iter().zip(&e.vectors) {
            assert!((v[0] - c(1.0 / s, 0.0)).norm() < 1e-14);
            assert!((v[1] - c(0.0, 2.0 / s) * (lambda.im / 2.0)).norm() < 1e-14);
        }
        assert!(matches!(eigensystem(&a, Phase::Component(2)), Err(RuntimeError::InvalidArgument(_))));
    }

    #[test]
    fn eigenvectors_of_a_real_eigenvalue_are_real() {
        let a = DMatrix::from_row_slice(3, 3, &[2.0, 1.0, 0.0, 0.0, -1.0, 3.0, 0.0, 0.0, 0.5]);
        let e = eigensystem(&a, Phase::Largest).unwrap();
        for (lambda, v) in e.values.iter().zip(&e.vectors) {
            assert_eq!(lambda.im, 0.0);
            assert!(v.iter().all(|z| z.im.abs() < 1e-14), "{v}");
            let residual = a.map(|x| c(x, 0.0)) * v - v * *lambda;
            assert!(residual.norm() < 1e-12);
        }
    }

    #[test]
    fn a_warm_started_sweep_gives_the_cold_eigenvalues() {
        // A(t) with a complex pair that meets the real axis and splits, beside a real root, then a
        // jump to unrelated matrices (poor hints), a size change and back.
        let a = |t: f64| {
            DMatrix::from_row_slice(
                4,
                4,
                &[
                    0.0,
                    0.0,
                    1.0,
                    0.0,
                    0.0,
                    0.0,
                    0.0,
                    1.0,
                    9.5 - t * t,
                    -22.9 + 3.0 * t,
                    -0.5 * t,
                    -1.7 * t,
                    11.7,
                    -18.4 - t * t,
                    18.4 * t,
                    -15.4 * t,
                ],
            )
        };
        let mut matrices: Vec<DMatrix<f64>> = (0..=200).map(|k| a(k as f64 * 0.05)).collect();
        matrices.push(DMatrix::from_row_slice(
            4,
            4,
            &[1e6, 1.0, 0.0, 0.0, 1e-6, 2.0, 1.0, 0.0, 0.0, 3.0, 3.0, 1.0, 0.0, 0.0, 4.0, 4.0],
        ));
        matrices.push(DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -4.0, 0.0]));
        matrices.push(a(1.0));
        let mut solver = EigenvalueSolver::new();
        let mut warm = Vec::new();
        for m in &matrices {
            solver.eigenvalues(m, &mut warm).unwrap();
            let cold = eigenvalues(m).unwrap();
            let scale = cold.iter().fold(1.0, |s: f64, z| s.max(z.norm()));
            assert_eq!(warm.len(), cold.len());
            for (w, c) in warm.iter().zip(&cold) {
                assert!((w - c).norm() < 1e-12 * scale, "{warm:?} != {cold:?}");
            }
        }
    }
}
