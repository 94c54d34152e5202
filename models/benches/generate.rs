//! How long the Whipple model (and the largest catalogue model) takes to derive (Kane's method) and to generate (derivation, Jacobians,
//! optimisation and emission), each in a fresh arena. The pendulum-sized baseline in the same run
//! (deriving a planar pendulum) lets figures be reported as ratios. Run with `cargo xtask bench`.

use kane::{Expr, Inertia, KanesMethod, Load, Point, ReferenceFrame, RigidBody, Vector};

fn main() {
    divan::main();
}

/// Baseline: a planar rigid pendulum.
#[divan::bench]
fn baseline_pendulum() -> usize {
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

/// Kane's method on the Whipple bicycle.
#[divan::bench]
fn whipple_derive() -> usize {
    kane::with_new_arena(|| {
        models::derive("whipple").expect("the Whipple model derives").equations.forcing.len()
    })
}

/// Everything `cargo xtask generate` does for the Whipple bicycle.
#[divan::bench]
fn whipple_generate() -> usize {
    models::generate("whipple").expect("the Whipple model generates").len()
}

/// Everything `cargo xtask generate` does for the largest combination of the catalogue.
#[divan::bench]
fn gyro_lean_generate() -> usize {
    models::generate("gyro+lean").expect("gyro+lean generates").len()
}
