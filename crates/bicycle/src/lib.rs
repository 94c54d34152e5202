//! `bicycle`: bicycle-rider dynamics in Moore's (2012) formulation: the generated models, parameter
//! sets and conversions, and the named analyses of the chapter.
#![warn(missing_docs)]

pub mod models;
pub mod params;
