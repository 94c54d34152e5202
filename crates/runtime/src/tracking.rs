//! Continuous mode tracking across a sweep: each step's eigenvalues matched to a linear
//! extrapolation of the previous two steps by a minimum-total-distance assignment (Hungarian
//! algorithm), so modes that cross keep their identity.

use nalgebra::Complex;

use crate::RuntimeError;

/// For each step of a sweep, the order of its eigenvalues that continues the previous step's modes:
/// `order[s][mode]` is the index into `sweep[s]` of that mode. The first step keeps its order.
pub fn mode_order(sweep: &[Vec<Complex<f64>>]) -> Result<Vec<Vec<usize>>, RuntimeError> {
    order_modes(sweep, true)
}

/// [`mode_order`], with the nearest-neighbour shortcut or (for the test that compares them) without.
fn order_modes(sweep: &[Vec<Complex<f64>>], shortcut: bool) -> Result<Vec<Vec<usize>>, RuntimeError> {
    let Some(first) = sweep.first() else { return Ok(Vec::new()) };
    let n = first.len();
    for (s, values) in sweep.iter().enumerate() {
        if values.len() != n {
            return Err(RuntimeError::InvalidArgument(format!(
                "sweep step {s} has {} eigenvalues but step 0 has {n}",
                values.len()
            )));
        }
        if values.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
            return Err(RuntimeError::InvalidArgument(format!("sweep step {s} has a non-finite eigenvalue")));
        }
    }
    let mut order: Vec<Vec<usize>> = vec![(0..n).collect()];
    let mut cost = vec![0.0; n * n];
    let mut predicted = vec![Complex::new(0.0, 0.0); n];
    for s in 1..sweep.len() {
        let mode = |step: usize, m: usize| sweep[step][order[step][m]];
        for (m, p) in predicted.iter_mut().enumerate() {
            *p = if s >= 2 { mode(s - 1, m) * 2.0 - mode(s - 2, m) } else { mode(s - 1, m) };
        }
        let nearest = if shortcut { nearest_is_a_permutation(&predicted, &sweep[s]) } else { None };
        let next = match nearest {
            Some(next) => next,
            None => {
                for (m, p) in predicted.iter().enumerate() {
                    for (j, z) in sweep[s].iter().enumerate() {
                        cost[m * n + j] = (z - p).norm();
                    }
                }
                assign(&cost, n)
            }
        };
        order.push(next);
    }
    Ok(order)
}

/// The assignment of each prediction to its nearest eigenvalue, if every prediction has a clearly
/// nearest one (the runner-up at least 1e-6 farther in squared distance, far beyond rounding) and
/// no two share it. Then that assignment is the unique minimum-total-distance one (the sum of the
/// row minima bounds every assignment's cost from below, and any other misses a strict minimum),
/// so it is what [`assign`] would return, found in `n^2` comparisons: most steps of a fine sweep.
fn nearest_is_a_permutation(predicted: &[Complex<f64>], values: &[Complex<f64>]) -> Option<Vec<usize>> {
    let n = values.len();
    let mut next = Vec::with_capacity(n);
    for p in predicted {
        let (mut best, mut best_d, mut second_d) = (0, f64::INFINITY, f64::INFINITY);
        for (j, z) in values.iter().enumerate() {
            let d = (z - p).norm_sqr();
            if d < best_d {
                (second_d, best_d, best) = (best_d, d, j);
            } else if d < second_d {
                second_d = d;
            }
        }
        let clear = second_d > best_d * (1.0 + 1e-6) && second_d - best_d > f64::MIN_POSITIVE;
        if !clear || next.contains(&best) {
            return None;
        }
        next.push(best);
    }
    Some(next)
}

/// The eigenvalues of a sweep reordered by [`mode_order`], so `tracked[s][mode]` is continuous in `s`.
pub fn track_modes(sweep: &[Vec<Complex<f64>>]) -> Result<Vec<Vec<Complex<f64>>>, RuntimeError> {
    let order = mode_order(sweep)?;
    Ok(sweep.iter().zip(&order).map(|(values, o)| o.iter().map(|&j| values[j]).collect()).collect())
}

/// Minimum-cost assignment of rows to columns of the square `n x n` row-major `cost` (Hungarian
/// algorithm with potentials, `O(n^3)`): `result[row] = column`.
fn assign(cost: &[f64], n: usize) -> Vec<usize> {
    // 1-based arrays; index 0 is the virtual start column.
    let mut u = vec![0.0; n + 1];
    let mut v = vec![0.0; n + 1];
    let mut row_of = vec![0usize; n + 1];
    let mut way = vec![0usize; n + 1];
    for row in 1..=n {
        row_of[0] = row;
        let mut col0 = 0;
        let mut min_to = vec![f64::INFINITY; n + 1];
        let mut used = vec![false; n + 1];
        loop {
            used[col0] = true;
            let r = row_of[col0];
            let mut delta = f64::INFINITY;
            let mut col1 = 0;
            for col in 1..=n {
                if !used[col] {
                    let reduced = cost[(r - 1) * n + col - 1] - u[r] - v[col];
                    if reduced < min_to[col] {
                        min_to[col] = reduced;
                        way[col] = col0;
                    }
                    if min_to[col] < delta {
                        delta = min_to[col];
                        col1 = col;
                    }
                }
            }
            for col in 0..=n {
                if used[col] {
                    u[row_of[col]] += delta;
                    v[col] -= delta;
                } else {
                    min_to[col] -= delta;
                }
            }
            col0 = col1;
            if row_of[col0] == 0 {
                break;
            }
        }
        loop {
            let col1 = way[col0];
            row_of[col0] = row_of[col1];
            col0 = col1;
            if col0 == 0 {
                break;
            }
        }
    }
    let mut result = vec![0; n];
    for col in 1..=n {
        result[row_of[col] - 1] = col - 1;
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> Complex<f64> {
        Complex::new(re, im)
    }

    fn check_tracking(sweep: Vec<Vec<Complex<f64>>>, expected: Vec<Vec<Complex<f64>>>) {
        let tracked = track_modes(&sweep).unwrap();
        assert_eq!(tracked, expected);
    }

    #[test]
    fn tracking_follows_crossing_modes() {
        // Two real modes s and 1 - s cross at s = 0.5, and a complex pair drifts; each step is sorted.
        let steps: Vec<f64> = (0..=10).map(|i| i as f64 / 10.0).collect();
        let truth: Vec<Vec<Complex<f64>>> = steps
            .iter()
            .map(|&s| vec![c(s, 0.0), c(1.0 - s, 0.0), c(-s, 1.0 + s), c(-s, -1.0 - s)])
            .collect();
        let sorted: Vec<Vec<Complex<f64>>> = truth
            .iter()
            .map(|v| {
                let mut v = v.clone();
                v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
                v
            })
            .collect();
        let first_order = sorted[0].clone();
        let expected: Vec<Vec<Complex<f64>>> = truth
            .iter()
            .map(|t| first_order.iter().map(|z0| t[truth[0].iter().position(|w| w == z0).unwrap()]).collect())
            .collect();
        check_tracking(sorted, expected);
    }

    #[test]
    fn tracking_rejects_ragged_sweeps() {
        let err = mode_order(&[vec![c(0.0, 0.0)], vec![]]).unwrap_err();
        assert!(err.to_string().contains("sweep step 1 has 0 eigenvalues"), "{err}");
        assert_eq!(mode_order(&[]).unwrap(), Vec::<Vec<usize>>::new());
    }

    #[test]
    fn assignment_is_optimal() {
        // Greedy (row 0 takes column 0 at cost 1) would pay 1 + 10; the optimum pays 2 + 2.
        assert_eq!(assign(&[1.0, 2.0, 2.0, 10.0], 2), vec![1, 0]);
        assert_eq!(assign(&[4.0, 1.0, 3.0, 2.0, 0.0, 5.0, 3.0, 2.0, 2.0], 3), vec![1, 0, 2]);
    }

    #[test]
    fn the_nearest_neighbour_shortcut_orders_as_the_hungarian_algorithm() {
        // Four modes on crossing, meeting and splitting paths (a real pair becoming a complex pair,
        // as the weave does), sampled coarsely and finely, with steps listed in scrambled order.
        for steps in [7, 40, 400] {
            let sweep: Vec<Vec<Complex<f64>>> = (0..steps)
                .map(|k| {
                    let t = k as f64 / (steps - 1) as f64 * 4.0 - 2.0;
                    let split = (t * t - 1.0).max(0.0).sqrt();
                    let pair = (1.0 - t * t).max(0.0).sqrt();
                    let mut v = vec![
                        c(-1.0 + split, pair),
                        c(-1.0 - split, -pair),
                        c(t, 0.0),
                        c(-t * 0.5 - 3.0, 0.0),
                    ];
                    v.rotate_left(k % 4);
                    v
                })
                .collect();
            assert_eq!(order_modes(&sweep, true).unwrap(), order_modes(&sweep, false).unwrap());
        }
        // The shortcut answers clear cases and leaves ties and shared neighbours to the algorithm.
        let values = [c(0.0, 1.0), c(0.0, -1.0), c(-2.0, 0.0)];
        let clear = nearest_is_a_permutation(&[c(-1.9, 0.0), c(0.1, 0.9), c(0.0, -1.1)], &values);
        assert_eq!(clear, Some(vec![2, 0, 1]));
        assert_eq!(nearest_is_a_permutation(&[c(0.0, 0.0), c(0.0, 1.0), c(-2.0, 0.0)], &values), None);
        assert_eq!(nearest_is_a_permutation(&[c(0.0, 0.9), c(0.0, 1.1), c(-2.0, 0.0)], &values), None);
    }
}
