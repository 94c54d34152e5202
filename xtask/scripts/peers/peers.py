"""Peers for `cargo xtask bench --peers`: the same Whipple bicycle (Moore's formulation, derived by
../sympy_whipple.py with SymPy's KanesMethod) through PyDy's code generators, timed on this machine.

Run: python3 xtask/scripts/peers/peers.py   (any Python 3; it makes and reuses target/peers-venv with
the pinned packages below, then runs itself there). Writes target/peers.json; prints progress.

Measured, at the benchmark bicycle (Meijaard et al. 2007) in Moore form:
  - SymPy: the derivation, and `count_ops` of the CSE of the constrained M and F (the very CSE that
    PyDy's C generator emits);
  - PyDy C (CMatrixGenerator) built with gcc -O2 into time_mf.c, a standalone C program: M+F, and
    M+F then a hand-written dense LU solve with partial pivoting, at the upright state at 4 m/s (the
    state of our `state_terms` and `accelerations_one_state` benches); checked against SymPy's
    lambdified M and F and numpy's solve;
  - PyDy Cython right-hand side (generate_ode_function(generator='cython')) called from Python, one
    call at the same state; and a 10 s simulation at 5 m/s from roll rate u4 = 0.5 rad/s with
    scipy's solve_ivp(method='RK45', rtol=1e-8, atol=1e-8).

The constrained model needs one change from sympy_whipple.py's defaults: KanesMethod's default
elimination of the dependent speeds (constraint_solver="LU") divides by pivots that vanish at the
upright state, so 27 of the 72 entries of its M and F are NaN there. The timed peers use
constraint_solver="CRAMER" (what SymPy's own bicycle test uses); LU is also derived, counted and
timed, at the state nudged by 1e-12 in yaw, roll and steer as PyDy's Carvallo-Whipple example nudges
its initial conditions; there its M and F are finite but reach 1e11 and cancel, so its u' is wrong
(about 13 where the steady motion has zero; CRAMER's is 1e-11): the nudge makes LU evaluable, not
right, and its figures are a cost only. PyDy takes the rest as PyDy's System would: KanesMethod's mass_matrix and
forcing over all eight speeds (five rows are the differentiated velocity constraints) with
q' = u, integrated over all 16 states (the constraints drift; the drift at 10 s is reported).
"""
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
VENV = ROOT / "target" / "peers-venv"
WORK = ROOT / "target" / "peers"
OUT = ROOT / "target" / "peers.json"

# Everything the venv holds, pinned (transitive dependencies too), so every run builds the same peers.
PINS = [
    "sympy==1.14.0",
    "mpmath==1.3.0",
    "pydy==0.9.4",
    "packaging==26.4",
    "cython==3.2.4",
    "numpy==2.4.6",
    "scipy==1.17.1",
    "setuptools==84.2.1",  # PyDy's Cython generator builds its extension with setuptools
]
GCC_FLAGS = ["-O2"]
CANNOT_RUN = 3  # exit status when this machine cannot provide the peers: xtask then skips them

# The benchmark bicycle in Moore form, in the order of models/src/whipple.rs PARAMETERS: the values of
# DynamicistToolKit's benchmark_to_moore(benchmark_parameters()), which our conversion
# (crates/bicycle/src/params/benchmark.rs) reproduces to 1e-14 (its test benchmark_bicycle_in_moore_form).
BENCHMARK_MOORE = {
    "rf": 0.35, "rr": 0.3, "d1": 0.9534570696121849, "d2": 0.2676445084476887,
    "d3": 0.03207142672761929, "l1": 0.4707271515135145, "l2": -0.47792881146460797,
    "l3": -0.00597083392418685, "l4": -0.3699518200282974, "mc": 85.0, "md": 2.0, "me": 4.0,
    "mf": 3.0, "ic11": 7.178169776497895, "ic22": 11.0, "ic33": 4.821830223502103,
    "ic31": 3.8225535938357873, "id11": 0.0603, "id22": 0.12, "ie11": 0.05841337700152972,
    "ie22": 0.06, "ie33": 0.007586622998470264, "ie31": 0.009119225261946298, "if11": 0.1405,
    "if22": 0.28, "g": 9.81,
}
LAMBDA = 0.3141592653589793  # the benchmark's steer axis tilt pi/10: its nominal pitch q5


# models/src/lib.rs CATALOGUE, each derived by sympy_whipple.py with the same components.
CATALOGUE = ["whipple", "lateral", "gyro", "lean", "flexible_rider", "gyro+lean", "lateral+lean",
             "lateral+gyro", "lateral+flexible_rider", "lateral+arms"]
# How long one SymPy derivation may run: enough for every model but the arms (about 7 s the largest).
DERIVATION_LIMIT_S = 60


def log(msg):
    print(f"peers: {msg}", flush=True)


def bootstrap():
    """Make target/peers-venv with the pinned packages (reused when its pins match) and re-run there."""
    python = VENV / "bin" / "python"
    if os.environ.get("PEERS_IN_VENV") == "1":
        return
    if not python.exists():
        log(f"creating {VENV}")
        if subprocess.run([sys.executable, "-m", "venv", str(VENV)]).returncode != 0:
            shutil.rmtree(VENV, ignore_errors=True)
            log(f"{sys.executable} cannot make a virtual environment (on Debian: apt-get install python3-venv)")
            sys.exit(CANNOT_RUN)
    marker = VENV / "peers-pins.txt"
    pins = "\n".join(PINS) + "\n"
    if not marker.exists() or marker.read_text() != pins:
        log("installing " + " ".join(PINS))
        pip = [str(python), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", *PINS]
        if subprocess.run(pip).returncode != 0:
            log("pip could not install the pinned packages from PyPI")
            sys.exit(CANNOT_RUN)
        marker.write_text(pins)
    os.environ["PEERS_IN_VENV"] = "1"
    os.execv(str(python), [str(python), str(Path(__file__).resolve()), *sys.argv[1:]])


def spread(samples):
    """Median, min and max of a list of timings."""
    s = sorted(samples)
    n = len(s)
    median = s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])
    return {"median": median, "min": s[0], "max": s[-1], "repetitions": n}


def cython_rhs(w, tmp_dir):
    """PyDy's Cython right-hand side of the derivation `w` (sympy_whipple.derive), as
    pydy.system.System sets it up for KanesMethod: the minimal mass-matrix form M(q) u' = F(q, u, r),
    q' = G(q, u) with KanesMethod's mass_matrix and forcing over all eight speeds (the dependent ones
    integrated through the differentiated constraints). Returns (rhs, q_order, u_order): rhs(x, t, r, p)
    with x = [q[q_order], u[u_order]] for q, u in the order of w.q, w.u (KanesMethod's order); also
    used by crates/python/bench/bench.py."""
    import sympy as sm
    from pydy.codegen.ode_function_generators import generate_ode_function

    kane = w.kane
    kd = kane.kindiffdict()
    rhs = generate_ode_function(
        kane.forcing, kane.q, kane.u, w.p, mass_matrix=kane.mass_matrix,
        coordinate_derivatives=sm.Matrix([kd[x.diff()] for x in kane.q]), specifieds=w.r,
        generator="cython", constants_arg_type="array", specifieds_arg_type="array",
        tmp_dir=str(tmp_dir))
    q_all, u_all = list(w.q), list(w.u)
    return rhs, [q_all.index(x) for x in kane.q], [u_all.index(x) for x in kane.u]


def main():
    bootstrap()
    started = time.perf_counter()
    import numpy as np
    import scipy
    import sympy as sm
    import Cython
    import pydy
    from pydy.codegen.c_code import CMatrixGenerator
    from pydy.codegen.ode_function_generators import generate_ode_function
    from scipy.integrate import solve_ivp
    from scipy.optimize import fsolve
    import sysconfig
    import timeit

    sys.path.insert(0, str(HERE.parent))
    import sympy_whipple

    gcc = shutil.which("gcc")
    if gcc is None:
        sys.exit("peers: gcc not found")
    if WORK.exists():
        shutil.rmtree(WORK)
    WORK.mkdir(parents=True)

    # SymPy's default elimination of the dependent speeds ("LU") gives M and F that are 0/0 at the
    # upright state; "CRAMER" (SymPy's own bicycle test) does not. The timed peers use CRAMER at the
    # exact state; LU is derived, counted and timed too, at the state nudged by 1e-12 in yaw, roll
    # and steer the way PyDy's Carvallo-Whipple example nudges its initial conditions.
    derived, sympy_figures = {}, {}
    for solver in ["LU", "CRAMER"]:
        log(f"deriving the Whipple bicycle with SymPy's KanesMethod(constraint_solver={solver!r})")
        t0 = time.perf_counter()
        derived[solver] = sympy_whipple.derive(solver)
        sympy_figures[solver] = {"derivation_s": time.perf_counter() - t0}
        log(f"derived in {sympy_figures[solver]['derivation_s']:.2f} s")
    w = derived["CRAMER"]
    kane = w.kane
    M, F = kane.mass_matrix, kane.forcing
    log(f"M is {M.shape[0]} x {M.shape[1]} over the speeds {[str(x.func) for x in kane.u]}")

    # The state: upright (every coordinate 0 but the pitch, solved from the holonomic constraint),
    # u6 = -v/rr, the dependent speeds solved from the velocity constraints; inputs zero.
    p = np.array([BENCHMARK_MOORE[s.name] for s in w.p])
    q_all, u_all = list(w.q), list(w.u)
    holonomic = sm.lambdify((q_all, w.p), w.holonomic, cse=True)
    B = sm.Matrix(w.velocity).jacobian(u_all)
    B_num = sm.lambdify((q_all, w.p), B, cse=True)
    dep = [u_all.index(x) for x in kane.u[len(kane.u) - B.shape[0]:]]
    ind = [i for i in range(len(u_all)) if i not in dep]

    def upright(v, roll_rate=0.0, nudge=0.0):
        q = np.zeros(8)
        q[[2, 3, 6]] = nudge
        q[4] = fsolve(lambda x: [holonomic(np.r_[q[:4], x[0], q[5:]], p)], [0.0], xtol=1e-15)[0]
        u = np.zeros(8)
        u[5] = -v / BENCHMARK_MOORE["rr"]
        u[3] = roll_rate
        b = np.array(B_num(q, p), dtype=float)
        u[dep] = np.linalg.solve(b[:, dep], -b[:, ind] @ u[ind])
        return q, u

    q, u = upright(4.0)
    r = np.zeros(3)
    names = lambda xs: [str(x.func) for x in xs]
    state = {
        "speed_m_per_s": 4.0,
        "q": dict(zip(names(q_all), q.tolist())),
        "u": dict(zip(names(u_all), u.tolist())),
        "r": dict(zip(names(w.r), r.tolist())),
        "p": dict(zip([s.name for s in w.p], p.tolist())),
        "pitch_minus_lambda": q[4] - LAMBDA,
        "holonomic_residual": float(holonomic(q, p)),
    }
    log(f"state: q5 = {q[4]!r} (lambda {LAMBDA!r}), u = {u.tolist()}")

    def c_peer(solver, q, u):
        """PyDy's C for M and F of one derivation, built with gcc into time_mf.c, run, and checked."""
        wd = WORK / f"c_{solver.lower()}"
        wd.mkdir()
        m, f = derived[solver].kane.mass_matrix, derived[solver].kane.forcing
        t0 = time.perf_counter()
        gen = CMatrixGenerator([q_all, u_all, w.r, w.p], [m, f])
        gen.write("whipple_mf", path=str(wd))
        codegen = time.perf_counter() - t0
        ops = sympy_whipple.count_cse_ops(gen.subexprs, [e for mat in gen.simplified_matrices for e in mat])
        sympy_figures[solver].update(cse_ops=int(ops), cse_subexpressions=len(gen.subexprs))
        log(f"{solver}: C written in {codegen:.1f} s; CSE of M and F: {ops} operations, "
            f"{len(gen.subexprs)} subexpressions")

        def c_array(name, x):
            return f"static double {name}[{len(x)}] = {{{', '.join(repr(float(v)) for v in x)}}};\n"

        (wd / "state.h").write_text(
            f"#define NQ {len(q)}\n#define NU {m.shape[0]}\n#define NR {len(r)}\n#define NP {len(p)}\n"
            + c_array("Q", q) + c_array("U", u) + c_array("R", r) + c_array("P", p))
        shutil.copy(HERE / "time_mf.c", wd / "time_mf.c")
        t0 = time.perf_counter()
        subprocess.run([gcc, *GCC_FLAGS, "-o", "time_mf", "time_mf.c", "whipple_mf.c", "-lm"], cwd=wd, check=True)
        gcc_seconds = time.perf_counter() - t0
        log(f"{solver}: gcc {' '.join(GCC_FLAGS)} in {gcc_seconds:.1f} s; timing")
        c = json.loads(subprocess.run([str(wd / "time_mf")], check=True, capture_output=True, text=True).stdout)

        # Check the C against SymPy's lambdified M and F, and its solve against numpy's.
        mf_num = sm.lambdify((q_all, u_all, w.r, w.p), [m, f], cse=True)
        m_ref, f_ref = (np.array(x, dtype=float) for x in mf_num(q, u, r, p))
        f_ref = f_ref.ravel()
        m_c, f_c, udot_c = np.array(c["M"]).reshape(m_ref.shape), np.array(c["F"]), np.array(c["udot"])
        scale = max(np.abs(m_ref).max(), np.abs(f_ref).max())
        udot_ref = np.linalg.solve(m_ref, f_ref)
        check = {
            "finite": bool(np.isfinite(m_c).all() and np.isfinite(f_c).all() and np.isfinite(udot_c).all()),
            "max_abs_diff_M_F_vs_lambdify": float(max(np.abs(m_c - m_ref).max(), np.abs(f_c - f_ref).max())),
            "max_abs_M_F": float(scale),
            "max_abs_diff_udot_vs_numpy_solve": float(np.abs(udot_c - udot_ref).max()),
            "max_abs_udot": float(np.abs(udot_ref).max()),
            "lu_status": c["lu_status"],
            "lu_known_solution_error": c["lu_known_solution_error"],
        }
        check["ok"] = bool(
            check["finite"] and check["lu_status"] == 0 and check["lu_known_solution_error"] <= 1e-9
            and check["max_abs_diff_M_F_vs_lambdify"] <= 1e-10 * max(scale, 1.0)
            and check["max_abs_diff_udot_vs_numpy_solve"] <= 1e-9 * max(check["max_abs_udot"], 1.0))
        if not check["ok"]:
            print(json.dumps(check, indent=1))
            sys.exit(f"peers: PyDy's C ({solver}) does not match SymPy's lambdified M and F at the state")
        result = {
            "mf_ns": spread(c["mf"]["ns_per_call"]), "mf_lu_ns": spread(c["mf_lu"]["ns_per_call"]),
            "calls_per_repetition": {"mf": c["mf"]["calls_per_repetition"],
                                     "mf_lu": c["mf_lu"]["calls_per_repetition"]},
            "codegen_s": codegen, "gcc_s": gcc_seconds, "check": check,
            "state": {"q": q.tolist(), "u": u.tolist()}, "udot": udot_c.tolist(),
        }
        log(f"{solver}: C matches lambdify (max diff {check['max_abs_diff_M_F_vs_lambdify']:.1e}); "
            f"M+F {result['mf_ns']['median']:.0f} ns, M+F+LU {result['mf_lu_ns']['median']:.0f} ns")
        return result

    # LU's M and F at the exact state, for the record.
    lu_num = sm.lambdify((q_all, u_all, w.r, w.p), [derived["LU"].kane.mass_matrix, derived["LU"].kane.forcing])
    with np.errstate(all="ignore"):
        lu_nan = int(sum(np.isnan(np.array(x, dtype=float)).sum() for x in lu_num(q, u, r, p)))
    sympy_figures["LU"]["nan_entries_of_M_F_at_the_state"] = lu_nan
    log(f"LU: {lu_nan} of the {M.shape[0] * (M.shape[0] + 1)} entries of M and F are NaN at the state")
    c_cramer = c_peer("CRAMER", q, u)
    nudge = 1e-12
    q_nudged, u_nudged = upright(4.0, nudge=nudge)
    c_lu = c_peer("LU", q_nudged, u_nudged)
    c_lu["nudge"] = {"q3 q4 q7": nudge}
    # The nudged state is as steady as the exact one, so u' there should be about zero: LU's is not
    # (its M and F reach 1/nudge and cancel), CRAMER's is.
    cramer_num = sm.lambdify((q_all, u_all, w.r, w.p), [M, F], cse=True)
    m_n, f_n = (np.array(v, dtype=float) for v in cramer_num(q_nudged, u_nudged, r, p))
    c_lu["max_abs_udot_nudged"] = {"LU": float(np.abs(c_lu["udot"]).max()),
                                   "CRAMER": float(np.abs(np.linalg.solve(m_n, f_n.ravel())).max())}
    log(f"max |u'| at the nudged (steady) state: {c_lu['max_abs_udot_nudged']}")

    # PyDy's Cython right-hand side, as pydy.system.System sets it up for KanesMethod: the minimal
    # mass-matrix form M(q) u' = F(q, u, r), q' = G(q, u) with KanesMethod's mass_matrix and forcing
    # over all eight speeds (the dependent ones integrated through the differentiated constraints).
    log("PyDy generate_ode_function(generator='cython'): CSE, Cython, compile")
    t0 = time.perf_counter()
    rhs, q_order, u_order = cython_rhs(w, WORK / "cython")
    cython_codegen = time.perf_counter() - t0

    def to_x(q, u):
        return np.ascontiguousarray(np.r_[q[q_order], u[u_order]])

    # Check it at the state (where u' = 0: steady upright motion) and where u' is not zero, the
    # simulation's start, against numpy's solve of SymPy's lambdified M and F.
    mf_num = sm.lambdify((q_all, u_all, w.r, w.p), [M, F], cse=True)
    q0, u0 = upright(5.0, roll_rate=0.5)
    rhs_check = {}
    for label, (qc, uc) in [("state", (q, u)), ("simulation_start", (q0, u0))]:
        m_ref, f_ref = (np.array(v, dtype=float) for v in mf_num(qc, uc, r, p))
        udot = np.linalg.solve(m_ref, f_ref.ravel())  # in KanesMethod's speed order, as xdot[8:]
        xdot = rhs(to_x(qc, uc), 0.0, r, p)
        diff = float(np.abs(xdot[8:] - udot).max())
        rhs_check[label] = {"max_abs_diff_udot": diff, "max_abs_udot": float(np.abs(udot).max())}
        if not (np.isfinite(xdot).all() and diff <= 1e-9 * max(np.abs(udot).max(), 1.0)):
            sys.exit(f"peers: PyDy's Cython right-hand side disagrees with numpy's solve by {diff} at the {label}")
    x = to_x(q, u)
    timer = timeit.Timer("rhs(x, 0.0, r, p)", globals={"rhs": rhs, "x": x, "r": r, "p": p})
    calls, _ = timer.autorange()
    calls = max(calls, int(calls * 0.2 / max(timer.timeit(calls), 1e-9)))
    rhs_ns = [1e9 * t / calls for t in timer.repeat(repeat=15, number=calls)]
    log(f"Cython rhs built in {cython_codegen:.1f} s; one call {spread(rhs_ns)['median']:.0f} ns")

    log("solve_ivp RK45, 10 s at 5 m/s from u4 = 0.5 rad/s")
    x0 = to_x(q0, u0)
    runs, sol = [], None
    for _ in range(5):
        t0 = time.perf_counter()
        sol = solve_ivp(lambda t, y: rhs(y, t, r, p), (0.0, 10.0), x0, method="RK45", rtol=1e-8, atol=1e-8)
        runs.append(time.perf_counter() - t0)
    end = sol.y[:, -1]
    q_end = np.empty(8)
    q_end[q_order] = end[:8]
    u_end = np.empty(8)
    u_end[u_order] = end[8:]
    b_end = np.array(B_num(q_end, p), dtype=float)
    simulation = {
        "t_end_s": 10.0, "speed_m_per_s": 5.0, "u4_0": 0.5, "method": "RK45", "rtol": 1e-8, "atol": 1e-8,
        "status": int(sol.status), "rhs_evaluations": int(sol.nfev), "steps": len(sol.t) - 1,
        "wall_s": spread(runs), "q4_end": float(q_end[3]), "q7_end": float(q_end[6]),
        "holonomic_residual_end": float(holonomic(q_end, p)),
        "velocity_constraint_residual_end": float(np.abs(b_end @ u_end).max()),
        "initial_state": {"q": q0.tolist(), "u": u0.tolist()},
    }
    log(f"{sol.nfev} evaluations, {spread(runs)['median']:.3f} s; q4(10 s) = {q_end[3]:.3e}, "
        f"holonomic drift {simulation['holonomic_residual_end']:.1e}")

    # Every catalogue model derived by SymPy, each in its own process with a time limit (the arms'
    # eight holonomic constraints make its symbolic elimination of a 13 x 13 block run for hours).
    catalogue = []
    for model in CATALOGUE:
        log(f"SymPy derives {model} (at most {DERIVATION_LIMIT_S} s)")
        script = [sys.executable, str(HERE.parent / "sympy_whipple.py"), model]
        try:
            out = subprocess.run(script, capture_output=True, text=True, timeout=DERIVATION_LIMIT_S)
            if out.returncode != 0:
                sys.exit(f"peers: SymPy's derivation of {model} failed:\n{out.stderr}")
            catalogue.append(json.loads(out.stdout))
            log(f"{model}: {catalogue[-1]['derivation_s']:.2f} s")
        except subprocess.TimeoutExpired:
            catalogue.append({"model": model, "stopped_after_s": DERIVATION_LIMIT_S})
            log(f"{model}: stopped after {DERIVATION_LIMIT_S} s")
    # The same models: SymPy's equations give our accelerations at a state with every coordinate,
    # speed and input nonzero (`bicycle eval`, built by `cargo xtask bench --peers`).
    import check_sympy_models
    for entry in catalogue:
        if "derivation_s" in entry:
            entry["udot_difference"] = check_sympy_models.check(entry["model"])

    gcc_version = subprocess.run([gcc, "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    result = {
        "about": "cargo xtask bench --peers: PyDy/SymPy on the Whipple bicycle, see xtask/scripts/peers/peers.py",
        "versions": {
            "python": sys.version.split()[0], "sympy": sm.__version__, "pydy": pydy.__version__,
            "cython": Cython.__version__, "numpy": np.__version__, "scipy": scipy.__version__,
            "gcc": gcc_version,
        },
        "pins": PINS,
        "gcc_flags": " ".join(GCC_FLAGS),
        "cython_extension_cflags": sysconfig.get_config_var("CFLAGS"),
        "state": state,
        "constraint_solver": "CRAMER",
        "speeds_order": names(kane.u),
        "coordinates_order": names(kane.q),
        "mass_matrix_shape": list(M.shape),
        "sympy": sympy_figures,
        "sympy_catalogue": catalogue,
        "c": c_cramer,
        "c_lu_nudged": c_lu,
        "cython_codegen_s": cython_codegen,
        "cython_rhs_one_call_ns": spread(rhs_ns),
        "cython_rhs_check": rhs_check,
        "cython_rhs_calls_per_repetition": calls,
        "simulation": simulation,
        "script_s": time.perf_counter() - started,
    }
    OUT.write_text(json.dumps(result, indent=1) + "\n")
    log(f"wrote {OUT} ({result['script_s']:.0f} s)")


if __name__ == "__main__":
    main()
