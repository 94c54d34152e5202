//! `kane-runtime`: numerics for any generated multibody model.
//!
//! Generated models implement [`Model`]; this crate solves their constraints, evaluates state
//! derivatives, linearises them exactly and analyses the result. It knows nothing of symbolic algebra.
#![warn(missing_docs)]

mod model;

pub use model::{Model, ModelInfo, Var};
