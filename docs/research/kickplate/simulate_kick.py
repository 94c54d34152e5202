"""Kick-plate force response of bicycle-kickplate-model.

Model: mechmotum/bicycle-kickplate-model@6cc4d6557eb2f6779743b090a1d516b724e206a3 (unmodified export in
$KP_DIR). Python 3.11.7, sympy 1.13.3, numpy 2.1.2, scipy 1.14.1.
Run: PYTHONPATH=. python -W ignore simulate_kick.py   (a few minutes)

Input: Fkp (lateral force along N2 at the rear contact, model.py:339) = 50 N for 0.5 <= t < 0.6 s, else 0;
plate displacement y = yd = ydd = 0; no steer torque; linear tyre law; v = 5 m/s; 3 s.
Initial state: the model's own setup_initial_conditions (q7 = 1e-14, as base_simulation.py).
Integration: scipy solve_ivp on the model's simulate.rhs, DOP853, rtol = atol = 1e-10, restarted at the
pulse edges t = 0.5 and 0.6 s (the input is discontinuous there); cross-checked with LSODA
rtol = atol = 1e-12 (the model's own simulate() uses LSODA, rtol 1e-12). Integration stops, as the
model's fall_detector does, if |roll| reaches 45 deg.
Patch (numerical only): the rhs is evaluated through kpcommon.rhs_bridged, which for |q7| < 1e-6
linearly interpolates the model's rhs between q7 = -1e-6 and +1e-6. Without it the integration stalls
(30000+ steps, status -1) in the pulse segment: before the kick q7 drifts from 1e-14 to ~1e-20, where
the model's 1/det(A_nh) (det ~ q7) makes its rhs round-off noise; the singularity is removable.
Also checks the linearisation: x' = J dx + B Fkp with J, B by central differences (as linearise.py).
"""
import numpy as np
from scipy.integrate import solve_ivp
import kpcommon as k

V, T_END, DT, F_KP, T_ON, T_OFF = 5.0, 3.0, 0.01, 50.0, 0.5, 0.6
COLS = ['t', 'q3', 'q4', 'q7', 'u3', 'u4', 'u7', 'q2', 'Fry', 'Ffy', 'Mrz', 'Mfz']
IDX = [k.STATE_NAMES.index(c) for c in COLS[1:]]


def fall(t, x):
    return np.deg2rad(45.0) - abs(x[3])


fall.terminal = True


def simulate(variant, method='DOP853', tol=1e-10):
    p = k.params(variant)
    x0, _ = k.steady_state(V, p, q7=1e-14)
    t_all = np.round(np.arange(0.0, T_END + DT/2, DT), 10)
    segs = [(0.0, T_ON, 0.0), (T_ON, T_OFF, F_KP), (T_OFF, T_END, 0.0)]
    ts, xs, x = [], [], x0
    for a, b, f in segs:
        ci = k.make_inputs(lambda t, f=f: f)
        te = t_all[(t_all >= a - 1e-12) & (t_all <= b + 1e-12)]
        sol = solve_ivp(lambda t, y: k.rhs_bridged(y, p, ci, t), (a, b), x, t_eval=te, method=method,
                        rtol=tol, atol=tol, events=fall)
        keep = slice(0, None) if not ts else slice(1, None)   # drop duplicated segment start
        ts.append(sol.t[keep])
        xs.append(sol.y.T[keep])
        if sol.status == 1:
            print(f'{variant}: |roll| reached 45 deg at t = {sol.t_events[0][0]:.4f} s; stopped')
            break
        x = sol.y[:, -1]
    return np.concatenate(ts), np.vstack(xs), x0, p


def write(path, t, X, note):
    with open(path, 'w') as f:
        f.write(f'# {note}\n')
        f.write(','.join(COLS) + '\n')
        for ti, xi in zip(t, X):
            f.write(f'{ti:.2f},' + ','.join(f'{xi[j]:.10e}' for j in IDX) + '\n')


def linear_check(variant, t, X, x0, p):
    import linearise as L
    x0l, _ = k.steady_state(V, p, q7=1e-8)
    J = L.full_jacobian(x0l, p, k.make_inputs())
    d = 1.0
    B = (k.rhs(x0l, p, k.make_inputs(lambda t: d)) - k.rhs(x0l, p, k.make_inputs(lambda t: -d)))/(2*d)
    dx = np.zeros(24)
    out = [dx.copy()]
    tl = [0.0]
    for a, b, f in [(0.0, T_ON, 0.0), (T_ON, T_OFF, F_KP), (T_OFF, t[-1], 0.0)]:
        te = t[(t >= a - 1e-12) & (t <= b + 1e-12)]
        sol = solve_ivp(lambda tt, y: J @ y + B*f, (a, b), dx, t_eval=te, rtol=1e-11, atol=1e-13)
        out += list(sol.y.T[1:])
        tl += list(sol.t[1:])
        dx = sol.y[:, -1]
    Xl = np.array(out)
    for name in ['q4', 'q7', 'u3']:
        j = k.STATE_NAMES.index(name)
        nl = X[:, j] - x0[j]
        print(f'{variant}: linear vs nonlinear {name}: max |diff| {np.max(np.abs(Xl[:, j] - nl)):.3e} '
              f'(max |nonlinear| {np.max(np.abs(nl)):.3e}) over t <= {t[-1]:.2f} s')


if __name__ == '__main__':
    for var, note in [('b', 'variant (b): camber force and moment signs flipped to the physical convention'),
                      ('a', 'variant (a): as published')]:
        t, X, x0, p = simulate(var)
        t2, X2, _, _ = simulate(var, method='LSODA', tol=1e-12)
        n = min(len(t), len(t2))
        print(f'{var}: DOP853(1e-10) vs LSODA(1e-12) max |diff| q4 {np.max(np.abs(X[:n, 3] - X2[:n, 3])):.2e}, '
              f'q7 {np.max(np.abs(X[:n, 6] - X2[:n, 6])):.2e}, Fry {np.max(np.abs(X[:n, 20] - X2[:n, 20])):.2e} N')
        write(f'kick_response_{var}.csv', t, X,
              f'bicycle-kickplate-model@6cc4d65, balanceassistv1_gabriele, linear tyre law, {note}; v = 5 m/s; '
              f'Fkp = 50 N along N2 at the rear contact for 0.5 <= t < 0.6 s; y = 0; no steer torque; '
              f'SI units (m, rad, rad/s, N, N m); DOP853 rtol = atol = 1e-10')
        i = np.argmax(np.abs(X[:, 3]))
        print(f'{var}: rows {len(t)}, t_end {t[-1]:.2f}, max |q4| {abs(X[i, 3]):.4e} rad at t = {t[i]:.2f}, '
              f'final q2 {X[-1, 1]:.4e} m, q3 {X[-1, 2]:.4e}, q4 {X[-1, 3]:.4e}, q7 {X[-1, 6]:.4e}')
        m = t <= 1.5
        linear_check(var, t[m], X[m], x0, p)
