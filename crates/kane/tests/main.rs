//! The engine's integration tests, one test binary (`integration`) with each file here a module:
//! `cargo test -p kane --test integration frames::` runs one file's. One binary is one link of the
//! engine and its dependencies, where a binary per file linked them once each; `autotests = false`
//! in Cargo.toml keeps cargo from also building each file alone, so a file added here must be
//! declared below (`every_test_file_is_compiled` in the `validation` crate fails until it is).

// Shared by the modules below.
mod common;
mod systems;

mod canonical;
mod frames;
mod kane_systems;
mod properties;
mod system;
