"""Shared set-up for running mechmotum/bicycle-kickplate-model headless.

Model: mechmotum/bicycle-kickplate-model@6cc4d6557eb2f6779743b090a1d516b724e206a3,
exported unmodified to $KP_DIR (default /tmp/kickplate); `python model.py` there generates
generated_functions.py (its own code path). Nothing of the model is rewritten here: this file
imports its rhs(), setup_initial_conditions(), calc_linear_tire_force() and eval_angles(), and only
supplies an input function like icsc2023_abstract_figure.calc_inputs (linear tyre law, y = 0) with
no steer controller (T4 = T6 = T7 = 0).
Packages used: Python 3.11.7, sympy 1.13.3, numpy 2.1.2, scipy 1.14.1 (pydy 0.7.1 installed, unused).
"""
import contextlib
import io
import os
import sys

import numpy as np

KP_DIR = os.environ.get('KP_DIR', '/tmp/kickplate')
sys.path.insert(0, KP_DIR)
with contextlib.redirect_stdout(io.StringIO()):
    import simulate as kpsim  # prints a test evaluation; silenced
    from symbols import ps, rr, rf, c_pf, c_pr, c_mpf, c_mpr, r_tf, r_tr
    from parameters import balanceassistv1_gabriele
    from inputs import calc_linear_tire_force
    from generated_functions import eval_angles, eval_dep_speeds, eval_holonomic

IDX = {str(s): i for i, s in enumerate(ps)}
STATE_NAMES = ['q1', 'q2', 'q3', 'q4', 'q5', 'q6', 'q7', 'q8', 'q11', 'q12',
               'u1', 'u2', 'u3', 'u4', 'u5', 'u6', 'u7', 'u8', 'u11', 'u12',
               'Fry', 'Ffy', 'Mrz', 'Mfz']


def params(variant):
    """Parameter array in the model's ps order.
    'a': balanceassistv1_gabriele as published.
    'b': camber terms flipped to the physical sign by negating c_pf, c_pr, c_mpf, c_mpr, so that
         calc_linear_tire_force gives Fy = (c_a*alpha - |c_p|*phi)*Fz, Mz = -(c_ma*alpha + |c_mp|*phi)*Fz.
    'c': as 'b' with r_tf = r_tr = 0 (no torus)."""
    p = dict(balanceassistv1_gabriele)
    if variant in ('b', 'c'):
        for s in (c_pf, c_pr, c_mpf, c_mpr):
            p[s] = -p[s]
    if variant == 'c':
        p[r_tf] = 0.0
        p[r_tr] = 0.0
    return np.array([p[s] for s in ps], dtype=float)


def make_inputs(fkp=lambda t: 0.0):
    """Input function r = [T4, T6, T7, Fkp, y, yd, ydd, Fry_, Ffy_, Mrz_, Mfz_] (same body as
    icsc2023_abstract_figure.calc_inputs, with the steer torque set to zero)."""
    def calc_inputs(t, x, p):
        q, u = x[:10], x[10:20]
        q11, q12, u11, u12 = q[8], q[9], u[8], u[9]
        c_f, c_r, k_f, k_r = p[2], p[9], p[26], p[27]
        Frz = -k_r*q11 - c_r*u11
        Ffz = -k_f*q12 - c_f*u12
        y, yd, ydd = 0.0, 0.0, 0.0
        c_af, c_ar = p[0], p[1]
        c_maf, c_mar, c_mpf_, c_mpr_, c_pf_, c_pr_ = p[3], p[4], p[5], p[6], p[7], p[8]
        alphar, alphaf, phir, phif = eval_angles(q, u, [y, yd], p)
        Fry, Mrz = calc_linear_tire_force(alphar, phir, Frz, c_ar, c_pr_, c_mar, c_mpr_)
        Ffy, Mfz = calc_linear_tire_force(alphaf, phif, Ffz, c_af, c_pf_, c_maf, c_mpf_)
        return [0.0, 0.0, 0.0, fkp(t), y, yd, ydd, Fry, Ffy, Mrz, Mfz]
    return calc_inputs


def steady_state(v, p, q7=1e-14, calc_inputs=None, quiet=True):
    """Operating point built exactly as base_simulation.py / icsc2023 do: q = 0 except q7 (1e-14 there)
    and q5 from eval_holonomic; u6 = -v/rr, u8 = -v/rf, other independent speeds 0; u1, u2, u5 from
    eval_dep_speeds then u2 forced to 0 (simulate.py:187); q11, q12 static compressions; tyre forces
    = steady-state law values."""
    calc_inputs = calc_inputs or make_inputs()
    q = np.array([0, 0, 0, 0, np.nan, 0, q7, 0, 0, 0], dtype=float)
    u = np.array([np.nan, np.nan, 0, 0, np.nan, -v/p[IDX['rr']], 0, -v/p[IDX['rf']], 0, 0])
    f = np.full(4, np.nan)
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        x0 = kpsim.setup_initial_conditions(q, u, f, p, calc_inputs)
    if not quiet:
        print(buf.getvalue())
    return x0, buf.getvalue()


def rhs(x, p, calc_inputs, t=0.0):
    return kpsim.rhs(t, x, calc_inputs, p)


def static_loads(p):
    """Static normal loads [N] as setup_initial_conditions computes them (rigid-tyre weight split)."""
    x0, log = steady_state(1.0, p)
    return p[IDX['k_r']]*x0[8], p[IDX['k_f']]*x0[9], x0, log


def rhs_bridged(x, p, calc_inputs, t=0.0, delta=1e-6):
    """The model's rhs, with its removable singularity at q7 = 0 bridged: for |q7| < delta the rhs is
    the linear interpolation between the model's rhs at q7 = -delta and q7 = +delta (everything else
    unchanged). The rhs is smooth through q7 = 0 but evaluates 1/det(A_nh) with det ~ q7, so for
    |q7| < ~1e-10 round-off dominates (relative rhs error ~1e-14/|q7|) (and q7 = 0 gives NaN), which stalls a tight-tolerance integrator
    whenever the steer angle passes through zero. Interpolation error ~ delta**2 * f''."""
    q7 = x[6]
    if abs(q7) >= delta:
        return kpsim.rhs(t, x, calc_inputs, p)
    xp, xm = x.copy(), x.copy()
    xp[6], xm[6] = delta, -delta
    fp = kpsim.rhs(t, xp, calc_inputs, p)
    fm = kpsim.rhs(t, xm, calc_inputs, p)
    w = (q7 + delta)/(2*delta)
    f = w*fp + (1 - w)*fm
    f[:10] = x[10:20]   # q' = u exactly (the first 10 entries of rhs are the speeds)
    return f
