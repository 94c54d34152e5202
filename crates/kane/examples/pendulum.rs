//! Derive the equation of motion of a simple pendulum from its energy, symbolically, and print it.
//!
//! Run with `cargo run -p kane --example pendulum`.

use kane::{count_ops, Expr};

fn main() {
    let q = Expr::dynamic("q");
    let (m, l, g) = (Expr::constant("m"), Expr::constant("l"), Expr::constant("g"));
    let (x, y) = (l * q.sin(), -l * q.cos());
    let kinetic = Expr::rational(1, 2) * m * (x.dt().powi(2) + y.dt().powi(2));
    let potential = m * g * y;
    let lagrangian = kinetic - potential;
    // Euler-Lagrange: d/dt(dL/dq') - dL/dq = 0.
    let qd = q.dt();
    let eom = lagrangian.diff(qd).dt() - lagrangian.diff(q);
    println!("L      = {lagrangian}");
    println!("EoM    = {eom} = 0");
    println!("ops    = {}", count_ops(&[eom]));
    let qdd = q.dt().dt();
    let at =
        |q0: f64| eom.subs(&[(qdd, Expr::zero())]).eval(&[(m, 1.0), (l, 1.0), (g, 9.81), (q, q0), (qd, 0.0)]);
    println!("static moment at q = 0.5: {:.6} (m g l sin q = {:.6})", at(0.5), 9.81 * 0.5f64.sin());
}
