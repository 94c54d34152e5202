"""The rider in the loop from Python: the manual control model's gains, loops and metric, and the
lane change."""

import numpy as np
import pytest

import bicycle_kane as bk


def test_the_benchmark_has_the_published_gains_at_4_8(benchmark):
    c = benchmark.control(4.8)
    assert c["failure"] is None
    # HumanControl's BenchmarkSteerGains.txt at 4.8 m/s.
    published = {"kDelta": 44.6406, "kPhiDot": -0.0529, "kPhi": 13.2253, "kPsi": 0.1720, "kY": 0.1001}
    for name, k in published.items():
        assert c["gains"][name] == pytest.approx(k, rel=1e-3)
    assert c["crossovers"]["Phi"] == pytest.approx(2.0) and c["crossovers"]["Y"] == pytest.approx(0.5)
    assert np.all(c["eigenvalues"].real < 0)
    assert set(c["open"]) == {"Delta", "PhiDot", "Phi", "Psi", "Y"}
    assert c["open"]["Phi"].dtype == np.complex128 and c["open"]["Phi"].shape == c["frequencies"].shape
    assert c["hqm_peak"] >= np.abs(c["hqm"]).max() - 1e-9


def test_the_loops_close_as_single_loops(benchmark):
    # Each closed loop is its open loop L closed on itself: L / (1 + L).
    w = np.array([0.5, 2.0, 12.0])
    c = benchmark.control(5.0, frequencies=w)
    for name in ["Delta", "Phi", "Y"]:
        l = c["open"][name]
        np.testing.assert_allclose(c["closed"][name], l / (1 + l), rtol=1e-12)


def test_a_failing_speed_says_why_and_gives_no_numbers(benchmark):
    c = benchmark.control(2.0)
    assert c["gains"] is None and c["hqm_peak"] is None
    assert c["failure"].startswith("no kPhiDot gain")


def test_roll_input_rules_and_given_gains(benchmark):
    roll = benchmark.control(6.0, input="roll")
    assert roll["gains"]["kDelta"] == 1.0 and "Delta" not in roll["open"]
    pole = benchmark.control(5.0, rule="pole-placement")
    assert pole["gains"]["kDelta"] == pytest.approx(46.5520391, rel=1e-7)
    given = benchmark.control(5.0, gains={"kDelta": 46.0, "kPhiDot": -0.05})
    assert given["gains"]["kDelta"] == 46.0 and given["gains"]["kPhiDot"] == -0.05
    with pytest.raises(bk.BicycleError, match="no gain `kTheta`"):
        benchmark.control(5.0, gains={"kTheta": 1.0})
    with pytest.raises(bk.BicycleError, match="not a gain rule"):
        benchmark.control(5.0, rule="guess")


def test_lane_change(benchmark):
    run = benchmark.lane_change(5.0, lane="single")
    assert run["time"].shape == run["front"].shape == run["torque"].shape == (501,)
    assert run["front"][-1] == pytest.approx(2.0, abs=1e-3)
    assert run["front_ahead"] == pytest.approx(1.02)
    with pytest.raises(bk.BicycleError, match="no rider controls the bicycle at 2 m/s"):
        benchmark.lane_change(2.0)
