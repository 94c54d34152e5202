"""With the real BicycleParameters package (skipped where it is not installed; .ci/run does not
install it): its parameter sets and Bicycle objects go straight in, and our linear model equals its
Meijaard2007Model."""

import os

import numpy as np
import pytest

import bicycle_kane as bk

bp = pytest.importorskip("bicycleparameters")
from bicycleparameters.models import Meijaard2007Model  # noqa: E402
from bicycleparameters.parameter_dicts import meijaard2007_browser_jason  # noqa: E402
from bicycleparameters.parameter_sets import Meijaard2007ParameterSet  # noqa: E402


def test_meijaard2007_parameter_set_and_model():
    par_set = Meijaard2007ParameterSet(meijaard2007_browser_jason, True)
    system = bk.System("whipple", par_set)
    model = Meijaard2007Model(par_set)
    speeds = np.linspace(0.0, 10.0, 21)
    theirs, _ = model.calc_eigen(v=speeds)
    ours = system.eig(speeds)
    for k in range(len(speeds)):
        np.testing.assert_allclose(np.sort_complex(ours[k]), np.sort_complex(theirs[k]), atol=1e-11)
    for a, b in zip(model.form_reduced_canonical_matrices(), system.canonical()):
        np.testing.assert_allclose(b, np.asarray(a, dtype=float), rtol=1e-12, atol=1e-12)


def test_bicycle_object_with_uncertain_values():
    data = os.path.join(os.path.dirname(bp.__file__), "app-data")
    bicycle = bp.Bicycle("Benchmark", pathToData=data)
    benchmark = {k: getattr(v, "nominal_value", v) for k, v in bicycle.parameters["Benchmark"].items()}
    np.testing.assert_array_equal(bk.System("whipple", bicycle).eig(5.0), bk.System("whipple", benchmark).eig(5.0))
