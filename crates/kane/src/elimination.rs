//! The constrained accelerations as expressions over the numbers of `M`, `F`, `B` and `b`, for code
//! generation: the elimination the runtime does numerically, written out for the model's sparsity.
//!
//! The entries of `M`, `F`, `B`, `b` are fresh symbols (structural zeros stay zero), so the result is
//! the numeric algorithm restricted to the nonzeros, not a symbolic expansion. The dependent
//! accelerations are eliminated with pivots chosen once, at generation, by scaled complete pivoting on
//! two sample states; the reduced mass matrix is factored `L D L^T`. Every pivot is an output, and the
//! runtime uses the result only when each pivot is large against its row (otherwise it solves with
//! partial pivoting), so no result ever rests on a division by a vanishing pivot.

use crate::arena::Expr;
use crate::eval::Interpreter;
use crate::kanes_method::EquationSet;

/// The elimination of one model.
pub struct Elimination {
    /// Symbols standing for `M` (row-major; zero where `M` is structurally zero; `M[i][j]` and
    /// `M[j][i]` are the same symbol).
    pub m: Vec<Expr>,
    /// Symbols for `F`.
    pub f: Vec<Expr>,
    /// Symbols for `B` (row-major, zeros kept).
    pub b: Vec<Expr>,
    /// Symbols for `b`.
    pub bias: Vec<Expr>,
    /// The accelerations `u'`, length `nu`.
    pub acc: Vec<Expr>,
    /// `C = -B_d^-1 B_i` (`nc x ni`): the dependent speeds are `u_d = C u_i`.
    pub c: Vec<Vec<Expr>>,
    /// The pivots: those of `B_d` in elimination order, then the `D` of the reduced mass matrix, then
    /// its diagonal.
    pub pivots: Vec<Expr>,
    /// The row of `B` each constraint pivot was taken from.
    pub pivot_rows: Vec<usize>,
    /// Intermediate values, in order: a symbol and the expression it stands for. They keep each step
    /// of the algorithm one value (so later steps do not re-expand earlier ones into longer sums).
    pub lets: Vec<(Expr, Expr)>,
}

/// Binds intermediate values to fresh symbols.
struct Lets(Vec<(Expr, Expr)>);

impl Lets {
    /// `value` as a symbol standing for it (a number or a symbol stays as it is).
    fn bind(&mut self, value: Expr) -> Expr {
        if value.as_symbol().is_some() || value.as_num().is_some() {
            return value;
        }
        let symbol = Expr::constant(&format!("elimination#{}", self.0.len()));
        self.0.push((symbol, value));
        symbol
    }
}

/// A small deterministic generator (xorshift64*) for the sample states.
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// `B` at two sample states: every coordinate zero with every parameter one, and a random state.
fn sample_constraints(eqs: &EquationSet) -> [Vec<f64>; 2] {
    let flat: Vec<Expr> = eqs.constraint_matrix.iter().flatten().copied().collect();
    let interp = Interpreter::new(&flat);
    let mut rng = Rng(0x5eed_1234_abcd_0001);
    let mut random: Vec<(Expr, f64)> = eqs.coordinates.iter().map(|&q| (q, 1.2 * rng.next() - 0.6)).collect();
    random.extend(eqs.parameters.iter().map(|&p| (p, 0.5 + rng.next())));
    let at = |values: &dyn Fn(Expr) -> f64| interp.eval(|s| values(s.expr()));
    let is_parameter = |e: Expr| eqs.parameters.contains(&e);
    let simple = at(&|e| if is_parameter(e) { 1.0 } else { 0.0 });
    let lookup = at(&|e| random.iter().find(|(x, _)| *x == e).map_or(0.0, |v| v.1));
    [simple, lookup]
}

/// Symbols `name[i,j]` for the structurally nonzero entries of `rows`.
fn symbols(name: &str, rows: &[Vec<Expr>], symmetric: bool) -> Vec<Expr> {
    let n = rows.first().map_or(0, Vec::len);
    let mut out = Vec::with_capacity(rows.len() * n);
    for (i, row) in rows.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            out.push(if e.is_zero() {
                Expr::zero()
            } else if symmetric && j < i {
                Expr::constant(&format!("{name}[{j},{i}]"))
            } else {
                Expr::constant(&format!("{name}[{i},{j}]"))
            });
        }
    }
    out
}

/// The elimination of `eqs` (see the module documentation); `None` if the dependent block of `B` is
/// structurally singular (no fixed pivot order exists: the runtime's partial pivoting is left to fail).
pub fn eliminate(eqs: &EquationSet) -> Option<Elimination> {
    let (nu, nc) = (eqs.speeds.len(), eqs.constraint_matrix.len());
    let dep = &eqs.dependent_speeds;
    let ind: Vec<usize> = (0..nu).filter(|i| !dep.contains(i)).collect();
    let ni = ind.len();
    let m = symbols("M", &eqs.mass_matrix, true);
    let f: Vec<Expr> = (0..nu)
        .map(|i| if eqs.forcing[i].is_zero() { Expr::zero() } else { Expr::constant(&format!("F[{i}]")) })
        .collect();
    let b = symbols("B", &eqs.constraint_matrix, false);
    let bias: Vec<Expr> =
        (0..nc)
            .map(|i| {
                if eqs.constraint_bias[i].is_zero() {
                    Expr::zero()
                } else {
                    Expr::constant(&format!("b[{i}]"))
                }
            })
            .collect();

    let mut lets = Lets(Vec::new());
    let triangular = forward_eliminate(eqs, &ind, &b, &bias, &mut lets)?;
    let dependent = back_substitute(&triangular, ni, &mut lets);
    let (mr, fr) = reduced_dynamics(&m, &f, dep, &ind, &dependent);
    let (l, d, diagonal) = ldlt(&mr, &mut lets);
    let ai = independent_accelerations(&l, &d, &fr, &mut lets);
    let acc = accelerations(nu, dep, &ind, &dependent, &ai);
    let Triangular { order, mut pivots, .. } = triangular;
    pivots.extend(d.iter().copied());
    pivots.extend(diagonal);
    let pivot_rows = order.iter().map(|&(r, _)| r).collect();
    let c = (0..nc).map(|k| (0..ni).map(|a| dependent.c(k, a)).collect()).collect();
    Some(Elimination { m, f, b, bias, acc, c, pivots, pivot_rows, lets: lets.0 })
}

/// The augmented constraint rows `[B_d | -B_i | -b]` after forward elimination.
struct Triangular {
    /// The rows, each pivot's column zero in the rows not yet eliminated when it was taken.
    rows: Vec<Vec<Expr>>,
    /// The pivots' (row, column), in elimination order.
    order: Vec<(usize, usize)>,
    /// The pivots themselves, in the same order.
    pivots: Vec<Expr>,
}

/// Forward elimination of `[B_d | -B_i | -b]` (`ind` the independent speeds), each pivot chosen by
/// scaled complete pivoting on the sample states; `None` if `B_d` is structurally singular.
#[allow(clippy::needless_range_loop)] // numeric kernels read best with indices
fn forward_eliminate(
    eqs: &EquationSet,
    ind: &[usize],
    b: &[Expr],
    bias: &[Expr],
    lets: &mut Lets,
) -> Option<Triangular> {
    let (nu, nc) = (eqs.speeds.len(), eqs.constraint_matrix.len());
    let dep = &eqs.dependent_speeds;
    let ni = ind.len();
    // The augmented rows [B_d | -B_i | -b], symbolic and at the two samples.
    let samples = sample_constraints(eqs);
    let width = nc + ni + 1;
    let mut rows: Vec<Vec<Expr>> = (0..nc)
        .map(|i| {
            let mut row: Vec<Expr> = dep.iter().map(|&d| b[i * nu + d]).collect();
            row.extend(ind.iter().map(|&j| -b[i * nu + j]));
            row.push(-bias[i]);
            row
        })
        .collect();
    let mut numeric: Vec<Vec<Vec<f64>>> = samples
        .iter()
        .map(|s| (0..nc).map(|i| dep.iter().map(|&d| s[i * nu + d]).collect()).collect())
        .collect();
    let (mut free_rows, mut free_cols): (Vec<usize>, Vec<usize>) = ((0..nc).collect(), (0..nc).collect());
    let mut order: Vec<(usize, usize)> = Vec::with_capacity(nc);
    let mut pivots = Vec::with_capacity(nc + 2 * ni);
    for _ in 0..nc {
        // Scaled complete pivoting on the samples, among structurally nonzero entries: the largest
        // mean over the samples of an entry's size against its row.
        let score = |r: usize, c: usize| -> f64 {
            numeric
                .iter()
                .map(|a| {
                    let row_max = free_cols.iter().fold(0.0f64, |x, &k| x.max(a[r][k].abs()));
                    if row_max > 0.0 {
                        a[r][c].abs() / row_max
                    } else {
                        0.0
                    }
                })
                .sum::<f64>()
                / numeric.len() as f64
        };
        let mut best: Option<(f64, usize, usize)> = None;
        for &r in &free_rows {
            for &c in &free_cols {
                if rows[r][c].is_zero() {
                    continue;
                }
                let s = score(r, c);
                if best.is_none_or(|(bs, _, _)| s > bs) {
                    best = Some((s, r, c));
                }
            }
        }
        let (_, r, c) = best?;
        let pivot = rows[r][c];
        let inverse = lets.bind(pivot.recip());
        for &i in free_rows.iter().filter(|&&i| i != r) {
            if rows[i][c].is_zero() {
                continue;
            }
            let l = lets.bind(rows[i][c] * inverse);
            for j in 0..width {
                if j != c && !rows[r][j].is_zero() {
                    rows[i][j] = lets.bind(rows[i][j] - l * rows[r][j]);
                }
            }
            rows[i][c] = Expr::zero();
            for a in numeric.iter_mut() {
                let l = a[i][c] / a[r][c];
                for j in 0..nc {
                    a[i][j] -= l * a[r][j];
                }
            }
        }
        free_rows.retain(|&x| x != r);
        free_cols.retain(|&x| x != c);
        order.push((r, c));
        pivots.push(pivot);
    }
    Some(Triangular { rows, order, pivots })
}

/// The dependent accelerations as `C a_i + c0`: row `k` holds the `ni` entries of `C`'s row `k`,
/// then `c0[k]`.
struct Dependent(Vec<Vec<Expr>>);

impl Dependent {
    /// `C[k][a]`.
    fn c(&self, k: usize, a: usize) -> Expr {
        self.0[k][a]
    }

    /// `c0[k]`.
    fn c0(&self, k: usize) -> Expr {
        self.0[k][self.0[k].len() - 1]
    }
}

/// Back substitution through the triangular rows, column by column of their right-hand side: the
/// dependent accelerations in terms of the `ni` independent ones.
fn back_substitute(triangular: &Triangular, ni: usize, lets: &mut Lets) -> Dependent {
    let Triangular { rows, order, .. } = triangular;
    let nc = order.len();
    let mut solution: Vec<Vec<Expr>> = vec![vec![Expr::zero(); ni + 1]; nc];
    for (k, &(r, c)) in order.iter().enumerate().rev() {
        let inverse = lets.bind(rows[r][c].recip());
        for col in 0..=ni {
            let mut terms = vec![rows[r][nc + col]];
            for &(_, c2) in &order[k + 1..] {
                if !rows[r][c2].is_zero() {
                    terms.push(-(rows[r][c2] * solution[c2][col]));
                }
            }
            solution[c][col] = lets.bind(Expr::sum(terms) * inverse);
        }
    }
    Dependent(solution)
}

/// The reduced mass matrix `T^T M T` and forcing `T^T (F - M t)`, with `T = [I; C]` over the
/// independent speeds `ind` and the dependent `dep`, and `t = [0; c0]`.
fn reduced_dynamics(
    m: &[Expr],
    f: &[Expr],
    dep: &[usize],
    ind: &[usize],
    dependent: &Dependent,
) -> (Vec<Vec<Expr>>, Vec<Expr>) {
    let (nu, nc, ni) = (f.len(), dep.len(), ind.len());
    let cmat = |k: usize, a: usize| dependent.c(k, a);
    let c0 = |k: usize| dependent.c0(k);
    // M T and F - M t first.
    let mij = |i: usize, j: usize| m[i * nu + j];
    let mt: Vec<Vec<Expr>> = (0..nu)
        .map(|row| {
            (0..ni)
                .map(|a| {
                    Expr::sum(
                        std::iter::once(mij(row, ind[a]))
                            .chain((0..nc).map(|k| mij(row, dep[k]) * cmat(k, a))),
                    )
                })
                .collect()
        })
        .collect();
    let g: Vec<Expr> = (0..nu)
        .map(|row| Expr::sum(std::iter::once(f[row]).chain((0..nc).map(|k| -(mij(row, dep[k]) * c0(k))))))
        .collect();
    let mut mr = vec![vec![Expr::zero(); ni]; ni];
    for a in 0..ni {
        for bcol in a..ni {
            let e = Expr::sum(
                std::iter::once(mt[ind[a]][bcol]).chain((0..nc).map(|k| cmat(k, a) * mt[dep[k]][bcol])),
            );
            mr[a][bcol] = e;
            mr[bcol][a] = e;
        }
    }
    let fr: Vec<Expr> = (0..ni)
        .map(|a| Expr::sum(std::iter::once(g[ind[a]]).chain((0..nc).map(|k| cmat(k, a) * g[dep[k]]))))
        .collect();
    (mr, fr)
}

/// `L D L^T` of the reduced mass matrix `mr`: `(L, D, the diagonal of mr)`, the diagonal bound once
/// since its pivot's scale (in the pivots) reads it too.
fn ldlt(mr: &[Vec<Expr>], lets: &mut Lets) -> (Vec<Vec<Expr>>, Vec<Expr>, Vec<Expr>) {
    let ni = mr.len();
    let mut l = vec![vec![Expr::zero(); ni]; ni];
    let mut d = vec![Expr::zero(); ni];
    let diagonal: Vec<Expr> = (0..ni).map(|k| lets.bind(mr[k][k])).collect();
    for k in 0..ni {
        d[k] = lets
            .bind(Expr::sum(std::iter::once(diagonal[k]).chain((0..k).map(|j| -(l[k][j] * l[k][j] * d[j])))));
        let inverse = lets.bind(d[k].recip());
        for i in k + 1..ni {
            let s = Expr::sum(std::iter::once(mr[i][k]).chain((0..k).map(|j| -(l[i][j] * l[k][j] * d[j]))));
            l[i][k] = lets.bind(s * inverse);
        }
    }
    (l, d, diagonal)
}

/// The independent accelerations from `L D L^T a_i = fr`: forward substitution, the diagonal, then
/// back substitution.
fn independent_accelerations(l: &[Vec<Expr>], d: &[Expr], fr: &[Expr], lets: &mut Lets) -> Vec<Expr> {
    let ni = fr.len();
    let mut y = vec![Expr::zero(); ni];
    for i in 0..ni {
        y[i] = lets.bind(Expr::sum(std::iter::once(fr[i]).chain((0..i).map(|j| -(l[i][j] * y[j])))));
    }
    let mut ai = vec![Expr::zero(); ni];
    for i in (0..ni).rev() {
        let z = y[i] * d[i].recip();
        ai[i] = lets.bind(Expr::sum(std::iter::once(z).chain((i + 1..ni).map(|j| -(l[j][i] * ai[j])))));
    }
    ai
}

/// All `nu` accelerations: the independent `ai`, and the dependent `C a_i + c0`.
fn accelerations(nu: usize, dep: &[usize], ind: &[usize], dependent: &Dependent, ai: &[Expr]) -> Vec<Expr> {
    let mut acc = vec![Expr::zero(); nu];
    for (a, &i) in ind.iter().enumerate() {
        acc[i] = ai[a];
    }
    for (k, &dk) in dep.iter().enumerate() {
        acc[dk] = Expr::sum(
            std::iter::once(dependent.c0(k)).chain((0..ind.len()).map(|a| dependent.c(k, a) * ai[a])),
        );
    }
    acc
}
