"""Baseline for `cargo xtask bench`: the same Whipple bicycle (Moore's formulation, as in
models/src/whipple.rs) derived with SymPy's KanesMethod, timed on this machine.

Run: python3 xtask/scripts/sympy_whipple.py   (needs `pip install sympy`)
Prints the derivation time in seconds and the operation count of SymPy's CSE of the mass matrix and
forcing (the constrained ones SymPy forms). `derive()` is also imported by `peers/peers.py`
(`cargo xtask bench --peers`), which times PyDy's generated code on the same equations.
"""
import time
from types import SimpleNamespace

import sympy as sm
import sympy.physics.mechanics as me


def derive(constraint_solver="LU"):
    """Derive the Whipple bicycle with KanesMethod; returns its symbols, constraints and the
    KanesMethod object after `kanes_equations` (its `mass_matrix` and `forcing` are over all eight
    speeds: three dynamical rows, five rows of the differentiated velocity constraints).

    `constraint_solver` is KanesMethod's method for eliminating the dependent speeds symbolically.
    SymPy's default, "LU", pivots on entries that vanish at the upright configuration (roll and steer
    zero), so its M and F evaluate to 0/0 = NaN there; "CRAMER" (what SymPy's own bicycle test uses)
    divides only by the determinant of the dependent columns, which does not vanish."""
    q = me.dynamicsymbols("q1:9")
    u = me.dynamicsymbols("u1:9")
    T4, T6, T7 = me.dynamicsymbols("T4 T6 T7")
    rf, rr, d1, d2, d3, l1, l2, l3, l4 = sm.symbols("rf rr d1 d2 d3 l1 l2 l3 l4")
    mc, md, me_, mf, g = sm.symbols("mc md me mf g")
    ic11, ic22, ic33, ic31, id11, id22 = sm.symbols("ic11 ic22 ic33 ic31 id11 id22")
    ie11, ie22, ie33, ie31, if11, if22 = sm.symbols("ie11 ie22 ie33 ie31 if11 if22")

    N = me.ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (q[2], N.z))
    B = A.orientnew("B", "Axis", (q[3], A.x))
    C = B.orientnew("C", "Axis", (q[4], B.y))
    D = C.orientnew("D", "Axis", (q[5], C.y))
    E = C.orientnew("E", "Axis", (q[6], C.z))
    F = E.orientnew("F", "Axis", (q[7], E.y))
    for frame, parent, axis, speed in [(A, N, N.z, u[2]), (B, A, A.x, u[3]), (C, B, B.y, u[4]),
                                       (D, C, C.y, u[5]), (E, C, C.z, u[6]), (F, E, E.y, u[7])]:
        frame.set_ang_vel(parent, speed * axis)

    O = me.Point("O")
    O.set_vel(N, 0)
    dn = O.locatenew("dn", q[0] * N.x + q[1] * N.y)
    dn.set_vel(N, u[0] * N.x + u[1] * N.y)
    do = dn.locatenew("do", -rr * B.z)
    co = do.locatenew("co", l1 * C.x + l2 * C.z)
    ce = do.locatenew("ce", d1 * C.x)
    fo = ce.locatenew("fo", d2 * C.z + d3 * E.x)
    eo = fo.locatenew("eo", l3 * E.x + l4 * E.z)
    a3e2 = A.z.dot(E.y)
    fn = fo.locatenew("fn", rf * (A.z - a3e2 * E.y) / sm.sqrt(1 - a3e2**2))
    do.v2pt_theory(dn, N, B)
    co.v2pt_theory(do, N, C)
    ce.v2pt_theory(do, N, C)
    fo.v2pt_theory(ce, N, E)
    eo.v2pt_theory(fo, N, E)
    rear = do.vel(N) + D.ang_vel_in(N).cross(rr * B.z)
    front = fo.vel(N) + F.ang_vel_in(N).cross(fn.pos_from(fo))
    holonomic = fn.pos_from(dn).dot(A.z)
    velocity = [rear.dot(A.x), rear.dot(A.y), front.dot(A.x), front.dot(A.y), front.dot(A.z)]

    bodies = [
        me.RigidBody("C", co, C, mc, (me.inertia(C, ic11, ic22, ic33, 0, 0, ic31), co)),
        me.RigidBody("D", do, D, md, (me.inertia(C, id11, id22, id11), do)),
        me.RigidBody("E", eo, E, me_, (me.inertia(E, ie11, ie22, ie33, 0, 0, ie31), eo)),
        me.RigidBody("F", fo, F, mf, (me.inertia(E, if11, if22, if11), fo)),
    ]
    loads = [(b.masscenter, b.mass * g * A.z) for b in bodies]
    loads += [(C, T4 * A.x - T6 * C.y - T7 * C.z), (D, T6 * C.y), (E, T7 * C.z)]
    kane = me.KanesMethod(
        N, [q[0], q[1], q[2], q[3], q[5], q[6], q[7]], [u[3], u[5], u[6]],
        kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u)],
        q_dependent=[q[4]], configuration_constraints=[holonomic],
        u_dependent=[u[0], u[1], u[2], u[4], u[7]], velocity_constraints=velocity,
        constraint_solver=constraint_solver,
    )
    kane.kanes_equations(bodies, loads)
    # The parameters in the order of models/src/whipple.rs PARAMETERS.
    p = [rf, rr, d1, d2, d3, l1, l2, l3, l4, mc, md, me_, mf, ic11, ic22, ic33, ic31, id11, id22, ie11,
         ie22, ie33, ie31, if11, if22, g]
    return SimpleNamespace(kane=kane, q=q, u=u, r=[T4, T6, T7], p=p, holonomic=holonomic,
                           velocity=velocity)


def count_cse_ops(replacements, reduced):
    """`sympy.count_ops` of what `sympy.cse` returned: every replacement plus every reduced expression."""
    return sum(sm.count_ops(r) for _, r in replacements) + sum(sm.count_ops(e) for e in reduced)


def cse_ops(kane):
    """Operation count of SymPy's CSE of the constrained mass matrix and forcing."""
    return count_cse_ops(*sm.cse(list(kane.mass_matrix) + list(kane.forcing)))


def main():
    start = time.perf_counter()
    kane = derive().kane
    derived = time.perf_counter() - start
    print(f"sympy {sm.__version__}: Whipple derivation {derived:.3f} s")
    start = time.perf_counter()
    ops = cse_ops(kane)
    print(f"cse of the constrained mass matrix and forcing: {ops} operations ({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main()
