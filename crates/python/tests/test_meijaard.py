"""The Meijaard et al. (2007) benchmark bicycle through the Python API: eigenvalues, critical speeds,
canonical matrices and the state-space model, as published."""

import numpy as np
import pytest

import bicycle_kane as bk

# Meijaard, Papadopoulos, Ruina, Schwab (2007) Proc. R. Soc. A 463:1955-1982, Table 2, recomputed to
# 17 digits with 40-digit arithmetic from the exact parameters (they agree with the published 14
# digits), as tests/meijaard.rs has them.
EIGENVALUES = {
    0: [-5.5309437176539346, -3.1316432479065557, 3.1316432479065557, 5.5309437176539346],
    1: [-7.1100801463744077, -3.1342312506657842, 3.5269617099006942 + 0.80774027519931005j],
    2: [-8.6738798483173716, -3.0715864564151425, 2.6823451751274535 + 1.6806629659067578j],
    3: [-10.351014672459228, -2.633661372536653, 1.7067560566397352 + 2.3158244738432436j],
    4: [-12.15861426576444, -1.4294442736132575, 0.41325331521124132 + 3.0791081860320536j],
    5: [-14.078389692798247, -0.32286642900408708, -0.77534188219584193 + 4.4648677137882251j],
    6: [-16.085371230980284, -0.0040669007697033624, -1.5264448658414171 + 5.876730605987084j],
    7: [-18.157884661252021, 0.10268170574766416, -2.1387564425836343 + 7.1952591332980426j],
    8: [-20.279408943945663, 0.1432787976571295, -2.6934868358109477 + 8.4603797139693359j],
    9: [-22.437885590408591, 0.15790184030917298, -3.2167540225249075 + 9.693773515317822j],
    10: [-24.624596350174, 0.16105338653171554, -3.7201684043728757 + 10.906811394762882j],
}

# The same file, "critical_speeds_table2a" (Table 2a, recomputed with mpmath root finding).
WEAVE = 4.292382536341098
CAPSIZE = 6.024262015388333
BIFURCATION = 0.68428307889245579629

# The same file, "matrices_recomputed_20_digits".
M = [[80.81722, 2.3194133220870913477], [2.3194133220870913477, 0.29784188199685552999]]
C1 = [[0.0, 33.866413914924943883], [-0.85035641456978437036, 1.6854039739755967411]]
K0 = [[-80.95, -2.5995168524987164073], [-2.5995168524987164073, -0.80329488458617688081]]
K2 = [[0.0, 76.597345895732221519], [0.0, 2.6543152379460402523]]

# The same file, "state_space_v5p2" (dtk.bicycle.benchmark_state_space, printed to 8 digits).
A_5P2 = [
    [0, 0, 1, 0],
    [0, 0, 0, 1],
    [9.48977445, -24.66951001, -0.54871674, -1.71868007],
    [11.71947687, -22.40642251, 19.11938721, -16.04130074],
]
B_5P2 = [[0, 0], [0, 0], [0.01593498, -0.12409203], [-0.12409203, 4.32384018]]


def expected(v):
    """The four eigenvalues at speed v (a complex pair written once), sorted by real then imaginary part."""
    values = []
    for z in EIGENVALUES[v]:
        values += [z, np.conj(z)] if np.iscomplex(z) else [complex(z)]
    return sorted(values, key=lambda z: (z.real, z.imag))


def check_eigenvalues(system, tol=1e-10):
    got = system.eig(np.arange(11.0))
    assert got.shape == (11, 4) and got.dtype == np.complex128
    for v in range(11):
        row = sorted(got[v], key=lambda z: (z.real, z.imag))
        np.testing.assert_allclose(row, expected(v), rtol=0, atol=tol, err_msg=f"v = {v} m/s")


def test_eigenvalues_0_to_10_m_per_s(benchmark):
    check_eigenvalues(benchmark)


def test_one_speed_gives_one_row(benchmark):
    got = benchmark.eig(5.0)
    assert got.shape == (4,)
    np.testing.assert_allclose(sorted(got, key=lambda z: (z.real, z.imag)), expected(5), atol=1e-10)


def test_critical_speeds(benchmark):
    c = benchmark.critical_speeds()
    assert abs(c["weave"] - WEAVE) < 1e-10
    assert abs(c["capsize"] - CAPSIZE) < 1e-10
    assert abs(c["bifurcation"] - BIFURCATION) < 1e-10


def test_canonical_matrices(benchmark):
    for got, want in zip(benchmark.canonical(), [M, C1, K0, K2]):
        assert got.shape == (2, 2)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_state_space_at_5_2_m_per_s(benchmark):
    a, b, states, inputs = benchmark.linearize(5.2)
    assert states == ["q4", "q7", "u4", "u7"] == benchmark.states
    assert inputs == ["T4", "T7"]
    np.testing.assert_allclose(a, A_5P2, atol=5e-8)
    np.testing.assert_allclose(b, B_5P2, atol=5e-9)


def test_eigenvectors_are_those_of_a(benchmark):
    values, vectors = benchmark.eig([2.0, 5.0], vectors=True, phase="q4")
    assert values.shape == (2, 4) and vectors.shape == (2, 4, 4)
    for k, v in enumerate([2.0, 5.0]):
        a = benchmark.linearize(v)[0]
        for i in range(4):
            x = vectors[k, :, i]
            np.testing.assert_allclose(a @ x, values[k, i] * x, atol=1e-9)
            assert abs(np.linalg.norm(x) - 1) < 1e-12
            assert abs(x[0].imag) < 1e-12 and x[0].real >= 0


@pytest.mark.parametrize("speed", [0.0, 3.0, 7.5])
def test_eig_agrees_with_numpy_on_a(benchmark, speed):
    a = benchmark.linearize(speed)[0]
    want = sorted(np.linalg.eigvals(a), key=lambda z: (z.real, z.imag))
    got = sorted(benchmark.eig(speed), key=lambda z: (z.real, z.imag))
    np.testing.assert_allclose(got, want, atol=1e-9)


def test_canonical_matrices_of_a_model_with_more_coordinates():
    lean = bk.System("lean", "browser-jason-lean", set={"k9": 128, "c9": 50})
    assert [m.shape for m in lean.canonical()] == [(3, 3)] * 4
