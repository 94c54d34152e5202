"""Eigenvalues of bicycle-kickplate-model linearised about upright straight running.

Model: mechmotum/bicycle-kickplate-model@6cc4d6557eb2f6779743b090a1d516b724e206a3 (unmodified export in
$KP_DIR, generated_functions.py built by its own model.py). Python 3.11.7, sympy 1.13.3, numpy 2.1.2,
scipy 1.14.1. Run: PYTHONPATH=. python -W ignore linearise.py   (about 1 min)

Method. f(x) = simulate.rhs(0, x, calc_inputs, p), the 24-state first-order ODE the model integrates
(x = [q1..q8, q11, q12, u1..u8, u11, u12, Fry, Ffy, Mrz, Mfz]), linear tyre law, no steer control.
Operating point x0 = simulate.setup_initial_conditions(...) exactly as base_simulation.py builds it
(q7 = 1e-14 there, here 1e-8: see below; u6 = -v/rr, u8 = -v/rf, u2 forced to 0, static compressions, steady tyre forces).
(1) FULL: J = df/dx by central differences, step h*max(1,|x_i|), h = 1e-6 (checked with 1e-5, 1e-7);
    its 24 eigenvalues contain 10 zeros (q1, q2, q3, q6, q8 ignorable; forward speed; the 4 conserved
    constraint residuals: holonomic and its rate, 2 longitudinal no-slip).
(2) REDUCED (check, and to tell the zeros from physical roots): z = [q4, q7, q11, q12, w, u3, u4, u7,
    u11, u12, Fry, Ffy, Mrz, Mfz], w = rear-contact lateral speed along A2 (= u2 at q3 = 0, w' = u2' - u1*u3); x(z) takes q5 from eval_holonomic = its baseline value (the model's
    initial condition leaves a 3.2 mm residual, kept), u6 = -v/rr, and (u1, u5, u8) from the model's
    three velocity constraints (eval_dep_speeds, re-solved for u8 instead of u2, which is regular at
    zero steer); Jz = d z'/dz by central differences; eigenvalues of Jz = the 14 non-zero ones.
q7 = 0 exactly gives NaN in f (1/det of the dependent-speed matrix) and setup_initial_conditions raises
LinAlgError, so the base point has a steer offset. The model's own q7 = 1e-14 works but leaves ~1e-3
round-off in the lateral->longitudinal/vertical entries of J (they should be O(q7)); q7 = 1e-8 (main
tables) leaves ~1e-8. The q7 steps (+-1e-6) straddle 0 without hitting it. Checked: q7 = 1e-10, 1e-14
and h = 1e-5, 1e-7 change no eigenvalue by more than ~1e-6 relative (see linearise.log).
"""
import sys
import numpy as np
from scipy.optimize import brentq
import kpcommon as k

Z_IDX = [3, 6, 8, 9, 11, 12, 13, 16, 18, 19, 20, 21, 22, 23]
Z_NAMES = [k.STATE_NAMES[i] for i in Z_IDX]


def full_jacobian(x0, p, ci, h=1e-6):
    n = len(x0)
    J = np.zeros((n, n))
    for i in range(n):
        d = h*max(1.0, abs(x0[i]))
        xp, xm = x0.copy(), x0.copy()
        xp[i] += d
        xm[i] -= d
        J[:, i] = (k.rhs(xp, p, ci) - k.rhs(xm, p, ci))/(2*d)
    return J


def constraint_matrix(q, p):
    """G (3x10) with G @ u = 0 the model's velocity constraints (y = yd = 0), from eval_dep_speeds:
    A_nh @ [u1, u2, u5] = -B_nh(u_ind), -B_nh linear in u_ind."""
    G = np.zeros((3, 10))
    ind = [2, 3, 5, 6, 7, 8, 9]
    A, _ = k.eval_dep_speeds(q, np.zeros(7), [0.0, 0.0], p)
    G[:, [0, 1, 4]] = A
    for j, col in enumerate(ind):
        e = np.zeros(7)
        e[j] = 1.0
        _, mB = k.eval_dep_speeds(q, e, [0.0, 0.0], p)
        G[:, col] = -np.asarray(mB, dtype=float).squeeze()
    return G


def make_x_of_z(x0, p):
    P = lambda n: p[k.IDX[n]]
    hargs = lambda q: (q[3], q[6], q[8], q[9], P('d1'), P('d2'), P('d3'), P('r_tf'), P('r_tr'), P('rf'), P('rr'))
    h0 = k.eval_holonomic(x0[4], *hargs(x0))

    def x_of_z(z):
        x = x0.copy()
        x[Z_IDX] = z
        q = x[:10]
        q[4] = brentq(lambda q5: k.eval_holonomic(q5, *hargs(q)) - h0, x0[4] - 0.2, x0[4] + 0.2, xtol=1e-16, rtol=1e-15)
        G = constraint_matrix(q, p)
        u = x[10:20]
        dep = [0, 4, 7]   # u1, u5, u8
        oth = [i for i in range(10) if i not in dep]
        u[dep] = np.linalg.solve(G[:, dep], -G[:, oth] @ u[oth])
        return x
    return x_of_z


def reduced_jacobian(x0, p, ci, h=1e-6):
    x_of_z = make_x_of_z(x0, p)
    z0 = x0[Z_IDX].copy()
    n = len(z0)
    J = np.zeros((n, n))
    for i in range(n):
        d = h*max(1.0, abs(z0[i]))
        zp, zm = z0.copy(), z0.copy()
        zp[i] += d
        zm[i] -= d
        J[:, i] = (zdot(x_of_z(zp), p, ci) - zdot(x_of_z(zm), p, ci))/(2*d)
    return J


def zdot(x, p, ci):
    """z' with the u2 slot replaced by the rear-contact lateral speed in the yaw frame,
    w = -u1*sin(q3) + u2*cos(q3), so that q3 is ignorable (q3 = 0 in the chart): w' = u2' - u1*u3."""
    xd = k.rhs(x, p, ci)
    zd = xd[Z_IDX]
    zd[4] = xd[11] - x[10]*x[12]
    return zd


def sort_ev(ev):
    # sort by real part descending (least stable first), then imag descending
    return np.array(sorted(ev, key=lambda c: (-round(c.real, 9), -c.imag)))


def split_full(ev_full, ev_red):
    """Match the 14 reduced eigenvalues to full-Jacobian ones; return (matched, rest, maxdiff)."""
    rest = list(ev_full)
    matched, diffs = [], []
    for lam in ev_red:
        j = int(np.argmin([abs(r - lam) for r in rest]))
        matched.append(rest[j])
        diffs.append(abs(rest[j] - lam)/max(1.0, abs(lam)))
        rest.pop(j)
    return np.array(matched), np.array(rest), max(diffs)


def run(variant, speeds, h=1e-6, q7=1e-8, verbose=True):
    p = k.params(variant)
    ci = k.make_inputs()
    rows, info = [], []
    for v in speeds:
        x0, _ = k.steady_state(v, p, q7=q7)
        Jf = full_jacobian(x0, p, ci, h)
        Jr = reduced_jacobian(x0, p, ci, h)
        evr, vecr = np.linalg.eig(Jr)
        evf = np.linalg.eigvals(Jf)
        matched, zeros, diff = split_full(evf, evr)
        ev = sort_ev(matched)
        rows.append((v, ev))
        info.append((v, diff, np.max(np.abs(zeros)), evr, vecr))
        if verbose:
            print(f'{variant} v={v:4.1f} full-vs-reduced rel diff {diff:.1e}, max |zero eig| {np.max(np.abs(zeros)):.1e}, '
                  f'unstable: {[complex(round(c.real, 6), round(c.imag, 6)) for c in ev if c.real > 0]}', flush=True)
            for lam, vec in zip(evr, vecr.T):
                if lam.real > 0 and lam.imag >= 0:
                    # rates of roll, steer, yaw [rad/s] and lateral speed w [m/s], normalised to the largest
                    r = np.abs(vec[[6, 7, 5, 4]])
                    r = r/r.max()
                    print(f'    {lam:.6f}: |u4| {r[0]:.3f} |u7| {r[1]:.3f} |u3| {r[2]:.3f} |w| {r[3]:.3f}', flush=True)
    return rows, info


def write_csv(path, rows):
    n = max(len(ev) for _, ev in rows)
    with open(path, 'w') as f:
        f.write('# eigenvalues (1/s), sorted by real part descending; 10 zero eigenvalues '
                '(ignorable q1 q2 q3 q6 q8, speed, 4 constraint residuals) removed\n')
        f.write('v,' + ','.join(f'ev{i+1}_re,ev{i+1}_im' for i in range(n)) + '\n')
        for v, ev in rows:
            f.write(f'{v:g},' + ','.join(f'{c.real:.9g},{c.imag:.9g}' for c in ev) + '\n')


if __name__ == '__main__':
    speeds = [float(s) for s in range(1, 11)]
    variants = sys.argv[1:] or ['a', 'b', 'c']
    for var in variants:
        rows, info = run(var, speeds)
        write_csv(f'eigenvalues_{var}.csv', rows)
        # step-size and steer-offset checks
        worst = 0.0
        for h, q7 in [(1e-5, 1e-8), (1e-7, 1e-8), (1e-6, 1e-10), (1e-6, 1e-14)]:
            rows2, _ = run(var, speeds, h=h, q7=q7, verbose=False)
            for (v, e1), (_, e2) in zip(rows, rows2):
                d = max(min(abs(a - b) for b in e2)/max(1.0, abs(a)) for a in e1)
                worst = max(worst, d)
            print(f'{var}: h={h:g}, q7={q7:g}: max rel change of eigenvalues vs h=1e-6, q7=1e-8: '
                  f'{max(max(min(abs(a - b) for b in e2)/max(1.0, abs(a)) for a in e1) for (v, e1), (_, e2) in zip(rows, rows2)):.1e}', flush=True)
