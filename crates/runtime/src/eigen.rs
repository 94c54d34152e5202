//! Eigenvalues and eigenvectors of a real state matrix, and continuous mode tracking across a sweep.
//!
//! Eigenvalues come from Francis' double-shift QR iteration on the balanced matrix's Hessenberg
//! form (`hqr`; nalgebra's real Schur decomposition where it does not converge) and are sorted by real part, then
//! imaginary part, so the same matrix always gives the same order. Each eigenvector is the right
//! singular vector of the smallest singular value of the complex matrix `A - lambda I`, unit-normalised
//! with its phase fixed so a reference component is real and positive (so eigenvectors of a sweep
//! can be compared and plotted). Tracking matches each step's eigenvalues to a linear extrapolation of
//! the previous two steps by a minimum-total-distance assignment (Hungarian algorithm), so modes that
//! cross keep their identity.

use nalgebra::{Complex, DMatrix, DVector};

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
        self.hints.clear();
        // (A 4 x 4 takes its characteristic polynomial's roots instead, below.)
        if n != crate::hqr::QUARTIC {
            if self.before.len() == n {
                self.hints.extend(self.previous.iter().zip(&self.before).map(|(p, b)| p * 2.0 - b));
            } else {
                self.hints.extend_from_slice(&self.previous);
            }
        }
        out.clear();
        out.resize(n, Complex::new(0.0, 0.0));
        // The eigenvalues of A^T are A's: the column-major entries are taken as a row-major matrix.
        self.h.clear();
        self.h.extend_from_slice(a.as_slice());
        // The bicycles' sizes (4 x 4, a leaning rider's 6 x 6, the flexible rider's 10 x 10) get
        // their own copies of the kernels, compiled for that size (loops unrolled, no index checks).
        let (h, scale, hints) = (&mut self.h, &mut self.scale, &mut self.hints);
        let fast = match n {
            4 => small_eigenvalues(h, a.as_slice(), 4, scale, hints, out),
            6 => small_eigenvalues(h, a.as_slice(), 6, scale, hints, out),
            10 => small_eigenvalues(h, a.as_slice(), 10, scale, hints, out),
            _ => small_eigenvalues(h, a.as_slice(), n, scale, hints, out),
        };
        std::mem::swap(&mut self.before, &mut self.previous);
        self.previous.clear();
        if !fast {
            let mut balanced = a.clone();
            balance(balanced.as_mut_slice(), n, &mut vec![1.0; n]);
            let schur = nalgebra::Schur::try_new(balanced, f64::EPSILON, ITERATIONS_PER_DIM * n)
                .ok_or(RuntimeError::EigenNotConverged(n))?;
            out.clear();
            out.extend(schur.complex_eigenvalues().iter().copied());
        }
        out.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        self.previous.extend_from_slice(out);
        Ok(())
    }
}

/// Balancing (from `scale`, afresh if that overflows), Hessenberg reduction and QR of the row-major
/// `h` (a copy of `a`); `false` where the caller's general Schur must decide (too large, or no
/// convergence). Inlined, so a constant `n` compiles it for that size.
#[inline(always)]
fn small_eigenvalues(
    h: &mut [f64],
    a: &[f64],
    n: usize,
    scale: &mut [f64],
    hints: &mut Vec<Complex<f64>>,
    out: &mut [Complex<f64>],
) -> bool {
    let (h, a, out) = (&mut h[..n * n], &a[..n * n], &mut out[..n]);
    if !balance(h, n, scale) {
        // The previous scaling overflows on this matrix: balance it afresh.
        h.copy_from_slice(a);
        scale.fill(1.0);
        balance(h, n, scale);
    }
    n <= crate::hqr::MAX_N && {
        crate::hqr::hessenberg(h, n);
        if n == crate::hqr::QUARTIC {
            // A bicycle's 4 x 4: its characteristic polynomial's roots are near-exact first
            // shifts, better than a sweep's extrapolated eigenvalues (a cold solve takes 3 QR
            // iterations instead of 6; the Whipple 1,000-speed sweep 1,642 instead of 3,007).
            crate::hqr::quartic_shifts(h, hints);
        }
        crate::hqr::hessenberg_eigenvalues(h, n, out, hints)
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

/// For each step of a sweep, the order of its eigenvalues that continues the previous step's modes:
/// `order[s][mode]` is the index into `sweep[s]` of that mode. The first step keeps its order.
pub fn mode_order(sweep: &[Vec<Complex<f64>>]) -> Result<Vec<Vec<usize>>, RuntimeError> {
    order_modes(sweep, true)
}

/// [`mode_order`], with the nearest-neighbour shortcut or (for the test that compares them) without.
fn order_modes(sweep: &[Vec<Complex<f64>>], shortcut: bool) -> Result<Vec<Vec<usize>>, RuntimeError> {
    let Some(first) = sweep.first() else { return Ok(Vec::new()) };
    let n = first.len();
    for (s, values) in sweep.iter().enumerate() {
        if values.len() != n {
            return Err(RuntimeError::InvalidArgument(format!(
                "sweep step {s} has {} eigenvalues but step 0 has {n}",
                values.len()
            )));
        }
        if values.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(RuntimeError::InvalidArgument(format!("sweep step {s} has a non-finite eigenvalue")));
        }
    }
    let mut order: Vec<Vec<usize>> = vec![(0..n).collect()];
    let mut cost = vec![0.0; n * n];
    let mut predicted = vec![Complex::new(0.0, 0.0); n];
    for s in 1..sweep.len() {
        let mode = |step: usize, m: usize| sweep[step][order[step][m]];
        for (m, p) in predicted.iter_mut().enumerate() {
            *p = if s >= 2 { mode(s - 1, m) * 2.0 - mode(s - 2, m) } else { mode(s - 1, m) };
        }
        let nearest = if shortcut { nearest_is_a_permutation(&predicted, &sweep[s]) } else { None };
        let next = match nearest {
            Some(next) => next,
            None => {
                for (m, p) in predicted.iter().enumerate() {
                    for (j, z) in sweep[s].iter().enumerate() {
                        cost[m * n + j] = (z - p).norm();
                    }
                }
                assign(&cost, n)
            }
        };
        order.push(next);
    }
    Ok(order)
}

/// The assignment of each prediction to its nearest eigenvalue, if every prediction has a clearly
/// nearest one (the runner-up at least 1e-6 farther in squared distance, far beyond rounding) and
/// no two share it. Then that assignment is the unique minimum-total-distance one (the sum of the
/// row minima bounds every assignment's cost from below, and any other misses a strict minimum),
/// so it is what [`assign`] would return, found in `n^2` comparisons: most steps of a fine sweep.
fn nearest_is_a_permutation(predicted: &[Complex<f64>], values: &[Complex<f64>]) -> Option<Vec<usize>> {
    let n = values.len();
    let mut next = Vec::with_capacity(n);
    for p in predicted {
        let (mut best, mut best_d, mut second_d) = (0, f64::INFINITY, f64::INFINITY);
        for (j, z) in values.iter().enumerate() {
            let d = (z - p).norm_sqr();
            if d < best_d {
                (second_d, best_d, best) = (best_d, d, j);
            } else if d < second_d {
                second_d = d;
            }
        }
        let clear = second_d > best_d * (1.0 + 1e-6) && second_d - best_d > f64::MIN_POSITIVE;
        if !clear || next.contains(&best) {
            return None;
        }
        next.push(best);
    }
    Some(next)
}

/// The eigenvalues of a sweep reordered by [`mode_order`], so `tracked[s][mode]` is continuous in `s`.
pub fn track_modes(sweep: &[Vec<Complex<f64>>]) -> Result<Vec<Vec<Complex<f64>>>, RuntimeError> {
    let order = mode_order(sweep)?;
    Ok(sweep.iter().zip(&order).map(|(values, o)| o.iter().map(|&j| values[j]).collect()).collect())
}

/// Minimum-cost assignment of rows to columns of the square `n x n` row-major `cost` (Hungarian
/// algorithm with potentials, `O(n^3)`): `result[row] = column`.
fn assign(cost: &[f64], n: usize) -> Vec<usize> {
    // 1-based arrays; index 0 is the virtual start column.
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut row_of = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for row in 1..=n {
        row_of[0] = row;
        let mut col0 = 0;
        let mut min_to = vec![f64::INFINITY; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[col0] = true;
            let r = row_of[col0];
            let mut delta = f64::INFINITY;
            let mut col1 = 0;
            for col in 1..=n {
                if !used[col] {
                    let reduced = cost[(r - 1) * n + col - 1] - u[r] - v[col];
                    if reduced < min_to[col] {
                        min_to[col] = reduced;
                        way[col] = col0;
                    }
                    if min_to[col] < delta {
                        delta = min_to[col];
                        col1 = col;
                    }
                }
            }
            for col in 0..=n {
                if used[col] {
                    u[row_of[col]] += delta;
                    v[col] -= delta;
                } else {
                    min_to[col] -= delta;
                }
            }
            col0 = col1;
            if row_of[col0] == 0 {
                break;
            }
        }
        loop {
            let col1 = way[col0];
            row_of[col0] = row_of[col1];
            col0 = col1;
            if col0 == 0 {
                break;
            }
        }
    }
    let mut result = vec![0; n];
    for col in 1..=n {
        result[row_of[col] - 1] = col - 1;
    }
    result
}

/// `D^-1 A D` for the diagonal `D` of powers of two that makes each row and column of comparable
/// size (Parlett and Reinsch's balancing, as LAPACK's `gebal` does before its QR iteration). The
/// eigenvalues are the same (powers of two scale exactly); their rounding error, about
/// `eps ||A||`, shrinks for badly scaled matrices: a rider's very stiff spring (`k9 = 1e12`) puts
/// `k/m ~ 5e11` beside entries of order one, and unbalanced the real part of its mode (0.1479 at
/// 1 m/s) had only four correct digits.
///
/// `b` is `n x n`, balanced in place; either storage order (balancing the transpose is balancing).
/// `scale` holds `D`'s diagonal: it starts as a previous matrix's (all ones for none), applied first
/// so a nearby matrix needs about one pass; `false` if applying it overflowed (`b` is then spoilt).
#[inline(always)]
fn balance(b: &mut [f64], n: usize, scale: &mut [f64]) -> bool {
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

    fn check_tracking(sweep: Vec<Vec<Complex<f64>>>, expected: Vec<Vec<Complex<f64>>>) {
        let tracked = track_modes(&sweep).unwrap();
        assert_eq!(tracked, expected);
    }

    #[test]
    fn tracking_follows_crossing_modes() {
        // Two real modes s and 1 - s cross at s = 0.5, and a complex pair drifts; each step is sorted.
        let steps: Vec<f64> = (0..=10).map(|i| i as f64 / 10.0).collect();
        let truth: Vec<Vec<Complex<f64>>> = steps
            .iter()
            .map(|&s| vec![c(s, 0.0), c(1.0 - s, 0.0), c(-s, 1.0 + s), c(-s, -1.0 - s)])
            .collect();
        let sorted: Vec<Vec<Complex<f64>>> = truth
            .iter()
            .map(|v| {
                let mut v = v.clone();
                v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
                v
            })
            .collect();
        let first_order = sorted[0].clone();
        let expected: Vec<Vec<Complex<f64>>> = truth
            .iter()
            .map(|t| first_order.iter().map(|z0| t[truth[0].iter().position(|w| w == z0).unwrap()]).collect())
            .collect();
        check_tracking(sorted, expected);
    }

    #[test]
    fn tracking_rejects_ragged_sweeps() {
        let err = mode_order(&[vec![c(0.0, 0.0)], vec![]]).unwrap_err();
        assert!(err.to_string().contains("sweep step 1 has 0 eigenvalues"), "{err}");
        assert_eq!(mode_order(&[]).unwrap(), Vec::<Vec<usize>>::new());
    }

    #[test]
    fn assignment_is_optimal() {
        // Greedy (row 0 takes column 0 at cost 1) would pay 1 + 10; the optimum pays 2 + 2.
        assert_eq!(assign(&[1.0, 2.0, 2.0, 10.0], 2), vec![1, 0]);
        assert_eq!(assign(&[4.0, 1.0, 3.0, 2.0, 0.0, 5.0, 3.0, 2.0, 2.0], 3), vec![1, 0, 2]);
    }

    #[test]
    fn the_nearest_neighbour_shortcut_orders_as_the_hungarian_algorithm() {
        // Four modes on crossing, meeting and splitting paths (a real pair becoming a complex pair,
        // as the weave does), sampled coarsely and finely, with steps listed in scrambled order.
        for steps in [7, 40, 400] {
            let sweep: Vec<Vec<Complex<f64>>> = (0..steps)
                .map(|k| {
                    let t = k as f64 / (steps - 1) as f64 * 4.0 - 2.0;
                    let split = (t * t - 1.0).max(0.0).sqrt();
                    let pair = (1.0 - t * t).max(0.0).sqrt();
                    let mut v = vec![
                        c(-1.0 + split, pair),
                        c(-1.0 - split, -pair),
                        c(t, 0.0),
                        c(-t * 0.5 - 3.0, 0.0),
                    ];
                    v.rotate_left(k % 4);
                    v
                })
                .collect();
            assert_eq!(order_modes(&sweep, true).unwrap(), order_modes(&sweep, false).unwrap());
        }
        // The shortcut answers clear cases and leaves ties and shared neighbours to the algorithm.
        let values = [c(0.0, 1.0), c(0.0, -1.0), c(-2.0, 0.0)];
        let clear = nearest_is_a_permutation(&[c(-1.9, 0.0), c(0.1, 0.9), c(0.0, -1.1)], &values);
        assert_eq!(clear, Some(vec![2, 0, 1]));
        assert_eq!(nearest_is_a_permutation(&[c(0.0, 0.0), c(0.0, 1.0), c(-2.0, 0.0)], &values), None);
        assert_eq!(nearest_is_a_permutation(&[c(0.0, 0.9), c(0.0, 1.1), c(-2.0, 0.0)], &values), None);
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
