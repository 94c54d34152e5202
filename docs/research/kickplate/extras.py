"""Extra checks on bicycle-kickplate-model@6cc4d6557eb2f6779743b090a1d516b724e206a3 (same set-up and
packages as linearise.py; reduced Jacobian only, which equals the full one to ~1e-10).
Run: PYTHONPATH=. python -W ignore extras.py
1. stability_scan.csv: largest real part (and its imaginary part) for variants a and b, v = 0.5..15 m/s.
2. eigenvalues_stiff_limit.csv: variant b with c_a = c_af = c_ar multiplied by 1000, c_p = c_ma = c_mp = 0
   and all relaxation lengths 1e-3 m: the no-lateral-slip (Whipple) limit of the model, for comparison
   with a Whipple model of the same parameter set (fast tyre roots |Re| > 200 1/s and the vertical roots
   are listed too).
3. eigenvalues_b_noMz.csv: variant b with c_ma = c_mp = 0 (no self-aligning moment).
"""
import numpy as np
import kpcommon as k
import linearise as L


def eig_reduced(p, v, q7=1e-8):
    x0, _ = k.steady_state(v, p, q7=q7)
    return L.sort_ev(np.linalg.eigvals(L.reduced_jacobian(x0, p, k.make_inputs())))


def with_(p, **kw):
    p = p.copy()
    for name, val in kw.items():
        p[k.IDX[name]] = val
    return p


if __name__ == '__main__':
    speeds = np.round(np.arange(0.5, 15.0001, 0.25), 4)
    with open('stability_scan.csv', 'w') as f:
        f.write('# largest real part of the 14 non-zero eigenvalues (1/s) and the imaginary part of that root\n')
        f.write('v,a_max_re,a_im,b_max_re,b_im\n')
        for v in speeds:
            row = [v]
            for var in 'ab':
                ev = eig_reduced(k.params(var), v)
                row += [ev[0].real, abs(ev[0].imag)]
            f.write(','.join(f'{x:.9g}' for x in row) + '\n')
            print('scan', v, row[1:], flush=True)
    pb = k.params('b')
    stiff = with_(pb, c_af=pb[k.IDX['c_af']]*1000, c_ar=pb[k.IDX['c_ar']]*1000, c_pf=0.0, c_pr=0.0,
                  c_maf=0.0, c_mar=0.0, c_mpf=0.0, c_mpr=0.0, s_yf=1e-3, s_yr=1e-3, s_zf=1e-3, s_zr=1e-3)
    nomz = with_(pb, c_maf=0.0, c_mar=0.0, c_mpf=0.0, c_mpr=0.0)
    for name, p in [('eigenvalues_stiff_limit.csv', stiff), ('eigenvalues_b_noMz.csv', nomz)]:
        rows = [(v, eig_reduced(p, v)) for v in [float(s) for s in range(1, 11)]]
        L.write_csv(name, rows)
        for v, ev in rows:
            print(name, v, ' '.join(f'{c.real:.4f}{c.imag:+.4f}j' for c in ev if abs(c.real) < 200), flush=True)
    # 4. stability boundaries of variant b (found by the scan above: a window near 5.6-5.8 m/s)
    from scipy.optimize import brentq
    maxre = lambda v: eig_reduced(pb, v)[0].real
    lo = brentq(maxre, 5.62, 5.66, xtol=1e-6)
    hi = brentq(maxre, 5.72, 5.74, xtol=1e-6)
    print(f'variant b stable for {lo:.4f} < v < {hi:.4f} m/s (weave pair crosses at the lower, a real root at the upper bound)')
    for v in [lo - 0.01, 0.5*(lo + hi), hi + 0.01]:
        print(f'  v = {v:.4f}: least stable roots', ' '.join(f'{c.real:.4f}{c.imag:+.4f}j' for c in eig_reduced(pb, v)[:3]))
    pa = k.params('a')
    print('variant a: min over the scan of the largest real part =', min(eig_reduced(pa, v)[0].real for v in speeds))
