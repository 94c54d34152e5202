//! Operator overloading so that model code reads like mathematics: `l1 * c1.sin() - 2 * q + 0.5`.

use crate::arena::{self, Expr};
use crate::expr::{add_many, mul_many, neg};
use crate::num::Num;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

impl Add for Expr {
    type Output = Expr;
    fn add(self, o: Expr) -> Expr {
        arena::with_mut(|a| add_many(a, [(Num::ONE, self), (Num::ONE, o)]))
    }
}

impl Sub for Expr {
    type Output = Expr;
    fn sub(self, o: Expr) -> Expr {
        arena::with_mut(|a| add_many(a, [(Num::ONE, self), (Num::MINUS_ONE, o)]))
    }
}

impl Mul for Expr {
    type Output = Expr;
    fn mul(self, o: Expr) -> Expr {
        arena::with_mut(|a| mul_many(a, Num::ONE, [(self, Num::ONE), (o, Num::ONE)]))
    }
}

impl Div for Expr {
    type Output = Expr;
    fn div(self, o: Expr) -> Expr {
        arena::with_mut(|a| mul_many(a, Num::ONE, [(self, Num::ONE), (o, Num::MINUS_ONE)]))
    }
}

impl Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        arena::with_mut(|a| neg(a, self))
    }
}

impl From<i32> for Expr {
    fn from(n: i32) -> Expr {
        Expr::int(n as i64)
    }
}

impl From<f64> for Expr {
    fn from(x: f64) -> Expr {
        Expr::float(x)
    }
}

macro_rules! scalar_ops {
    ($t:ty) => {
        impl Add<$t> for Expr {
            type Output = Expr;
            fn add(self, o: $t) -> Expr {
                self + Expr::from(o)
            }
        }
        impl Add<Expr> for $t {
            type Output = Expr;
            fn add(self, o: Expr) -> Expr {
                Expr::from(self) + o
            }
        }
        impl Sub<$t> for Expr {
            type Output = Expr;
            fn sub(self, o: $t) -> Expr {
                self - Expr::from(o)
            }
        }
        impl Sub<Expr> for $t {
            type Output = Expr;
            fn sub(self, o: Expr) -> Expr {
                Expr::from(self) - o
            }
        }
        impl Mul<$t> for Expr {
            type Output = Expr;
            fn mul(self, o: $t) -> Expr {
                self * Expr::from(o)
            }
        }
        impl Mul<Expr> for $t {
            type Output = Expr;
            fn mul(self, o: Expr) -> Expr {
                Expr::from(self) * o
            }
        }
        impl Div<$t> for Expr {
            type Output = Expr;
            fn div(self, o: $t) -> Expr {
                self / Expr::from(o)
            }
        }
        impl Div<Expr> for $t {
            type Output = Expr;
            fn div(self, o: Expr) -> Expr {
                Expr::from(self) / o
            }
        }
    };
}

scalar_ops!(i32);
scalar_ops!(f64);

impl AddAssign for Expr {
    fn add_assign(&mut self, o: Expr) {
        *self = *self + o;
    }
}

impl SubAssign for Expr {
    fn sub_assign(&mut self, o: Expr) {
        *self = *self - o;
    }
}

impl MulAssign for Expr {
    fn mul_assign(&mut self, o: Expr) {
        *self = *self * o;
    }
}

impl std::iter::Sum for Expr {
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        Expr::sum(iter)
    }
}
