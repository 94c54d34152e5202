//! How the library writes a number, in one place below every module that writes one.

/// A number in its shortest form that reads back to the same double: plain decimals from 1e-5 to
/// 1e16 (`0.3`, `-12.5`, `0`), exponent form outside (`1e200`, `2.5e-8`).
pub fn number(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-5..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
