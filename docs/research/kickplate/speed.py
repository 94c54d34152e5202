"""Speed: the kick-plate model's rhs against ours (bicycle_kane, whipple+kickplate_tyres), in one process,
interleaved rounds. Run with a venv holding both: its sympy/scipy and bicycle_kane (pip install
./crates/python), PYTHONPATH=. python -W ignore speed.py. Ours also solves the dependent coordinate
(Newton on the front contact) at every call; its rhs does not."""
import time, numpy as np
import kpcommon as kp
import bicycle_kane as bk
p = kp.params('b'); ci = kp.make_inputs()
x0, _ = kp.steady_state(5.0, p, q7=1e-8)
x = x0.copy(); x[3] = 0.01; x[13] = 0.1
ours = bk.System('whipple+kickplate_tyres', 'kickplate-balanceassistv1-gabriele+kickplate-linear')
q, u = ours.upright(5.0)
q = np.array(q); u = np.array(u); q[3] = 0.01; u[3] = 0.1
Q = np.tile(q, (1000, 1)); U = np.tile(u, (1000, 1))
def per_call(f, n):
    t = time.perf_counter()
    for _ in range(n): f()
    return (time.perf_counter() - t) / n
rows = []
for rep in range(5):
    a = per_call(lambda: kp.rhs(x, p, ci), 500)
    b = per_call(lambda: ours.state_derivative(q, u), 5000)
    c = per_call(lambda: ours.state_derivative(Q, U), 50) / 1000
    rows.append((a, b, c))
    print(f"round {rep}: KP rhs {a*1e6:.1f} us; ours one call {b*1e6:.2f} us ({a/b:.0f}x); ours per state in a 1000-state call {c*1e9:.0f} ns ({a/c:.0f}x)")
r1 = sorted(a/b for a, b, c in rows); r2 = sorted(a/c for a, b, c in rows)
print("median ratios", r1[2], r2[2])
