"""Uncertainties and sensitivities from Python (issue 26), as the command line gives them."""

import json
import subprocess
import warnings

import pytest

import bicycle_kane as bk

from test_errors import cli


def rigid():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return bk.System("whipple", "rigid")


def test_critical_speeds_carry_their_uncertainties():
    speeds = rigid().critical_speeds(samples=500, seed=3)
    assert 0.02 < speeds["std"]["weave"] < 0.05
    mc = speeds["monte_carlo"]
    assert mc["samples"] == 500 and mc["failed"] == 0
    assert abs(mc["mean"]["weave"] - speeds["weave"]) < 4 * speeds["std"]["weave"] / 500**0.5 + 1e-3
    # An exact set has none.
    assert "std" not in bk.System("whipple", "benchmark").critical_speeds()


@pytest.mark.skipif(cli() is None, reason="the bicycle binary is not built")
def test_the_same_numbers_as_the_command_line():
    out = subprocess.run(
        [str(cli()), "critical-speeds", "--params", "rigid", "--samples", "200", "--seed", "5", "--format", "json"],
        capture_output=True, text=True, check=True,
    )
    expected = json.loads(out.stdout)
    got = rigid().critical_speeds(samples=200, seed=5)
    assert got["std"] == expected["std"]
    assert got["monte_carlo"]["mean"] == expected["monte_carlo"]["mean"]


def test_sensitivity_is_ranked_and_gravity_has_elasticity_one_half():
    rows = bk.System("whipple", "benchmark").sensitivity()
    assert rows[0]["name"] == "rf"
    g = next(r for r in rows if r["name"] == "g")
    for quantity in ["weave speed", "capsize speed", "bifurcation speed"]:
        assert abs(g["elasticity"][quantity] - 0.5) < 1e-9
    at_speed = bk.System("whipple", "benchmark").sensitivity(speed=5.0)
    assert "im weave (3)" in at_speed[0]["derivative"]
