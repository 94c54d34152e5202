//! Tests of seating riders: the built-in data's derivations, the seated pose, and
//! comparisons with published parameter sets.

mod data;
mod published;
mod seating;
