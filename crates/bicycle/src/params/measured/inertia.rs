//! Moments of inertia from pendulum periods (BicycleParameters' `inertia` module): the compound
//! pendulum for moments about `y`, the torsional pendulum calibrated with a rod for the wheels and
//! for the in-plane tensors, and the parallel axis theorem.

use std::f64::consts::PI;

use super::com::Line;
use super::uncertain::Uncertain;

/// The moment about the mass centre of a body of mass `m` swinging with period `period` about a
/// pivot at `l` from its mass centre: `(T / 2 pi)^2 m g l - m l^2`.
pub(super) fn compound_pendulum(
    period: &Uncertain,
    m: &Uncertain,
    g: &Uncertain,
    l: &Uncertain,
) -> Uncertain {
    (period / (2.0 * PI)).squared() * m * g * l - m * l.squared()
}

/// A torsional pendulum's stiffness, from the period `period` of the calibration rod (a solid
/// cylinder of mass `m`, length `length` and diameter `diameter` twisted about a transverse axis).
pub(super) fn rod_stiffness(
    m: &Uncertain,
    length: &Uncertain,
    diameter: &Uncertain,
    period: &Uncertain,
) -> Uncertain {
    let radius = diameter / 2.0;
    let rod = m / 12.0 * (3.0 * radius.squared() + length.squared());
    4.0 * PI * PI * rod / period.squared()
}

/// The moment about the torsional pendulum's axis of a body that swings with `period`.
pub(super) fn torsional(stiffness: &Uncertain, period: &Uncertain) -> Uncertain {
    stiffness * period.squared() / (4.0 * PI * PI)
}

/// The in-plane tensor `[Ixx, Ixz, Izz]` from the moments `moments[i]` about the pendulum axes
/// `e_i = (cos beta_i, 0, -sin beta_i)`: `J_i = Ixx cos^2 - 2 Ixz sin cos + Izz sin^2`. Three
/// orientations are solved exactly; more in the least-squares sense (BicycleParameters' `pinv`,
/// whose derivative, exact here, includes the residuals' part).
pub(super) fn in_plane_tensor(lines: &[Line], moments: &[Uncertain]) -> [Uncertain; 3] {
    let rows: Vec<[Uncertain; 3]> = lines
        .iter()
        .map(|line| {
            let (s, c) = (line.beta.sin(), line.beta.cos());
            [c.squared(), -2.0 * &s * &c, s.squared()]
        })
        .collect();
    let (matrix, right) = if rows.len() == 3 {
        (rows.to_vec(), moments.to_vec())
    } else {
        // The normal equations: for a matrix of full column rank, pinv(A) J = (A^T A)^-1 A^T J, a
        // function of A and J whose derivative is pinv's.
        let product = |f: &dyn Fn(&[Uncertain; 3]) -> Uncertain| {
            rows.iter().skip(1).fold(f(&rows[0]), |sum, row| sum + f(row))
        };
        let matrix = (0..3)
            .map(|i| std::array::from_fn(|j| product(&|row| &row[i] * &row[j])))
            .collect::<Vec<[Uncertain; 3]>>();
        let right = (0..3)
            .map(|i| {
                rows.iter()
                    .zip(moments)
                    .skip(1)
                    .fold(&rows[0][i] * &moments[0], |sum, (row, m)| sum + &row[i] * m)
            })
            .collect();
        (matrix, right)
    };
    let [xx, xz, zz] = solve3(matrix, right);
    [xx, xz, zz]
}

/// The solution of the 3x3 system `matrix x = right`, by Gaussian elimination with partial pivoting
/// on the nominal values.
fn solve3(mut a: Vec<[Uncertain; 3]>, mut b: Vec<Uncertain>) -> [Uncertain; 3] {
    for k in 0..3 {
        let pivot = (k..3).max_by(|&i, &j| a[i][k].value().abs().total_cmp(&a[j][k].value().abs())).unwrap();
        a.swap(k, pivot);
        b.swap(k, pivot);
        for i in k + 1..3 {
            let factor = &a[i][k] / &a[k][k];
            let (upper, lower) = a.split_at_mut(i);
            for (entry, above) in lower[0].iter_mut().zip(&upper[k]).skip(k) {
                *entry = &*entry - &factor * above;
            }
            b[i] = &b[i] - &factor * &b[k];
        }
    }
    let mut x: [Uncertain; 3] = std::array::from_fn(|_| Uncertain::exact(0.0));
    for i in (0..3).rev() {
        let mut sum = b[i].clone();
        for j in i + 1..3 {
            sum = sum - &a[i][j] * &x[j];
        }
        x[i] = sum / &a[i][i];
    }
    x
}

/// A body's in-plane inertia `[Ixx, Iyy, Izz, Ixz]` moved by the parallel axis theorem from its
/// mass centre to a point `(dx, 0, dz)` from it, for a body of mass `m`.
pub(super) fn parallel_axis(
    inertia: &[Uncertain; 4],
    m: &Uncertain,
    dx: &Uncertain,
    dz: &Uncertain,
) -> [Uncertain; 4] {
    let [xx, yy, zz, xz] = inertia;
    [xx + m * dz.squared(), yy + m * (dx.squared() + dz.squared()), zz + m * dx.squared(), xz - m * dx * dz]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tensor_is_recovered_from_its_axes() {
        // Moments about four axes of a known tensor: three solve it exactly, four by least squares.
        let (xx, xz, zz) = (0.5, -0.1, 0.3);
        let lines: Vec<Line> = [0.1, 0.9, 2.0, 2.7]
            .iter()
            .map(|&b| Line {
                beta: Uncertain::variable(b, 0.01),
                slope: Uncertain::exact(0.0),
                intercept: Uncertain::exact(0.0),
            })
            .collect();
        let moments: Vec<Uncertain> = lines
            .iter()
            .map(|l| {
                let (s, c) = l.beta.value().sin_cos();
                Uncertain::variable(xx * c * c - 2.0 * xz * s * c + zz * s * s, 0.001)
            })
            .collect();
        for n in [3, 4] {
            let tensor = in_plane_tensor(&lines[..n], &moments[..n]);
            for (got, want) in tensor.iter().zip([xx, xz, zz]) {
                assert!((got.value() - want).abs() < 1e-14, "{n}: {} vs {want}", got.value());
            }
        }
    }
}
