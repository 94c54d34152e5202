//! Critical-speed derivatives by the implicit function theorem.
//!
//! A critical speed `v*(p)` is where an eigenvalue condition holds: the weave pair's real part is
//! zero, the capsize root is zero, or two real roots meet (the bifurcation). For the first two,
//! `dv*/dp = -(dRe lambda/dp) / (dRe lambda/dv)`. At the meeting the eigenvalue has no derivative,
//! but the characteristic polynomial `chi(lambda, v, p)` vanishes with its `lambda`-derivative, so
//! `dv*/dp = -chi_p / chi_v`; with the adjugate of the singular `lambda I - A` proportional to
//! `v w^T`, that is `-(w^T A_p v) / (w^T A_v v)` for the double root's right and left null vectors.

use super::eigen::bilinear;
use super::{linear_derivatives, LinearDerivatives};
use crate::error::BicycleError;
use crate::modes::CriticalSpeeds;
use crate::system::System;
use kane_runtime::{eigenvalues, eigenvectors, Complex, DMatrix, DVector, Phase};

/// The gradient of each critical speed with respect to the model parameters (model order).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CriticalDerivatives {
    /// `d v_bifurcation / d p_k`.
    pub bifurcation: Option<Vec<f64>>,
    /// `d v_weave / d p_k`.
    pub weave: Option<Vec<f64>>,
    /// `d v_capsize / d p_k`.
    pub capsize: Option<Vec<f64>>,
}

/// Which condition a critical speed satisfies.
#[derive(Clone, Copy, PartialEq)]
enum Condition {
    /// Two real roots meet.
    Meeting,
    /// An oscillatory pair's real part is zero.
    PairOnAxis,
    /// A real root is zero.
    RootAtZero,
}

/// The derivatives of the critical speeds `speeds` of `system` (as
/// [`crate::modes::critical_speeds`] found them).
pub fn critical_speed_derivatives(
    system: &System,
    speeds: &CriticalSpeeds,
) -> Result<CriticalDerivatives, BicycleError> {
    let gradient = |speed: Option<f64>, condition| -> Result<Option<Vec<f64>>, BicycleError> {
        speed.map(|v| gradient_at(&linear_derivatives(system, v)?, condition)).transpose()
    };
    Ok(CriticalDerivatives {
        bifurcation: gradient(speeds.bifurcation, Condition::Meeting)?,
        weave: gradient(speeds.weave, Condition::PairOnAxis)?,
        capsize: gradient(speeds.capsize, Condition::RootAtZero)?,
    })
}

/// `dv*/dp` at a critical speed where `condition` holds.
fn gradient_at(d: &LinearDerivatives, condition: Condition) -> Result<Vec<f64>, BicycleError> {
    let values = eigenvalues(&d.a)?;
    let by = |f: &dyn Fn(&Complex<f64>) -> f64| {
        values.iter().copied().min_by(|x, y| f(x).total_cmp(&f(y))).expect("a bicycle has eigenvalues")
    };
    let lambda = match condition {
        Condition::PairOnAxis => by(&|z| if z.im > 0.0 { z.re.abs() } else { f64::INFINITY }),
        Condition::RootAtZero => by(&|z| if z.im == 0.0 { z.re.abs() } else { f64::INFINITY }),
        // The two nearest eigenvalues (real or a pair split by rounding): their mean is the root.
        Condition::Meeting => {
            let mut best = (f64::INFINITY, values[0]);
            for (i, x) in values.iter().enumerate() {
                for y in &values[i + 1..] {
                    if (x - y).norm() < best.0 {
                        best = ((x - y).norm(), Complex::new(0.5 * (x.re + y.re), 0.0));
                    }
                }
            }
            best.1
        }
    };
    let [v, w] = match condition {
        Condition::Meeting => meeting_null_vectors(&d.a, lambda.re)?,
        _ => [
            eigenvectors(&d.a, &[lambda], Phase::Largest)?.remove(0),
            eigenvectors(&d.a.transpose(), &[lambda], Phase::Largest)?.remove(0),
        ],
    };
    // `dv*/dp = -Re(w^T A_p v / s) / Re(w^T A_v v / s)`: with `s = w^T v` for the pair (the
    // eigenvalue's own derivative), and `s = w^T A_v v` for a real root, where the ratio is real
    // and at a meeting `w^T v` vanishes.
    let along_v = bilinear(&w, &d.da_dv, &v);
    let s = match condition {
        Condition::PairOnAxis => bilinear(&w, &DMatrix::identity(d.a.nrows(), d.a.ncols()), &v),
        Condition::RootAtZero | Condition::Meeting => along_v,
    };
    let speed_rate = (along_v / s).re;
    Ok(d.da_dp.iter().map(|da| -(bilinear(&w, da, &v) / s).re / speed_rate).collect())
}

/// The right and left null vectors of `A - lambda I` at a double root `lambda`, from its singular
/// value decomposition: at a (nearly) defective root inverse iteration does not converge to them.
fn meeting_null_vectors(a: &DMatrix<f64>, lambda: f64) -> Result<[DVector<Complex<f64>>; 2], BicycleError> {
    let n = a.nrows();
    let shifted = a - DMatrix::identity(n, n) * lambda;
    let svd = shifted.svd(true, true);
    let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
        return Err(BicycleError::Runtime(kane_runtime::RuntimeError::EigenNotConverged(n)));
    };
    let smallest = svd.singular_values.imin();
    let complex = |x: DVector<f64>| x.map(|r| Complex::new(r, 0.0));
    Ok([complex(v_t.row(smallest).transpose()), complex(u.column(smallest).into_owned())])
}
