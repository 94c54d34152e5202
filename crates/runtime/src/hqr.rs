//! Eigenvalues of a small real matrix without allocation inside: Householder reduction to upper
//! Hessenberg form, then Francis' implicit double-shift QR iteration (Golub and Van Loan,
//! *Matrix Computations*, algorithms 7.4.2 and 7.5.1, with Wilkinson's exceptional shifts).
//!
//! The bicycle's state matrices are 4 x 4 to 10 x 10: a general Schur decomposition that also
//! accumulates the orthogonal factor costs several times this. Matrices are row-major slices.

use nalgebra::{Complex, Dim};

/// Iterations allowed per eigenvalue before giving up (then the caller's general Schur decides).
const ITERATIONS_PER_VALUE: usize = 60;

/// Reduces the `n x n` row-major `a` (`n = dim.value()`, at most [`MAX_N`]) to upper Hessenberg form
/// in place by Householder similarity transformations (the entries below the subdiagonal are set to zero).
#[inline(always)]
pub(crate) fn hessenberg<D: Dim>(a: &mut [f64], dim: D) {
    let n = dim.value();
    debug_assert!(n <= MAX_N, "hessenberg takes at most {MAX_N} x {MAX_N}");
    for k in 0..n.saturating_sub(2) {
        // The reflector that zeroes a[k+2.., k]: v = x - alpha e1 with alpha = -sign(x0) |x|.
        let norm = (k + 1..n).map(|i| a[i * n + k].powi(2)).sum::<f64>().sqrt();
        if norm == 0.0 {
            continue;
        }
        let x0 = a[(k + 1) * n + k];
        let alpha = if x0 >= 0.0 { -norm } else { norm };
        let mut v = [0.0; MAX_N];
        let v = &mut v[..n];
        v[k + 1] = x0 - alpha;
        for i in k + 2..n {
            v[i] = a[i * n + k];
        }
        let vv: f64 = v[k + 1..].iter().map(|x| x * x).sum();
        if vv == 0.0 {
            continue;
        }
        let beta = 2.0 / vv;
        // From the left: rows k+1.., columns k..; w = beta v^T A, accumulated row by row (contiguous).
        let mut w = [0.0; MAX_N];
        let w = &mut w[k..n];
        for (i, row) in a.chunks_exact(n).enumerate().skip(k + 1) {
            for (w, x) in w.iter_mut().zip(&row[k..]) {
                *w += v[i] * x;
            }
        }
        for w in w.iter_mut() {
            *w *= beta;
        }
        for (i, row) in a.chunks_exact_mut(n).enumerate().skip(k + 1) {
            for (x, w) in row[k..].iter_mut().zip(w.iter()) {
                *x -= w * v[i];
            }
        }
        // From the right: every row, columns k+1...
        let v = &v[k + 1..];
        for row in a.chunks_exact_mut(n) {
            let s: f64 = row[k + 1..].iter().zip(v).map(|(x, v)| x * v).sum();
            let s = beta * s;
            for (x, v) in row[k + 1..].iter_mut().zip(v) {
                *x -= s * v;
            }
        }
        a[(k + 1) * n + k] = alpha;
        for i in k + 2..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// Largest dimension [`hessenberg`] and [`eigenvalues`] take (their scratch lives on the stack).
pub(crate) const MAX_N: usize = 32;

/// The eigenvalues of the upper Hessenberg `h` (`n x n` row-major for `n = dim.value()`, destroyed), unsorted, written
/// into `out`; `false` if the iteration did not converge. `hints` (a nearby matrix's eigenvalues, or
/// none) choose the first shifts for each eigenvalue: near-exact shifts converge in fewer
/// iterations, and any shift is valid, so poor hints cost only speed.
#[allow(clippy::many_single_char_names)] // the textbook's names for the shift and reflector
#[inline(always)]
pub(crate) fn hessenberg_eigenvalues<D: Dim>(
    h: &mut [f64],
    dim: D,
    out: &mut [Complex<f64>],
    hints: &[Complex<f64>],
) -> bool {
    let n = dim.value();
    let at = |i: usize, j: usize| i * n + j;
    let norm: f64 = (0..n).map(|i| (i.saturating_sub(1)..n).map(|j| h[at(i, j)].abs()).sum::<f64>()).sum();
    if norm == 0.0 {
        out[..n].fill(Complex::new(0.0, 0.0));
        return true;
    }
    // The active block is rows and columns lo..=hi; eigenvalues are found from the bottom up.
    let mut hi = n as isize - 1;
    let mut shift = 0.0; // sum of the exceptional shifts, subtracted from the diagonal
    let mut iterations = 0;
    while hi >= 0 {
        let last = hi as usize;
        // Deflate: the lowest negligible subdiagonal entry above `last` splits the matrix.
        let mut lo = last;
        while lo > 0 {
            let s = h[at(lo - 1, lo - 1)].abs() + h[at(lo, lo)].abs();
            let s = if s == 0.0 { norm } else { s };
            if h[at(lo, lo - 1)].abs() <= f64::EPSILON * s {
                h[at(lo, lo - 1)] = 0.0;
                break;
            }
            lo -= 1;
        }
        let x = h[at(last, last)];
        if lo == last {
            // A 1 x 1 block: one real eigenvalue.
            out[last] = Complex::new(x + shift, 0.0);
            hi -= 1;
            iterations = 0;
            continue;
        }
        let y = h[at(last - 1, last - 1)];
        let w = h[at(last, last - 1)] * h[at(last - 1, last)];
        if lo == last - 1 {
            // A 2 x 2 block: a real pair or a complex conjugate pair.
            let p = 0.5 * (y - x);
            let q = p * p + w;
            let z = q.abs().sqrt();
            let x = x + shift;
            if q >= 0.0 {
                let z = p + z.copysign(p);
                out[last - 1] = Complex::new(x + z, 0.0);
                out[last] = Complex::new(if z != 0.0 { x - w / z } else { x + z }, 0.0);
            } else {
                out[last - 1] = Complex::new(x + p, -z);
                out[last] = Complex::new(x + p, z);
            }
            hi -= 2;
            iterations = 0;
            continue;
        }
        if iterations == ITERATIONS_PER_VALUE {
            return false;
        }
        let (mut x, mut y, mut w) = (x, y, w);
        if iterations == 10 || iterations == 20 {
            // An exceptional shift breaks a cycle of the standard one.
            shift += x;
            for i in 0..=last {
                h[at(i, i)] -= x;
            }
            let s = h[at(last, last - 1)].abs() + h[at(last - 1, last - 2)].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        } else if iterations == 0 && !hints.is_empty() {
            (x, y, w) = hinted_shifts(x, y, w, shift, hints);
        }
        iterations += 1;
        // The first column of (H - s1)(H - s2) for the two shifts (the eigenvalues of the trailing
        // 2 x 2 block), started at the lowest row m where the bulge does not couple to row m - 1.
        let mut m = last - 2;
        let (mut p, mut q, mut r);
        loop {
            let z = h[at(m, m)];
            let (rr, ss) = (x - z, y - z);
            p = (rr * ss - w) / h[at(m + 1, m)] + h[at(m, m + 1)];
            q = h[at(m + 1, m + 1)] - z - rr - ss;
            r = h[at(m + 2, m + 1)];
            // Reciprocals multiply: a division costs several multiplications' time.
            let s = 1.0 / (p.abs() + q.abs() + r.abs());
            p *= s;
            q *= s;
            r *= s;
            if m == lo {
                break;
            }
            let coupling = h[at(m, m - 1)].abs() * (q.abs() + r.abs());
            let scale = p.abs() * (h[at(m - 1, m - 1)].abs() + z.abs() + h[at(m + 1, m + 1)].abs());
            if coupling <= f64::EPSILON * scale {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=last {
            h[at(i, i - 2)] = 0.0;
            if i != m + 2 {
                h[at(i, i - 3)] = 0.0;
            }
        }
        // Chase the bulge down with 3 x 3 reflectors (2 x 2 in the last step).
        for k in m..last {
            let end = k == last - 1;
            let mut scale = 0.0;
            if k != m {
                p = h[at(k, k - 1)];
                q = h[at(k + 1, k - 1)];
                r = if end { 0.0 } else { h[at(k + 2, k - 1)] };
                if p == 0.0 && q == 0.0 && r == 0.0 {
                    continue;
                }
                // Scaled only where the squares would overflow or underflow: a division less on
                // the iteration's critical path.
                let squares = p * p + q * q + r * r;
                if squares.is_normal() && squares < 1e300 {
                    scale = 1.0;
                } else {
                    scale = p.abs() + q.abs() + r.abs();
                    let inverse = 1.0 / scale;
                    p *= inverse;
                    q *= inverse;
                    r *= inverse;
                }
            }
            let s = (p * p + q * q + r * r).sqrt().copysign(p);
            if s == 0.0 {
                continue;
            }
            if k == m {
                if lo != m {
                    h[at(k, k - 1)] = -h[at(k, k - 1)];
                }
            } else {
                h[at(k, k - 1)] = -s * scale;
            }
            p += s;
            let (inverse_s, inverse_p) = (1.0 / s, 1.0 / p);
            let (vx, vy, vz) = (p * inverse_s, q * inverse_s, r * inverse_s);
            let (q, r) = (q * inverse_p, r * inverse_p);
            // Only the active block matters for its eigenvalues. Rows and columns are taken as
            // slices, so the loops carry no index checks.
            let (upper, lower) = h.split_at_mut((k + 1) * n);
            let row_k = &mut upper[k * n + k..=k * n + last];
            let (row_k1, rest) = lower.split_at_mut(n);
            let row_k1 = &mut row_k1[k..=last];
            if end {
                for (a, b) in row_k.iter_mut().zip(row_k1) {
                    let t = *a + q * *b;
                    *b -= t * vy;
                    *a -= t * vx;
                }
            } else {
                let row_k2 = &mut rest[k..=last];
                for ((a, b), c) in row_k.iter_mut().zip(row_k1).zip(row_k2) {
                    let mut t = *a + q * *b;
                    t += r * *c;
                    *c -= t * vz;
                    *b -= t * vy;
                    *a -= t * vx;
                }
            }
            for row in h[lo * n..(last.min(k + 3) + 1) * n].chunks_exact_mut(n) {
                if end {
                    let c = &mut row[k..k + 2];
                    let t = vx * c[0] + vy * c[1];
                    c[1] -= t * q;
                    c[0] -= t;
                } else {
                    let c = &mut row[k..k + 3];
                    let mut t = vx * c[0] + vy * c[1];
                    t += vz * c[2];
                    c[2] -= t * r;
                    c[1] -= t * q;
                    c[0] -= t;
                }
            }
        }
    }
    true
}

/// The monic characteristic polynomial `det(x I - H)` of the 4 x 4 upper Hessenberg `h`
/// (row-major), `c[k]` the coefficient of `x^k`, by La Budde's recurrence over the leading blocks
/// (expansion along each block's last column).
fn characteristic_polynomial(h: &[f64]) -> [f64; QUARTIC + 1] {
    let n = QUARTIC;
    // p[m] is the polynomial of the leading m x m block, coefficients from x^0.
    let mut p = [[0.0; QUARTIC + 1]; QUARTIC + 1];
    p[0][0] = 1.0;
    for m in 1..=n {
        let (done, rest) = p.split_at_mut(m);
        let next = &mut rest[0];
        let last = &done[m - 1];
        let diagonal = h[(m - 1) * n + m - 1];
        for k in 0..m {
            next[k + 1] += last[k];
            next[k] -= diagonal * last[k];
        }
        let mut product = 1.0;
        for i in 1..m {
            product *= h[(m - i) * n + m - i - 1];
            let factor = h[(m - 1 - i) * n + m - 1] * product;
            for (x, y) in next.iter_mut().zip(&done[m - 1 - i][..m - i]) {
                *x -= factor * y;
            }
        }
    }
    p[n]
}

/// The dimension [`quartic_shifts`] takes.
pub(crate) const QUARTIC: usize = 4;

/// The eigenvalues of the 4 x 4 upper Hessenberg `h` (row-major) as the roots of its
/// characteristic polynomial in closed form (Ferrari's method), into `out`: first shifts for the QR
/// iteration. Polynomial roots can be far less accurate than the iteration's eigenvalues, but any
/// shift is valid (a poor one costs only iterations); nothing is written unless every root is finite.
pub(crate) fn quartic_shifts(h: &[f64], out: &mut Vec<Complex<f64>>) {
    let [d, c1, b, a, _] = characteristic_polynomial(h);
    // x = y - a/4: y^4 + p y^2 + q y + r.
    let a4 = 0.25 * a;
    let a2 = a * a;
    let p = b - 0.375 * a2;
    let q = c1 - 0.5 * a * b + 0.125 * a2 * a;
    let r = d - a4 * c1 + a2 * b / 16.0 - 3.0 * a2 * a2 / 256.0;
    let roots = if q == 0.0 {
        // y^4 + p y^2 + r: y^2 is a root of z^2 + p z + r.
        let [z1, z2] = quadratic(p, r);
        [z1.sqrt(), -z1.sqrt(), z2.sqrt(), -z2.sqrt()]
    } else {
        // (y^2 + p/2 + m)^2 = (s y - q / (2 s))^2 with s^2 = 2 m, m the resolvent cubic's largest
        // root: m^3 + p m^2 + (p^2/4 - r) m - q^2/8 = 0, positive since it is negative at zero.
        let Some(m) = largest_cubic_root(p, 0.25 * p * p - r, -0.125 * q * q) else { return };
        if m <= 0.0 {
            return;
        }
        let s = (2.0 * m).sqrt();
        let t = 0.5 * q / s;
        let [y1, y2] = quadratic(-s, 0.5 * p + m + t);
        let [y3, y4] = quadratic(s, 0.5 * p + m - t);
        [y1, y2, y3, y4]
    };
    if roots.iter().all(|z| z.re.is_finite() && z.im.is_finite()) {
        out.extend(roots.iter().map(|z| Complex::new(z.re - a4, z.im)));
    }
}

/// The roots of `x^2 + b x + c`; a real pair has zero imaginary parts exactly.
fn quadratic(b: f64, c: f64) -> [Complex<f64>; 2] {
    let half = -0.5 * b;
    let disc = half * half - c;
    if disc >= 0.0 {
        // The larger root without cancellation, the other from the product.
        let big = half + disc.sqrt().copysign(half);
        let small = if big != 0.0 { c / big } else { 0.0 };
        [Complex::new(big, 0.0), Complex::new(small, 0.0)]
    } else {
        let im = (-disc).sqrt();
        [Complex::new(half, im), Complex::new(half, -im)]
    }
}

/// The largest real root of `t^3 + a t^2 + b t + c` (Cardano's or the trigonometric form, then a
/// Newton step), or `None` if it is not finite.
fn largest_cubic_root(a: f64, b: f64, c: f64) -> Option<f64> {
    // t = s - a/3: s^3 + p s + q.
    let a3 = a / 3.0;
    let p = b - a * a3;
    let q = (2.0 * a3 * a3 - b) * a3 + c;
    let half = 0.5 * q;
    let third = p / 3.0;
    let disc = half * half + third * third * third;
    let s = if disc > 0.0 {
        let root = disc.sqrt();
        // The two cube roots without cancellation: u = cbrt(-q/2 -+ root), v = -p / (3 u).
        let u = cube_root(-half - root.copysign(half));
        if u != 0.0 {
            u - third / u
        } else {
            0.0
        }
    } else if third < 0.0 {
        let rho = (-third).sqrt();
        let cos = (-half / (rho * rho * rho)).clamp(-1.0, 1.0);
        2.0 * rho * (cos.acos() / 3.0).cos()
    } else {
        0.0
    };
    let mut t = s - a3;
    // One Newton step mends the closed form's rounding.
    let f = ((t + a) * t + b) * t + c;
    let df = (3.0 * t + 2.0 * a) * t + b;
    if df != 0.0 {
        t -= f / df;
    }
    t.is_finite().then_some(t)
}

/// The real cube root to about 1e-14 relative: a first guess from the exponent's bits (within 4%)
/// and two Halley steps. Cheaper than `f64::cbrt`, and enough for a shift (the Newton step on the
/// cubic after it polishes the root anyway).
fn cube_root(x: f64) -> f64 {
    let a = x.abs();
    if a == 0.0 || !a.is_finite() {
        return x;
    }
    let mut y = f64::from_bits(a.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..2 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * a) / (2.0 * y3 + a);
    }
    y.copysign(x)
}

/// The double shift `(x, y, w)` (the shifts are the eigenvalues of `[[y, .], [., x]]` with `w` the
/// product of its off-diagonal entries) moved to the hints nearest the standard shifts: the hint
/// nearest the first and, for a real one, the real hint nearest the second (or itself again); a
/// complex hint with its conjugate. `shift` is what the diagonal has already been shifted by.
fn hinted_shifts(x: f64, y: f64, w: f64, shift: f64, hints: &[Complex<f64>]) -> (f64, f64, f64) {
    let p = 0.5 * (y - x);
    let q = p * p + w;
    let root = q.abs().sqrt();
    let (first, second) = if q >= 0.0 {
        (Complex::new(x + p + root, 0.0), Complex::new(x + p - root, 0.0))
    } else {
        (Complex::new(x + p, root), Complex::new(x + p, -root))
    };
    let nearest = |z: Complex<f64>, skip: Option<usize>, real: bool| {
        (0..hints.len())
            .filter(|&i| Some(i) != skip && (!real || hints[i].im == 0.0))
            .min_by(|&i, &j| (hints[i] - shift - z).norm_sqr().total_cmp(&(hints[j] - shift - z).norm_sqr()))
    };
    let Some(i) = nearest(first, None, false) else { return (x, y, w) };
    let h1 = hints[i] - shift;
    let (sum, product) = if h1.im != 0.0 {
        (2.0 * h1.re, h1.norm_sqr())
    } else {
        let h2 = nearest(second, Some(i), true).map_or(h1.re, |j| hints[j].re - shift);
        (h1.re + h2, h1.re * h2)
    };
    // x + y = sum and x y - w = product.
    let half = 0.5 * sum;
    (half, half, half * half - product)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Const, Dyn};

    /// A deterministic pseudo-random sequence in [-1, 1) (a linear congruential generator).
    fn numbers(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        }
    }

    /// The closed-form roots of the characteristic polynomial are the eigenvalues (to the
    /// polynomial's conditioning) for random matrices with real and complex eigenvalues.
    #[test]
    fn quartic_shifts_are_the_eigenvalues_of_random_matrices() {
        let mut next = numbers(7);
        for trial in 0..200 {
            let mut h: Vec<f64> = (0..QUARTIC * QUARTIC).map(|_| 3.0 * next()).collect();
            hessenberg(&mut h, Const::<QUARTIC>);
            let mut shifts = Vec::new();
            quartic_shifts(&h, &mut shifts);
            let mut exact = vec![Complex::new(0.0, 0.0); QUARTIC];
            assert!(hessenberg_eigenvalues(&mut h.clone(), Const::<QUARTIC>, &mut exact, &[]));
            assert_eq!(shifts.len(), QUARTIC, "trial {trial}: no shifts");
            let scale = exact.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            for z in &exact {
                let nearest = shifts.iter().map(|s| (s - z).norm()).fold(f64::INFINITY, f64::min);
                assert!(
                    nearest < 1e-6 * scale,
                    "trial {trial}: {z} is {nearest:e} from every shift {shifts:?}"
                );
            }
        }
    }

    fn sorted(mut v: Vec<Complex<f64>>) -> Vec<Complex<f64>> {
        v.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        v
    }

    fn ours(a: &[f64], n: usize) -> Vec<Complex<f64>> {
        let mut h = a.to_vec();
        hessenberg(&mut h, Dyn(n));
        let mut out = vec![Complex::new(0.0, 0.0); n];
        assert!(hessenberg_eigenvalues(&mut h, Dyn(n), &mut out, &[]), "no convergence for {a:?}");
        sorted(out)
    }

    fn nalgebras(a: &[f64], n: usize) -> Vec<Complex<f64>> {
        let m = nalgebra::DMatrix::from_row_slice(n, n, a);
        sorted(nalgebra::Schur::new(m).complex_eigenvalues().iter().copied().collect())
    }

    #[test]
    fn the_cube_root_is_the_standard_one_to_1e_14() {
        let mut next = numbers(7);
        for _ in 0..100_000 {
            let x = next() * 10f64.powi((next() * 200.0) as i32 - 100);
            assert!((cube_root(x) / x.cbrt() - 1.0).abs() < 1e-14, "{x:e}");
        }
        assert_eq!(cube_root(0.0), 0.0);
        assert!((cube_root(-8.0) + 2.0).abs() < 1e-14, "the sign is kept");
        assert!(cube_root(f64::NAN).is_nan());
    }

    #[test]
    fn the_reduction_is_a_similarity_to_hessenberg_form() {
        let mut next = numbers(3);
        let n = 6;
        let a: Vec<f64> = (0..n * n).map(|_| next()).collect();
        let mut h = a.clone();
        hessenberg(&mut h, Dyn(n));
        for i in 0..n {
            for j in 0..i.saturating_sub(1) {
                assert_eq!(h[i * n + j], 0.0);
            }
        }
        let trace = |m: &[f64]| (0..n).map(|i| m[i * n + i]).sum::<f64>();
        let frobenius = |m: &[f64]| m.iter().map(|x| x * x).sum::<f64>();
        assert!((trace(&a) - trace(&h)).abs() < 1e-14);
        assert!((frobenius(&a) - frobenius(&h)).abs() < 1e-13);
    }

    #[test]
    fn random_matrices_agree_with_the_schur_decomposition() {
        for seed in 0..400 {
            let mut next = numbers(seed);
            let n = 1 + (seed as usize % 12);
            // Entries over six decades, as a state matrix's are. The two agree to 2.3e-14 of the
            // largest entry at worst over these seeds.
            let a: Vec<f64> = (0..n * n).map(|_| next() * 10f64.powf(3.0 * next())).collect();
            let (x, y) = (ours(&a, n), nalgebras(&a, n));
            let scale = a.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
            for (p, q) in x.iter().zip(&y) {
                assert!((p - q).norm() < 1e-12 * scale, "seed {seed}, n {n}: {x:?} != {y:?}");
            }
        }
    }

    #[test]
    fn special_matrices() {
        // Zero, identity, a Jordan block, a rotation, a permutation (eigenvalues on the unit circle,
        // where the standard shift stalls without the exceptional one), a companion matrix.
        let c = Complex::new;
        assert_eq!(ours(&[0.0; 9], 3), [c(0.0, 0.0); 3]);
        assert_eq!(ours(&[1.0, 0.0, 0.0, 1.0], 2), [c(1.0, 0.0); 2]);
        let jordan = ours(&[2.0, 1.0, 0.0, 0.0, 2.0, 1.0, 0.0, 0.0, 2.0], 3);
        assert!(jordan.iter().all(|z| (z - c(2.0, 0.0)).norm() < 1e-5), "{jordan:?}");
        let rotation = ours(&[0.0, -1.0, 1.0, 0.0], 2);
        assert_eq!(rotation, [c(0.0, -1.0), c(0.0, 1.0)]);
        let shift: Vec<f64> = (0..16).map(|k| if (k / 4 + 1) % 4 == k % 4 { 1.0 } else { 0.0 }).collect();
        let roots = ours(&shift, 4);
        for (z, e) in roots.iter().zip([c(-1.0, 0.0), c(0.0, -1.0), c(0.0, 1.0), c(1.0, 0.0)]) {
            assert!((z - e).norm() < 1e-12, "{roots:?}");
        }
        // x^3 - 6x^2 + 11x - 6 = (x - 1)(x - 2)(x - 3).
        let companion = ours(&[6.0, -11.0, 6.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0], 3);
        for (z, e) in companion.iter().zip([1.0, 2.0, 3.0]) {
            assert!((z - c(e, 0.0)).norm() < 1e-12, "{companion:?}");
        }
    }
}
