//! The baseline of the derivation benchmarks: a planar rigid pendulum derived by Kane's method.

use kane::{Expr, Inertia, KanesMethod, Load, Point, ReferenceFrame, RigidBody, Vector};

/// A planar rigid pendulum derived by Kane's method: the baseline.
pub fn pendulum() -> usize {
    kane::with_new_arena(|| {
        let (q, u) = (Expr::dynamic("q"), Expr::dynamic("u"));
        let (m, l, g) = (Expr::constant("m"), Expr::constant("l"), Expr::constant("g"));
        let n = ReferenceFrame::new("N");
        let b = ReferenceFrame::new("B").orient_axis(n, &n.z(), q);
        let o = Point::new("O");
        o.set_vel(n, Vector::zero());
        let c = o.locate_new("C", l * b.x());
        let mut km = KanesMethod::new(n);
        km.coordinates(&[q], &[]).speeds(&[u], &[]).kinematic(q, u);
        km.body(RigidBody::new("rod", c, b, m, Inertia::diagonal(b, Expr::zero(), Expr::zero(), m * l * l)));
        km.load(Load::Force(c, m * g * n.x())).parameters(&[m, l, g]);
        km.equations().expect("well formed").forcing.len()
    })
}
