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

/// Whether the pivots of a generated elimination are safe: each of the `NC` constraint pivots
/// (`pivots[..NC]`, taken from rows `rows` of `B`, `NC x NU` row-major) is above [`PIVOT_RATIO`]
/// times the largest entry of its row of `B`, and each `D` of the reduced mass matrix's `L D L^T`
/// (the next `NI` entries) is positive and above `PIVOT_TOLERANCE * NI` times that matrix's diagonal
/// entry (the last `NI`). Non-finite pivots are never safe.
pub fn pivots_are_safe<const NU: usize, const NC: usize>(
    b: &[f64],
    pivots: &[f64],
    rows: &[usize; NC],
) -> bool {
    let ni = (pivots.len() - NC) / 2;
    for (k, &row) in rows.iter().enumerate() {
        // pivot > PIVOT_RATIO * max |b_row|, as independent comparisons (no chain of maxima).
        let pivot = pivots[k].abs();
        if !(pivot.is_finite() && pivot > 0.0) {
            return false;
        }
        let bound = pivot / PIVOT_RATIO;
        if !b[row * NU..(row + 1) * NU].iter().fold(true, |ok, v| ok & (v.abs() < bound)) {
            return false;
        }
    }
    let (d, diagonal) = pivots[NC..].split_at(ni);
    d.iter()
        .zip(diagonal)
        .all(|(&d, &m)| d.is_finite() && m.is_finite() && d > PIVOT_TOLERANCE * ni as f64 * m.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_or_non_finite_pivots_are_not_safe() {
        // B = [[2, 1, 0], [0, 1e-20, 1]] (rows 0, 1 pivoted in order), one independent speed.
        let b = [2.0, 1.0, 0.0, 0.0, 1e-20, 1.0];
        assert!(pivots_are_safe::<3, 2>(&b, &[2.0, 1.0, 0.5, 1.0], &[0, 1]));
        assert!(
            !pivots_are_safe::<3, 2>(&b, &[2.0, 1e-20, 0.5, 1.0], &[0, 1]),
            "a vanishing constraint pivot"
        );
        assert!(!pivots_are_safe::<3, 2>(&b, &[2.0, 1.0, -0.5, 1.0], &[0, 1]), "a negative mass pivot");
        assert!(!pivots_are_safe::<3, 2>(&b, &[2.0, f64::NAN, 0.5, 1.0], &[0, 1]));
    }
}
