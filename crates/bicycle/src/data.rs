//! The names of the built-in bicycles and riders (their files are in `crates/bicycle/data/`), on
//! their own so that the parameter-set grammar (`params::ParamSpec`) tells them from set names
//! without the modules that read them.

/// The built-in bicycles: BicycleParameters' measured bicycles, by its names in lower case.
pub const BUILTIN_BICYCLES: [&str; 13] = [
    "balanceassistv1",
    "browser",
    "browserins",
    "crescendo",
    "fisher",
    "gyro",
    "pista",
    "rigid",
    "rigidcl",
    "silver",
    "stratos",
    "yellow",
    "yellowrev",
];

/// The built-in riders (Yeadon measurements): BicycleParameters' riders, in lower case.
pub const BUILTIN_RIDERS: [&str; 7] = ["aurelia", "charlie", "child", "chris", "jason", "luke", "mont"];
