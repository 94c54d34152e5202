"""Benchmark (not a test) of bicycle_kane from Python beside PyDy's Cython right-hand side of the same
Whipple bicycle, called from Python in the same run on this machine.

Run: python3 crates/python/bench/bench.py   (any Python 3 with venv; takes a few minutes the first
time). It reuses the project's PyDy setup, xtask/scripts/peers/peers.py: its virtual environment
target/peers-venv with the same pinned sympy, pydy, cython, numpy and scipy (made if missing), its
derivation (xtask/scripts/sympy_whipple.py, SymPy's KanesMethod, constraint_solver="CRAMER" as the
timed peers there use) and its `cython_rhs`, the PyDy Cython right-hand side `cargo xtask bench
--peers` times. bicycle_kane is installed into that environment from ./crates/python (release build).
Writes target/bench-python.json and prints one table of ratios (ours / peer: below 1 means faster).

Timed, at the benchmark bicycle (Meijaard et al. 2007) in Moore form:
  1. one state derivative from Python: `System.state_derivative(q, u)` against `rhs(x, t, r, p)`, at
     the upright state at 4 m/s (peers.py's state);
  2. 10,000 states: one vectorised `state_derivative` call against a Python loop of 10,000 `rhs`
     calls (PyDy has no vectorised call), the states random near the upright motion and consistent
     with the constraints (solved by bicycle_kane, checked against PyDy's u' to 1e-9);
  3. a 1,000-speed eigenvalue sweep: `System.eig(speeds)` (exact linearisation, mode tracking)
     against what a PyDy user does with the same right-hand side: at each speed, the reduced A over
     roll, steer and their rates by central differences of `rhs` (8 calls, step 1e-6), each
     perturbed state made consistent by solving the dependent speeds from SymPy's lambdified velocity
     constraint matrix, then numpy's eigvals (checked against ours to 1e-5).
Timings here vary twofold between runs: compare figures within one run only.
"""
import json
import os
import subprocess
import sys
import time
import timeit
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
sys.path.insert(0, str(ROOT / "xtask" / "scripts" / "peers"))
sys.path.insert(0, str(ROOT / "xtask" / "scripts"))
import peers  # noqa: E402  (the project's PyDy setup: PINS, VENV, spread, cython_rhs)

OUT = ROOT / "target" / "bench-python.json"
WORK = ROOT / "target" / "bench-python"


def log(msg):
    print(f"bench: {msg}", flush=True)


def bootstrap():
    """Run in peers.py's venv (made with its pins if missing), with bicycle_kane installed from source."""
    python = peers.VENV / "bin" / "python"
    if os.environ.get("BENCH_IN_VENV") == "1":
        return
    if not python.exists():
        log(f"creating {peers.VENV}")
        subprocess.run([sys.executable, "-m", "venv", str(peers.VENV)], check=True)
    marker = peers.VENV / "peers-pins.txt"
    pins = "\n".join(peers.PINS) + "\n"
    pip = [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    if not marker.exists() or marker.read_text() != pins:
        log("installing " + " ".join(peers.PINS))
        subprocess.run([*pip, *peers.PINS], check=True)
        marker.write_text(pins)
    log("installing bicycle_kane from ./crates/python (release build)")
    subprocess.run([*pip, "--force-reinstall", "--no-deps", str(ROOT / "crates" / "python")], check=True)
    os.environ["BENCH_IN_VENV"] = "1"
    os.execv(str(python), [str(python), str(Path(__file__).resolve()), *sys.argv[1:]])


def best_per_call(stmt, globals_, number, repeat=7):
    """Timings per call [s] of `stmt`, `number` calls per repetition."""
    timer = timeit.Timer(stmt, globals=globals_)
    return [t / number for t in timer.repeat(repeat=repeat, number=number)]


def main():
    bootstrap()
    import numpy as np
    import sympy as sm
    import pydy
    import sympy_whipple

    import bicycle_kane as bk

    WORK.mkdir(parents=True, exist_ok=True)
    log("deriving the Whipple bicycle with SymPy (CRAMER) and building PyDy's Cython right-hand side")
    t0 = time.perf_counter()
    w = sympy_whipple.derive("CRAMER")
    rhs, q_order, u_order = peers.cython_rhs(w, WORK / "cython")
    log(f"peer ready in {time.perf_counter() - t0:.0f} s")
    p = np.array([peers.BENCHMARK_MOORE[s.name] for s in w.p])
    r = np.zeros(3)
    bike = bk.System("whipple", "benchmark")
    # The same numbers (our conversion reproduces DynamicistToolKit's to 1e-14), in the same order.
    assert list(bike.parameters) == [s.name for s in w.p]
    assert np.allclose(list(bike.parameters.values()), p, rtol=1e-13, atol=0)
    assert bike.coordinates == [str(x.func) for x in w.q] and bike.speeds == [str(x.func) for x in w.u]

    def to_x(q, u):
        """A state in PyDy's order (KanesMethod's: independent coordinates and speeds first)."""
        return np.ascontiguousarray(np.r_[q[q_order], u[u_order]])

    def udot_peer(x):
        """u' in Moore's order from PyDy's x'."""
        out = np.empty(8)
        out[u_order] = x[8:]
        return out

    figures = {}

    # 1. One state derivative from Python.
    q, u = bike.upright(4.0)
    x = to_x(q, u)
    assert np.abs(bike.state_derivative(q, u)[8:] - udot_peer(rhs(x, 0.0, r, p))).max() < 1e-9
    n = 20000
    ours = best_per_call("f(q, u)", {"f": bike.state_derivative, "q": q, "u": u}, n)
    theirs = best_per_call("rhs(x, 0.0, r, p)", {"rhs": rhs, "x": x, "r": r, "p": p}, n)
    figures["one_state_derivative"] = {"ours_s": peers.spread(ours), "pydy_s": peers.spread(theirs)}

    # 2. 10,000 states: one vectorised call against a loop of rhs calls.
    count = 10_000
    rng = np.random.default_rng(0)
    Q, U = np.tile(q, (count, 1)), np.tile(u, (count, 1))
    Q[:, 3], Q[:, 6] = rng.uniform(-0.3, 0.3, count), rng.uniform(-0.3, 0.3, count)
    U[:, 3], U[:, 6] = rng.uniform(-1, 1, count), rng.uniform(-1, 1, count)
    U[:, 5] = -rng.uniform(3, 7, count) / 0.3
    Q, U = bike.solve(Q, U)
    X = np.array([to_x(Q[k], U[k]) for k in range(count)])
    ours_x = bike.state_derivative(Q, U)
    theirs_x = np.array([udot_peer(rhs(X[k], 0.0, r, p)) for k in range(count)])
    scale = np.abs(theirs_x).max()
    agree = float(np.abs(ours_x[:, 8:] - theirs_x).max())
    assert agree < 1e-9 * max(scale, 1.0), agree

    def loop():
        for k in range(count):
            rhs(X[k], 0.0, r, p)

    ours = best_per_call("f(Q, U)", {"f": bike.state_derivative, "Q": Q, "U": U}, 1)
    theirs = best_per_call("loop()", {"loop": loop}, 1)
    figures["states_10000"] = {"ours_s": peers.spread(ours), "pydy_s": peers.spread(theirs),
                               "max_abs_diff_udot": agree, "max_abs_udot": float(scale)}

    # 3. A 1,000-speed sweep.
    speeds = np.linspace(0.0, 10.0, 1000)
    q_all, u_all = list(w.q), list(w.u)
    B = sm.Matrix(w.velocity).jacobian(u_all)
    B_num = sm.lambdify((q_all, w.p), B, cse=True)
    dep = [u_all.index(s) for s in w.kane.u[len(w.kane.u) - B.shape[0]:]]
    ind = [i for i in range(8) if i not in dep]
    reduced = [(True, 3), (True, 6), (False, 3), (False, 6)]  # q4, q7, u4, u7 in Moore's order
    rows = [q_order.index(3), q_order.index(6), 8 + u_order.index(3), 8 + u_order.index(6)]

    def consistent(qv, uv):
        b = np.asarray(B_num(qv, p), dtype=float)
        uv = uv.copy()
        uv[dep] = np.linalg.solve(b[:, dep], -b[:, ind] @ uv[ind])
        return to_x(qv, uv)

    def pydy_sweep():
        h = 1e-6
        out = np.empty((len(speeds), 4), dtype=complex)
        for k, v in enumerate(speeds):
            q0, u0 = q.copy(), np.zeros(8)
            u0[5] = -v / 0.3
            a = np.empty((4, 4))
            for j, (is_q, i) in enumerate(reduced):
                xs = []
                for sign in (1.0, -1.0):
                    qv, uv = q0.copy(), u0.copy()
                    (qv if is_q else uv)[i] += sign * h
                    xs.append(rhs(consistent(qv, uv), 0.0, r, p)[rows])
                a[:, j] = (xs[0] - xs[1]) / (2 * h)
            out[k] = np.sort_complex(np.linalg.eigvals(a))
        return out

    theirs_e = pydy_sweep()
    ours_e = np.sort_complex(bike.eig(speeds))
    agree_e = float(np.abs(ours_e - theirs_e).max())
    assert agree_e < 1e-5, agree_e
    ours = best_per_call("f(s)", {"f": bike.eig, "s": speeds}, 1, repeat=5)
    theirs = best_per_call("g()", {"g": pydy_sweep}, 1, repeat=3)
    figures["sweep_1000_speeds"] = {"ours_s": peers.spread(ours), "pydy_s": peers.spread(theirs),
                                    "max_abs_diff_eigenvalues": agree_e}

    result = {
        "about": "crates/python/bench/bench.py: bicycle_kane from Python beside PyDy's Cython rhs",
        "versions": {"python": sys.version.split()[0], "bicycle_kane": bk.__version__,
                     "pydy": pydy.__version__, "sympy": sm.__version__, "numpy": np.__version__},
        "state": {"speed_m_per_s": 4.0, "q": q.tolist(), "u": u.tolist()},
        "figures": figures,
    }
    OUT.write_text(json.dumps(result, indent=1) + "\n")
    log(f"wrote {OUT}")
    print()
    print(f"{'':34} {'bicycle_kane':>14} {'PyDy Cython':>14} {'ours / peer':>12}")
    for name, label, unit, scale_ in [
        ("one_state_derivative", "one state derivative", "us", 1e6),
        ("states_10000", "10,000 state derivatives", "ms", 1e3),
        ("sweep_1000_speeds", "1,000-speed eigenvalue sweep", "ms", 1e3),
    ]:
        f = figures[name]
        a, b = f["ours_s"]["median"], f["pydy_s"]["median"]
        print(f"{label:34} {a * scale_:>11.2f} {unit} {b * scale_:>11.2f} {unit} {a / b:>12.4f}")


if __name__ == "__main__":
    main()
