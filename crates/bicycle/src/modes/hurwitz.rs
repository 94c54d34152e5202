//! Critical speeds of a four-state reduced model from its characteristic polynomial, without a scan
//! of eigenvalues. `A(v)` is quadratic in the speed (`linear::SpeedPolynomial`), so the coefficients
//! of `det(s I - A(v)) = s^4 + c3 s^3 + c2 s^2 + c1 s + c0` are polynomials in `v` (of degrees 2, 4,
//! 6, 8). By Orlando's formula the Hurwitz determinant `c3 c2 c1 - c1^2 - c3^2 c0` is, up to sign, the
//! product of the sums of every two eigenvalues, so it vanishes exactly where a complex pair crosses
//! the imaginary axis (or two real roots are opposite); `c0`, their product, where a real eigenvalue
//! crosses zero; the discriminant where two real roots meet. Their roots in the speed are found on
//! these polynomials, and each is told for what it is (weave, capsize, bifurcation, as
//! [`super::critical`] defines them) by the eigenvalues just either side of it.

use super::eigenvalues_at;
use crate::error::BicycleError;
use crate::linear::SpeedPolynomial;
use crate::system::System;
use kane_runtime::Complex;

use super::critical::CriticalSpeeds;

/// Most coefficients a polynomial here has: the Hurwitz determinant's degree is 12.
const TERMS: usize = 13;

/// A polynomial in the scaled speed `t = v / max`, coefficients from the constant term up (fixed
/// storage: the analysis runs once per parameter set and allocates nothing here).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Poly {
    c: [f64; TERMS],
    len: usize,
}

impl Poly {
    fn new(coefficients: &[f64]) -> Poly {
        let mut c = [0.0; TERMS];
        c[..coefficients.len()].copy_from_slice(coefficients);
        Poly { c, len: coefficients.len() }
    }

    fn eval(&self, t: f64) -> f64 {
        self.c[..self.len].iter().rev().fold(0.0, |acc, c| acc * t + c)
    }

    fn add(&self, other: &Poly) -> Poly {
        let mut out = *self;
        out.len = self.len.max(other.len);
        for (o, b) in out.c.iter_mut().zip(&other.c[..other.len]) {
            *o += b;
        }
        out
    }

    fn sub(&self, other: &Poly) -> Poly {
        self.add(&other.scale(-1.0))
    }

    fn scale(&self, k: f64) -> Poly {
        let mut out = *self;
        out.c.iter_mut().for_each(|c| *c *= k);
        out
    }

    fn mul(&self, other: &Poly) -> Poly {
        let mut out = Poly { c: [0.0; TERMS], len: self.len + other.len - 1 };
        assert!(out.len <= TERMS, "a product of degree {} exceeds the storage", out.len - 1);
        for (i, a) in self.c[..self.len].iter().enumerate() {
            for (j, b) in other.c[..other.len].iter().enumerate() {
                out.c[i + j] += a * b;
            }
        }
        out
    }
}

/// The determinant of the submatrix of `a` on `rows` and `columns` (equally many, at most 4), by
/// cofactors along its first row.
fn minor(a: &[[Poly; 4]; 4], rows: &[usize], columns: &[usize]) -> Poly {
    if let ([r], [c]) = (rows, columns) {
        return a[*r][*c];
    }
    let (first, rest) = (rows[0], &rows[1..]);
    let mut sum = Poly::new(&[0.0]);
    for (k, &column) in columns.iter().enumerate() {
        let mut others = [0usize; 3];
        let mut n = 0;
        for &c in columns.iter().filter(|&&c| c != column) {
            others[n] = c;
            n += 1;
        }
        let term = a[first][column].mul(&minor(a, rest, &others[..n]));
        sum = if k % 2 == 0 { sum.add(&term) } else { sum.sub(&term) };
    }
    sum
}

/// The characteristic polynomial's coefficients `[c0, c1, c2, c3]` of a 4 x 4 `A(t)`: `c_k` is
/// `(-1)^(4-k)` times the sum of the principal minors of order `4 - k`.
fn characteristic(a: &[[Poly; 4]; 4]) -> [Poly; 4] {
    let sum = |order: u32| {
        let mut total = Poly::new(&[0.0]);
        for mask in (0u32..16).filter(|m| m.count_ones() == order) {
            let mut rows = [0usize; 4];
            let mut n = 0;
            for i in (0..4).filter(|i| mask >> i & 1 == 1) {
                rows[n] = i;
                n += 1;
            }
            total = total.add(&minor(a, &rows[..n], &rows[..n]));
        }
        total
    };
    [sum(4), sum(3).scale(-1.0), sum(2), sum(1).scale(-1.0)]
}

/// The discriminant of the monic quartic `s^4 + b s^3 + c s^2 + d s + e`: zero where two roots meet.
fn discriminant(b: f64, c: f64, d: f64, e: f64) -> f64 {
    256.0 * e.powi(3) - 192.0 * b * d * e * e - 128.0 * c * c * e * e + 144.0 * c * d * d * e
        - 27.0 * d.powi(4)
        + 144.0 * b * b * c * e * e
        - 6.0 * b * b * d * d * e
        - 80.0 * b * c * c * d * e
        + 18.0 * b * c * d.powi(3)
        + 16.0 * c.powi(4) * e
        - 4.0 * c.powi(3) * d * d
        - 27.0 * b.powi(4) * e * e
        + 18.0 * b.powi(3) * c * d * e
        - 4.0 * b.powi(3) * d.powi(3)
        - 4.0 * b * b * c.powi(3) * e
        + b * b * c * c * d * d
}

/// The roots of `f` in `(from, to]` of `[0, 1]` cut in `intervals` equal steps (sign changes at
/// the steps in that range, refined to adjacent floating-point numbers), in increasing order.
fn roots(f: &dyn Fn(f64) -> f64, intervals: usize, from: f64, to: f64) -> Vec<f64> {
    let mut found = Vec::new();
    let first = (from * intervals as f64).floor() as usize;
    let last = ((to * intervals as f64).ceil() as usize).min(intervals);
    let start = first as f64 / intervals as f64;
    let mut previous = (start, f(start));
    for k in first + 1..=last {
        let t = k as f64 / intervals as f64;
        let y = f(t);
        if previous.1 == 0.0 && k > first + 1 {
            found.push(previous.0);
        } else if previous.1 * y < 0.0 {
            // The Illinois method (regula falsi with the stuck end's value halved), to adjacent
            // floating-point numbers.
            let ((mut lo, mut f_lo), (mut hi, mut f_hi)) = (previous, (t, y));
            let mut side = 0;
            for _ in 0..200 {
                let mut mid = hi - f_hi * (hi - lo) / (f_hi - f_lo);
                if !(mid > lo && mid < hi) {
                    mid = 0.5 * (lo + hi);
                }
                if mid <= lo || mid >= hi {
                    break;
                }
                let f_mid = f(mid);
                if f_mid == 0.0 {
                    (lo, hi) = (mid, mid);
                    break;
                }
                if (f_mid > 0.0) == (f_lo > 0.0) {
                    (lo, f_lo) = (mid, f_mid);
                    if side == -1 {
                        f_hi *= 0.5;
                    }
                    side = -1;
                } else {
                    (hi, f_hi) = (mid, f_mid);
                    if side == 1 {
                        f_lo *= 0.5;
                    }
                    side = 1;
                }
            }
            found.push(0.5 * (lo + hi));
        }
        previous = (t, y);
    }
    found
}

/// The critical speeds on `[0, max]` from the characteristic polynomial, where the reduced model has
/// four states and its `A` fits a quadratic in the speed there; `None` otherwise (the caller scans).
/// Each root is checked against the eigenvalues at `v -+ 1e-7 max(v, 1)`: the same crossings as the scan
/// of [`super::critical`], with the speeds where they happen solved on the polynomials.
pub(crate) fn critical_speeds(system: &System, max: f64) -> Result<Option<CriticalSpeeds>, BicycleError> {
    let Some(fit) = SpeedPolynomial::fit(system, 0.0, max)? else { return Ok(None) };
    let [a0, a1, a2] = fit.monomial();
    if a0.shape() != (4, 4) {
        return Ok(None);
    }
    let a: [[Poly; 4]; 4] = std::array::from_fn(|i| {
        std::array::from_fn(|j| Poly::new(&[a0[(i, j)], a1[(i, j)] * max, a2[(i, j)] * max * max]))
    });
    let [c0, c1, c2, c3] = characteristic(&a);
    let hurwitz = c3.mul(&c2).mul(&c1).sub(&c1.mul(&c1)).sub(&c3.mul(&c3).mul(&c0));
    let discriminant = |t: f64| discriminant(c3.eval(t), c2.eval(t), c1.eval(t), c0.eval(t));

    let eigs = |v: f64| eigenvalues_at(system, v);
    // Whether `f` of the eigenvalues crosses zero at the speed `v`, rising (from at most zero to above)
    // or falling.
    let crosses =
        |v: f64, f: &dyn Fn(&[Complex<f64>]) -> Option<f64>, rising: bool| -> Result<bool, BicycleError> {
            let h = 1e-7 * v.max(1.0);
            let (below, above) = (f(&eigs(v - h)?), f(&eigs(v + h)?));
            Ok(match (below, above) {
                (Some(b), Some(a)) if rising => b <= 0.0 && a > 0.0,
                (Some(b), Some(a)) => b > 0.0 && a <= 0.0,
                _ => false,
            })
        };
    let first = |candidates: Vec<f64>, f: &dyn Fn(&[Complex<f64>]) -> Option<f64>, rising: bool| {
        for t in candidates {
            let v = t * max;
            if v > 0.0 && crosses(v, f, rising)? {
                return Ok(Some(v));
            }
        }
        Ok::<_, BicycleError>(None)
    };
    // The scan's steps (0.05 m/s): roots closer than that may be passed over, as the scan would.
    let intervals = ((max / 0.05).ceil() as usize).max(1);
    let weave = first(
        roots(&|t| hurwitz.eval(t), intervals, 0.0, 1.0),
        &|e| super::critical::largest_real_part(e, true),
        false,
    )?;
    // Bifurcation below the weave speed (anywhere without one), capsize above it (as the scan).
    let split = weave.map_or(1.0, |w| w / max);
    let below = roots(&discriminant, intervals, 0.0, split).into_iter().filter(|&t| t < split).collect();
    let bifurcation = first(below, &super::critical::unstable_pair_split, true)?;
    let capsize = match weave {
        Some(_) => {
            let above =
                roots(&|t| c0.eval(t), intervals, split, 1.0).into_iter().filter(|&t| t > split).collect();
            first(above, &|e| super::critical::largest_real_part(e, false), true)?
        }
        None => None,
    };
    Ok(Some(CriticalSpeeds { bifurcation, weave, capsize }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_characteristic_polynomial_of_a_constant_matrix() {
        // diag(1, 2, 3, 4): (s - 1)(s - 2)(s - 3)(s - 4) = s^4 - 10 s^3 + 35 s^2 - 50 s + 24.
        let a: [[Poly; 4]; 4] = std::array::from_fn(|i| {
            std::array::from_fn(|j| Poly::new(&[if i == j { (i + 1) as f64 } else { 0.0 }]))
        });
        let c = characteristic(&a);
        let values: Vec<f64> = c.iter().map(|p| p.eval(0.3)).collect();
        assert_eq!(values, [24.0, -50.0, 35.0, -10.0]);
        // A double root: (s - 1)^2 (s - 2)(s - 3).
        assert_eq!(discriminant(-7.0, 17.0, -17.0, 6.0), 0.0);
    }
}
