"""State derivatives: vectorised calls equal one-at-a-time ones, agree with `evaluate` (the command
line's `eval`), and reproduce the Basu-Mandal et al. (2007) nonlinear benchmark."""

import numpy as np
import pytest

import bicycle_kane as bk


def random_states(system, n, seed=1):
    """n states near the upright motion at 3..7 m/s: roll, steer and their rates perturbed."""
    rng = np.random.default_rng(seed)
    q0, u0 = system.upright(5.0)
    q = np.tile(q0, (n, 1))
    u = np.tile(u0, (n, 1))
    roll, steer = system.coordinates.index("q4"), system.coordinates.index("q7")
    q[:, roll] = rng.uniform(-0.3, 0.3, n)
    q[:, steer] = rng.uniform(-0.3, 0.3, n)
    u[:, system.speeds.index("u4")] = rng.uniform(-1, 1, n)
    u[:, system.speeds.index("u7")] = rng.uniform(-1, 1, n)
    u[:, system.speeds.index("u6")] = -rng.uniform(3, 7, n) / system.parameters["rr"]
    return q, u


@pytest.mark.parametrize("n", [3, 500])  # below and above the size where the GIL is released
def test_vectorised_equals_one_at_a_time(benchmark, n):
    q, u = random_states(benchmark, n)
    r = np.random.default_rng(2).uniform(-1, 1, (n, 3))
    many = benchmark.state_derivative(q, u, r)
    assert many.shape == (n, 16)
    one = np.array([benchmark.state_derivative(q[k], u[k], r[k]) for k in range(n)])
    assert np.array_equal(many, one)
    # One row of inputs for every state.
    same = benchmark.state_derivative(q, u, r[0])
    assert np.array_equal(same[1], benchmark.state_derivative(q[1], u[1], r[0]))
    # Non-contiguous and integer-valued inputs are read as given.
    assert np.array_equal(benchmark.state_derivative(np.asfortranarray(q), u, r), many)


def test_derivative_is_at_the_solved_state(benchmark):
    q, u = random_states(benchmark, 20)
    qs, us = benchmark.solve(q, u)
    x = benchmark.state_derivative(q, u)
    assert np.array_equal(x[:, :8], us)  # q' = u at the solved state
    independent = [i for i, n in enumerate(benchmark.coordinates) if n != "q5"]
    assert np.array_equal(qs[:, independent], q[:, independent])
    assert not np.allclose(qs[:, 4], q[:, 4])
    # Solving is idempotent and the derivative at the solved state is the same.
    assert np.allclose(benchmark.state_derivative(qs, us), x, rtol=0, atol=1e-12)


def test_agrees_with_evaluate(benchmark):
    q, u = random_states(benchmark, 1)
    named_q = {n: float(q[0, i]) for i, n in enumerate(benchmark.coordinates) if n in ("q4", "q7")}
    named_u = {n: float(u[0, i]) for i, n in enumerate(benchmark.speeds) if n in ("u4", "u6", "u7")}
    e = benchmark.evaluate(named_q, named_u, {"T7": 0.5})
    x = benchmark.state_derivative(q[0], u[0], [0, 0, 0.5])
    assert list(e["udot"]) == benchmark.speeds
    np.testing.assert_allclose(list(e["udot"].values()), x[8:], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(list(e["u"].values()), x[:8], rtol=1e-12, atol=1e-12)
    assert e["residual"] < 1e-12
    text = benchmark.evaluate(",".join(f"{k}={v!r}" for k, v in named_q.items()), named_u, "T7=0.5")
    assert text == e


def test_basu_mandal_nonlinear_benchmark(benchmark):
    # Basu-Mandal, Chatterjee, Papadopoulos (2007), Proc. R. Soc. A 463:1983-2003, Table 1, in Moore's
    # coordinates (via dtk.bicycle.basu_to_moore_input, moorepants/DynamicistToolKit@95e401d) and the
    # expected u' (mechmotum/symbrim@47b954c), as tests/basu_mandal.rs has them: a strongly nonlinear
    # state (35.6 degrees of roll).
    q = [-0.0, -0.17447337661787718, -0.0, 0.6206670416476966, 0.3300446174593725, -0.0, -0.2311385135743, -0.0]
    u = [2.6703213326046784, -2.453592884421596e-14, -0.7830033527065, -0.6068425835418,
         0.0119185528069, -8.912989661489, -0.4859824687093, -8.0133620584155]
    udot = [0.5903429412631302, -2.090870556233152, -0.8353281706376822, 7.855528112824374,
            -0.12055438978863461, -1.8472554144218631, 4.6198904039391895, -2.4548072904552343]
    # The state has 13 significant figures and its dependent entries are re-solved: 1e-11 relative.
    x = benchmark.state_derivative(q, u)
    np.testing.assert_allclose(x[8:], udot, rtol=1e-11, atol=1e-11)
    # The same from the independent entries by name, as `bicycle eval` takes them.
    e = benchmark.evaluate(
        "q4=0.6206670416476966,q7=-0.2311385135743",
        "u4=-0.6068425835418,u6=-8.912989661489,u7=-0.4859824687093",
    )
    np.testing.assert_allclose(list(e["udot"].values()), udot, rtol=1e-11, atol=1e-11)
    assert e["q"]["q5"] == pytest.approx(0.3300446174593725, abs=1e-12)
    assert e["u"]["u3"] == pytest.approx(-0.7830033527065, abs=1e-12)


def test_upright_motion_is_steady(benchmark):
    q, u = benchmark.upright(4.0)
    assert q[4] == pytest.approx(np.pi / 10, abs=1e-15)
    assert u[5] == pytest.approx(-4.0 / 0.3)
    x = benchmark.state_derivative(q, u)
    assert np.abs(x[8:]).max() < 1e-10


def test_other_models():
    lean = bk.System("gyro+lean", "browser-jason-lean+gyrobike-flywheel", set={"k9": 128, "c9": 50})
    q, u = lean.upright(3.0)
    x = lean.state_derivative(np.tile(q, (70, 1)), np.tile(u, (70, 1)))
    assert x.shape == (70, 2 * len(q)) and np.abs(x[:, len(q):]).max() < 1e-9
