//! The names of the built-in bicycles and riders (their files are in `crates/bicycle/data/`), on
//! their own so that the parameter-set grammar (`params::ParamSpec`) tells them from set names
//! without the rider module that reads them.

/// The built-in bicycles, each with the seat and handlebar geometry a rider needs.
pub const BUILTIN_BICYCLES: [&str; 4] = ["rigid", "rigidcl", "gyro", "browser"];

/// The built-in riders (Yeadon measurements).
pub const BUILTIN_RIDERS: [&str; 3] = ["jason", "charlie", "child"];
