//! How long the Whipple model (and the largest catalogue model) takes to derive (Kane's method) and to generate (derivation, Jacobians,
//! optimisation and emission), each in a fresh arena. The pendulum-sized baseline in the same run
//! (deriving a planar pendulum) lets figures be reported as ratios. Run with `cargo xtask bench`.

#[path = "common/pendulum.rs"]
mod pendulum;

fn main() {
    divan::main();
}

/// Baseline: a planar rigid pendulum.
#[divan::bench]
fn baseline_pendulum() -> usize {
    pendulum::pendulum()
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
