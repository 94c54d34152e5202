//! The crate's integration tests, one test binary (`integration`) with each file here a module:
//! `cargo test -p yeadon --test integration quadrature::` runs one file's. One binary is one link of
//! the crate and its dependencies, where a binary per file linked them once each; `autotests = false`
//! in Cargo.toml keeps cargo from also building each file alone, so a file added here must be
//! declared below (`every_test_file_is_compiled` in the `validation` crate fails until it is).

// Shared by the modules below.
mod common;

mod bicycleparameters;
mod errors;
mod forms;
mod invariants;
mod landmarks;
mod quadrature;
mod regression;
mod scaling;
mod solids;
