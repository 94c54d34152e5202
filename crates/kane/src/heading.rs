//! The heading symmetry: on flat, level ground with no force fixed in the ground, turning the whole
//! system about the vertical changes nothing but the direction of its ground-plane velocity.
//!
//! So the accelerations at heading `h` are those at heading zero, with the ground-plane speeds
//! `(u_x, u_y)` turned by `-h` into the heading's frame, and the ground-plane accelerations turned back
//! by `h`. `state_accelerations` evaluates that way: `M`, `F`, `B` and `b` lose every `cos h`, `sin h`
//! and their products (for the Whipple bicycle 1,974 -> 1,747 operations, and the rear contact's
//! constraint rows become unit rows).
//!
//! The model declares the heading (`System::set_heading`); generation checks the symmetry in numbers
//! at random states (`M = W M0 W^T`, `F = W F0`, `B W = B0`, `b = b0` with `W` the rotation of the
//! ground-plane speeds, which make `u' = W u0'`) and uses it only where it holds: a lateral force
//! along the ground's `n2`, for one, breaks it.

use crate::arena::Expr;
use crate::description::Roles;
use crate::eval::Interpreter;
use crate::kanes_method::EquationSet;
use std::collections::HashMap;

/// `M`, `F`, `B` and `b` at zero heading, and how to turn them into the accelerations at any heading.
pub struct ZeroHeading {
    /// `M`, `F`, `B` and `b` (row-major, in that order) at zero heading, over the turned
    /// ground-plane speeds: each `u_x`, `u_y` replaced by its symbol in `lets`.
    pub turned_terms: Vec<Expr>,
    /// The turned ground-plane speeds bound to their values: `c u_x + s u_y` and `c u_y - s u_x`.
    pub lets: Vec<(Expr, Expr)>,
    /// The heading angle.
    heading: Expr,
    /// The indices of `u_x` and `u_y` among the speeds.
    planar: [usize; 2],
    /// `u_x` and `u_y`.
    speeds: [Expr; 2],
}

impl ZeroHeading {
    /// `terms` over the turned speeds at zero heading, where they are the speeds themselves.
    pub fn unturned(&self, terms: &[Expr]) -> Vec<Expr> {
        let back = [(self.lets[0].0, self.speeds[0]), (self.lets[1].0, self.speeds[1])];
        terms.iter().map(|e| e.subs(&back)).collect()
    }

    /// The accelerations at the heading from `zero`, those at zero heading: the ground-plane pair
    /// turned back.
    pub fn turn_back(&self, zero: &[Expr]) -> Vec<Expr> {
        let (c, s) = (self.heading.cos(), self.heading.sin());
        let [x, y] = self.planar;
        let mut acc = zero.to_vec();
        acc[x] = c * zero[x] - s * zero[y];
        acc[y] = s * zero[x] + c * zero[y];
        acc
    }
}

/// The zero-heading terms of `eqs` (`terms`: `M`, `F`, `B`, `b` row-major), if the roles declare a
/// heading and the symmetry holds.
pub fn zero_heading(eqs: &EquationSet, roles: &Roles, terms: &[Expr]) -> Option<ZeroHeading> {
    let (heading, ux, uy) = roles.heading?;
    let index = |u: Expr| eqs.speeds.iter().position(|&s| s == u);
    let planar = [index(ux)?, index(uy)?];
    let zero = Expr::zero();
    let turned = [Expr::constant("heading_ux"), Expr::constant("heading_uy")];
    let turned_terms =
        terms.iter().map(|e| e.subs(&[(heading, zero)]).subs(&[(ux, turned[0]), (uy, turned[1])])).collect();
    let (c, s) = (heading.cos(), heading.sin());
    let lets = vec![(turned[0], c * ux + s * uy), (turned[1], c * uy - s * ux)];
    let z = ZeroHeading { turned_terms, lets, heading, planar, speeds: [ux, uy] };
    holds(eqs, terms, &z).then_some(z)
}

/// Whether `M = W M0 W^T`, `F = W F0`, `B W = B0` and `b = b0` at two random states, each entry to
/// `1e-12` of the largest.
fn holds(eqs: &EquationSet, terms: &[Expr], z: &ZeroHeading) -> bool {
    let (nu, nc) = (eqs.speeds.len(), eqs.constraint_matrix.len());
    let full = Interpreter::new(terms);
    let zero = Interpreter::new(&z.turned_terms);
    let turn = Interpreter::new(&z.lets.iter().map(|l| l.1).collect::<Vec<_>>());
    let mut rng = crate::elimination::Rng(0x4ead_1e55_5eed_0003);
    (0..2).all(|_| {
        let mut values: HashMap<Expr, f64> = HashMap::new();
        for &q in &eqs.coordinates {
            values.insert(q, 2.0 * rng.next() - 1.0);
        }
        for &v in eqs.speeds.iter().chain(&eqs.inputs) {
            values.insert(v, 2.0 * rng.next() - 1.0);
        }
        for &p in &eqs.parameters {
            values.insert(p, 0.5 + rng.next());
        }
        let h = values[&z.heading];
        let turned = turn.eval(|s| values[&s.expr()]);
        for (l, v) in z.lets.iter().zip(turned) {
            values.insert(l.0, v);
        }
        let value = |s: crate::Symbol| values.get(&s.expr()).copied().unwrap_or(f64::NAN);
        let (a, b) = (full.eval(value), zero.eval(value));
        // W: the identity but for the rotation by h in the ground-plane speeds.
        let (c, s) = (h.cos(), h.sin());
        let [x, y] = z.planar;
        let w = |i: usize, j: usize| -> f64 {
            if (i == x && j == x) || (i == y && j == y) {
                c
            } else if i == x && j == y {
                -s
            } else if i == y && j == x {
                s
            } else {
                f64::from(u8::from(i == j))
            }
        };
        let (m, rest) = b.split_at(nu * nu);
        let (f, rest) = rest.split_at(nu);
        let (bm, bias) = rest.split_at(nc * nu);
        let mut expected = Vec::with_capacity(terms.len());
        for i in 0..nu {
            for j in 0..nu {
                let mut sum = 0.0;
                for k in 0..nu {
                    for l in 0..nu {
                        sum += w(i, k) * m[k * nu + l] * w(j, l);
                    }
                }
                expected.push(sum);
            }
        }
        expected.extend((0..nu).map(|i| (0..nu).map(|k| w(i, k) * f[k]).sum::<f64>()));
        // B W = B0, so B = B0 W^T.
        for r in 0..nc {
            expected.extend((0..nu).map(|j| (0..nu).map(|k| bm[r * nu + k] * w(j, k)).sum::<f64>()));
        }
        expected.extend_from_slice(bias);
        let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        scale.is_finite()
            && scale > 0.0
            && a.iter().zip(&expected).all(|(got, want)| (got - want).abs() <= 1e-12 * scale)
    })
}
