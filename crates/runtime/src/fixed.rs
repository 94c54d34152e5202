//! The check that makes a generated model's own elimination safe to use.
//!
//! A generated model solves its constrained accelerations with pivots fixed at generation, written
//! out for its sparsity (`Model::fixed_accelerations`, from `kane::eliminate`). Such a result is used
//! only when every pivot is large against its scale; otherwise the runtime solves with partial
//! pivoting, which also names the culprit of a failure.

use crate::lu::PIVOT_TOLERANCE;

/// Smallest ratio of a fixed constraint pivot to the largest entry of its row: below it the pivot
/// order chosen at generation could lose digits that partial pivoting keeps, so the general path
/// solves instead.
pub const PIVOT_RATIO: f64 = 1e-3;

/// Whether a constraint pivot of a generated elimination is safe: finite, nonzero and above
/// [`PIVOT_RATIO`] times every other entry of the row of `B` it was taken from (`row`, only the
/// structurally nonzero entries; a non-finite entry is never below it).
#[inline(always)]
pub fn constraint_pivot_is_safe<const N: usize>(pivot: f64, row: [f64; N]) -> bool {
    let pivot = pivot.abs();
    let bound = pivot / PIVOT_RATIO;
    // Independent comparisons, no chain of maxima.
    pivot.is_finite() && pivot > 0.0 && row.iter().fold(true, |ok, v| ok & (v.abs() < bound))
}

/// Whether every entry of `small` is negligible (below `1e-12` times the largest of `scale`, which
/// must be finite and not all zero): a generated linear model's check that the dropped states do not
/// feed the kept ones, where generation could not show it.
#[inline(always)]
pub fn negligible<const N: usize, const M: usize>(small: [f64; N], scale: [f64; M]) -> bool {
    let largest = scale.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let bound = 1e-12 * largest;
    largest.is_finite() && largest > 0.0 && small.iter().fold(true, |ok, v| ok & (v.abs() <= bound))
}

/// Whether every check holds (each evaluated: no branches between them).
#[inline(always)]
pub fn all<const N: usize>(checks: [bool; N]) -> bool {
    checks.iter().fold(true, |ok, &c| ok & c)
}

/// Whether the `D` of a generated elimination's reduced mass matrix `L D L^T` are safe: each finite,
/// positive and above `PIVOT_TOLERANCE * NI` times that matrix's (finite) diagonal entry.
#[inline(always)]
pub fn mass_pivots_are_safe<const NI: usize>(d: [f64; NI], diagonal: [f64; NI]) -> bool {
    let tolerance = PIVOT_TOLERANCE * NI as f64;
    d.iter()
        .zip(&diagonal)
        .fold(true, |ok, (&d, &m)| ok & d.is_finite() & m.is_finite() & (d > tolerance * m.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_or_non_finite_pivots_are_not_safe() {
        // B = [[2, 1, 0], [0, 1e-20, 1]], pivoted on its diagonal.
        assert!(constraint_pivot_is_safe(2.0, [1.0]));
        assert!(!constraint_pivot_is_safe(1e-20, [1.0]), "a vanishing constraint pivot");
        assert!(!constraint_pivot_is_safe(0.0, []), "a zero constraint pivot");
        assert!(!constraint_pivot_is_safe(f64::NAN, [1.0]));
        assert!(!constraint_pivot_is_safe(2.0, [f64::INFINITY]), "a non-finite row entry");
        assert!(mass_pivots_are_safe([0.5], [1.0]));
        assert!(!mass_pivots_are_safe([-0.5], [1.0]), "a negative mass pivot");
        assert!(!mass_pivots_are_safe([1e-20], [1.0]), "a vanishing mass pivot");
        assert!(!mass_pivots_are_safe([0.5], [f64::NAN]));
        assert!(negligible([1e-13, -1e-13], [0.5, -2.0]));
        assert!(!negligible([1e-11], [0.5, -2.0]), "a coupling that matters");
        assert!(!negligible([0.0], [0.0]), "no scale");
        assert!(!negligible([f64::NAN], [1.0]));
    }
}
