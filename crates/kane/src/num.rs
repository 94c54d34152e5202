//! Numeric constants of the expression graph: exact rationals, with floats as the fallback.
//!
//! Rational arithmetic is exact while it fits in `i64`; on overflow the result becomes a float.
//! Floats are always finite (constructors reject NaN and infinity).

use std::cmp::Ordering;
use std::fmt;
use std::ops::Neg;

/// A numeric constant: an exact rational `num/den` (`den > 0`, lowest terms) or a finite float.
#[derive(Clone, Copy, Debug)]
pub enum Num {
    /// Exact rational number in lowest terms with a positive denominator.
    Rat(i64, i64),
    /// Finite floating-point number (never NaN, never infinite, `-0.0` stored as `0.0`).
    Float(f64),
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Num {
    /// Zero.
    pub const ZERO: Num = Num::Rat(0, 1);
    /// One.
    pub const ONE: Num = Num::Rat(1, 1);
    /// Minus one.
    pub const MINUS_ONE: Num = Num::Rat(-1, 1);

    /// The integer `n`.
    pub fn int(n: i64) -> Num {
        Num::Rat(n, 1)
    }

    /// The rational `n/d` in lowest terms; `None` when `d == 0`.
    pub fn rational(n: i64, d: i64) -> Option<Num> {
        Self::from_i128(n as i128, d as i128)
    }

    /// A float constant; `None` when `x` is NaN or infinite.
    pub fn float(x: f64) -> Option<Num> {
        if x.is_finite() {
            Some(Num::Float(if x == 0.0 { 0.0 } else { x }))
        } else {
            None
        }
    }

    fn from_i128(n: i128, d: i128) -> Option<Num> {
        if d == 0 {
            return None;
        }
        let g = gcd(n, d).max(1);
        let (mut n, mut d) = (n / g, d / g);
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Some(Num::Rat(n, d)),
            _ => Num::float(n as f64 / d as f64),
        }
    }

    /// The value as an `f64` (correctly rounded for rationals with exactly representable parts).
    pub fn to_f64(self) -> f64 {
        match self {
            Num::Rat(n, d) => n as f64 / d as f64,
            Num::Float(x) => x,
        }
    }

    /// True for exact or float zero.
    pub fn is_zero(self) -> bool {
        match self {
            Num::Rat(n, _) => n == 0,
            Num::Float(x) => x == 0.0,
        }
    }

    /// True for exactly one (rational one only).
    pub fn is_one(self) -> bool {
        matches!(self, Num::Rat(1, 1))
    }

    /// True for exactly minus one (rational only).
    pub fn is_minus_one(self) -> bool {
        matches!(self, Num::Rat(-1, 1))
    }

    /// True when the value is negative.
    pub fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }

    /// The integer value, if this is an exact integer.
    pub fn as_int(self) -> Option<i64> {
        match self {
            Num::Rat(n, 1) => Some(n),
            _ => None,
        }
    }

    /// True for exact rationals.
    pub fn is_exact(self) -> bool {
        matches!(self, Num::Rat(..))
    }
}

impl std::ops::Add for Num {
    type Output = Num;
    fn add(self, o: Num) -> Num {
        match (self, o) {
            (Num::Rat(a, b), Num::Rat(c, d)) => {
                Self::from_i128(a as i128 * d as i128 + c as i128 * b as i128, b as i128 * d as i128)
                    .expect("nonzero denominator")
            }
            _ => Num::float(self.to_f64() + o.to_f64()).expect("finite sum of finite constants"),
        }
    }
}

impl std::ops::Mul for Num {
    type Output = Num;
    fn mul(self, o: Num) -> Num {
        match (self, o) {
            (Num::Rat(a, b), Num::Rat(c, d)) => {
                Self::from_i128(a as i128 * c as i128, b as i128 * d as i128).expect("nonzero denominator")
            }
            _ => Num::float(self.to_f64() * o.to_f64()).expect("finite product of finite constants"),
        }
    }
}

impl std::ops::Neg for Num {
    type Output = Num;
    fn neg(self) -> Num {
        self * Num::MINUS_ONE
    }
}

impl Num {
    /// Absolute value.
    pub fn abs(self) -> Num {
        if self.is_negative() {
            self.neg()
        } else {
            self
        }
    }

    /// Reciprocal; `None` for zero.
    pub fn recip(self) -> Option<Num> {
        match self {
            Num::Rat(n, d) => Self::from_i128(d as i128, n as i128),
            Num::Float(x) => {
                if x == 0.0 {
                    None
                } else {
                    Num::float(1.0 / x)
                }
            }
        }
    }

    /// Integer power; `None` for a zero base with a negative exponent or a non-finite float.
    pub fn powi(self, e: i64) -> Option<Num> {
        if e < 0 {
            return self.recip()?.powi(-e);
        }
        match self {
            Num::Rat(n, d) => {
                let e32 = u32::try_from(e).ok()?;
                match ((n as i128).checked_pow(e32), (d as i128).checked_pow(e32)) {
                    (Some(a), Some(b)) => Self::from_i128(a, b),
                    _ => Num::float(self.to_f64().powi(e32 as i32)),
                }
            }
            Num::Float(x) => Num::float(x.powi(i32::try_from(e).ok()?)),
        }
    }

    /// Total order by value (used for sorting constants in printing, never for canonical ids).
    pub fn cmp_value(self, o: Num) -> Ordering {
        self.to_f64().total_cmp(&o.to_f64())
    }
}

impl PartialEq for Num {
    fn eq(&self, o: &Num) -> bool {
        match (*self, *o) {
            (Num::Rat(a, b), Num::Rat(c, d)) => a == c && b == d,
            (Num::Float(x), Num::Float(y)) => x.to_bits() == y.to_bits(),
            _ => false,
        }
    }
}

impl Eq for Num {}

impl std::hash::Hash for Num {
    fn hash<H: std::hash::Hasher>(&self, h: &mut H) {
        match *self {
            Num::Rat(a, b) => {
                0u8.hash(h);
                a.hash(h);
                b.hash(h);
            }
            Num::Float(x) => {
                1u8.hash(h);
                x.to_bits().hash(h);
            }
        }
    }
}

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Num::Rat(n, 1) => write!(f, "{n}"),
            Num::Rat(n, d) => write!(f, "{n}/{d}"),
            Num::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rationals_are_reduced_and_signed_in_numerator() {
        assert_eq!(Num::rational(2, -4), Some(Num::Rat(-1, 2)));
        assert_eq!(Num::rational(1, 0), None);
        assert_eq!(Num::int(3) + Num::rational(1, 2).unwrap(), Num::Rat(7, 2));
    }

    #[test]
    fn overflow_falls_back_to_float() {
        let big = Num::int(i64::MAX);
        assert!(matches!(big * big, Num::Float(_)));
    }

    #[test]
    fn non_finite_floats_are_rejected() {
        assert_eq!(Num::float(f64::NAN), None);
        assert_eq!(Num::float(f64::INFINITY), None);
        assert_eq!(Num::float(-0.0), Some(Num::Float(0.0)));
    }

    #[test]
    fn powers() {
        assert_eq!(Num::rational(2, 3).unwrap().powi(-2), Some(Num::Rat(9, 4)));
        assert_eq!(Num::ZERO.powi(-1), None);
    }
}
