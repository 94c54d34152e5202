//! `kane`: a symbolic multibody engine that derives Kane's equations of motion.
//!
//! Expressions live in a hash-consed graph: every distinct node is stored once and an [`Expr`] is a
//! small `Copy` id into it, so common subexpressions are shared by construction. Constructors keep the
//! graph canonical (flattened, sorted, like terms collected, exact rational constants folded).
//!
//! ```
//! use kane::Expr;
//!
//! let q = Expr::dynamic("q");
//! let l = Expr::constant("l");
//! // Position of a pendulum bob and its speed squared: sin^2 + cos^2 = 1 is applied on construction.
//! let (x, y) = (l * q.sin(), -l * q.cos());
//! let v2 = x.dt() * x.dt() + y.dt() * y.dt();
//! assert_eq!(v2.to_string(), "l^2*q'^2");
//! // Like terms collect, derivatives are exact.
//! assert_eq!((x - x).to_string(), "0");
//! assert_eq!(x.diff(q).to_string(), "l*cos(q)");
//! let value = v2.eval(&[(l, 2.0), (q, 0.3), (q.dt(), 1.5)]);
//! assert!((value - 9.0).abs() < 1e-12);
//! ```
//!
//! On top of it, the mechanics vocabulary of SymPy: [`ReferenceFrame`], [`Vector`], [`Point`],
//! [`RigidBody`], [`Load`] and [`KanesMethod`], which derives `M(q) u' = F(q, u, r)` together with the
//! velocity and holonomic constraints (see [`EquationSet`]). A pendulum: a point mass on a massless
//! rod of length `l`, swinging about `n3` with gravity along `n1`.
//!
//! ```
//! use kane::{Expr, KanesMethod, Load, Particle, Point, ReferenceFrame, Vector};
//!
//! let (q, u) = (Expr::dynamic("q"), Expr::dynamic("u"));
//! let (m, l, g) = (Expr::constant("m"), Expr::constant("l"), Expr::constant("g"));
//! let n = ReferenceFrame::new("N");
//! let b = ReferenceFrame::new("B").orient_axis(n, &n.z(), q);
//! let pivot = Point::new("O");
//! pivot.set_vel(n, Vector::zero());
//! let bob = pivot.locate_new("P", l * b.x());
//! let mut kane = KanesMethod::new(n);
//! kane.coordinates(&[q], &[]).speeds(&[u], &[]).kinematic(q, u);
//! kane.particle(Particle::new("bob", bob, m)).load(Load::Force(bob, m * g * n.x()));
//! kane.parameters(&[m, l, g]);
//! let eqs = kane.equations().unwrap();
//! assert_eq!(eqs.mass_matrix[0][0].to_string(), "m*l^2");
//! assert_eq!(eqs.forcing[0].to_string(), "-m*l*g*sin(q)");
//! ```
#![warn(missing_docs)]

mod arena;
mod diff;
mod eval;
mod expr;
mod lower;
mod num;
mod ops;
mod print;
mod products;
mod subs;
mod symbols;

pub use arena::{arena_len, with_new_arena, Expr, Func, Node, Symbol, SymbolKind};
pub use eval::Interpreter;
pub use lower::{count_ops, lower, reachable, Term};
pub use num::Num;
pub use optimize::factor_sums;
pub use subs::Substitution;
pub use symbols::name_of;
mod body;
mod description;
mod element;
mod elimination;
mod emit;
mod error;
mod frame;
pub mod heading;
mod kanes_method;
mod optimize;
mod point;
mod system;
mod upright;
mod vector;

pub use body::{Inertia, Load, Particle, RigidBody};
pub use description::{
    BodyDescription, Derivation, ModelDescription, Output, ParameterRule, Roles, Rule, Variable,
};
pub use element::Element;
pub use elimination::{eliminate, Elimination};
pub use emit::{emit_catalogue, emit_model, module_name};
pub use error::MechanicsError;
pub use frame::{mat_mul, mat_vec, transpose, Mat3, ReferenceFrame, UnrelatedFrames};
pub use kanes_method::{EquationSet, ExprMatrix, KanesMethod};
pub use point::Point;
pub use system::System;
pub use upright::{upright_linear, UprightLinear};
pub use vector::Vector;
