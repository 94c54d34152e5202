"""Check that sympy_whipple.py's catalogue models are ours: at a state with every coordinate, speed
and input nonzero, SymPy's equations (KanesMethod, CRAMER) give the accelerations `bicycle eval`
gives.

Run (after `cargo build --release -p bicycle-cli`, with SymPy and NumPy, e.g. in target/peers-venv):
    target/peers-venv/bin/python xtask/scripts/check_sympy_models.py [MODEL...]
Prints the largest relative difference per model; exits 1 if one is above 1e-9.
"""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import sympy as sm

import sympy_whipple

ROOT = Path(__file__).resolve().parents[2]
BICYCLE = ROOT / "target" / "release" / "bicycle"
# The parameter set each model is benchmarked with (bicycle::system::CHAPTER_SETS, from each component's chapter set).
# lateral+arms is not here: SymPy does not derive it in reasonable time.
SETS = {
    "whipple": "benchmark", "lateral": "benchmark+lateral-1m", "gyro": "gyrobike",
    "lean": "browser-jason-lean", "flexible_rider": "delorenzo",
    "gyro+lean": "browser-jason-lean+gyrobike-flywheel", "lateral+lean": "browser-jason-lean+lateral-1m",
    "lateral+gyro": "gyrobike+lateral-1m", "lateral+flexible_rider": "delorenzo+lateral-1m",
}


def bicycle(*args):
    out = subprocess.run([str(BICYCLE), *args, "--format", "json"], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"bicycle {' '.join(args)}: {out.stderr}")
    return json.loads(out.stdout)


def check(model):
    components = [] if model == "whipple" else model.split("+")
    w = sympy_whipple.derive("CRAMER", components)
    params = bicycle("params", SETS[model], "--model", model)["parameters"]

    def value(symbol):
        # SymPy names a component's parameters after it (`d4_lean`); ours are `d4`, or `d4_lean`
        # where two components share the name.
        name = symbol.name
        for c in components:
            if name.endswith("_" + c):
                base = name[: -len(c) - 1]
                name = name if name in params else base
        if name not in params:
            sys.exit(f"{model}: no value for {symbol.name}")
        return params[name]

    # Independent coordinates and speeds, all nonzero (dependent ones are solved by `bicycle eval`).
    rng = np.random.default_rng(7)
    dependent_q = {str(q.func) for q in w.kane.q[len(w.kane.q) - len(w.kane._qdep):]}
    dependent_u = {str(u.func) for u in w.kane.u[len(w.kane.u) - len(w.kane._udep):]}
    qs = {str(q.func): 0.2 * rng.uniform(-1, 1) for q in w.q if str(q.func) not in dependent_q}
    us = {str(u.func): rng.uniform(-1, 1) for u in w.u if str(u.func) not in dependent_u}
    us["u6"] = -10.0
    rs = {str(r.func): rng.uniform(-1, 1) for r in w.r}
    ours = bicycle("eval", "--model", model, "--params", SETS[model],
                   "--q", ",".join(f"{k}={v!r}" for k, v in qs.items()),
                   "--u", ",".join(f"{k}={v!r}" for k, v in us.items()),
                   "--r", ",".join(f"{k}={v!r}" for k, v in rs.items()))
    values = {q: ours["q"][str(q.func)] for q in w.q}
    values.update({u: ours["u"][str(u.func)] for u in w.u})
    values.update({p: value(p) for p in w.p})
    values.update({r: rs[str(r.func)] for r in w.r})
    symbols = list(values)
    numbers = [values[s] for s in symbols]
    M = sm.lambdify([symbols], w.kane.mass_matrix, cse=True)(numbers)
    F = sm.lambdify([symbols], w.kane.forcing, cse=True)(numbers)
    udot = np.linalg.solve(np.array(M, dtype=float), np.array(F, dtype=float).ravel())
    theirs = {str(u.func): x for u, x in zip(w.kane.u, udot)}
    scale = max(abs(x) for x in ours["udot"].values())
    error = max(abs(theirs[k] - ours["udot"][k]) for k in theirs) / scale
    print(f"check: {model:24s} largest |u' SymPy - u' ours| / max |u'| = {error:.1e}", flush=True)
    return error


def main():
    models = sys.argv[1:] or list(SETS)
    worst = max(check(m) for m in models)
    sys.exit(0 if worst < 1e-9 else 1)


if __name__ == "__main__":
    main()
