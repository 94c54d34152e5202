//! Time Kane's method on the test systems: build the description and derive its equation set, each
//! iteration in a fresh arena so no iteration reuses another's hash-consed nodes or memos.
//!
//! Run with `cargo bench -p kane --bench derive`.

#[path = "../tests/systems/mod.rs"]
mod systems;

use systems::{Angles, Links, System};

fn main() {
    divan::main();
}

/// Build and derive in a fresh arena; returns the arena size so the work cannot be optimised away.
fn derive(build: fn() -> System) -> usize {
    kane::with_new_arena(|| {
        build().kane.equations().expect("equations");
        kane::arena_len()
    })
}

#[divan::bench]
fn pendulum() -> usize {
    derive(systems::pendulum)
}

#[divan::bench]
fn double_pendulum_particles() -> usize {
    derive(|| systems::double_pendulum(Links::Particles, Angles::Absolute))
}

#[divan::bench]
fn double_pendulum_rods() -> usize {
    derive(|| systems::double_pendulum(Links::Rods, Angles::Relative))
}

#[divan::bench]
fn rigid_body() -> usize {
    derive(|| systems::rigid_body("321"))
}

#[divan::bench]
fn rolling_disc() -> usize {
    derive(systems::rolling_disc)
}

#[divan::bench]
fn four_bar() -> usize {
    derive(systems::four_bar)
}
