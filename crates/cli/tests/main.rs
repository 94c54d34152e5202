//! The command line's integration tests, one test binary (`integration`) with each file here a
//! module: `cargo test -p bicycle-cli --test integration hostile::` runs one file's. One binary is
//! one link of the library and its dependencies, where a binary per file linked them once each;
//! `autotests = false` in Cargo.toml keeps cargo from also building each file alone, so a file added
//! here must be declared below (`every_test_file_is_compiled` in the `validation` crate fails until
//! it is).

mod browser;
mod cli;
mod every_command;
mod fuzz;
mod hostile;
mod http;
mod measured;
mod serve;
mod uncertainty;
