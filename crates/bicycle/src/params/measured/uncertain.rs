//! A number with a first-order uncertainty that remembers where it came from, as the Python
//! `uncertainties` package's numbers do.
//!
//! Every measured value with a `+/-` is an independent random variable `x_i` with standard
//! deviation `s_i`. A computed [`Uncertain`] keeps its nominal value and, for each input variable it
//! depends on, the sensitivity `d f / d x_i * s_i` (its gradient scaled by the inputs' standard
//! deviations). Arithmetic applies the chain rule to these exactly, so the standard deviation is
//! `sqrt(sum_i (df/dx_i s_i)^2)` and two results' covariance is `sum_i (df/dx_i s_i)(dg/dx_i s_i)`:
//! correlations through shared inputs are kept, as `uncertainties` keeps them.

use std::ops::{Add, Div, Mul, Neg, Sub};
use std::sync::atomic::{AtomicU64, Ordering};

/// Identities of independent variables: each [`Uncertain::variable`] takes the next, so variables
/// made anywhere in the process never share one.
static NEXT_VARIABLE: AtomicU64 = AtomicU64::new(0);

/// A value with its linear dependence on independent input variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Uncertain {
    value: f64,
    /// `(variable, d value / d variable * its standard deviation)`, sorted by variable, no repeats.
    terms: Vec<(u64, f64)>,
}

impl Uncertain {
    /// An exact number: no uncertainty, correlated with nothing.
    pub fn exact(value: f64) -> Uncertain {
        Uncertain { value, terms: Vec::new() }
    }

    /// A new independent variable with standard deviation `std_dev` (not negative).
    pub fn variable(value: f64, std_dev: f64) -> Uncertain {
        let id = NEXT_VARIABLE.fetch_add(1, Ordering::Relaxed);
        Uncertain { value, terms: vec![(id, std_dev)] }
    }

    /// The nominal value.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Its first-order terms: `(variable, d value / d variable * that variable's standard
    /// deviation)`, sorted by variable.
    pub fn terms(&self) -> &[(u64, f64)] {
        &self.terms
    }

    /// The same first-order terms about another nominal value (one a bit-exact `f64` path computed).
    pub fn at(&self, value: f64) -> Uncertain {
        Uncertain { value, terms: self.terms.clone() }
    }

    /// Whether it depends on no uncertain input.
    pub fn is_exact(&self) -> bool {
        self.terms.is_empty()
    }

    /// The standard deviation, to first order.
    pub fn std_dev(&self) -> f64 {
        // `abs`: an empty sum of floats is -0.0.
        self.terms.iter().map(|(_, s)| s * s).sum::<f64>().sqrt().abs()
    }

    /// The covariance of `self` and `other`, to first order.
    pub fn covariance(&self, other: &Uncertain) -> f64 {
        let (mut i, mut j, mut sum) = (0, 0, 0.0);
        while i < self.terms.len() && j < other.terms.len() {
            let ((a, sa), (b, sb)) = (self.terms[i], other.terms[j]);
            if a == b {
                sum += sa * sb;
            }
            i += usize::from(a <= b);
            j += usize::from(b <= a);
        }
        sum
    }

    /// The correlation coefficient of `self` and `other`; NaN where either has no uncertainty.
    pub fn correlation(&self, other: &Uncertain) -> f64 {
        self.covariance(other) / (self.std_dev() * other.std_dev())
    }

    /// `f(self)` with derivative `derivative` at `self`.
    fn unary(&self, value: f64, derivative: f64) -> Uncertain {
        Uncertain { value, terms: self.terms.iter().map(|&(id, s)| (id, s * derivative)).collect() }
    }

    /// `f(a, b)` with partial derivatives `da`, `db` at `(a, b)`.
    fn binary(a: &Uncertain, b: &Uncertain, value: f64, da: f64, db: f64) -> Uncertain {
        let mut terms = Vec::with_capacity(a.terms.len() + b.terms.len());
        let (mut i, mut j) = (0, 0);
        loop {
            match (a.terms.get(i), b.terms.get(j)) {
                (Some(&(x, sx)), Some(&(y, sy))) if x == y => {
                    terms.push((x, sx * da + sy * db));
                    i += 1;
                    j += 1;
                }
                (Some(&(x, sx)), Some(&(y, _))) if x < y => {
                    terms.push((x, sx * da));
                    i += 1;
                }
                (Some(_), Some(&(y, sy))) | (None, Some(&(y, sy))) => {
                    terms.push((y, sy * db));
                    j += 1;
                }
                (Some(&(x, sx)), None) => {
                    terms.push((x, sx * da));
                    i += 1;
                }
                (None, None) => break,
            }
        }
        Uncertain { value, terms }
    }

    /// The square root.
    pub fn sqrt(&self) -> Uncertain {
        let r = self.value.sqrt();
        self.unary(r, 0.5 / r)
    }

    /// The sine (of radians).
    pub fn sin(&self) -> Uncertain {
        self.unary(self.value.sin(), self.value.cos())
    }

    /// The cosine (of radians).
    pub fn cos(&self) -> Uncertain {
        self.unary(self.value.cos(), -self.value.sin())
    }

    /// The tangent (of radians).
    pub fn tan(&self) -> Uncertain {
        let c = self.value.cos();
        self.unary(self.value.tan(), 1.0 / (c * c))
    }

    /// The arc sine, in radians.
    pub fn asin(&self) -> Uncertain {
        let x = self.value;
        self.unary(x.asin(), 1.0 / (1.0 - x * x).sqrt())
    }

    /// The arc tangent, in radians.
    pub fn atan(&self) -> Uncertain {
        let x = self.value;
        self.unary(x.atan(), 1.0 / (1.0 + x * x))
    }

    /// The square.
    pub fn squared(&self) -> Uncertain {
        self * self
    }

    /// The arithmetic mean of `items` (at least one).
    pub fn mean(items: &[Uncertain]) -> Uncertain {
        let sum = items.iter().skip(1).fold(items[0].clone(), |sum, x| &sum + x);
        sum / items.len() as f64
    }
}

impl crate::params::benchmark::Real for Uncertain {
    fn sin(&self) -> Self {
        Uncertain::sin(self)
    }
    fn cos(&self) -> Self {
        Uncertain::cos(self)
    }
    fn tan(&self) -> Self {
        Uncertain::tan(self)
    }
}

impl From<f64> for Uncertain {
    fn from(value: f64) -> Uncertain {
        Uncertain::exact(value)
    }
}

impl Neg for &Uncertain {
    type Output = Uncertain;
    fn neg(self) -> Uncertain {
        self.unary(-self.value, -1.0)
    }
}

impl Neg for Uncertain {
    type Output = Uncertain;
    fn neg(self) -> Uncertain {
        -&self
    }
}

/// The four operators for every pairing of owned and borrowed `Uncertain` and `f64` operands, from
/// one rule: the value and the two partial derivatives.
macro_rules! operator {
    ($Trait:ident, $method:ident, |$a:ident, $b:ident| ($value:expr, $da:expr, $db:expr)) => {
        impl $Trait<&Uncertain> for &Uncertain {
            type Output = Uncertain;
            fn $method(self, other: &Uncertain) -> Uncertain {
                let ($a, $b) = (self.value, other.value);
                Uncertain::binary(self, other, $value, $da, $db)
            }
        }
        impl $Trait<Uncertain> for Uncertain {
            type Output = Uncertain;
            fn $method(self, other: Uncertain) -> Uncertain {
                (&self).$method(&other)
            }
        }
        impl $Trait<&Uncertain> for Uncertain {
            type Output = Uncertain;
            fn $method(self, other: &Uncertain) -> Uncertain {
                (&self).$method(other)
            }
        }
        impl $Trait<Uncertain> for &Uncertain {
            type Output = Uncertain;
            fn $method(self, other: Uncertain) -> Uncertain {
                self.$method(&other)
            }
        }
        impl $Trait<f64> for &Uncertain {
            type Output = Uncertain;
            fn $method(self, other: f64) -> Uncertain {
                self.$method(&Uncertain::exact(other))
            }
        }
        impl $Trait<f64> for Uncertain {
            type Output = Uncertain;
            fn $method(self, other: f64) -> Uncertain {
                (&self).$method(&Uncertain::exact(other))
            }
        }
        impl $Trait<&Uncertain> for f64 {
            type Output = Uncertain;
            fn $method(self, other: &Uncertain) -> Uncertain {
                (&Uncertain::exact(self)).$method(other)
            }
        }
        impl $Trait<Uncertain> for f64 {
            type Output = Uncertain;
            fn $method(self, other: Uncertain) -> Uncertain {
                (&Uncertain::exact(self)).$method(&other)
            }
        }
    };
}

operator!(Add, add, |a, b| (a + b, 1.0, 1.0));
operator!(Sub, sub, |a, b| (a - b, 1.0, -1.0));
operator!(Mul, mul, |a, b| (a * b, b, a));
operator!(Div, div, |a, b| (a / b, 1.0 / b, -a / (b * b)));

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-14 * a.abs().max(b.abs()).max(1e-300)
    }

    #[test]
    fn propagates_and_correlates() {
        let x = Uncertain::variable(2.0, 0.1);
        let y = Uncertain::variable(3.0, 0.2);
        let sum = &x + &y;
        assert!(close(sum.std_dev(), (0.01f64 + 0.04).sqrt()));
        // x - x is exactly zero, with no uncertainty left: the terms cancel.
        assert_eq!((&x - &x).std_dev(), 0.0);
        let product = &x * &y;
        assert!(close(product.std_dev(), ((3.0 * 0.1f64).powi(2) + (2.0 * 0.2f64).powi(2)).sqrt()));
        assert!(close(x.covariance(&product), 0.1 * 0.1 * 3.0));
        assert!(close((&x * 2.0).correlation(&x), 1.0));
        assert!(close((-&x).correlation(&x), -1.0));
        assert!(close(x.correlation(&y), 0.0));
        let ratio = &x / &y;
        assert!(close(ratio.std_dev(), ((0.1f64 / 3.0).powi(2) + (2.0 * 0.2 / 9.0f64).powi(2)).sqrt()));
        assert!(Uncertain::exact(1.0).correlation(&x).is_nan());
    }

    #[test]
    fn functions_have_their_derivatives() {
        let x = Uncertain::variable(0.3, 1.0);
        let d = |f: fn(&Uncertain) -> Uncertain, g: fn(f64) -> f64| {
            let h = 1e-6;
            let numeric = (g(0.3 + h) - g(0.3 - h)) / (2.0 * h);
            assert!((f(&x).std_dev() - numeric.abs()).abs() < 1e-8, "{} vs {numeric}", f(&x).std_dev());
            assert_eq!(f(&x).value(), g(0.3));
        };
        d(Uncertain::sqrt, f64::sqrt);
        d(Uncertain::sin, f64::sin);
        d(Uncertain::cos, f64::cos);
        d(Uncertain::tan, f64::tan);
        d(Uncertain::asin, f64::asin);
        d(Uncertain::atan, f64::atan);
        let mean = Uncertain::mean(&[Uncertain::variable(1.0, 0.3), Uncertain::variable(2.0, 0.4)]);
        assert_eq!(mean.value(), 1.5);
        assert!(close(mean.std_dev(), 0.25));
    }
}
