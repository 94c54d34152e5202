"""Baseline for `cargo xtask bench`: the same Whipple bicycle (Moore's formulation, as in
models/src/whipple.rs) derived with SymPy's KanesMethod, timed on this machine.

Run: python3 xtask/scripts/sympy_whipple.py [MODEL]   (needs `pip install sympy`)
Prints the derivation time in seconds and the operation count of SymPy's CSE of the mass matrix and
forcing (the constrained ones SymPy forms). `derive()` is also imported by `peers/peers.py`
(`cargo xtask bench --peers`), which times PyDy's generated code on the same equations.
"""
import json
import sys
import time
from types import SimpleNamespace

import sympy as sm
import sympy.physics.mechanics as me


def derive(constraint_solver="LU", components=()):
    """Derive the Whipple bicycle with KanesMethod; returns its symbols, constraints and the
    KanesMethod object after `kanes_equations` (its `mass_matrix` and `forcing` are over all eight
    speeds: three dynamical rows, five rows of the differentiated velocity constraints).

    `components` extend it as the catalogue's models do (`lateral`, `gyro`, `lean`,
    `flexible_rider`, `arms`: see `COMPONENTS` and models/src/*.rs), each adding its coordinates,
    bodies and loads in the order given.

    `constraint_solver` is KanesMethod's method for eliminating the dependent speeds symbolically.
    SymPy's default, "LU", pivots on entries that vanish at the upright configuration (roll and steer
    zero), so its M and F evaluate to 0/0 = NaN there; "CRAMER" (what SymPy's own bicycle test uses)
    divides only by the determinant of the dependent columns, which does not vanish."""
    q = list(me.dynamicsymbols("q1:9"))
    u = list(me.dynamicsymbols("u1:9"))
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
    loads = [(C, T4 * A.x - T6 * C.y - T7 * C.z), (D, T6 * C.y), (E, T7 * C.z)]
    # The parameters in the order of models/src/whipple.rs PARAMETERS.
    p = [rf, rr, d1, d2, d3, l1, l2, l3, l4, mc, md, me_, mf, ic11, ic22, ic33, ic31, id11, id22, ie11,
         ie22, ie33, ie31, if11, if22, g]
    bike = SimpleNamespace(N=N, A=A, B=B, C=C, D=D, E=E, F=F, O=O, do=do, fo=fo, q=q, u=u, p=p,
                           r=[T4, T6, T7], bodies=bodies, loads=loads, holonomic=[holonomic],
                           velocity=velocity, independent_q=[q[0], q[1], q[2], q[3], q[5], q[6], q[7]],
                           dependent_q=[q[4]], independent_u=[u[3], u[5], u[6]],
                           dependent_u=[u[0], u[1], u[2], u[4], u[7]])
    for name in components:
        COMPONENTS[name](bike)
    loads = [(b.masscenter, b.mass * g * A.z) for b in bike.bodies] + bike.loads
    kane = me.KanesMethod(
        N, bike.independent_q, bike.independent_u,
        kd_eqs=[qi.diff() - ui for qi, ui in zip(bike.q, bike.u)],
        q_dependent=bike.dependent_q, configuration_constraints=bike.holonomic,
        u_dependent=bike.dependent_u, velocity_constraints=bike.velocity,
        constraint_solver=constraint_solver,
    )
    kane.kanes_equations(bike.bodies, loads)
    return SimpleNamespace(kane=kane, q=bike.q, u=bike.u, r=bike.r, p=bike.p, holonomic=holonomic,
                           velocity=velocity)


def _coordinate(bike, independent=True):
    """The next coordinate and its speed (`q9`, `u9`, ...), with `q' = u`."""
    k = len(bike.q) + 1
    q, u = me.dynamicsymbols(f"q{k} u{k}")
    bike.q.append(q)
    bike.u.append(u)
    (bike.independent_q if independent else bike.dependent_q).append(q)
    (bike.independent_u if independent else bike.dependent_u).append(u)
    return q, u


def _parameters(names, component):
    """Symbols for a component's parameters, named after it (`d4_lean`): two components may both
    have a `d4`, which are different lengths."""
    return sm.symbols(" ".join(f"{n}_{component}" for n in names.split()))


def _torque(bike, torque, axis, on, reaction):
    bike.loads += [(on, torque * axis), (reaction, -torque * axis)]


def _spring_damper(bike, k, c, q, u, axis, on, reaction):
    _torque(bike, -(k * q + c * u), axis, on, reaction)


def lateral(bike):
    """models/src/lateral.rs: a lateral force along n2 at a point of the rear frame."""
    d4, d5 = _parameters("d4 d5", "lateral")
    fcl = me.dynamicsymbols("Fcl")
    cl = bike.do.locatenew("cl", d4 * bike.C.x + d5 * bike.C.z)
    cl.v2pt_theory(bike.do, bike.N, bike.C)
    bike.loads.append((cl, fcl * bike.N.y))
    bike.p += [d4, d5]
    bike.r.append(fcl)


def gyro(bike):
    """models/src/gyro.rs: a flywheel at the front wheel centre, spinning about the wheel's axis."""
    q, u = _coordinate(bike)
    mg, ig11, ig22 = _parameters("mg ig11 ig22", "gyro")
    t = me.dynamicsymbols(f"T{len(bike.q)}")
    G = bike.F.orientnew("G", "Axis", (q, bike.F.y))
    G.set_ang_vel(bike.F, u * bike.F.y)
    bike.bodies.append(me.RigidBody("G", bike.fo, G, mg, (me.inertia(bike.E, ig11, ig22, ig11), bike.fo)))
    _torque(bike, t, bike.E.y, G, bike.F)
    bike.p += [mg, ig11, ig22]
    bike.r.append(t)


def lean(bike):
    """models/src/lean.rs: the upper body leaning on a hinge with a passive spring-damper."""
    q, u = _coordinate(bike)
    d4, l5, l6, lam, mg, ig11, ig22, ig33, ig31, k9, c9 = _parameters(
        "d4 l5 l6 lam mg ig11 ig22 ig33 ig31 k9 c9", "lean")
    t = me.dynamicsymbols(f"T{len(bike.q)}")
    C, N = bike.C, bike.N
    Cl = C.orientnew("Cl", "Axis", (-lam, C.y))
    G = Cl.orientnew("G", "Axis", (q, Cl.x))
    G.set_ang_vel(Cl, u * Cl.x)
    hinge = bike.do.locatenew("cg", -d4 * sm.sin(lam) * C.x + d4 * sm.cos(lam) * C.z)
    hinge.v2pt_theory(bike.do, N, C)
    go = hinge.locatenew("go", l5 * G.x + l6 * G.z)
    go.v2pt_theory(hinge, N, G)
    bike.bodies.append(me.RigidBody("G", go, G, mg, (me.inertia(G, ig11, ig22, ig33, 0, 0, ig31), go)))
    _torque(bike, t, G.x, G, C)
    _spring_damper(bike, k9, c9, q, u, G.x, G, C)
    bike.p += [d4, l5, l6, lam, mg, ig11, ig22, ig33, ig31, k9, c9]
    bike.r.append(t)


def flexible_rider(bike):
    """models/src/flexible_rider.rs: the de Lorenzo rider, lower body leaning on a foot pivot with a
    lateral seat spring, upper body leaning and twisting at the hip (with its `bfr01` blend)."""
    (q1, u1), (q2, u2), (q3, u3) = _coordinate(bike), _coordinate(bike), _coordinate(bike)
    k = len(bike.q) - 2
    names = ("lam d4 d5 l5 l6 l7 l8 mh mj ih11 ih22 ih33 ih31 ij11 ij22 ij33 ij31 "
             "k9 c9 k10 c10 k11 c11 stiffness_factor damping_factor bfr01")
    (lam, d4, d5, l5, l6, l7, l8, mh, mj, ih11, ih22, ih33, ih31, ij11, ij22, ij33, ij31,
     k9, c9, k10, c10, k11, c11, fk, fc, bfr01) = syms = _parameters(names, "flexible_rider")
    t1, t2, t3 = me.dynamicsymbols(f"T{k} T{k + 1} T{k + 2}")
    C, N = bike.C, bike.N
    Df = C.orientnew("Df", "Axis", (-lam, C.y))
    H = Df.orientnew("H", "Axis", (q1, Df.x))
    H.set_ang_vel(Df, u1 * Df.x)
    I = H.orientnew("I", "Axis", (q2, H.x))
    I.set_ang_vel(H, u2 * H.x)
    J = I.orientnew("J", "Axis", (q3, I.z))
    J.set_ang_vel(I, u3 * I.z)
    foot = bike.do.locatenew("dh", d4 * Df.z)
    foot.v2pt_theory(bike.do, N, C)
    ho = foot.locatenew("ho", l5 * H.x + l6 * H.z)
    ho.v2pt_theory(foot, N, H)
    hip = foot.locatenew("hi", d5 * H.z)
    hip.v2pt_theory(foot, N, H)
    jo = hip.locatenew("jo", l7 * J.x + l8 * J.z)
    exact = jo.v2pt_theory(hip, N, J)
    slipped = ho.vel(N) + I.ang_vel_in(N).cross(jo.pos_from(ho))
    jo.set_vel(N, exact + bfr01 * (slipped - exact))
    seat = foot.locatenew("ds", hip.pos_from(foot).dot(Df.z) * Df.z)
    seat.v2pt_theory(foot, N, C)
    bike.bodies += [
        me.RigidBody("H", ho, H, mh, (me.inertia(H, ih11, ih22, ih33, 0, 0, ih31), ho)),
        me.RigidBody("J", jo, J, mj, (me.inertia(J, ij11, ij22, ij33, 0, 0, ij31), jo)),
    ]
    x = hip.pos_from(seat).dot(Df.y)
    force = -(fk * k9 * x + fc * c9 * x.diff(me.dynamicsymbols._t)) * Df.y
    bike.loads += [(hip, force), (seat, -force)]
    for q, u, stiffness, damping, axis, on, reaction, t in [
            (q2, u2, k10, c10, H.x, I, H, t2), (q3, u3, k11, c11, I.z, J, I, t3)]:
        _spring_damper(bike, fk * stiffness, fc * damping, q, u, axis, on, reaction)
        _torque(bike, t, axis, on, reaction)
    _torque(bike, t1, Df.x, H, C)
    bike.p += list(syms)
    bike.r += [t1, t2, t3]


def arms(bike):
    """models/src/arms.rs: both arms from the shoulders to the grips, eight dependent coordinates held
    by eight holonomic constraints (hands on the grips, elbows level)."""
    names = "d6 d7 d8 d9 d10 d11 d12 d13 l5 l6 mg ig11 ig33 mh ih11 ih33 mi ii11 ii33 mj ij11 ij33"
    (d6, d7, d8, d9, d10, d11, d12, d13, l5, l6, *masses) = syms = _parameters(names, "arms")
    C, E, B, N = bike.C, bike.E, bike.B, bike.N
    for side, sign, (m1, i11, i33, m2, j11, j33), letters in [
            ("right", 1, masses[:6], "GH"), ("left", -1, masses[6:], "IJ")]:
        qs = [_coordinate(bike, independent=False) for _ in range(4)]
        (a, ua), (b, ub), (c, uc), (e, ue) = qs
        upper = C.orientnew(letters[0], "Body", (a, b, c), "123")
        lower = upper.orientnew(letters[1], "Axis", (e, upper.y))
        shoulder = bike.do.locatenew(f"s_{side}", d6 * C.x + sign * d7 * C.y + d8 * C.z)
        shoulder.v2pt_theory(bike.do, N, C)
        elbow = shoulder.locatenew(f"e_{side}", d12 * upper.z)
        hand = elbow.locatenew(f"h_{side}", d13 * lower.z)
        grip = bike.fo.locatenew(f"g_{side}", d9 * E.x + sign * d10 * E.y + d11 * E.z)
        go = shoulder.locatenew(f"go_{side}", l5 * upper.z)
        go.v2pt_theory(shoulder, N, upper)
        ho = elbow.locatenew(f"ho_{side}", l6 * lower.z)
        elbow.v2pt_theory(shoulder, N, upper)
        ho.v2pt_theory(elbow, N, lower)
        bike.bodies += [
            me.RigidBody(letters[0], go, upper, m1, (me.inertia(upper, i11, i11, i33), go)),
            me.RigidBody(letters[1], ho, lower, m2, (me.inertia(lower, j11, j11, j33), ho)),
        ]
        miss = hand.pos_from(grip)
        constraints = [miss.dot(C.x), miss.dot(C.y), miss.dot(C.z), upper.y.dot(B.z)]
        bike.holonomic += constraints
        rates = {qi.diff(): ui for qi, ui in zip(bike.q, bike.u)}
        bike.velocity += [h.diff(me.dynamicsymbols._t).subs(rates) for h in constraints]
    bike.p += list(syms)


COMPONENTS = {"lateral": lateral, "gyro": gyro, "lean": lean, "flexible_rider": flexible_rider,
              "arms": arms}


def derivation_seconds(model, constraint_solver="CRAMER"):
    """Seconds SymPy's KanesMethod takes to derive the catalogue model `model` (`gyro+lean`)."""
    components = [] if model == "whipple" else model.split("+")
    start = time.perf_counter()
    derive(constraint_solver, components)
    return time.perf_counter() - start


def count_cse_ops(replacements, reduced):
    """`sympy.count_ops` of what `sympy.cse` returned: every replacement plus every reduced expression."""
    return sum(sm.count_ops(r) for _, r in replacements) + sum(sm.count_ops(e) for e in reduced)


def cse_ops(kane):
    """Operation count of SymPy's CSE of the constrained mass matrix and forcing."""
    return count_cse_ops(*sm.cse(list(kane.mass_matrix) + list(kane.forcing)))


def main():
    if len(sys.argv) > 1:
        # `sympy_whipple.py MODEL`: the derivation time of one catalogue model, for peers.py.
        print(json.dumps({"model": sys.argv[1], "derivation_s": derivation_seconds(sys.argv[1])}))
        return
    start = time.perf_counter()
    kane = derive().kane
    derived = time.perf_counter() - start
    print(f"sympy {sm.__version__}: Whipple derivation {derived:.3f} s")
    start = time.perf_counter()
    ops = cse_ops(kane)
    print(f"cse of the constrained mass matrix and forcing: {ops} operations ({time.perf_counter() - start:.1f} s)")


if __name__ == "__main__":
    main()
