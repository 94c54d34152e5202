//! Eigenvalue derivatives: `dlambda = w^T dA v / (w^T v)` with `v`, `w` the right and left
//! eigenvectors (for a real `A` the left ones are the right eigenvectors of `A^T`).

use super::LinearDerivatives;
use crate::error::BicycleError;
use kane_runtime::{eigenvalues, eigenvectors, Complex, DMatrix, DVector, Phase};

/// The eigenvalues of `A` at one speed and their derivatives.
#[derive(Clone, Debug)]
pub struct EigenDerivatives {
    /// The eigenvalues, sorted by real then imaginary part (as `eig` prints them).
    pub values: Vec<Complex<f64>>,
    /// `d lambda_i / d p_k` as `[i][k]`; `None` for an eigenvalue that is (numerically) repeated,
    /// where it has no derivative (two real roots meeting, as at the bifurcation speed).
    pub d_dp: Vec<Option<Vec<Complex<f64>>>>,
    /// `d lambda_i / d v`, likewise.
    pub d_dv: Vec<Option<Complex<f64>>>,
}

/// The eigenvalues of `d.a` with their derivatives along each parameter and the speed.
pub fn eigenvalue_derivatives(d: &LinearDerivatives) -> Result<EigenDerivatives, BicycleError> {
    let values = eigenvalues(&d.a)?;
    let right = eigenvectors(&d.a, &values, Phase::Largest)?;
    let left = eigenvectors(&d.a.transpose(), &values, Phase::Largest)?;
    let (mut d_dp, mut d_dv) = (Vec::with_capacity(values.len()), Vec::with_capacity(values.len()));
    for (v, w) in right.iter().zip(&left) {
        let scale = bilinear(w, &DMatrix::identity(d.a.nrows(), d.a.ncols()), v);
        // A simple eigenvalue's left and right vectors are far from orthogonal; near a double root
        // they become orthogonal and the derivative grows without bound.
        if scale.norm() < 1e-6 * w.norm() * v.norm() {
            d_dp.push(None);
            d_dv.push(None);
            continue;
        }
        d_dp.push(Some(d.da_dp.iter().map(|da| bilinear(w, da, v) / scale).collect()));
        d_dv.push(Some(bilinear(w, &d.da_dv, v) / scale));
    }
    Ok(EigenDerivatives { values, d_dp, d_dv })
}

/// `w^T m v` (no conjugation: `w` is a left eigenvector of the real matrix as a column).
pub(super) fn bilinear(
    w: &DVector<Complex<f64>>,
    m: &DMatrix<f64>,
    v: &DVector<Complex<f64>>,
) -> Complex<f64> {
    let mut sum = Complex::new(0.0, 0.0);
    for i in 0..m.nrows() {
        let mut row = Complex::new(0.0, 0.0);
        for j in 0..m.ncols() {
            row += v[j] * m[(i, j)];
        }
        sum += w[i] * row;
    }
    sum
}
