"""Responses, simulation and sweeps through the Python API, and the GIL released while they run."""

import math
import threading
import time

import numpy as np
import pytest

import bicycle_kane as bk


def test_impulse_and_step_responses(benchmark):
    r = benchmark.response("impulse", "T7", 5.0, t_end=2.0, outputs=201)
    assert r["states"] == ["q4", "q7", "u4", "u7"]
    assert r["t"].shape == (201,) and r["x"].shape == (201, 4)
    np.testing.assert_array_equal(r["response"]["q7"], r["x"][:, 1])
    # An impulse in steer torque starts the steer rate at B's entry: x(0+) = B e.
    b = benchmark.linearize(5.0)[1]
    np.testing.assert_allclose(r["x"][0], b[:, 1], atol=1e-12)
    s = benchmark.response("step", "T4", 5.0)
    assert s["t"][-1] == 5.0 and s["x"].shape == (501, 4)


def test_frequency_response(benchmark):
    f = benchmark.response("frequency", "T7", 5.0)
    assert f["frequencies"].shape == (200,)
    assert f["frequencies"][0] == pytest.approx(0.1) and f["frequencies"][-1] == pytest.approx(100)
    w = np.array([1.0, 10.0])
    g = benchmark.response("frequency", "T7", 5.0, frequencies=w)
    a, b, _, _ = benchmark.linearize(5.0)
    for k, wk in enumerate(w):
        h = np.linalg.solve(1j * wk * np.eye(4) - a, b[:, 1])
        assert g["magnitude_db"]["q7"][k] == pytest.approx(20 * np.log10(abs(h[1])), abs=1e-9)


def test_simulation_conserves_energy(benchmark):
    sim = benchmark.simulate(4.6, 2.0, init={"u4": 0.5}, outputs=21)
    assert sim["t"].shape == (21,) and sim["fell"] is None
    assert set(sim["q"]) == set(benchmark.coordinates) and sim["q"]["q4"].shape == (21,)
    assert np.ptp(sim["energy"]) < 1e-6 * abs(sim["energy"][0])
    assert sim["residual"].max() < 1e-9
    assert sim["lateral"] == ["q4", "q7"]
    # Below the weave speed a kick grows and the bicycle falls over.
    slow = benchmark.simulate(2.0, 10.0, init="u4=0.5")
    assert slow["fell"] is not None and slow["t"][-1] <= slow["fell"]
    assert abs(slow["q"]["q4"][-1]) <= math.pi / 3 + 1e-9


def test_tyres_that_slip():
    # The default parameters of a model on tyres: its bicycle's set with the Schwalbe tyre at 400 kPa.
    tyres = bk.System("whipple+tyres")
    assert tyres.set_name == "benchmark+schwalbe-400kpa"
    assert {"alpha_r", "alpha_f"} <= set(tyres.coordinates)
    eigs = tyres.eig(0.0)
    assert eigs.shape == (8,) and np.all(np.isfinite(eigs))
    # The kick plate's push on the rear tyre, with the tyre's Magic Formula and with its linear law.
    full = tyres.simulate(4.3, 2.0, outputs=201, pulses=["Fyr=100:0.5:0.6"])
    linear = tyres.simulate(4.3, 2.0, outputs=201, pulses=["Fyr=100:0.5:0.6"], linear_tyres=True)
    assert abs(full["q"]["q4"][:50]).max() < 1e-12 < abs(full["q"]["q4"][100])
    assert abs(full["q"]["q4"] - linear["q"]["q4"]).max() < 0.05 * abs(linear["q"]["q4"]).max()
    with pytest.raises(bk.BicycleError, match="pulse `Fyr=1`"):
        tyres.simulate(4.3, 1.0, pulses=["Fyr=1"])


def test_parameter_sweep(benchmark):
    # A wheel's spin inertia is at most twice its diametral one (if11 = 0.1405).
    values = np.linspace(0.1, 0.28, 5)
    swept = benchmark.sweep("if22", values, 5.0)
    assert swept.shape == (5, 4)
    for k, x in enumerate(values):
        b = bk.System(set={"if22": x})
        np.testing.assert_allclose(
            sorted(swept[k], key=lambda z: (z.real, z.imag)),
            sorted(b.eig(5.0), key=lambda z: (z.real, z.imag)),
            atol=1e-10,
        )
    one = benchmark.sweep("if22", 0.28, 5.0)
    assert one.shape == (4,)
    # Each step is checked as a loaded set is, and the step is named.
    with pytest.raises(bk.BicycleError, match=r"at if22 = 0\.5: the inertia of the front wheel"):
        benchmark.sweep("if22", [0.2, 0.5], 5.0)


def test_gil_is_released_during_a_long_sweep(benchmark):
    """A sweep runs in a thread while this thread keeps running Python code."""
    speeds = np.linspace(0.0, 10.0, 20000)  # about half a second
    span = {}

    def work():
        span["start"] = time.perf_counter()
        span["result"] = benchmark.eig(speeds)
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    ticks = []
    worker.start()
    while worker.is_alive():
        ticks.append(time.perf_counter())  # Python bytecode: runs only while this thread has the GIL
    worker.join()
    assert span["result"].shape == (20000, 4)
    during = [t for t in ticks if span["start"] < t < span["end"]]
    # Holding the GIL for the whole sweep would leave this thread no tick inside it.
    assert len(during) > 1000, f"{len(during)} ticks while the sweep ran {span['end'] - span['start']:.3f} s"


def test_body_poses_place_the_benchmark_bicycle():
    poses = {b["name"]: b for b in bk.System("whipple", "benchmark").body_poses()}
    assert list(poses) == ["rear frame", "rear wheel", "front frame", "front wheel"]
    rear = poses["rear frame"]
    assert rear["mass"] == 85.0 and rear["component"] == "whipple"
    # Meijaard et al. 2007: the rear frame's mass centre 0.3 m ahead and 0.9 m up; IBxz = 2.4.
    np.testing.assert_allclose(rear["position"], [0.3, 0.0, -0.9], atol=1e-12)
    np.testing.assert_allclose(rear["inertia"][0, 2], 2.4, rtol=1e-12)
    np.testing.assert_allclose(rear["inertia"], rear["inertia"].T, atol=0)
