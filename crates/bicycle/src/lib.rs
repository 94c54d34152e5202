//! `bicycle`: bicycle-rider dynamics in Moore's (2012) formulation: parameter sets and conversions,
//! and (later) the generated models and the named analyses of the chapter.
#![warn(missing_docs)]

pub mod params;
