//! Tests of the runtime against hand-written models with closed-form answers.

mod alloc;
mod check;
mod pendulum;
mod sleigh;
