//! Dual numbers `re + eps * e` with `e^2 = 0`: forward-mode derivatives of generated code.
//!
//! The emitter writes the upright linear model and the holonomic residual a second time over
//! [`Dual`] (`Model::upright_linear_tangent`), so one call gives the derivative of every entry along
//! one direction of the inputs (a parameter, the speed), exact to rounding: the derivative of the
//! code the model runs, not a difference quotient.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

/// A value and its derivative along one direction.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Dual {
    /// The value.
    pub re: f64,
    /// Its derivative.
    pub eps: f64,
}

impl Dual {
    /// Zero, with zero derivative.
    pub const ZERO: Dual = Dual { re: 0.0, eps: 0.0 };

    /// `re` with derivative `eps`.
    pub const fn new(re: f64, eps: f64) -> Dual {
        Dual { re, eps }
    }

    /// A constant: derivative zero.
    pub const fn constant(re: f64) -> Dual {
        Dual { re, eps: 0.0 }
    }

    /// `f(re)` with derivative `df * eps` (the chain rule).
    fn chain(self, f: f64, df: f64) -> Dual {
        Dual { re: f, eps: df * self.eps }
    }

    /// Integer power.
    pub fn powi(self, n: i32) -> Dual {
        let d = if n == 0 { 0.0 } else { f64::from(n) * self.re.powi(n - 1) };
        self.chain(self.re.powi(n), d)
    }

    /// Real power `self^y`.
    pub fn powf(self, y: impl Into<Dual>) -> Dual {
        let y = y.into();
        let f = self.re.powf(y.re);
        let dx = if y.eps == 0.0 { 0.0 } else { f * self.re.ln() * y.eps };
        Dual { re: f, eps: y.re * self.re.powf(y.re - 1.0) * self.eps + dx }
    }

    /// Square root.
    pub fn sqrt(self) -> Dual {
        let f = self.re.sqrt();
        self.chain(f, 0.5 / f)
    }

    /// Sine.
    pub fn sin(self) -> Dual {
        self.chain(self.re.sin(), self.re.cos())
    }

    /// Cosine.
    pub fn cos(self) -> Dual {
        self.chain(self.re.cos(), -self.re.sin())
    }

    /// Tangent.
    pub fn tan(self) -> Dual {
        let t = self.re.tan();
        self.chain(t, 1.0 + t * t)
    }

    /// Exponential.
    pub fn exp(self) -> Dual {
        let e = self.re.exp();
        self.chain(e, e)
    }

    /// Natural logarithm.
    pub fn ln(self) -> Dual {
        self.chain(self.re.ln(), 1.0 / self.re)
    }

    /// Arc sine.
    pub fn asin(self) -> Dual {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }

    /// Arc cosine.
    pub fn acos(self) -> Dual {
        self.chain(self.re.acos(), -1.0 / (1.0 - self.re * self.re).sqrt())
    }

    /// Arc tangent.
    pub fn atan(self) -> Dual {
        self.chain(self.re.atan(), 1.0 / (1.0 + self.re * self.re))
    }

    /// The angle of `(x, self)`.
    pub fn atan2(self, x: impl Into<Dual>) -> Dual {
        let x = x.into();
        let r2 = self.re * self.re + x.re * x.re;
        Dual { re: self.re.atan2(x.re), eps: (x.re * self.eps - self.re * x.eps) / r2 }
    }
}

impl From<f64> for Dual {
    fn from(re: f64) -> Dual {
        Dual::constant(re)
    }
}

impl Neg for Dual {
    type Output = Dual;
    fn neg(self) -> Dual {
        Dual { re: -self.re, eps: -self.eps }
    }
}

impl Add for Dual {
    type Output = Dual;
    fn add(self, y: Dual) -> Dual {
        Dual { re: self.re + y.re, eps: self.eps + y.eps }
    }
}

impl Sub for Dual {
    type Output = Dual;
    fn sub(self, y: Dual) -> Dual {
        Dual { re: self.re - y.re, eps: self.eps - y.eps }
    }
}

impl Mul for Dual {
    type Output = Dual;
    fn mul(self, y: Dual) -> Dual {
        Dual { re: self.re * y.re, eps: self.eps * y.re + self.re * y.eps }
    }
}

impl Div for Dual {
    type Output = Dual;
    fn div(self, y: Dual) -> Dual {
        let re = self.re / y.re;
        Dual { re, eps: (self.eps - re * y.eps) / y.re }
    }
}

impl AddAssign for Dual {
    fn add_assign(&mut self, y: Dual) {
        *self = *self + y;
    }
}

/// The mixed operations with a constant on either side, as generated code writes them (`2.0 * x`).
macro_rules! mixed {
    ($($tr:ident $f:ident),*) => {$(
        impl $tr<f64> for Dual {
            type Output = Dual;
            fn $f(self, y: f64) -> Dual {
                self.$f(Dual::constant(y))
            }
        }
        impl $tr<Dual> for f64 {
            type Output = Dual;
            fn $f(self, y: Dual) -> Dual {
                Dual::constant(self).$f(y)
            }
        }
    )*};
}
mixed!(Add add, Sub sub, Mul mul, Div div);

#[cfg(test)]
mod tests {
    use super::*;

    /// Each rule against a central difference of the `f64` function.
    #[test]
    fn derivatives_match_differences() {
        let x = 0.37;
        let h = 1e-6;
        type Check = (&'static str, fn(Dual) -> Dual, fn(f64) -> f64);
        let checks: [Check; 12] = [
            ("powi", |x| x.powi(3), |x| x.powi(3)),
            ("powf", |x| x.powf(1.7), |x| x.powf(1.7)),
            ("sqrt", Dual::sqrt, f64::sqrt),
            ("sin", Dual::sin, f64::sin),
            ("cos", Dual::cos, f64::cos),
            ("tan", Dual::tan, f64::tan),
            ("exp", Dual::exp, f64::exp),
            ("ln", Dual::ln, f64::ln),
            ("asin", Dual::asin, f64::asin),
            ("acos", Dual::acos, f64::acos),
            ("atan", Dual::atan, f64::atan),
            ("quotient", |x| (2.0 * x + 1.0) / (x * x - 3.0), |x| (2.0 * x + 1.0) / (x * x - 3.0)),
        ];
        for (name, dual, real) in checks {
            let d = dual(Dual::new(x, 1.0));
            let difference = (real(x + h) - real(x - h)) / (2.0 * h);
            assert_eq!(d.re, real(x), "{name}");
            assert!(
                (d.eps - difference).abs() < 1e-8 * difference.abs().max(1.0),
                "{name}: {} vs {difference}",
                d.eps
            );
        }
        let (y, x2) = (Dual::new(0.4, 1.0), Dual::new(-0.9, 0.0));
        let difference = ((0.4 + h).atan2(-0.9) - (0.4 - h).atan2(-0.9)) / (2.0 * h);
        assert!((y.atan2(x2).eps - difference).abs() < 1e-8);
        let exponent = Dual::new(0.37, 0.0).powf(Dual::new(1.7, 1.0)).eps;
        assert!((exponent - 0.37f64.powf(1.7) * 0.37f64.ln()).abs() < 1e-15);
    }
}
