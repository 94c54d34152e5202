"""Parameter sets: built-in names, files, BicycleParameters benchmark dicts and objects, Moore dicts,
lists of parts, overrides; the catalogue's descriptions."""

import numpy as np
import pytest

import bicycle_kane as bk

# The benchmark bicycle as BicycleParameters writes it (Meijaard2007ParameterSet's keys, with the
# speed `v` that set carries): moorepants/BicycleParameters@e061bc9:data/bicycles/Benchmark/
# Parameters/BenchmarkBenchmark.txt, copied verbatim to
# crates/bicycle/tests/data/bicycleparameters/BenchmarkBenchmark.txt: Meijaard et al. (2007) Table 1.
BENCHMARK = {
    "w": 1.02, "c": 0.08, "lam": np.pi / 10, "g": 9.81, "rR": 0.3, "mR": 2.0, "IRxx": 0.0603,
    "IRyy": 0.12, "xB": 0.3, "zB": -0.9, "mB": 85.0, "IBxx": 9.2, "IByy": 11.0, "IBzz": 2.8,
    "IBxz": 2.4, "xH": 0.9, "zH": -0.7, "mH": 4.0, "IHxx": 0.05892, "IHyy": 0.06, "IHzz": 0.00708,
    "IHxz": -0.00756, "rF": 0.35, "mF": 3.0, "IFxx": 0.1405, "IFyy": 0.28,
}

# The same bicycle in Moore form, as DynamicistToolKit converts it (dtk.bicycle.benchmark_to_moore,
# moorepants/DynamicistToolKit@95e401d:dtk/bicycle.py).
MOORE = {
    "rf": 0.35, "rr": 0.3, "d1": 0.9534570696121849, "d2": 0.2676445084476887,
    "d3": 0.03207142672761929, "l1": 0.4707271515135145, "l2": -0.47792881146460797,
    "l3": -0.00597083392418685, "l4": -0.3699518200282974, "mc": 85.0, "md": 2.0, "me": 4.0,
    "mf": 3.0, "ic11": 7.178169776497895, "ic22": 11.0, "ic33": 4.821830223502103,
    "ic31": 3.8225535938357873, "id11": 0.0603, "id22": 0.12, "ie11": 0.05841337700152972,
    "ie22": 0.06, "ie33": 0.007586622998470264, "ie31": 0.009119225261946298, "if11": 0.1405,
    "if22": 0.28, "g": 9.81,
}


class UFloat:
    """Stands in for an `uncertainties` number: BicycleParameters' Bicycle.parameters hold those."""

    def __init__(self, nominal, std):
        self.nominal_value, self.std_dev = nominal, std


class Meijaard2007ParameterSet:
    """Stands in for bicycleparameters.parameter_sets.Meijaard2007ParameterSet: a `parameters` dict."""

    def __init__(self, parameters):
        self.parameters = parameters


class Bicycle:
    """Stands in for bicycleparameters.Bicycle: `parameters["Benchmark"]` holds uncertain values."""

    def __init__(self, benchmark):
        self.parameters = {"Benchmark": {k: UFloat(v, 0.01) for k, v in benchmark.items()}}


def check_same(a, b, tol=1e-12):
    np.testing.assert_allclose(a.eig(np.linspace(0, 10, 11)), b.eig(np.linspace(0, 10, 11)), atol=tol)


def test_benchmark_dict_converts_to_moore_form():
    got = bk.parameter_set(BENCHMARK)
    assert list(got) == list(MOORE)
    for name, want in MOORE.items():
        assert got[name] == pytest.approx(want, rel=1e-14, abs=1e-16), name


@pytest.mark.parametrize(
    "params",
    [
        BENCHMARK,
        {**BENCHMARK, "v": 5.0},
        Meijaard2007ParameterSet({**BENCHMARK, "v": 1.0}),
        Bicycle(BENCHMARK),
        {k: UFloat(v, 0.0) for k, v in BENCHMARK.items()},
        {k: np.float64(v) for k, v in BENCHMARK.items()},
        MOORE,
        bk.parameter_set("benchmark"),
        [BENCHMARK],
    ],
    ids=["dict", "with-v", "parameter-set", "bicycle", "ufloats", "numpy", "moore", "round-trip", "list"],
)
def test_benchmark_forms_give_the_benchmark_bicycle(benchmark, params):
    system = bk.System("whipple", params)
    check_same(system, benchmark)
    c = system.critical_speeds()
    assert abs(c["weave"] - 4.292382536341098) < 1e-10
    assert abs(c["capsize"] - 6.024262015388333) < 1e-10


def test_benchmark_dict_errors_name_the_parameter():
    with pytest.raises(bk.BicycleError, match=r"^the benchmark parameter dict: required parameter `mB` is missing$"):
        bk.System("whipple", {k: v for k, v in BENCHMARK.items() if k != "mB"})
    with pytest.raises(bk.BicycleError, match=r"unknown parameter `mb` \(did you mean `mB`\?\)"):
        bk.parameter_set({**BENCHMARK, "mb": 85.0})
    with pytest.raises(bk.BicycleError, match="`mF = -3` is not physical: a mass must be positive"):
        bk.parameter_set({**BENCHMARK, "mF": -3.0})
    with pytest.raises(bk.BicycleError, match="the value of `c` is not a number"):
        bk.parameter_set({**BENCHMARK, "c": "eight centimetres"})
    with pytest.raises(bk.BicycleError, match="the value of `c` is not finite"):
        bk.parameter_set({**BENCHMARK, "c": float("nan")})


def test_parts_combine_in_order():
    # The Browser bicycle with rider Jason leaning, and the GyroBike's flywheel: as `+` on the command line.
    joined = bk.parameter_set("browser-jason-lean+gyrobike-flywheel")
    listed = bk.parameter_set(["browser-jason-lean", "gyrobike-flywheel"])
    assert listed == joined
    # A later part wins; a benchmark dict combines with a component's parameters.
    assert bk.parameter_set(["benchmark", {"rr": 0.31}])["rr"] == 0.31
    gyro = bk.System("gyro", [BENCHMARK, "gyrobike-flywheel"])
    assert gyro.parameters["rr"] == 0.3 and "mg" in gyro.parameters


def test_model_parameters_by_the_models_names():
    values = bk.parameter_set("browser-jason-lean+gyrobike-flywheel", model="gyro+lean")
    names = [p["name"] for p in bk.model_info("gyro+lean")["parameters"]]
    assert list(values) == names
    assert "mg_gyro" in values and "mg_lean" in values
    # The leaning rider's lam is computed from the bicycle (the nominal pitch).
    lean = bk.System("lean", "browser-jason-lean")
    assert lean.parameters["lam"] == pytest.approx(values["lam"])


def test_overrides_and_nominal_speeds():
    lean = bk.System("lean", "browser-jason-lean", set={"k9": 128, "c9": 50})
    assert lean.parameters["k9"] == 128 and lean.parameters["c9"] == 50
    assert bk.System("lean", "browser-jason-lean", set="k9=128,c9=50").parameters == lean.parameters
    gyro = bk.System("gyro", "gyrobike", nominal={"u9": -104.7})
    assert gyro.nominal == {"u9": -104.7}
    still = bk.System("gyro", "gyrobike")
    assert not np.allclose(gyro.eig(2.0), still.eig(2.0))
    # The flywheel rate as a sweep variable at the same speed gives the same eigenvalues.
    swept = still.sweep("u9", [0.0, -104.7], 2.0)
    np.testing.assert_allclose(np.sort_complex(swept[1]), np.sort_complex(gyro.eig(2.0)), atol=1e-10)
    np.testing.assert_allclose(np.sort_complex(swept[0]), np.sort_complex(still.eig(2.0)), atol=1e-10)


def test_builtin_names_and_files(tmp_path):
    assert "benchmark" in bk.parameter_sets() and "gyrobike" in bk.parameter_sets()
    text = "".join(f"{k} = {v!r}+/-0.0\n" for k, v in BENCHMARK.items())
    path = tmp_path / "MyBike.txt"
    path.write_text(text)
    from_file = bk.System("whipple", path)
    assert from_file.set_name == "MyBike" and str(path) in from_file.source
    check_same(from_file, bk.System())
    assert bk.System("whipple", str(path)).parameters == from_file.parameters


def test_rider_seated_gives_a_benchmark_dict():
    seated = bk.rider("jason", seat_on="rigid")
    assert set(seated) == {"configuration", "rider", "combined", "arms"}
    assert seated["rider"]["mB"] == pytest.approx(83.5)
    # The combined bicycle is a benchmark dict: the same system as `rigid+jason` on the command line.
    combined = bk.System("whipple", seated["combined"])
    check_same(combined, bk.System("whipple", "rigid+jason"), tol=1e-9)
    body = bk.rider("jason")
    assert body["com"].shape == (3,) and body["inertia"].shape == (3, 3)
    assert body["mass"] == pytest.approx(sum(s["mass"] for s in body["segments"].values()))
    with pytest.raises(bk.BicycleError, match="`nobody`"):
        bk.rider("nobody")
    with pytest.raises(bk.BicycleError, match="`tandem`"):
        bk.rider("jason", seat_on="tandem")


def test_catalogue_descriptions():
    names = bk.models()
    assert names[0] == "whipple" and "gyro+lean" in names
    info = bk.model_info("whipple")
    assert [c["name"] for c in info["coordinates"]] == ["q1", "q2", "q3", "q4", "q5", "q6", "q7", "q8"]
    assert info["dependent_coordinates"] == ["q5"]
    assert info["dependent_speeds"] == ["u1", "u2", "u3", "u5", "u8"]
    assert info["reduced_states"] == ["q4", "q7", "u4", "u7"]
    rr = next(p for p in info["parameters"] if p["name"] == "rr")
    assert rr["unit"] == "m" and rr["doc"] and rr["key"] == "rr"
    mg = next(p for p in bk.model_info("gyro+lean")["parameters"] if p["name"] == "mg_lean")
    assert mg["key"] == "lean.mg" and mg["component"] == "lean"
    system = bk.System("gyro+lean", "browser-jason-lean+gyrobike-flywheel")
    assert system.info == bk.model_info("gyro+lean")
    assert system.coordinates == [c["name"] for c in system.info["coordinates"]]
    assert repr(system) == "System(model='gyro+lean', params='browser-jason-lean+gyrobike-flywheel')"


def test_values_the_model_does_not_use_are_a_warning():
    with pytest.warns(UserWarning, match=r"model `whipple` does not use.*gyro\.mg"):
        bk.System("whipple", "gyrobike")


def test_a_measured_inertia_a_little_outside_the_triangle_inequality_is_a_warning():
    # moorepants/BicycleParameters' BrowserBenchmark.txt, verbatim: its rear frame's largest principal
    # moment exceeds the sum of the other two by 2.3%, within the pendulum measurement's uncertainty.
    import pathlib

    browser = pathlib.Path(__file__).parents[2] / "bicycle/tests/data/bicycleparameters/BrowserBenchmark.txt"
    with pytest.warns(UserWarning, match=r"the inertia of the rear frame .* by 2\.3%"):
        system = bk.System("whipple", str(browser))
    assert len(system.eig([5.0])[0]) == 4


def test_components_in_any_order_name_one_model():
    a = bk.System("lean+gyro", "browser-jason-lean+gyrobike-flywheel")
    assert a.info == bk.model_info("gyro+lean")
