//! Tests of seating riders: the built-in data's derivations, the seated pose, the arms data, and
//! comparisons with published parameter sets.

mod arms;
mod data;
mod published;
mod seating;
